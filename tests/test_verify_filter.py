"""The checker's certified double filter (``verify/_filter.py``) and its exact point-in-polygon
ordering (``verify/escape.py`` ``inside_strict``) against the exact decisions they replace.

The filter may only say "excluded" where the exact pre-test ``dmin <= sigma0^2 <= dmax`` fails;
ties (``sigma0^2`` exactly the minimum or maximum distance, touching and degenerate segments)
are pinned with ``@example``: there the filter must stay undecided.  The point test must give
``point_in_polygon(..., strict=True)``'s answer on every input, boundary points included.
"""
from __future__ import annotations

from hypothesis import example, given, settings, strategies as st

from exactgrasp.geometry.polygon import point_in_polygon, point_segment_distance2, segment_distance2
from exactgrasp.geometry.vector import norm2, sub
from exactgrasp.numbers import Rational as Q
from exactgrasp.testing import any_polygons
from exactgrasp.verify._filter import cover, pair_filter
from exactgrasp.verify.escape import inside_strict

# Small-denominator rationals make exact ties (sigma0^2 equal to a distance) common.
coord = st.builds(Q, st.integers(-40, 40), st.sampled_from([1, 2, 3, 4, 7, 10**9 + 7]))
point = st.tuples(coord, coord)


def _exact_excluded(f1, f2, s0) -> bool:
    """The exact pre-test of ``verify/critical.py`` fails: no two points at squared distance s0."""
    if len(f1) == 2 and len(f2) == 2:
        dmin = segment_distance2(f1[0], f1[1], f2[0], f2[1])
    elif len(f1) == 2:
        dmin = point_segment_distance2(f2[0], f1[0], f1[1])
    elif len(f2) == 2:
        dmin = point_segment_distance2(f1[0], f2[0], f2[1])
    else:
        dmin = norm2(sub(f1[0], f2[0]))
    dmax = max(norm2(sub(p, q)) for p in f1 for q in f2)
    return not dmin <= s0 <= dmax


feature = st.one_of(st.tuples(point), st.tuples(point, point))


@settings(max_examples=300, deadline=None)
@given(feature, feature, st.one_of(coord.filter(lambda q: q > 0), st.integers(1, 3000).map(Q)))
# sigma0^2 equal to dmin (the segments' gap 1) and to dmax (opposite corners, 1 + 4 = 5).
@example(((Q(0), Q(0)), (Q(2), Q(0))), ((Q(0), Q(1)), (Q(2), Q(1))), Q(1))
@example(((Q(0), Q(0)), (Q(2), Q(0))), ((Q(0), Q(1)), (Q(2), Q(1))), Q(5))
# Touching segments (dmin = 0), a zero-length segment, two equal points at sigma0 (1/3)^2.
@example(((Q(0), Q(0)), (Q(1), Q(1))), ((Q(1), Q(1)), (Q(3), Q(0))), Q(1, 10**9 + 7))
@example(((Q(1, 3), Q(1, 3)), (Q(1, 3), Q(1, 3))), ((Q(0), Q(0)),), Q(2, 9))
@example(((Q(0), Q(0)),), ((Q(1, 3), Q(0)),), Q(1, 9))
# Just beyond the ties in the last digit a double can see.
@example(((Q(0), Q(0)), (Q(2), Q(0))), ((Q(0), Q(1)), (Q(2), Q(1))), Q(10**9 + 6, 10**9 + 7))
def test_filter_rejects_only_what_the_exact_test_rejects(f1, f2, s0):
    filt = pair_filter(s0)
    assert filt is not None
    exact = _exact_excluded(f1, f2, s0)
    got = filt.excluded(cover(list(f1)), cover(list(f2)))
    assert not got or exact, (f1, f2, s0)


@settings(max_examples=200, deadline=None)
@given(feature, feature, st.integers(1, 400).map(Q))
def test_filter_decides_far_and_near_pairs(f1, f2, s0):
    """The filter is not vacuous: pairs clear of the tie by more than the disks' radii are
    decided (so a broken filter that always answers "undecided" fails here)."""
    d1, d2 = cover(list(f1)), cover(list(f2))
    s = ((d1[0] - d2[0]) ** 2 + (d1[1] - d2[1]) ** 2) ** 0.5
    r = d1[2] + d2[2]
    sigma = float(s0) ** 0.5
    if s > (r + sigma) * 1.001 or (s + r) * 1.001 < sigma:
        assert pair_filter(s0).excluded(d1, d2)


@given(feature)
def test_cover_holds_the_points(f):
    mx, my, rho = cover(list(f))
    assert all(Q(rho) ** 2 >= (Q(mx) - p[0]) ** 2 + (Q(my) - p[1]) ** 2 for p in f)


@given(st.one_of(coord.filter(lambda q: q > 0), st.integers(1, 10**6).map(Q)))
@example(Q(1, 10**30))
@example(Q(10**40 + 1))
def test_sigma_bounds_are_exact_bounds(s0):
    f = pair_filter(s0)
    assert Q(f.s_lo) ** 2 <= s0 <= Q(f.s_hi) ** 2


def test_out_of_range_scenes_fall_back_to_exact():
    assert pair_filter(Q(0)) is None
    assert pair_filter(Q(1, 2 ** 900)) is None
    assert cover([(Q(2) ** 500, Q(0))]) is None
    f = pair_filter(Q(1))
    assert not f.excluded(None, cover([(Q(0), Q(0))]))


@settings(max_examples=100, deadline=None)
@given(any_polygons(), st.data())
def test_inside_strict_is_point_in_polygon(vertices, data):
    vs = [(Q(x), Q(y)) for x, y in vertices]
    n = len(vs)
    i = data.draw(st.integers(0, n - 1))
    a, b = vs[i], vs[(i + 1) % n]
    t = data.draw(st.sampled_from([Q(0), Q(1, 2), Q(1, 3), Q(1)]))
    # A vertex, a point on an edge, a point on an edge's horizontal line, or anywhere.
    candidates = [a, (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])),
                  (data.draw(coord), a[1]), data.draw(point)]
    for p in candidates:
        assert inside_strict(vs, p) == point_in_polygon(vs, p, strict=True), (vs, p)


def test_inside_strict_pinned():
    sq = [(Q(0), Q(0)), (Q(2), Q(0)), (Q(2), Q(2)), (Q(0), Q(2))]
    notch = [(Q(0), Q(0)), (Q(4), Q(0)), (Q(4), Q(2)), (Q(2), Q(1)), (Q(0), Q(2))]
    for vs, p in [(sq, (Q(1), Q(1))), (sq, (Q(0), Q(1))), (sq, (Q(1), Q(0))), (sq, (Q(2), Q(2))),
                  (sq, (Q(3), Q(0))), (sq, (Q(-1), Q(2))), (notch, (Q(2), Q(1))),
                  (notch, (Q(1), Q(1))), (notch, (Q(3), Q(1))), (notch, (Q(2), Q(3, 2))),
                  (notch, (Q(-1), Q(1))), (notch, (Q(5), Q(2)))]:
        assert inside_strict(vs, p) == point_in_polygon(vs, p, strict=True), (vs, p)
