"""PlannedGrasp's statuses: what is certified with and without a proof (planning/_grasp.py).

The contour search's value is never taken as a certified bound (proofs/escape_critical_values.md
section 6: it can lie above the escape height); a stopped proof's bracket keeps the proof's own
sealed level below, and the contour search's certified route can only lower the upper end.
"""
from __future__ import annotations

import importlib
from types import SimpleNamespace

from exactgrasp import api, load_scene
from exactgrasp.basket.proved import EscapeProof
from exactgrasp.numbers import Rational
from exactgrasp.planning._grasp import DepthStatus, evaluate
from exactgrasp.planning._segments import basket_segments

HEXAGON = "examples/hexagon.json"


def _first_stance():
    s = load_scene(HEXAGON)
    problem = api.problem_of(s)
    seg = basket_segments(api.layout(problem), problem.shared)[0]
    return problem, seg, Rational(1, 2)


def _fake_depth(fast_value, lower, upper, route):
    """An api.depth stand-in: a stopped proof with the given bracket (relative to U0 = 0), and a
    contour search whose value is ``fast_value`` and whose certified route is ``route``."""
    def depth(sp, **kw):
        esc = EscapeProof(False, lower=lower, upper=upper, U0=Rational(0), budget="budget_seconds", boxes=10)
        return SimpleNamespace(depth=None, fast_depth=fast_value, caged=False, escape=esc, escape_certified=False,
                               depth_upper_bound=route)
    return depth


def test_a_stopped_proofs_bracket_is_not_raised_to_the_contour_value(monkeypatch):
    g_mod = importlib.import_module("exactgrasp.planning._grasp")
    problem, seg, t = _first_stance()
    # The contour value (3) lies above the proof's sealed level (1): the bracket keeps 1.
    monkeypatch.setattr(g_mod.api, "depth", _fake_depth(Rational(3), Rational(1), Rational(5), Rational(4)))
    g = evaluate(problem, seg, t, prove=True, dropoff=False)
    assert g.depth_status == DepthStatus.BRACKET and g.depth_bracket == (Rational(1), Rational(4))
    assert g.certified_depth == 1 and g.ranking_depth == 1
    assert "stopped proof" in g.proved_sides


def test_without_a_proof_only_the_route_is_certified(monkeypatch):
    g_mod = importlib.import_module("exactgrasp.planning._grasp")
    problem, seg, t = _first_stance()
    monkeypatch.setattr(g_mod.api, "depth", lambda sp, **kw: SimpleNamespace(
        depth=Rational(3), escape_certified=False, depth_upper_bound=Rational(4)))
    g = evaluate(problem, seg, t, prove=False, dropoff=False)
    assert g.depth_status == DepthStatus.UPPER_BOUND and g.depth_bracket == (Rational(0), Rational(4))
    assert g.certified_depth is None and g.ranking_depth == 3
    assert "upper bound certified only" in g.proved_sides and "depth<=4" in repr(g)
    monkeypatch.setattr(g_mod.api, "depth", lambda sp, **kw: SimpleNamespace(
        depth=Rational(3), escape_certified=False, depth_upper_bound=None))
    g = evaluate(problem, seg, t, prove=False, dropoff=False)
    assert g.depth_status == DepthStatus.NOT_PROVED and g.depth_bracket is None
    assert g.certified_depth is None and g.ranking_depth == 3 and "no certified bound" in g.proved_sides


def test_the_real_contour_search_gives_no_certified_lower_bound():
    problem, seg, t = _first_stance()
    g = evaluate(problem, seg, t, prove=False, dropoff=False)
    assert g.depth_status in (DepthStatus.UPPER_BOUND, DepthStatus.NOT_PROVED) and g.certified_depth is None
    if g.depth_bracket is not None:
        assert g.depth_bracket[0] == 0
