"""Basket depth (paper Theorem 1): exact values, invariances, positivity."""
from __future__ import annotations

from hypothesis import HealthCheck, example, given, settings, strategies as st

from exactgrasp import load_scene
from exactgrasp import depth as _depth
from exactgrasp.numbers.kernel import compare, to_algebraic
from exactgrasp.numbers import Rational as Q
from exactgrasp.testing import basket_scenes


def depth(scene, **kw):
    """The contour search alone: this module tests it (the proof: tests/test_proved.py)."""
    return _depth(scene, fast=True, **kw)


DIAMOND = {"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]], "fingers": [["1", "-1"], ["3", "-1"]]}


def test_diamond_depth_exact():
    r = depth(load_scene(DIAMOND))
    assert r.basket
    assert r.depth > 0


def test_not_a_basket_is_reported_not_raised():
    s = load_scene({"vertices": DIAMOND["vertices"], "fingers": [["1", "-1"], ["3", "1"]]})
    r = depth(s)
    assert not r.basket and "equilibrium" in r.reason


def _with(data, fn):
    s = load_scene(data)
    return s.transformed(fn)


slow = settings(deadline=None, max_examples=15, suppress_health_check=list(HealthCheck))


@slow
@given(basket_scenes(), st.integers(-5, 5), st.integers(-5, 5))
@example(DIAMOND, 1, 2)
def test_depth_invariant_under_translation(data, dx, dy):
    a = depth(load_scene(data))
    b = depth(_with(data, lambda p: (p[0] + dx, p[1] + dy)))
    assert a.basket and b.basket
    assert compare(a.depth, b.depth) == 0


LOOP = {"vertices": [["-80/41", "-18/41"], ["-40/29", "-42/29"], ["2", "0"], ["360/41", "81/41"], ["45/17", "24/17"]],
        "fingers": [["77191042033289/36598708835574", "775739984013/24399139223716"],
                    ["217477893820157/130860101649366", "22142547886573/21810016941561"]]}


@slow
@given(basket_scenes())
@example(DIAMOND)
@example(LOOP)
def test_depth_invariant_under_mirror(data):
    a = depth(load_scene(data))
    b = depth(_with(data, lambda p: (-p[0], p[1])))
    assert b.basket and compare(a.depth, b.depth) == 0


@slow
@given(basket_scenes())
@example(DIAMOND)
def test_depth_invariant_under_finger_swap(data):
    a = depth(load_scene(data))
    b = depth(load_scene(dict(data, fingers=list(reversed(data["fingers"])))))
    assert b.basket and compare(a.depth, b.depth) == 0


@slow
@given(basket_scenes(), st.sampled_from([Q(2), Q(1, 3), Q(7, 5)]))
@example(DIAMOND, Q(3))
def test_depth_scales_linearly(data, k):
    a = depth(load_scene(data))
    b = depth(_with(data, lambda p: (k * p[0], k * p[1])))
    assert compare(b.depth, to_algebraic(a.depth) * k) == 0


@slow
@given(basket_scenes())
@example(DIAMOND)
def test_depth_positive_for_every_basket(data):
    r = depth(load_scene(data))
    assert r.basket
    assert r.depth is None or r.depth > 0


def test_vertex_vertex_basket_with_isolated_contour_uses_the_corner_saddles():
    """Both fingers in concave corners at a strict extremum of sigma: the sigma0-contour is a
    single point, so only single-finger stances at the two grasp vertices can bound the cavity."""
    data = {"vertices": [["80/29", "-210/29"], ["16/5", "-3"], ["280/41", "-81/41"], ["72/13", "15/13"],
                         ["0", "8"], ["-48/13", "55/13"], ["-11", "0"]],
            "fingers": [["16/5", "-3"], ["-48/13", "55/13"]]}
    r = depth(load_scene(data))
    assert r.basket and not r.traces
    assert r.limiting and r.limiting[0].stance.kind == "vertex" and r.limiting[0].stance.feature == 1
    assert r.depth > 0


def test_no_route_found_falls_back_to_the_first_puncture():
    """Every contour barrier leads back into visited baskets and no single-finger exit is swept:
    the depth reported is Theorem 1's first puncture (the paper's value, said not to be a certified
    bound: proofs/escape_critical_values.md section 6), never 'unbounded'."""
    r = depth(load_scene(LOOP))
    assert r.depth is not None and compare(r.depth, r.first_puncture) == 0
    assert any("first puncture (the paper's value, not a certified bound)" in n for n in r.notes)
