"""Certified escapes: level slide-off and free fall (exactgrasp/basket/escape.py)."""
from __future__ import annotations

import json
import os

import pytest
from hypothesis import example, given, strategies as st

import exactgrasp.basket.escape as esc
from exactgrasp import load_scene
from exactgrasp import depth as _depth
from exactgrasp.basket.escape import certify_exit, ray_leaves, slides_off
from exactgrasp.geometry.polygon import Polygon, point_in_polygon
from exactgrasp.io.report import depth_json
from exactgrasp.numbers import Rational as Q
from exactgrasp.testing import convex_polygons, star_polygons


def depth(scene, **kw):
    """The contour search alone: this module tests it (the proof: tests/test_proved.py)."""
    return _depth(scene, fast=True, **kw)


SQUARE = Polygon.from_vertices([(0, 0), (2, 0), (2, 2), (0, 2)])
U_SHAPE = Polygon.from_vertices([(0, 0), (6, 0), (6, 4), (4, 4), (4, 1), (2, 1), (2, 4), (0, 4)])
HERE = os.path.dirname(__file__)


def _sampled_inside(P, f, d, steps=400, reach=64):
    """Some sampled point of the ray strictly inside P (a witness that the ray meets int P)."""
    return any(point_in_polygon(P.vertices, (f[0] + Q(i, steps) * reach * d[0], f[1] + Q(i, steps) * reach * d[1]))
               for i in range(1, steps + 1))


@pytest.mark.parametrize("f, d, clear", [
    ((1, 0), (1, 0), True),     # along the bottom edge, then beyond the corner
    ((1, 0), (0, 1), False),    # straight into the square
    ((1, 0), (0, -1), True),    # away from it
    ((2, 2), (1, 1), True),     # from a corner outwards
    ((2, 2), (-1, -1), False),  # from a corner through the diagonal
    ((-1, 2), (1, 0), True),    # along the top edge's line, touching only the boundary
    ((-1, 1), (1, -1), True),   # through the corner (0, 0) only
    ((-1, 3), (1, -1), False),  # through the corner (0, 2) and on into the square
    ((-1, 1), (1, 0), False),   # through the middle
])
def test_ray_leaves_on_a_square(f, d, clear):
    fq, dq = (Q(f[0]), Q(f[1])), (Q(d[0]), Q(d[1]))
    assert ray_leaves(SQUARE, fq, dq) is clear
    assert _sampled_inside(SQUARE, fq, dq) is not clear


@given(st.one_of(convex_polygons(), star_polygons()), st.integers(-12, 12), st.integers(-12, 12),
       st.integers(-4, 4), st.integers(-4, 4))
@example([(0, 0), (6, 0), (6, 4), (4, 4), (4, 1), (2, 1), (2, 4), (0, 4)], 4, 8, 0, -1)   # down a slot wall
@example([(0, 0), (6, 0), (6, 4), (4, 4), (4, 1), (2, 1), (2, 4), (0, 4)], -4, 16, 1, 0)  # along the rim line
def test_ray_leaves_agrees_with_sampling_and_with_the_unfiltered_loop(vertices, x, y, dx, dy):
    if dx == 0 and dy == 0:
        return
    P = Polygon.from_vertices(vertices)
    f, d = (Q(x, 4), Q(y, 4)), (Q(dx), Q(dy))
    if point_in_polygon(P.vertices, f):
        return  # a finger is never inside its obstacle
    clear = ray_leaves(P, f, d)
    if clear:
        assert not _sampled_inside(P, f, d, steps=200)  # soundness: no interior point on a clear ray
    saved = esc._edges_near_line
    esc._edges_near_line = lambda P_, f_, d_: range(P_.n)
    try:
        assert ray_leaves(P, f, d) is clear  # the double-precision edge filter changes nothing
    finally:
        esc._edges_near_line = saved


def test_slides_off_both_ways_blocked_in_a_slot():
    up = (Q(1), Q(0))
    assert slides_off((SQUARE, SQUARE), ((Q(1), Q(0)), (Q(-5), Q(1))), up) is True
    assert slides_off((U_SHAPE, U_SHAPE), ((Q(3), Q(0)), (Q(3), Q(2))), up) is False
    # The same part with the second finger above it: both slide off along the bottom and the top.
    assert slides_off((U_SHAPE, U_SHAPE), ((Q(3), Q(0)), (Q(3), Q(5))), up) is True
    # A quarter turn: the world's horizontal is the body's vertical, and the slot still blocks.
    assert slides_off((U_SHAPE, U_SHAPE), ((Q(3), Q(0)), (Q(3), Q(2))), (Q(0), Q(1))) is False


def test_diamond_escape_is_certified_and_reported():
    s = load_scene(os.path.join(HERE, "..", "examples", "diamond.json"))
    r = depth(s)
    assert r.escape_certified is True and r.depth_upper_bound == r.depth
    j = depth_json(r)
    # With fast=True no proof runs: the contour search's own verdict is in "fast".
    assert j["escape"] is None and j["fast"]["depth"] == j["depth"]
    assert j["fast"]["escape_certified"] is True and j["fast"]["depth_upper_bound"] == j["depth"]
    ra = depth(s, mode="auto")
    assert ra.escape_certified is True and ra.depth_upper_bound == r.depth


# tests/data/escape_scenes.json: scenes found by tests/crosscheck_random.py where the engine's
# lowest exit lies below the brute force's bracket (the part is caught again past it).


def test_certificate_never_claims_an_exit_the_brute_force_refutes():
    with open(os.path.join(HERE, "data", "escape_scenes.json")) as fh:
        scenes = json.load(fh)
    assert any(e["engine_limiting"].startswith("contour") for e in scenes.values())
    for name, entry in scenes.items():
        r = depth(load_scene(entry["scene"]))
        assert r.basket and abs(float(r.depth) - entry["engine_depth"]) < 1e-6, name
        assert r.escape_certified is not True, name  # the depth is only a lower bound here
        if entry["caged"]:
            assert r.depth_upper_bound is None, name  # no escape at all: no certified route either
        elif r.depth_upper_bound is not None:  # a certified route is a genuine escape: above the bracket's floor
            assert float(r.depth_upper_bound) >= entry["brute_force_low"] - 1e-9, name


def test_single_finger_exits_are_not_certified():
    class _Single:  # anything without a contour point
        point = None

    s = load_scene(os.path.join(HERE, "..", "examples", "diamond.json"))
    assert certify_exit(depth(s).tracer, _Single()) is None


def test_small_edge_filter_is_the_numpy_filter():
    # The Python-float filter for small polygons makes the same double decisions as numpy's.
    import random

    from exactgrasp.basket import escape
    from exactgrasp.geometry.polygon import Polygon
    from exactgrasp.numbers import Rational as Q
    from exactgrasp.numbers.ball import ball_sqrt

    rnd = random.Random(11)
    P = Polygon.from_vertices([(Q(x), Q(y)) for x, y in [(0, 0), (5, -1), (7, 2), (4, 6), (1, 4), (-2, 3)]])
    for _ in range(200):
        f = (Q(rnd.randrange(-40, 40), 7), Q(rnd.randrange(-40, 40), 7))
        d = (Q(rnd.randrange(-9, 10), 3), Q(rnd.randrange(-9, 10), 5))
        if rnd.random() < 0.3:  # a ball-valued direction (its width enters the error bound)
            d = (ball_sqrt(Q(2)) * d[0], d[1])
        small = escape._edges_near_line(P, f, d)
        saved, escape._SMALL = escape._SMALL, 0
        try:
            assert escape._edges_near_line(P, f, d) == small
        finally:
            escape._SMALL = saved
