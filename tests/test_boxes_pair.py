"""The pair test of the box filter (``proofs/box_filter.md`` Lemmas 4 and 5), engine and checker.

A sliver held across its thickness (the rate run's three-vertex part: 27 long, area 1, the
fingers 0.06 apart on its two long edges) has a configuration space whose two obstacles --
"finger 1 inside" and "finger 2 inside" -- meet in a thin wall along the whole grasp: a box
straddling it has each finger undecided at every size, so the lower flood leaked along the
wall (352 k boxes in 30 s without a lower bound).  The pair test decides such a box blocked
when the two fingers' normal coordinates, added, stay positive over it.  Its claims are
checked here against exact point-in-polygon tests at rational configurations of the box,
independent of both the float filter and the checker's bound.
"""
from __future__ import annotations

import json
import time

import numpy as np
import pytest
from hypothesis import example, given, settings, strategies as st

from exactgrasp import depth, load_scene, problem_of
from exactgrasp.basket.boxes import BLOCKED, FREE, BoxTree, rotation_of
from exactgrasp.basket.proved import _level_between, _Search, clusters, TIE
from exactgrasp.basket.critical import critical_values
from exactgrasp.geometry.polygon import point_in_polygon
from exactgrasp.io.certificate import depth_certificate
from exactgrasp.numbers.kernel import compare
from exactgrasp.verify import verify
from exactgrasp.verify.escape import Boxes

SLIVER = {"vertices": [["-9", "-12"], ["12", "5"], ["2", "-3"]],
          "fingers": [["10561/13140", "-160189/39420"], ["917/1212", "-1623/404"]]}
#: A box on the wall between the two fingers' obstacles, beside the grasp (mixed on main).
WALL = (16, 34591, 16, 34212, 14, 8178)


def _problem():
    return problem_of(load_scene(SLIVER))


def _checker(p, tree):
    d = tree.domain
    return Boxes(p.polygons, p.center_of_mass, p.finger_points, (d.x0, d.y0, d.size))


def _some_finger_inside(p, chart, cx, cy, t) -> bool:
    """Exactly: at the configuration, is some finger strictly inside its polygon?"""
    co, si = rotation_of(chart, t)
    b = p.center_of_mass
    for f in (0, 1):
        vx, vy = p.finger_points[f][0] - cx, p.finger_points[f][1] - cy
        q = (b[0] + co * vx + si * vy, b[1] - si * vx + co * vy)
        if point_in_polygon(p.polygons[f].vertices, q, strict=True):
            return True
    return False


def _samples(tree, key, k=4):
    x0, x1, y0, y1, chart, t0, t1 = tree.bounds(key)
    for i in range(k + 1):
        for j in range(k + 1):
            for m in range(k + 1):
                yield chart, x0 + (x1 - x0) * i / k, y0 + (y1 - y0) * j / k, t0 + (t1 - t0) * m / k


def _classify(tree, key):
    return int(tree._classify(*[np.array([v], dtype=np.int64) for v in key])[0][0])


def test_a_box_on_the_wall_between_the_two_obstacles_is_blocked():
    p = _problem()
    tree = BoxTree(p)
    assert _classify(tree, WALL) == BLOCKED
    assert _checker(p, tree).blocked(WALL)
    # The single-finger test (Lemma 3) decides it for neither finger, yet at every sampled
    # configuration one of them is inside.
    exact = _checker(p, tree)
    cx, cy, ax, ay, co, si, dth, _ = exact._centre(WALL)
    assert not any(all(exact._finger(f, cx, cy, ax, ay, co, si, dth)) for f in (0, 1))
    assert all(_some_finger_inside(p, *s) for s in _samples(tree, WALL))


_levels = st.integers(min_value=12, max_value=19)


@settings(max_examples=60, deadline=None)
@given(_levels, _levels, st.integers(min_value=10, max_value=17), st.floats(-1, 1), st.floats(-1, 1),
       st.floats(-1, 1))
@example(16, 16, 14, 0.0, 0.0, 0.0)
def test_pair_blocked_boxes_near_the_grasp_hold_no_free_configuration(lx, ly, lt, ox, oy, ot):
    p = _problem()
    tree = BoxTree(p)
    d = tree.domain
    # Boxes of every shape around the wall box's position (the grasp's neighbourhood).
    x0, x1, y0, y1, chart, t0, t1 = tree.bounds(WALL)
    cx = float((x0 + x1) / 2) + ox * 0.004
    cy = float((y0 + y1) / 2) + oy * 0.004
    tt = float((t0 + t1) / 2) + ot * 0.004
    size = float(d.size)
    key = (lx, int((cx - float(d.x0)) / size * 2 ** lx), ly, int((cy - float(d.y0)) / size * 2 ** ly),
           lt, int((tt + 1) / 2 * 2 ** lt))
    cls = _classify(tree, key)
    exact = _checker(p, tree)
    if cls == BLOCKED:
        assert exact.blocked(key)
    if exact.blocked(key):
        assert all(_some_finger_inside(p, *s) for s in _samples(tree, key, 2))
    if cls == FREE:
        assert not any(_some_finger_inside(p, *s) for s in _samples(tree, key, 2))


def test_the_lower_flood_of_the_pinched_sliver_is_sealed():
    # On main the seal at the first level never closed (the flood ran down the wall).
    p = _problem()
    U0 = p.center_of_mass[1]
    s = _Search(p, time.monotonic() + 60, 200_000)
    heights, _, _ = clusters(critical_values(p, screen=False), U0, float(s.tree.domain.size) * TIE)
    lo = _level_between(U0, heights[0], 1 / 16)
    s.uniform(3)
    sealed = None
    for _ in range(4):
        sealed = s.seal(lo, float(heights[0]) - float(lo))
        if sealed is not None:
            break
    assert sealed is True
    assert s.tree.size() < 100_000
    # The closed region's walls, re-decided by the checker (a sample here; the whole
    # certificate in the slow test below): a leaf touching the region is in it, above the
    # level or blocked -- some of them by the pair test alone.
    t = s.tree
    region = set(s.region(lo))
    exact = _checker(p, t)
    walls = sorted(set(t.neighbours(sorted(region)).tolist()) - region)
    walls = [j for j in walls if float(t.cylo[j]) <= float(lo)]
    assert walls
    pair_only = 0
    for j in walls[::max(1, len(walls) // 300)]:
        key = t.key(j)
        assert exact.blocked(key)
        cx, cy, ax, ay, co, si, dth, _ = exact._centre(key)
        if not any(all(exact._finger(f, cx, cy, ax, ay, co, si, dth)) for f in (0, 1)):
            pair_only += 1
    assert pair_only > 0


@pytest.mark.slow
def test_the_sliver_certificate_with_pair_blocked_walls_verifies():
    # The default budget stops the sliver's proof before an upper bound (its free way out is a
    # channel about 1e-4 wide), but the lower bound now stands, and the certificate's walls --
    # some of them blocked only by the pair test -- are re-decided exactly by the checker.
    s = load_scene(SLIVER)
    r = depth(s)
    e = r.escape
    assert e.lower is not None and compare(e.lower, e.U0) > 0, (e, r.notes)
    cert = json.loads(json.dumps(depth_certificate(problem_of(s), r)))
    assert cert["escape"] is not None
    rep = verify(cert)
    assert rep.ok, rep.failure


@pytest.mark.slow
def test_the_disc_diamond_gets_a_certified_bracket_over_its_tied_candidates():
    # Thin walls at 45 degrees (least width 4.243 against a gap of 4.113 between the discs):
    # without the pair test the proof stopped at the box budget with no upper bound; now both
    # bounds stand and the bracket holds the reduction's two escapes 7.7e-14 apart, reported as
    # such (not certified: the theorem needs one candidate), inside the brute force's bracket.
    r = depth(load_scene({"vertices": [["3", "0"], ["0", "3"], ["-3", "0"], ["0", "-3"]],
                          "fingers": [["-69/32", "-27/32"], ["69/32", "-27/32"]], "finger_radius": "1/10"})).escape
    assert r.lower is not None and r.upper is not None, r
    assert any("candidate values within" in n for n in r.notes), r.notes
    lo, hi = float(r.lower - r.U0), float(r.upper - r.U0)
    assert 0.7455 - 0.0045 <= hi and lo <= 1.5045 + 0.0045
