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


@pytest.mark.slow  # open (issue 16): on some random parts snap returns another stance within the tolerance
@settings(max_examples=20, deadline=None)
@given(basket_scenes(), st.integers(-3, 3), st.integers(-3, 3))
def test_snap_returns_a_perturbed_basket_stance_exactly(data, i, j):
    s = load_scene(data)
    # The claim is for parts far larger than the tolerance: on a part 1e-10 across, a simpler
    # stance within 2e-9 of the fingers is a different, equally valid answer.
    P = s.polygon
    assume(min(abs(P.edge_vector(k)[0]) + abs(P.edge_vector(k)[1]) for k in range(P.n)) > Rational(1, 10 ** 6))
    # Fingers on horizontal edges form a 2-D patch of stances (every nearby pair is one): there
    # snap returns a stance within the tolerance, not necessarily the unperturbed one.
    assume(not any(P.edge_vector(c.edge)[1] == 0 for c in s.fingers))
    m = dict(data)
    m["fingers"] = _perturbed(s.finger_points, (EPS * i / 3, EPS * j / 3))
    # a tolerance a little above the perturbation; the stance's denominators are small
    r = snap(m, tolerance="2e-9")
    assert tuple(mv.point for mv in r.moves) == s.finger_points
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
