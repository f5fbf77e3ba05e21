"""select: chosen grasps are exact baskets with the engine's numbers; the margin constraint; rotations;
a brute-force sweep over the basket pieces (slow)."""
from __future__ import annotations

import json
import pickle

import pytest
from hypothesis import given, settings

from exactgrasp import api, load_scene, select
from exactgrasp.cli import main
from exactgrasp.errors import ExactGraspError, PlanningError
from exactgrasp.numbers import Rational
from exactgrasp.numbers.kernel import compare
from exactgrasp.planning._segments import basket_segments, stance_problem
from exactgrasp.testing import convex_polygons, scenes

from _planning_checks import assert_exact_basket

DIAMOND = {"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]]}
HEXAGON = "examples/hexagon.json"


def _check_grasps(r):
    for g in r.grasps:
        s = load_scene(g.scene)
        assert api.grasp_status(s).basket
        assert_exact_basket(s.polygon, s.center_of_mass, g)
        assert g.exact_rational and s.finger_points == g.points
        assert compare(g.fast_depth, api.depth(s, fast=True).depth) == 0
        if g.margin is not None:
            assert compare(g.margin, api.drop_off(s, fast=True).margin) == 0
    assert len({(g.rotation, g.piece) for g in r.grasps}) == len(r.grasps)


def test_select_hexagon_with_a_margin():
    r = select(load_scene(HEXAGON), top=2, margin="1/4", prove=False)
    assert len(r.grasps) == 2
    assert all(g.margin >= Rational(1, 4) for g in r.grasps)
    _check_grasps(r)
    # the ranking is by the fast lower bound, deepest first
    assert compare(r.grasps[0].fast_depth, r.grasps[1].fast_depth) >= 0
    # every candidate meeting the margin that beat the best was evaluated and rejected by it
    for c in r.candidates:
        if c.margin is not None and c.margin >= Rational(1, 4):
            assert compare(c.fast_depth, r.grasps[0].fast_depth) <= 0
    assert "not a proved optimum" in r.search and len(repr(r)) < 300
    assert pickle.loads(pickle.dumps(r)).grasps[0].points == r.grasps[0].points


def test_select_proves_the_chosen_depth():
    r = select(DIAMOND, top=1, budget_seconds=60)
    g, = r.grasps
    assert g.depth_status == "proved" and r.certified == 1
    assert g.depth == api.depth(load_scene(g.scene)).depth
    assert compare(g.depth, g.fast_depth) >= 0        # the fast depth is a lower bound


def test_select_opening_range():
    r = select(load_scene(HEXAGON), opening="7:15/2", top=3, prove=False)
    for c in r.candidates:
        assert Rational(49) <= c.sigma_squared <= Rational(225, 4)
    _check_grasps(r)


def test_select_over_rational_rotations():
    s = load_scene(DIAMOND)
    r = select(s, rotations=4, top=2, prove=False)
    assert r.rotations[0] == 0 and None in r.rotations       # identity and the half turn
    _check_grasps(r)
    for g in r.grasps:
        rs = load_scene(g.scene)
        assert rs.polygon.area == s.polygon.area and rs.center_of_mass == s.center_of_mass


def test_bad_options():
    with pytest.raises(PlanningError):
        select(DIAMOND, top=0)
    with pytest.raises(PlanningError):
        select(DIAMOND, tolerance="2")


def test_cli_select_and_place_json(capsys):
    assert main(["select", HEXAGON, "--top", "1", "--fast", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    g = out["grasps"][0]
    assert g["depth_status"] in ("lower-bound", "bracket") and out["candidates"] > 0
    assert "not proved" in g["proved_sides"] and g["depth"] is None
    assert main(["place", HEXAGON, "--opening", "7", "--fast", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["grasps"][0]["check"]["opening_exact"] is True
    assert main(["select", HEXAGON, "--margin", "x"]) == 2


def _sweep(scene, k=32):
    """Dense exact sampling of every basket piece at t = i/k: the best fast depth found."""
    problem = api.problem_of(scene)
    best = None
    for seg in basket_segments(api.layout(problem), problem.shared):
        for i in range(k + 1):
            sp = stance_problem(problem, seg, Rational(i, k))
            if not api.grasp_status(sp).basket:
                continue
            try:
                d = api.depth(sp, mode="auto", fast=True).depth
            except ExactGraspError:
                continue
            if d is not None and (best is None or compare(d, best) > 0):
                best = d
    return best


@pytest.mark.slow
@settings(max_examples=12, deadline=None)
@given(scenes(convex_polygons(min_vertices=3, max_vertices=6)))
def test_bruteforce_sweep_finds_nothing_much_deeper(data):
    """The sweep's best over select's best (fast depths), all pieces refined: the gap is within the stated
    tolerance in depth terms (measured: see the README's Planning section)."""
    s = load_scene(data)
    r = select(s, top=1, prove=False, refine_pieces=1000, tolerance=Rational(1, 32))
    sweep = _sweep(s)
    if sweep is None:
        return
    assert r.grasps
    gap = float(sweep) - float(r.grasps[0].fast_depth)
    assert gap <= 0.05 * float(sweep) + 1e-12, (gap, float(sweep))


def test_proofs_share_one_budget_in_ranking_order():
    """With no proof budget nothing is called proved: each chosen grasp keeps the contour search's
    certified bounds; a small budget goes to the best-ranked grasp first."""
    r = select(load_scene(HEXAGON), top=2, budget_seconds=0)
    assert len(r.grasps) == 2 and r.certified == 0 and r.proof_seconds == 0
    for g in r.grasps:
        assert g.depth is None and g.depth_status in ("bracket", "lower-bound")
        assert "not proved" in g.proved_sides and any("budget" in n for n in g.notes)
        lo = g.depth_bracket[0] if g.depth_bracket else g.fast_depth
        assert compare(lo, g.fast_depth) == 0
    assert "0 of 2 proved" in r.search
    r = select(load_scene(HEXAGON), top=2, budget_seconds=0.5)
    best = max(r.grasps, key=lambda g: float(g.fast_depth))
    assert not any("spent" in n for n in best.notes), "the best-ranked grasp's proof starts"
    for g in r.grasps:
        assert g.depth_status in ("proved", "caged") or (g.depth is None and "not proved" in g.proved_sides)


def test_unproved_bounds_hold_the_proved_depth():
    """The bounds a grasp keeps without a proof hold the depth the proof finds (an independent run)."""
    g, = select(DIAMOND, top=1, budget_seconds=0).grasps
    lo, hi = g.depth_bracket if g.depth_bracket else (g.fast_depth, None)
    proved = api.depth(load_scene(g.scene), budget_seconds=60).depth
    assert compare(lo, proved) <= 0 and (hi is None or compare(proved, hi) <= 0)


def test_proofs_run_side_by_side_on_a_pool():
    """With workers the chosen grasps are proved in parallel, each to the same depth as a proof
    run alone; the search statement says how the budget was shared."""
    r = select(DIAMOND, top=2, rotations=2, budget_seconds=120, workers=2)
    assert len(r.grasps) == 2 and "side by side on 2 processes" in r.search
    for g in r.grasps:
        assert g.depth_status == "proved"
        assert compare(g.depth, api.depth(load_scene(g.scene), budget_seconds=120).depth) == 0


def test_side_by_side_shares_grow_as_the_queue_empties(monkeypatch):
    """The pool scheduler: at most ``workers`` proofs in flight, started in ranking order, each
    with an equal share of the processes' remaining time among the proofs not started yet (the
    last one all of it), results in the calls' order."""
    import threading
    import time as _time
    from concurrent.futures import ThreadPoolExecutor

    import importlib

    sel = importlib.import_module("exactgrasp.planning.select")

    seen, lock, live = [], threading.Lock(), [0, 0]

    def fake(deadline, share, problem, seg, t, **kw):
        with lock:
            live[0] += 1
            live[1] = max(live[1], live[0])
            seen.append((problem, share, deadline - _time.time()))
        _time.sleep(0.05)
        with lock:
            live[0] -= 1
        return problem

    class Runner:
        workers = 2
        pool = ThreadPoolExecutor(max_workers=2)

    monkeypatch.setattr(sel, "_prove_by", fake)
    calls = [(k, None, None, {}) for k in range(5)]
    out, shares = sel._prove_side_by_side(Runner, calls, range(5), _time.time() + 10)
    assert out == [0, 1, 2, 3, 4] and live[1] == 2
    assert [k for k, _, _ in seen[:2]] == [0, 1]  # ranking order
    for k, share, left in seen:
        assert abs(share - left * 2 / (5 - k)) < 0.05  # remaining x workers / (not started yet)
    assert shares[4] >= seen[4][2]  # the last one may use everything that is left
    again, _ = sel._prove_side_by_side(Runner, calls, [3], _time.time() + 1)
    assert again[3] == 3 and again[0] is None
