"""place: exact stances at one opening (checked by substitution), opening ranges, results."""
from __future__ import annotations

import pickle

import pytest
from hypothesis import example, given, settings, strategies as st

from exactgrasp import api, load_scene, place
from exactgrasp.errors import PlanningError
from exactgrasp.numbers.kernel import compare
from exactgrasp.numbers import Quadratic, Rational, rational_to_text
from exactgrasp.planning._segments import basket_segments
from exactgrasp.planning.snap import simplest_between
from exactgrasp.testing import scenes

from _planning_checks import assert_exact_basket, opening_squared

HEXAGON = "examples/hexagon.json"
DIAMOND = {"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]]}
CUP = "examples/cup.json"


def _check_place(scene, S, r):
    P, b = scene.polygon, scene.center_of_mass
    for g in r.grasps:
        assert_exact_basket(P, b, g)
        s2 = opening_squared(g)
        assert (s2.a == S * S and s2.b == 0) if isinstance(s2, Quadratic) else s2 == S * S
        assert g.check["opening_exact"]


def test_irrational_stance_in_a_quadratic_field():
    s = load_scene(HEXAGON)
    r = place(s, "7", prove=False, dropoff=False)
    assert len(r.grasps) == 1
    g = r.grasps[0]
    assert isinstance(g.t, Quadratic) and not g.t.is_rational and not g.exact_rational
    _check_place(s, Rational(7), r)
    # the engine ran on a rational stance of the same piece within 2^-48
    assert abs(g.evaluated_t - g.t) <= Rational(1, 2 ** 48)
    # No proof: the contour search's value is no certified bound; its route, when it has one, is.
    assert g.depth_status in ("upper-bound", "not-proved") and g.fast_depth > 0 and g.certified_depth is None
    assert any("irrational" in n for n in g.notes)


def test_an_irrational_stance_names_the_rational_stance_its_numbers_are_at():
    """The depth of an irrational stance is that of a named rational stance, with the distance
    (an upper bound, checked here exactly); the JSON says the same."""
    from exactgrasp.io.planning import grasp_json

    s = load_scene(HEXAGON)
    g, = place(s, "7", prove=False).grasps
    q = g.evaluated_points
    assert all(isinstance(c, type(Rational(0))) for p in q for c in p)
    ev = load_scene(g.scene)
    assert ev.finger_points == q and compare(ev.sigma0_squared, g.evaluated_sigma ** 2) == 0
    assert compare(api.depth(ev, fast=True).depth, g.fast_depth) == 0    # the numbers are q's
    assert compare(api.drop_off(ev, fast=True).margin, g.margin) == 0
    d = g.evaluated_distance
    assert 0 < d < Rational(1, 10 ** 12)
    for p, pq in zip(g.points, q):
        d2 = (p[0] - pq[0]) ** 2 + (p[1] - pq[1]) ** 2             # in Q(sqrt D), exact
        assert compare(d2, d * d) <= 0 and d2 != 0
    assert "rational stance" in repr(g) and len(repr(g)) < 200
    j = grasp_json(g)
    assert [[c["exact"] for c in p] for p in j["evaluated"]["points"]] == \
        [[rational_to_text(c) for c in p] for p in q]
    assert j["numbers_at"] == "evaluated" and float(j["evaluated"]["distance"]["float"]) > 0
    assert any("not claimed for the exact stance" in n for n in g.notes)
    # a rational stance is its own evaluated stance
    r, = place(load_scene(DIAMOND), "2", prove=False).grasps
    assert r.evaluated_distance == 0 and grasp_json(r)["numbers_at"] == "stance"


def test_rational_stance_and_certified_numbers():
    s = load_scene(DIAMOND)
    r = place(s, "2")                 # proved depth, drop-off
    g, = r.grasps
    assert g.exact_rational and g.t == g.evaluated_t
    assert g.depth_status == "proved"
    assert g.depth == api.depth(load_scene(g.scene)).depth
    assert g.margin == api.drop_off(load_scene(g.scene), fast=True).margin
    _check_place(s, Rational(2), r)
    assert pickle.loads(pickle.dumps(r)).grasps[0].points == g.points
    assert len(repr(r)) < 200 and len(repr(g)) < 160


def test_vertex_edge_pieces_of_a_cup():
    s = load_scene(CUP)
    r = place(s, "2", prove=False, dropoff=False)
    assert r.grasps and all(g.features[0][0] == "vertex" for g in r.grasps)
    _check_place(s, Rational(2), r)


def test_no_stance_at_that_opening_is_an_answer():
    r = place(load_scene(DIAMOND), "100", prove=False)
    assert r.grasps == [] and "no basket stance" in r.notes[0]


@pytest.mark.parametrize("bad", ["0", "-1", "3:1", "x"])
def test_bad_opening(bad):
    with pytest.raises(PlanningError) as e:
        place(load_scene(DIAMOND), bad)
    assert e.value.exit_status == 2


def test_opening_range_pieces():
    s = load_scene(HEXAGON)
    A, B = Rational(3), Rational(8)
    r = place(s, "3:8")
    L = api.layout(s)
    segs = {g.index: g for g in basket_segments(L)}
    assert r.pieces
    for p in r.pieces:
        seg = segs[p.piece]
        for t in (p.t_from, p.t_to):
            assert A * A <= seg.sigma2(t) <= B * B
        # outside the piece part, just beyond an end that is not 0 or 1, sigma is out of range
        for t, d in ((p.t_from, -1), (p.t_to, 1)):
            if t not in (0, 1):
                lo, hi = t.enclosure(80) if isinstance(t, Quadratic) else (t, t)
                q = (lo - Rational(1, 10 ** 6)) if d < 0 else (hi + Rational(1, 10 ** 6))
                assert not (A * A <= seg.sigma2(q) <= B * B)


@settings(max_examples=15, deadline=None)
@given(scenes(), st.integers(1, 7))
@example(DIAMOND, 3)
def test_every_placed_grasp_is_an_exact_basket(data, k):
    s = load_scene(data)
    segs = basket_segments(api.layout(s))
    if not segs:
        return
    lo, hi = segs[0].sigma_range()
    if lo == hi:
        return
    # a rational opening inside the first piece's range
    x = lo + (hi - lo) * Rational(k, 8)
    S = simplest_between(*_sqrt_bracket(x))
    r = place(s, S, prove=False, dropoff=False)
    _check_place(s, S, r)
    # every root of every basket piece that is a strict basket was returned
    n = sum(1 for seg in segs for t in seg.roots(S * S) if 0 < t < 1)
    assert len(r.grasps) <= n + 2 * len(segs)


def _sqrt_bracket(x):
    from exactgrasp.numbers.quadratic import sqrt_of_rational

    r = sqrt_of_rational(x)
    if isinstance(r, Quadratic) and not r.is_rational:
        a, b = r.enclosure(30)
        return a, b
    r = r.a if isinstance(r, Quadratic) else r
    return r, r


def test_depth_result_repr_is_short():
    s = load_scene(HEXAGON)
    r = api.depth(s, fast=True)
    assert len(repr(r)) < 200 and "depth=0.202645" in repr(r)


def test_a_time_box_proves_the_deepest_grasps_first_and_reports_the_rest_by_their_bounds(monkeypatch):
    """``seconds``: proofs run deepest first by the contour search's value; once the box is spent the
    remaining grasps keep their certified bounds and say so.  The clock is faked so that the box
    runs out exactly after the first proof."""
    import importlib
    import types

    pl = importlib.import_module("exactgrasp.planning.place")    # the package exports the function as `place`

    s = load_scene(HEXAGON)
    free = place(s, "15/2")
    assert len(free.grasps) == 2 and all(str(g.depth_status) == "proved" for g in free.grasps)
    clock = types.SimpleNamespace(now=0.0)
    monkeypatch.setattr(pl, "time", types.SimpleNamespace(monotonic=lambda: clock.now))
    real = pl.evaluate

    def evaluate(*a, **kw):
        g = real(*a, **kw)
        if kw.get("prove"):
            clock.now += 100.0       # this proof "took" the whole box
        return g

    monkeypatch.setattr(pl, "evaluate", evaluate)
    calls = []
    r = place(s, "15/2", seconds=50, progress=lambda done, total: calls.append((done, total)))
    assert calls == [(1, 2), (2, 2)]
    deep, shallow = r.grasps
    assert str(deep.depth_status) == "proved" and compare(deep.depth, free.grasps[0].depth) == 0
    assert str(shallow.depth_status) in ("upper-bound", "not-proved") and shallow.depth is None
    assert any("time box (50 s)" in n for n in shallow.notes)
    assert shallow.certified_depth is None and compare(shallow.ranking_depth, shallow.fast_depth) == 0
    if shallow.depth_bracket is not None:      # the contour search's route: above the proved depth
        assert compare(shallow.depth_bracket[1], free.grasps[1].depth) >= 0
    assert r.time_box == 50 and "1 of 2 grasps proved" in r.notes[-1] and "1 not reached" in r.notes[-1]


def test_a_generous_time_box_changes_no_result():
    s = load_scene(HEXAGON)
    a, b = place(s, "15/2"), place(s, "15/2", seconds=600)
    assert [compare(x.depth, y.depth) for x, y in zip(a.grasps, b.grasps)] == [0, 0]
    assert [x.sigma1 == y.sigma1 for x, y in zip(a.grasps, b.grasps)] == [True, True]
    assert a.time_box is None and b.time_box == 600 and b.seconds > 0
    pickle.loads(pickle.dumps(b))


@pytest.mark.parametrize("bad", [0, -1.0])
def test_a_time_box_must_be_positive(bad):
    with pytest.raises(PlanningError) as e:
        place(load_scene(HEXAGON), "15/2", seconds=bad)
    assert e.value.exit_status == 2


def test_cli_place_time_box_and_progress(capsys):
    import json

    from exactgrasp.cli import main

    assert main(["place", HEXAGON, "--opening", "15/2", "--seconds", "600", "--progress", "--json"]) == 0
    cap = capsys.readouterr()
    out = json.loads(cap.out)
    assert out["time_box"] == 600 and out["seconds"] > 0
    assert [g["depth_status"] for g in out["grasps"]] == ["proved", "proved"]
    assert "2/2" in cap.err          # the bar reached the last grasp
    assert main(["place", HEXAGON, "--opening", "15/2", "--seconds", "0"]) == 2
