"""snap: approximate fingers to the exact stance (1e-9 perturbations come back exactly), clear errors beyond TOL."""
from __future__ import annotations

import json
import pickle

import pytest
from hypothesis import assume, example, given, settings, strategies as st

from exactgrasp import api, load_scene, snap
from exactgrasp.cli import main
from exactgrasp.errors import SnapError
from exactgrasp.numbers import Rational
from exactgrasp.testing import basket_scenes

HEXAGON = "examples/hexagon.json"
EPS = Rational(1, 10 ** 9)


def _perturbed(points, dx):
    (x1, y1), (x2, y2) = points
    return [[str(x1 + dx[0]), str(y1 - dx[1])], [str(x2 - dx[1]), str(y2 + dx[0])]]


def test_hexagon_perturbed_by_1e9_returns_the_stance():
    s = load_scene(HEXAGON)
    m = s.to_mapping()
    m["fingers"] = _perturbed(s.finger_points, (EPS, EPS / 2))
    r = snap(m, tolerance="1e-8")
    assert tuple(mv.point for mv in r.moves) == s.finger_points
    assert r.scene.fingers == s.fingers
    assert all(mv.distance_squared <= Rational(1, 10 ** 16) for mv in r.moves)
    assert api.grasp_status(r.scene).basket
    assert pickle.loads(pickle.dumps(r)).moves == r.moves and len(repr(r)) < 120


def test_python_floats_are_read_by_their_binary_value():
    s = load_scene(HEXAGON)
    part = {k: v for k, v in s.to_mapping().items() if k != "fingers"}
    r = snap(part, [tuple(float(c) for c in p) for p in s.finger_points], tolerance=Rational(1, 10 ** 12))
    assert r.scene.finger_points == s.finger_points


def test_beyond_tolerance_names_the_nearest_stance():
    s = load_scene(HEXAGON)
    m = s.to_mapping()
    m["fingers"] = _perturbed(s.finger_points, (Rational(1, 1000), 0))
    with pytest.raises(SnapError) as e:
        snap(m, tolerance="1e-6")
    err = e.value
    assert err.exit_status == 2 and isinstance(err, ValueError)
    assert err.nearest["piece"] == 2 and "piece 2" in str(err) and "a move of" in str(err)
    assert 0 < float(err.distance) <= 2e-3
    # with a tolerance above the distance it snaps
    snap(m, tolerance="0.002")


def test_boundary_snap_only_projects():
    s = load_scene(HEXAGON)
    m = s.to_mapping()
    # off the boundary, outward along edge 0's normal by 1e-9 (and finger 2 inside)
    (x1, y1), (x2, y2) = s.finger_points
    m["fingers"] = [[str(x1 - EPS), str(y1 - EPS)], [str(x2 - EPS), str(y2)]]
    r = snap(m, tolerance="1e-8", to="boundary")
    assert r.target == "boundary" and r.piece is None
    for mv in r.moves:
        assert s.polygon.locate_on_boundary(mv.point)
        assert mv.distance_squared <= Rational(1, 10 ** 16) * 4
    with pytest.raises(SnapError):
        snap(m, tolerance="1e-12", to="boundary")


def _pieces_through(s):
    """``(t0, coordinates)`` of every basket piece through the scene's stance: the piece parameter and
    the stance's coordinates as affine functions ``(g0, g1)`` of ``t`` (read off the piece's ends)."""
    P = s.polygon
    out = []
    for p in api.layout(s).pieces:
        if p.stability != "basket" or p.region or p.start == p.end:
            continue
        (e1, a1), (e2, a2) = p.start
        (_, c1), (_, c2) = p.end
        funcs = [(Rational(0), Rational(1)), (a1, c1 - a1), (a2, c2 - a2)]
        for e, a, c in ((e1, a1, c1), (e2, a2, c2)):
            A, C = P.point(e, a), P.point(e, c)
            funcs += [(A[0], C[0] - A[0]), (A[1], C[1] - A[1])]
        # t0 from the finger points (a contact u = 1 is the next edge's u = 0: the points are unique)
        cand = [((s.finger_points[i][k] - g0) / g1) for i in (0, 1) for k, (g0, g1) in
                enumerate(funcs[3 + 2 * i: 5 + 2 * i]) if g1 != 0]
        if not cand:
            continue
        t0 = cand[0]
        if 0 < t0 < 1 and all(g0 + t0 * g1 == s.finger_points[i][k] for i in (0, 1)
                              for k, (g0, g1) in enumerate(funcs[3 + 2 * i: 5 + 2 * i])):
            out.append((t0, funcs))
    return out


def _no_other_simple_stance(t0, funcs, half_width, q_max):
    """No coordinate takes a rational of denominator ``<= q_max`` at another ``t`` within ``half_width``
    of ``t0`` (brute force over the denominators, exact)."""
    import math

    for g0, g1 in funcs:
        v, h = g0 + t0 * g1, abs(g1) * half_width
        for q in range(1, q_max + 1):
            for p in range(math.floor((v - h) * q), math.ceil((v + h) * q) + 1):
                if v - h <= Rational(p, q) <= v + h and Rational(p, q) != v:
                    return False
    return True


# Failing examples of an earlier snap, pinned: a window end rounded through a 53-bit float (no
# simplest t, the nearest stance kept), and exact stances of tiny parts (huge denominators) moved
# to a simpler neighbour.
_SEED8 = {"vertices": [["0", "0"], ["180/29", "-189/29"], ["12", "-1"], ["228/29", "97/29"], ["102/29", "-23/29"],
                       ["62/29", "19/29"], ["188/29", "139/29"], ["168/29", "160/29"]],
          "fingers": [["461719/243890", "-9696099/4877800"], ["1218599/243890", "82377/24389"]]}
_TINY3 = {"vertices": [["0", "0"], ["6171/10000000000", "383/1000000000"], ["0", "10001/10000000000"]],
          "fingers": [["1244415006461/4220011280000000000", "231701967659/1266003384000000000"],
                      ["0", "156823/480000000000"]]}
_TINY9 = {"vertices": [["0", "0"], ["1/10000000000", "-1/1000000"], ["0", "10001/10000000000"]],
          "fingers": [["149995001/24000000240000000000", "-149995001/2400000024000000"],
                      ["51007250174993/960096004800000000000000", "-20001332116518331/320032001600000000000000"]]}
_THIN = {"vertices": [["0", "-833/10000000000"], ["999999999999/10000000000", "-2183/400000000"],
                      ["0", "82431/1250000000"]],
         "center_of_mass": ["333333333333/10000000000", "15101/750000000"],
         "fingers": [["233880780187747157985711760850122989147/7511090072305841065015753520000000000",
                      "-19792342037828330319109194295213/11266635108458761597523630280000000000"],
                     ["666666666665503590399527496409600473/159999999999761572615124800000000000",
                      "30225457999953894204986121331757/479999999999284717845374400000000000"]]}
_TINY10 = {"vertices": [["0", "-1/5000000000"], ["5001/10000000000", "2499/5000000000"], ["0", "9999/10000000000"]],
           "fingers": [["97955838917/400080008000000000", "11467527617/46884375937500000"],
                       ["0", "193648751/600000000000000"]]}
_VERTEX11 = {"vertices": [["0", "0"], ["36/5", "-48/5"], ["44/5", "-42/5"], ["11/5", "2/5"], ["27/5", "14/5"],
                          ["24/5", "18/5"]],
             "fingers": [["11/5", "2/5"], ["2557/1120", "-2557/840"]]}
# A short piece on a large part: the finger coordinates offered to the simplest-stance rule were
# another piece's (the last one the nearest-piece loop had looked at).
_SHORT = {"vertices": [["-642537049471/10000000000", "0"], ["-94429001/1250000000", "-249778009757/10000000000"],
                       ["1545349/10000000000", "0"], ["0", "499999915179/5000000000"]],
          "fingers": [["-11463914023277647226841615083358824230623150739/423382506408067890401413806084995050000000000",
                       "-1531479294010317427008727279271677871572142981/105845626602016972600353451521248762500000000"],
                      ["158533430806919993864058809092411568868521/1169597602405662388950750622250059050000000000",
                       "-1832163118004834694773326399617228672883531/292399400601415597237687655562514762500000000"]]}


@settings(deadline=None)
@given(basket_scenes(), st.integers(-3, 3), st.integers(-3, 3))
@example(_SHORT, 0, 1)
@example(_SEED8, 0, 1)
@example(_VERTEX11, 0, 2)
@example(_TINY10, 0, 0)
@example(_SEED8, 3, -3)
@example(_TINY3, 0, 0)
@example(_TINY9, 0, 0)
@example(_THIN, 0, 0)
@example(_THIN, 2, 1)
def test_snap_returns_a_perturbed_basket_stance_exactly(data, i, j):
    _check_perturbed(data, i, j)


@pytest.mark.slow
@settings(max_examples=300, deadline=None)
@given(basket_scenes(), st.integers(-3, 3), st.integers(-3, 3))
def test_snap_returns_a_perturbed_basket_stance_exactly_many(data, i, j):
    """The same promise on 300 fresh draws (the default run has the profile's few)."""
    _check_perturbed(data, i, j)


def _check_perturbed(data, i, j):
    """The promise of :func:`snap`: the stance ``basket_scenes`` draws sits at ``t = k/8`` of its piece;
    perturbed by at most ``sqrt(2) 1e-9`` with a tolerance of ``2e-9`` it comes back exactly whenever
    no other stance within the tolerance has a coordinate as simple (checked here by brute force on
    the piece's own parametrisation, not by snap's code); an exact stance comes back unperturbed."""
    s = load_scene(data)
    m = dict(data)
    m["fingers"] = _perturbed(s.finger_points, (EPS * i / 3, EPS * j / 3))
    tol = Rational(2, 10 ** 9)
    if (i, j) != (0, 0):
        through = _pieces_through(s)
        assume(through)
        for t0, funcs in through:
            # every t whose fingers are both within tol of the perturbed ones is this close to t0
            d = [max(abs(funcs[3 + 2 * k][1]), abs(funcs[4 + 2 * k][1])) for k in (0, 1)]
            assume(max(d) > 0)
            q = int(Rational(t0).denominator)
            assume(_no_other_simple_stance(t0, funcs, (tol + EPS * 2) / max(d), q))
    r = snap(m, tolerance=tol)
    assert tuple(mv.point for mv in r.moves) == s.finger_points
    assert all(mv.distance_squared <= tol * tol for mv in r.moves)
    assert api.grasp_status(r.scene).basket


def test_cli_snap_on_depth_check_layout_drop_off(tmp_path, capsys):
    s = load_scene(HEXAGON)
    m = s.to_mapping()
    m["fingers"] = [[float(c) for c in p] for p in s.finger_points]   # a float export
    f = tmp_path / "approx.json"
    f.write_text(json.dumps(m))
    assert main(["depth", str(f), "--fast"]) == 2             # not exactly on the boundary
    capsys.readouterr()
    assert main(["depth", str(f), "--fast", "--snap", "1e-9", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["basket"] and out["snap"]["target"] == "basket"
    assert [mv["contact"]["u"]["exact"] for mv in out["snap"]["moves"]] == ["829/2158", "829/1992"]
    for cmd in (["check"], ["layout"], ["drop-off", "--fast"]):
        assert main(cmd + [str(f), "--snap", "1e-9", "--json"]) == 0
        assert "snap" in json.loads(capsys.readouterr().out)
    assert main(["check", str(f), "--snap", "boundary:1e-9"]) == 0
    assert "snap: finger 1 moved" in capsys.readouterr().out
    assert main(["depth", str(f), "--snap", "1e-20"]) == 2
    assert "no basket stance within" in capsys.readouterr().err


@given(st.fractions(min_value=-10 ** 6, max_value=10 ** 6), st.integers(1, 60))
@example(__import__("fractions").Fraction(1421400695045432457028073, 259407341636406038400000000), 40)
def test_simplest_between_holds_its_interval_at_any_size(x, k):
    """Exact integer floors: large numerators and denominators (a 53-bit floor was wrong there and
    left an empty interval or a zero division)."""
    from exactgrasp.planning.snap import simplest_between

    q = Rational(x.numerator, x.denominator)
    w = Rational(1, 10 ** k)
    v = simplest_between(q - w, q + w)
    assert q - w <= v <= q + w
    assert v.denominator <= q.denominator
