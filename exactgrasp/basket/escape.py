"""Certified escapes: the part slides off both fingers level and then falls free.

The escape search of :mod:`exactgrasp.basket.depth` stops where the part leaves the
two-finger stratum -- a free single-finger saddle, or a contour minimum that no compressive
forces hold -- and takes the exit's height as the escape level.  That is always a lower
bound of the true escape height; it *is* the escape height when from the exit
configuration the part can reach ``h -> -oo`` without rising.  This module certifies one
such route exactly:

1. translate the part horizontally (the centre-of-mass height stays at the exit's), so that
   both fingers move along the same horizontal direction ``d`` in the body frame, until
   they are beyond the part's extent in that direction; then
2. translate it straight down.

Step 1 is collision-free iff neither open ray ``f_i + t d`` (``t > 0``) from finger ``i``'s
body position meets the interior of finger ``i``'s obstacle ``P_i``.  After it, both
fingers lie beyond the part along ``d``, which is perpendicular to the vertical, so step 2
never meets them.  The whole route stays at or below the exit's height.

The ray test is exact: the ray meets ``int P`` iff one of the open intervals between
consecutive boundary events (parameters where it meets an edge, or the open interval past
the last one) has an interior point inside ``P``; each interval is tested at one point.
Numbers are evaluated as lazy balls (intervals with an exact fallback), so ties by
construction -- a finger on its own edge, the ray along a horizontal edge -- are decided
exactly.  ``float`` mode has no exact values: :func:`certify_exit` then returns ``None``
(not decided), and :func:`slides_off` on shadowless balls returns ``None`` on an undecided
sign, never a guess.
"""
from __future__ import annotations

from typing import Any, Optional, Sequence, Tuple


from ..errors import UncertainPredicateError
from ..geometry.polygon import Polygon, point_in_polygon
from ..geometry.vector import Vec, cross, sub
from ..numbers.ball import Ball
from ..numbers.doubles import scale_exponent, scaled
from ..numbers.field import current, using

__all__ = ["ray_leaves", "slides_off", "certify_exit"]


def _lazy(x: Any) -> Any:
    # Exact numbers become balls with an exact shadow: comparisons are decided by intervals
    # first and re-decided exactly only on a tie (exact algebraic arithmetic on the contour's
    # quartic roots costs milliseconds per operation, the ball a microsecond).
    if type(x) is Ball:
        return x
    return Ball.lazy(x)


def _edges_near_line(P: Polygon, f: Vec, d: Vec):
    """Indices of the edges that may meet the line ``f + t d``; the others certainly do not.

    A double-precision filter with a generous error bound (CGAL-style static filter): an
    edge whose two ends are certainly strictly on one side of the line can hold no event.
    Everything it cannot decide goes to the exact loop.  The side of a vertex is the sign
    of ``d x (V - f)``, unchanged when the positions and ``d`` are scaled by powers of two:
    both are scaled exactly into ``[-1, 1]`` first (``Polygon.vertices_scaled``), so parts
    of any size are filtered without overflow, and when an input has no finite enclosure
    every edge goes to the exact loop.
    """
    everything = list(range(P.n))
    ends_f = [_ends(v) for v in f]
    ends_d = [_ends(v) for v in d]
    if any(e is None for e in ends_f + ends_d):
        return everything
    small = P.n <= _SMALL
    k, V = P.vertices_scaled_xy if small else P.vertices_scaled
    kf = scale_exponent(c for e in ends_f for c in e)
    if kf > k:  # a finger beyond the part's extent: the part's doubles shrink instead
        shrink = 2.0 ** (k - kf)
        V = tuple((x * shrink, y * shrink) for x, y in V) if small else V * shrink
        k = kf
    m = scale_exponent(c for e in ends_d for c in e)
    (fx, fy), rf = _mid_rad(ends_f, k)
    (dx, dy), rd = _mid_rad(ends_d, m)
    rad = max(rf, rd)
    if small:
        return _edges_near_line_small(V, fx, fy, dx, dy, rad)
    import numpy as np

    rx, ry = V[:, 0] - fx, V[:, 1] - fy
    side = dx * ry - dy * rx
    # |error| <= (input perturbation rad in d) |r| + |d| (rad in f, rounding of V) + rounding:
    # bounded for any |d|, with a wide margin over the few ulps of double rounding.
    reach = np.abs(V[:, 0]) + np.abs(V[:, 1]) + abs(fx) + abs(fy) + rad
    norm_d = abs(dx) + abs(dy) + rad
    bound = norm_d * reach * 2.0 ** -40 + 4 * rad * reach * (1 + norm_d) + 2.0 ** -900
    sgn = np.where(side > bound, 1, np.where(side < -bound, -1, 0))
    nxt = np.roll(sgn, -1)
    keep = ~((sgn == nxt) & (sgn != 0))
    return [int(j) for j in np.flatnonzero(keep)]


#: Up to this many vertices the filter runs on Python floats (no numpy import, same doubles):
#: a depth walk asks it a few times, so at 128-4096 edges the 0.1 s numpy import of a
#: command-line process would cost more than the array version saves.
_SMALL = 4096


def _edges_near_line_small(V, fx: float, fy: float, dx: float, dy: float, rad: float):
    """:func:`_edges_near_line` on Python floats (scaled vertices ``V``): the same double
    operations and the same bound as the array version."""
    norm_d = abs(dx) + abs(dy) + rad
    sgn = []
    for vx, vy in V:
        side = dx * (vy - fy) - dy * (vx - fx)
        reach = abs(vx) + abs(vy) + abs(fx) + abs(fy) + rad
        bound = norm_d * reach * 2.0 ** -40 + 4 * rad * reach * (1 + norm_d) + 2.0 ** -900
        sgn.append(1 if side > bound else (-1 if side < -bound else 0))
    n = len(sgn)
    return [j for j in range(n) if not (sgn[j] == sgn[(j + 1) % n] and sgn[j] != 0)]


def _ends(x: Any):
    """Exact rational ends ``(lo, hi)`` of a number's enclosure, ``None`` when it has none."""
    if type(x) is Ball:
        b = x.finite_bounds()
        return b
    return (x, x)


def _mid_rad(ends, k: int):
    """Doubles of the midpoints scaled by ``2**-k`` and a bound on their distance to every
    point of the (scaled) enclosures: the half-width plus the rounding of the midpoints."""
    mids = [(lo + hi) / 2 for lo, hi in ends]
    half = max((hi - lo) / 2 for lo, hi in ends)
    vals = scaled(mids, k)
    rad = scaled([half], k)[0] + 2.0 ** -50 * max(abs(v) for v in vals)
    return vals, rad


def _ends_ahead(a: Vec, b: Vec, f: Vec, d: Vec) -> list:
    """Ray parameters ``t > 0`` of the ends of a segment that lies on the ray's line."""
    dd = d[0] * d[0] + d[1] * d[1]
    ts = (((p[0] - f[0]) * d[0] + (p[1] - f[1]) * d[1]) / dd for p in (a, b))
    return [t for t in ts if t > 0]


def ray_leaves(P: Polygon, f: Vec, d: Vec, contact: Optional[Tuple[int, Any]] = None) -> bool:
    """Whether the open ray ``f + t d`` (``t > 0``) misses the interior of ``P`` (exact).

    ``f`` may lie on the boundary (a finger in contact) or outside; ``d != 0``.
    ``contact = (edge, u)`` states that ``f`` is that boundary point (known by
    construction): the edges through ``f`` then meet the ray only at ``t = 0`` unless they
    run along it, which spares exact decisions of ties that are certain anyway.

    Examples
    --------
    >>> from exactgrasp.numbers import Rational as Q
    >>> sq = Polygon.from_vertices([(0, 0), (2, 0), (2, 2), (0, 2)])
    >>> ray_leaves(sq, (Q(1), Q(0)), (Q(1), Q(0))), ray_leaves(sq, (Q(1), Q(0)), (Q(0), Q(1)))
    (True, False)
    >>> ray_leaves(sq, (Q(-1), Q(1)), (Q(1), Q(0)))   # through the square
    False
    """
    f = (_lazy(f[0]), _lazy(f[1]))
    d = (_lazy(d[0]), _lazy(d[1]))
    events: list = []
    through = set()
    if contact is not None:
        k, u = contact
        through = {k % P.n} | ({(k - 1) % P.n} if u == 0 else set()) | ({(k + 1) % P.n} if u == 1 else set())
    for j in _edges_near_line(P, f, d):
        a, b = P.edge(j)
        e = sub(b, a)
        af = sub(a, f)
        den = cross(d, e)
        if den == 0:
            # Parallel: the edge holds events only when the ray's line carries it (an edge
            # through f does by construction), and then they are its ends.
            if j in through or cross(af, d) == 0:
                events.extend(_ends_ahead(a, b, f, d))
        elif j not in through:  # an edge through f meets the ray's line only at f itself (t = 0)
            t = cross(af, e) / den
            u = cross(af, d) / den
            if t > 0 and 0 <= u <= 1:
                events.append(t)
    events.sort()
    ts = [0 * d[0]] + events
    probes = [(ts[i] + ts[i + 1]) / 2 for i in range(len(ts) - 1) if ts[i + 1] != ts[i]]
    probes.append(ts[-1] + 1)
    for t in probes:
        if point_in_polygon(P.vertices, (f[0] + t * d[0], f[1] + t * d[1]), strict=True):
            return False
    return True


def slides_off(polygons: Sequence[Polygon], fingers_body: Sequence[Vec], rotation: Sequence[Any],
               contacts: Optional[Sequence[Optional[Tuple[int, Any]]]] = None) -> Optional[bool]:
    """Whether the part, at the pose ``rotation = (cos, sin)``, slides off both fingers level and falls.

    ``fingers_body[i]`` is finger ``i``'s position in the body frame, ``polygons[i]`` the
    obstacle it must stay out of, ``contacts[i]`` its ``(edge, u)`` when it touches.  ``True``: a certified escape route at the current height
    (see the module docstring); ``False``: this route is blocked in both horizontal
    directions (the part may still escape otherwise); ``None``: undecided (float mode).

    Examples
    --------
    A square on one finger at the middle of its bottom edge, the other finger far left:

    >>> from exactgrasp.numbers import Rational as Q
    >>> sq = Polygon.from_vertices([(0, 0), (2, 0), (2, 2), (0, 2)])
    >>> slides_off((sq, sq), ((Q(1), Q(0)), (Q(-5), Q(1))), (Q(1), Q(0)))
    True
    >>> slides_off((sq, sq), ((Q(1), Q(0)), (Q(-1), Q(1))), (Q(1), Q(0)))  # rightwards blocked, leftwards free
    True

    A U-shaped part with the second finger in its slot: blocked both ways.

    >>> U = Polygon.from_vertices([(0, 0), (6, 0), (6, 4), (4, 4), (4, 1), (2, 1), (2, 4), (0, 4)])
    >>> slides_off((U, U), ((Q(3), Q(0)), (Q(3), Q(2))), (Q(1), Q(0)))
    False
    """
    c, s = rotation
    horizontal = (c, -s)  # R^T (1, 0): the world's horizontal in the body frame
    try:
        for sign in (1, -1):
            d = (sign * horizontal[0], sign * horizontal[1])
            if all(ray_leaves(P, f, d, c) for P, f, c in zip(polygons, fingers_body, contacts or (None, None))):
                return True
    except UncertainPredicateError:
        return None
    return False


def certify_exit(tracer, stance) -> Optional[bool]:
    """:func:`slides_off` at a contour exit of the escape search; ``None`` for other exits.

    A contour exit (a contour minimum that no compressive forces hold, where the part leaves
    the two-finger stratum) is reached along the contour itself, below the route's level,
    so a certified slide-off there certifies the escape.  ``tracer`` supplies the fingers'
    polygons (:meth:`ContourTracer.polygon_of`).

    Examples
    --------
    >>> from exactgrasp import load_scene, depth
    >>> r = depth(load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
    ...                       "fingers": [["1", "-1"], ["3", "-1"]]}))
    >>> exit_ = r.path[-1]  # the last stance of the escape route
    >>> exit_.kind, exit_.feasible, certify_exit(r.tracer, exit_), r.escape_certified
    (<StanceKind.VERTEX_EDGE: 'vertex-edge'>, True, True, True)
    """
    checks = current().lazy_checks()
    if checks is None:
        # Without exact values the ties by construction (a finger on its own edge) cannot be
        # decided; the float path reports no certificate rather than an uncertain one.
        return None
    pt = getattr(stance, "point", None)
    if pt is None:
        # A single-finger saddle: the route *to* it (the contour up to where the finger
        # reaches that contact, then a rotation about the contact) is not certified here,
        # so neither is the escape through it.
        return None
    P1, P2 = tracer.polygon_of(0), tracer.polygon_of(1)
    body = (P1.point(*pt.f1), P2.point(*pt.f2))
    # The test uses lazy exact balls (the same answers, faster) in the field the active one
    # names for such checks: the exact field's own counts stay those of exact arithmetic.
    with using(checks):
        return slides_off((P1, P2), body, (pt.c, pt.s), (pt.f1, pt.f2))
