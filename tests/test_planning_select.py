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
    # the ranking is by the contour search's value, deepest first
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
    assert compare(g.depth, g.fast_depth) >= 0        # on this part the contour value is below the proved depth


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
    assert g["depth_status"] in ("upper-bound", "not-proved") and out["candidates"] > 0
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
    """With no proof budget nothing is called proved: each chosen grasp keeps what the contour
    search certifies (an upper bound at most); a small budget goes to the best-ranked grasp first."""
    r = select(load_scene(HEXAGON), top=2, budget_seconds=0)
    assert len(r.grasps) == 2 and r.certified == 0 and r.proof_seconds == 0
    for g in r.grasps:
        assert g.depth is None and g.depth_status in ("upper-bound", "not-proved")
        assert "not proved" in g.proved_sides and any("budget" in n for n in g.notes)
        assert g.certified_depth is None and compare(g.ranking_depth, g.fast_depth) == 0
        if g.depth_bracket is not None:
            assert g.depth_bracket[0] == 0 and compare(g.depth_bracket[1], g.fast_depth) >= 0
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


def _fake_pool_runner(monkeypatch, needs, deadline_in):
    """The pool scheduler with threads for processes and fake proofs: ``needs[k]`` seconds each,
    stopping early at the deadline or when their slot's stop byte is set (as a real proof does
    between rounds).  Returns the grasps, the (k, slot, start) log and the stop log."""
    import importlib
    import threading
    import time as _time
    from concurrent.futures import ThreadPoolExecutor
    from types import SimpleNamespace

    sel = importlib.import_module("exactgrasp.planning.select")
    log, stops_seen, lock, live = [], [], threading.Lock(), [0, 0]
    T0 = _time.time()

    class Runner:
        workers = 2
        pool = ThreadPoolExecutor(max_workers=2)
        stops = [0, 0]

    def fake(slot, deadline, k, seg, t, **kw):
        start = _time.time()
        with lock:
            live[0] += 1
            live[1] = max(live[1], live[0])
            log.append((k, slot, start - T0))
        budget = None
        while _time.time() - start < needs[k]:
            if _time.time() > deadline:
                budget = "budget_seconds"
                break
            if Runner.stops[slot]:
                budget = "stopped"
                with lock:
                    stops_seen.append((k, _time.time() - T0))
                break
            _time.sleep(0.005)
        with lock:
            live[0] -= 1
        status = sel.DepthStatus.PROVED if budget is None else sel.DepthStatus.LOWER_BOUND
        return SimpleNamespace(k=k, depth_status=status, proof_budget=budget, notes=[])

    monkeypatch.setattr(sel, "_prove_by", fake)
    calls = [(k, None, None, {}) for k in range(len(needs))]
    out = sel._prove_side_by_side(Runner, calls, _time.time() + deadline_in)
    assert [g.k for g in out] == list(range(len(needs))) and live[1] == 2
    assert [k for k, _, _ in log[:2]] == [0, 1]  # ranking order
    return out, log, stops_seen


def test_side_by_side_a_hard_proof_keeps_its_process_while_nobody_waits(monkeypatch):
    """The first proof needs 0.7 s, more than its share (1.2 s x 2 / 5 = 0.48 s); the four quick
    ones are served by the other process, so it is never stopped and proves."""
    out, log, stops = _fake_pool_runner(monkeypatch, [0.7, 0.05, 0.05, 0.05, 0.05], 1.2)
    assert not stops and all(g.depth_status == "proved" for g in out)
    assert [slot for k, slot, _ in log if k > 0] == [log[1][1]] * 4  # all on the other process


def test_side_by_side_a_proof_past_its_share_gives_way_to_those_waiting(monkeypatch):
    """Two hard proofs first (1 s each) and three quick ones, 1 s in all: the hard ones are
    stopped at the ends of their shares (about 0.4 s and 0.5 s), only because proofs wait and no
    process is free, and the quick ones prove; the time left is too short to run them again."""
    out, log, stops = _fake_pool_runner(monkeypatch, [1.0, 1.0, 0.05, 0.05, 0.05], 1.0)
    assert sorted(k for k, _ in stops) == [0, 1]
    (k0, t0), (k1, t1) = sorted(stops)
    assert 0.38 < t0 < 0.95 and 0.48 < t1 < 0.99, stops  # not before the ends of their shares
    assert [g.depth_status for g in out] == ["lower-bound", "lower-bound", "proved", "proved", "proved"]
    assert out[0].proof_budget == "stopped" and any("taken back" in n for n in out[0].notes)
    assert len(log) == 5  # no second run


def test_side_by_side_a_stopped_proof_runs_again_with_what_is_left(monkeypatch):
    """A hard proof (1.3 s) is stopped at its share (3 s x 2 / 5 = 1.2 s) while the second one
    (1.3 s) holds the other process and three quick ones wait; once nobody waits and a process is
    free, 1.7 s are left, well above the 1.2 s it had: it runs again from the start and proves."""
    out, log, stops = _fake_pool_runner(monkeypatch, [1.3, 1.3, 0.03, 0.03, 0.03], 3.0)
    assert [k for k, _ in stops] == [0] and 1.18 < stops[0][1] < 1.6, stops
    assert [k for k, _, _ in log].count(0) == 2
    assert all(g.depth_status == "proved" for g in out)
    assert any("second run" in n for n in out[0].notes)


def test_the_command_defaults_to_one_process_per_cpu_at_most_top(monkeypatch):
    """``exactgrasp select`` without ``--workers`` proves side by side on the machine's CPUs (at
    most ``--top`` processes), as ``batch`` does; ``--workers 1`` and the API stay in-process."""
    import os

    import exactgrasp.planning as planning
    from exactgrasp.cli.select import default_workers

    monkeypatch.setattr(os, "cpu_count", lambda: 2)
    assert default_workers(5) == 2 and default_workers(1) == 1
    seen = []
    real = planning.select

    def spy(*a, **kw):
        seen.append(kw["workers"])
        return real(*a, **kw)

    monkeypatch.setattr(planning, "select", spy)
    assert main(["select", HEXAGON, "--top", "1", "--fast", "--json"]) == 0
    assert main(["select", HEXAGON, "--top", "3", "--fast", "--json"]) == 0
    assert main(["select", HEXAGON, "--top", "3", "--fast", "--workers", "1", "--json"]) == 0
    assert seen == [1, 2, 1]
