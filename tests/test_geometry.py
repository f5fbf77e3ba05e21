"""Geometry: polygons, exact rigid motions, membership."""
from __future__ import annotations

from hypothesis import example, given, strategies as st

from exactgrasp.geometry.motion import RigidMotion, Rotation
from exactgrasp.geometry.polygon import Polygon, convex_hull, point_in_polygon, segments_intersect
from exactgrasp.numbers import Rational as Q
from exactgrasp.testing import convex_polygons, star_polygons

rats = st.fractions(min_value=-50, max_value=50, max_denominator=30).map(lambda f: Q(f.numerator, f.denominator))


@given(rats)
def test_pythagorean_rotation_is_exact(t):
    r = Rotation.from_half_angle_tangent(t)
    assert r.c * r.c + r.s * r.s == 1
    assert r.half_angle_tangent() == t


@given(rats, rats, rats, rats, rats)
def test_rigid_motion_roundtrip(t, dx, dy, px, py):
    m = RigidMotion(Rotation.from_half_angle_tangent(t), (dx, dy))
    assert m.apply_inverse(m.apply((px, py))) == (px, py)


@given(convex_polygons())
def test_convex_hulls_are_convex_ccw(verts):
    P = Polygon.from_vertices(verts)
    assert P.is_convex and P.area > 0
    assert P.contains(P.centroid)


@given(star_polygons())
def test_star_polygons_are_simple_and_contain_origin(verts):
    P = Polygon.from_vertices(verts)
    assert P.area > 0
    assert point_in_polygon(P.vertices, (Q(0), Q(0)), strict=True)


def test_concave_vertex_classification():
    cup = Polygon.from_vertices([(0, 0), (3, 0), (3, 3), (2, 3), (2, 1), (1, 1), (1, 3), (0, 3)])
    concave = [i for i in range(cup.n) if not cup.is_convex_vertex(i)]
    assert [cup.vertex(i) for i in concave] == [(2, 1), (1, 1)]


def test_centroid_exact():
    P = Polygon.from_vertices([(0, 0), (3, 0), (0, 3)])
    assert P.centroid == (1, 1) and P.area == Q(9, 2)


def test_segment_intersection_touching():
    assert segments_intersect((0, 0), (2, 0), (1, 0), (1, 5))
    assert not segments_intersect((0, 0), (1, 1), (2, 0), (3, 5))


def test_boundary_location_and_distance():
    P = Polygon.from_vertices([(0, 0), (4, 0), (4, 2), (0, 2)])
    assert P.locate_on_boundary((4, 1)) == [(1, Q(1, 2))]
    assert P.distance2_to_boundary((2, 1)) == 1
    assert P.distance2_to_boundary((5, 3)) == 2


def test_convex_hull_drops_collinear():
    assert convex_hull([(0, 0), (1, 0), (2, 0), (1, 1)]) == [(0, 0), (2, 0), (1, 1)]


@given(st.one_of(convex_polygons(), star_polygons()), st.integers(-30, 30), st.integers(-30, 30),
       st.integers(-3, 3), st.sampled_from([2, 3, 5]), st.booleans())
@example([(0, 0), (4, 0), (4, 4), (0, 4)], 0, 2, 0, 2, True)   # on a vertical edge, rational y
@example([(0, 0), (4, 0), (4, 4), (0, 4)], 4, 0, 1, 2, False)  # y = sqrt 2 on the edge x = 4
def test_point_in_polygon_filter_matches_the_exact_loop(vertices, x, y, k, d, strict):
    """The rational y-bounds filter for irrational points changes no answer."""
    import exactgrasp.geometry.polygon as poly
    from exactgrasp.numbers import Quadratic

    P = Polygon.from_vertices(vertices)
    p = (Q(x, 4), Quadratic(Q(y, 4), Q(k, 2), d))
    fast = point_in_polygon(P.vertices, p, strict=strict)
    saved = poly._rational_bounds
    poly._rational_bounds = lambda v: (None, None)
    try:
        assert fast == point_in_polygon(P.vertices, p, strict=strict)
    finally:
        poly._rational_bounds = saved


def test_candidate_pairs_hold_every_overlapping_pair_and_no_far_one():
    # Independent of the sweep: every non-adjacent pair of edges whose exact bounding boxes
    # meet must be a candidate (the prefilter may only over-report), and no candidate's boxes
    # are apart by more than the prefilter's margin (so it is not "report everything").
    import random

    from exactgrasp.geometry import polygon as G
    from exactgrasp.numbers import Rational

    rnd = random.Random(5)
    for _ in range(200):
        n = rnd.randrange(3, 160)
        scale = Rational(10) ** rnd.choice([-300, -3, 0, 3, 300])
        pts = [(scale * Rational(rnd.randrange(-50, 50), rnd.randrange(1, 9)),
                scale * Rational(rnd.randrange(-50, 50), rnd.randrange(1, 9))) for _ in range(n)]
        boxes = []
        for j in range(n):
            (x0, y0), (x1, y1) = pts[j], pts[(j + 1) % n]
            boxes.append((min(x0, x1), max(x0, x1), min(y0, y1), max(y0, y1)))
        span = max(max(abs(x), abs(y)) for x, y in pts)
        got = set(G._candidate_pairs(pts))
        for a in range(n):
            for b in range(a + 2, n):
                if (a, b) == (0, n - 1):
                    continue
                A, B = boxes[a], boxes[b]
                gap = max(A[0] - B[1], B[0] - A[1], A[2] - B[3], B[2] - A[3])
                if gap <= 0:
                    assert (a, b) in got, (n, a, b)
                elif gap > span * Rational(1, 10 ** 6):
                    assert (a, b) not in got, (n, a, b)
        assert all(b - a not in (1, n - 1) for a, b in got)
