"""Validated simple polygons with exact rational vertices.

Conventions (paper section II): vertices are counter-clockwise, edge ``j``
runs from vertex ``j`` to vertex ``j+1`` (indices mod ``n``), and its inward
normal is ``rot90(P[j+1] - P[j])`` -- a rational, non-unit perpendicular, so
no square root is ever taken to classify or solve anything.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, List, Optional, Sequence, Tuple

from ..errors import InvalidSceneError
from ..numbers import Rational
from ..numbers.rational import exact_sum
from ..numbers.doubles import scale_exponent, scaled, to_double
from .vector import Vec, cross, dot, norm2, rot90, sub


def orientation(a: Vec, b: Vec, c: Vec) -> int:
    """Sign of the turn ``a -> b -> c`` (+1 left, -1 right, 0 collinear), exact.

    Examples
    --------
    >>> orientation((0, 0), (1, 0), (1, 1))
    1
    """
    v = cross(sub(b, a), sub(c, a))
    return (v > 0) - (v < 0)


def _on_segment(a: Vec, b: Vec, p: Vec) -> bool:
    return min(a[0], b[0]) <= p[0] <= max(a[0], b[0]) and min(a[1], b[1]) <= p[1] <= max(a[1], b[1])


def segments_intersect(a: Vec, b: Vec, c: Vec, d: Vec) -> bool:
    """Whether closed segments ``ab`` and ``cd`` share a point (exact).

    Examples
    --------
    >>> segments_intersect((0, 0), (2, 2), (0, 2), (2, 0))
    True
    >>> segments_intersect((0, 0), (1, 0), (2, 0), (3, 0))
    False
    """
    o1, o2 = orientation(a, b, c), orientation(a, b, d)
    o3, o4 = orientation(c, d, a), orientation(c, d, b)
    if o1 != o2 and o3 != o4 and 0 not in (o1, o2, o3, o4):
        return True
    if o1 == 0 and _on_segment(a, b, c):
        return True
    if o2 == 0 and _on_segment(a, b, d):
        return True
    if o3 == 0 and _on_segment(c, d, a):
        return True
    if o4 == 0 and _on_segment(c, d, b):
        return True
    if o1 != o2 and o3 != o4:
        # One endpoint touches the other segment's line but not inside it.
        return False
    return False


def point_segment_distance2(p: Vec, a: Vec, b: Vec) -> Any:
    """Squared distance from ``p`` to the closed segment ``ab`` (exact for rationals).

    Examples
    --------
    >>> point_segment_distance2((0, 2), (-1, 0), (1, 0)), point_segment_distance2((3, 0), (-1, 0), (1, 0))
    (mpq(4,1), 4)
    """
    v = sub(b, a)
    w = sub(p, a)
    vv = norm2(v)
    if vv == 0:
        return norm2(w)
    if isinstance(vv, int):
        vv = Rational(vv)  # plain integer input: keep the division exact
    u = dot(w, v) / vv
    if u <= 0:
        return norm2(w)
    if u >= 1:
        return norm2(sub(p, b))
    return cross(v, w) ** 2 / vv


def segment_distance2(a: Vec, b: Vec, c: Vec, d: Vec) -> Any:
    """Squared distance between the closed segments ``ab`` and ``cd`` (exact; 0 when they meet).

    Examples
    --------
    >>> segment_distance2((0, 0), (1, 0), (0, 2), (1, 3))
    4
    """
    if segments_intersect(a, b, c, d):
        return Rational(0)
    return min(point_segment_distance2(a, c, d), point_segment_distance2(b, c, d),
               point_segment_distance2(c, a, b), point_segment_distance2(d, a, b))


def signed_area2(vertices: Sequence[Vec]) -> Rational:
    """Twice the signed area (positive for counter-clockwise), exact.

    Examples
    --------
    >>> signed_area2([(0, 0), (1, 0), (0, 1)])
    mpq(1,1)
    """
    n = len(vertices)
    return exact_sum(cross(vertices[i], vertices[(i + 1) % n]) for i in range(n))


def _candidate_pairs(vertices: Sequence[Vec]) -> List[Tuple[int, int]]:
    """Pairs of non-adjacent edges whose bounding boxes may overlap.

    A float prefilter with a generous relative margin, so it can only report
    too many pairs, never too few; each candidate is then decided exactly.
    The coordinates are first scaled exactly by a power of two into ``[-1, 1]``
    (:mod:`exactgrasp.numbers.doubles`): boxes overlap or not regardless of the
    scale, no double overflows (``1e400`` coordinates), and the margin stays far
    above the rounding of every coordinate, subnormal ones included.

    Python floats, not numpy: the sweep is a Python loop either way, and on Python
    floats it is 1-4x faster at 128-2048 edges than on numpy scalars, without the
    0.1 s numpy import in a command-line process (issue 19, start-up).
    """
    n = len(vertices)
    k = scale_exponent(c for p in vertices for c in p)
    flat = scaled([c for p in vertices for c in p], k)
    xy = list(zip(flat[0::2], flat[1::2]))
    margin = 1e-9 * (1.0 + max(max(abs(x), abs(y)) for x, y in xy))
    lo, hi = [], []
    for j in range(n):
        (x0, y0), (x1, y1) = xy[j], xy[(j + 1) % n]
        lo.append((min(x0, x1) - margin, min(y0, y1) - margin))
        hi.append((max(x0, x1) + margin, max(y0, y1) + margin))
    pairs: List[Tuple[int, int]] = []
    active: List[int] = []
    # Sweep over x: only edges whose x-ranges overlap are compared.
    for j in sorted(range(n), key=lambda i: lo[i][0]):
        active = [k for k in active if hi[k][0] >= lo[j][0]]
        for k in active:
            if lo[k][1] <= hi[j][1] and lo[j][1] <= hi[k][1]:
                a, b = (j, k) if j < k else (k, j)
                if b - a not in (1, n - 1):
                    pairs.append((a, b))
        active.append(j)
    return sorted(pairs)


@dataclass(frozen=True)
class Polygon:
    """A simple counter-clockwise polygon with exact rational vertices.

    Construct with :meth:`Polygon.from_vertices`, which validates and
    normalises (orientation, collinear vertices) and records what it changed
    in ``notes``.

    Examples
    --------
    >>> P = Polygon.from_vertices([(0, 0), (2, 0), (2, 1), (0, 1)])
    >>> P.n, P.area, P.centroid
    (4, mpq(2,1), (mpq(1,1), mpq(1,2)))
    >>> P.inward_normal(0)
    (mpq(0,1), mpq(2,1))
    """

    vertices: Tuple[Vec, ...]
    notes: Tuple[str, ...] = field(default=(), compare=False)

    @staticmethod
    def from_vertices(points: Sequence[Sequence], field_name: str = "vertices") -> "Polygon":
        """Validate and normalise a vertex list into a simple CCW polygon.

        Raises
        ------
        InvalidSceneError
            Fewer than 3 vertices, repeated consecutive vertices, a spike
            (an edge folding back on its predecessor), zero area, or a
            self-intersection (the error names both edges).
        """
        pts = [(Rational(p[0]), Rational(p[1])) for p in points]
        notes: List[str] = []
        if len(pts) < 3:
            raise InvalidSceneError(f"a polygon needs at least 3 vertices, got {len(pts)}",
                                    field=field_name, count=len(pts))
        for i in range(len(pts)):
            if pts[i] == pts[(i + 1) % len(pts)]:
                j = (i + 1) % len(pts)
                raise InvalidSceneError(
                    f"vertices {i} and {j} are the same point ({_fmt(pts[i])})",
                    field=f"{field_name}[{j}]", index=j)
        # Merge straight-through collinear vertices (they are not features of
        # the part: a finger there is on an edge); a fold-back is an error.
        merged = list(range(len(pts)))
        changed = True
        while changed and len(merged) >= 3:
            changed = False
            m = len(merged)
            for pos in range(m):
                i_prev, i, i_next = merged[pos - 1], merged[pos], merged[(pos + 1) % m]
                a, b, c = pts[i_prev], pts[i], pts[i_next]
                if cross(sub(b, a), sub(c, b)) == 0:
                    if dot(sub(b, a), sub(c, b)) < 0:
                        raise InvalidSceneError(
                            f"the boundary folds back on itself at vertex {i} ({_fmt(b)})",
                            field=f"{field_name}[{i}]", index=i)
                    notes.append(f"vertex {i} ({_fmt(b)}) is collinear with its neighbours "
                                 f"{i_prev} and {i_next}; merged into one edge")
                    del merged[pos]
                    changed = True
                    break
        if len(merged) < 3:
            raise InvalidSceneError("the polygon has zero area", field=field_name)
        index_map = merged
        pts = [pts[i] for i in merged]
        for a, b in _candidate_pairs(pts):
            n = len(pts)
            if segments_intersect(pts[a], pts[(a + 1) % n], pts[b], pts[(b + 1) % n]):
                ia = (index_map[a], index_map[(a + 1) % n])
                ib = (index_map[b], index_map[(b + 1) % n])
                raise InvalidSceneError(
                    f"the polygon is not simple: edge {ia[0]}-{ia[1]} meets edge {ib[0]}-{ib[1]}",
                    field=field_name, edges=(ia, ib))
        area2 = signed_area2(pts)
        if area2 == 0:
            raise InvalidSceneError("the polygon has zero area", field=field_name)
        if area2 < 0:
            pts.reverse()
            n = len(pts)
            of = " (after the merges above)" if len(pts) < len(points) else ""
            # Every index a result reports is of the reversed list: say how to read it back.
            notes.append(f"vertices were clockwise; reversed to counter-clockwise: vertex i of the results is input "
                         f"vertex {n - 1} - i{of}, edge j is input edge ({n - 2} - j) mod {n} run the other way "
                         "(u read as 1 - u); contact-form fingers are read in the input's own numbering")
        return Polygon(tuple(pts), tuple(notes))

    # -- combinatorics -------------------------------------------------------------
    @cached_property
    def n(self) -> int:
        return len(self.vertices)

    def vertex(self, i: int) -> Vec:
        return self.vertices[i % self.n]

    def edge(self, j: int) -> Tuple[Vec, Vec]:
        return self.vertex(j), self.vertex(j + 1)

    # The statics and the contour walk ask for the same edge vectors and normals
    # millions of times on large parts; the polygon is immutable, so they are built once.
    @cached_property
    def _edge_vectors(self) -> Tuple[Vec, ...]:
        V, n = self.vertices, len(self.vertices)
        return tuple(sub(V[(j + 1) % n], V[j]) for j in range(n))

    @cached_property
    def _inward_normals(self) -> Tuple[Vec, ...]:
        return tuple(rot90(e) for e in self._edge_vectors)

    @cached_property
    def vertices_xy(self) -> Tuple[Tuple[float, float], ...]:
        """The vertices as pairs of doubles (the entries of :attr:`vertices_float`)."""
        return tuple((float(x), float(y)) for x, y in self.vertices)

    @cached_property
    def vertices_float(self):
        """The vertices as an ``(n, 2)`` array of doubles (for filters that bound their own error).

        Nearest doubles, ``+-inf`` beyond the range of doubles; filters that must work at any
        scale use :attr:`vertices_scaled` instead.
        """
        import numpy as np

        return np.array([(to_double(x), to_double(y)) for x, y in self.vertices], dtype=float)

    @cached_property
    def vertices_scaled_xy(self):
        """``(k, V)`` as :attr:`vertices_scaled`, ``V`` a tuple of pairs of Python floats (no numpy)."""
        k = scale_exponent(c for p in self.vertices for c in p)
        flat = scaled([c for p in self.vertices for c in p], k)
        return k, tuple(zip(flat[0::2], flat[1::2]))

    @cached_property
    def vertices_scaled(self):
        """``(k, V)``: the vertices times ``2**-k`` as an ``(n, 2)`` array of doubles in ``[-1, 1]``.

        The scaling is exact (a power of two, :func:`exactgrasp.numbers.doubles.scale_exponent`),
        so a filter evaluating scale-invariant signs on ``V`` works for parts of any size.

        Examples
        --------
        >>> from exactgrasp.numbers import Rational
        >>> P = Polygon.from_vertices([(0, 0), (Rational(10) ** 400, 0), (0, 1)])
        >>> k, V = P.vertices_scaled
        >>> k, float(V[1, 0]) <= 1.0
        (1329, True)
        """
        import numpy as np

        k = scale_exponent(c for p in self.vertices for c in p)
        V = np.array(scaled([c for p in self.vertices for c in p], k), dtype=float).reshape(self.n, 2)
        return k, V

    def edge_vector(self, j: int) -> Vec:
        """``P[j+1] - P[j]`` (not unit)."""
        return self._edge_vectors[j % self.n]

    def inward_normal(self, j: int) -> Vec:
        """Inward normal of edge ``j``, ``rot90(P[j+1] - P[j])``, with ``|n| = |edge|``."""
        return self._inward_normals[j % self.n]

    def edge_length2(self, j: int) -> Rational:
        return norm2(self.edge_vector(j))

    def turn(self, i: int) -> Rational:
        """``cross(e_{i-1}, e_i)``: > 0 at a convex vertex, < 0 at a concave (reflex) one."""
        return cross(self.edge_vector(i - 1), self.edge_vector(i))

    def is_convex_vertex(self, i: int) -> bool:
        return self.turn(i) > 0

    @cached_property
    def is_convex(self) -> bool:
        return all(self.turn(i) > 0 for i in range(self.n))

    @cached_property
    def area(self) -> Rational:
        return signed_area2(self.vertices) / 2

    @cached_property
    def centroid(self) -> Vec:
        """Exact area centroid."""
        xs, ys = [], []
        for i in range(self.n):
            (x0, y0), (x1, y1) = self.edge(i)
            w = x0 * y1 - x1 * y0
            xs.append((x0 + x1) * w)
            ys.append((y0 + y1) * w)
        a6 = 6 * self.area
        return (exact_sum(xs) / a6, exact_sum(ys) / a6)

    def point(self, j: int, u) -> Vec:
        """The boundary point at affine parameter ``u`` of edge ``j``."""
        (x0, y0), (x1, y1) = self.edge(j)
        return (x0 + u * (x1 - x0), y0 + u * (y1 - y0))

    # -- membership ----------------------------------------------------------------
    def locate_on_boundary(self, p: Vec) -> List[Tuple[int, Rational]]:
        """All ``(edge, u)`` with ``u`` in ``[0, 1)`` such that ``p`` is that boundary point.

        Exact; a vertex is reported once, as ``(i, 0)``.

        Examples
        --------
        >>> P = Polygon.from_vertices([(0, 0), (2, 0), (2, 1), (0, 1)])
        >>> P.locate_on_boundary((1, 0)), P.locate_on_boundary((2, 0))
        ([(0, mpq(1,2))], [(1, mpq(0,1))])
        """
        hits = []
        for j in range(self.n):
            a, b = self.edge(j)
            v = sub(b, a)
            w = sub(p, a)
            if cross(v, w) != 0:
                continue
            u = Rational(dot(w, v)) / norm2(v)
            if 0 <= u < 1:
                hits.append((j, u))
        return hits

    def contains(self, p: Vec, strict: bool = True) -> bool:
        """Point membership (exact for any ordered field): ``strict`` excludes the boundary.

        Examples
        --------
        >>> P = Polygon.from_vertices([(0, 0), (2, 0), (2, 1), (0, 1)])
        >>> P.contains((1, 1/2)), P.contains((1, 0)), P.contains((1, 0), strict=False)
        (True, False, True)
        """
        return point_in_polygon(self.vertices, p, strict)

    def distance2_to_boundary(self, p: Vec) -> Rational:
        """Squared distance from ``p`` to the boundary, exact for rational ``p``."""
        return Rational(min(point_segment_distance2(p, *self.edge(j)) for j in range(self.n)))

    def convex_hull_contains(self, p: Vec) -> bool:
        """Whether ``p`` lies in the closed convex hull of the vertices (exact)."""
        hull = convex_hull(self.vertices)
        return all(orientation(hull[i], hull[(i + 1) % len(hull)], p) >= 0 for i in range(len(hull)))


def point_in_polygon(vertices: Sequence[Vec], p: Vec, strict: bool = True,
                     on_line: Optional[Tuple[int, Any]] = None) -> bool:
    """Crossing-number membership test, generic over ordered fields.

    Only comparisons and ``+ - *`` are used, so it is exact for rationals and
    quadratic/algebraic numbers.  Boundary points are inside iff not ``strict``.
    ``on_line = (j, t)`` states that ``p`` lies on the line of edge ``j`` at
    parameter ``t`` (known by construction): edge ``j`` is then decided from
    ``t`` alone -- on the boundary iff ``0 <= t <= 1``, otherwise it meets the
    ray only at ``p``'s own line point outside the segment, i.e. not at all --
    instead of by a cross product that is exactly zero (undecidable on balls).
    """
    if strict and type(p[0]).__name__ == "Ball":  # a ball exists: its module is loaded
        got = _inside_doubles(vertices, p, on_line)
        if got is not None:
            return got
    n = len(vertices)
    inside = False
    px, py = p
    # Rational bounds of an irrational py: an edge whose y-range misses them can neither
    # hold p nor straddle p's horizontal line, decided with cheap rational comparisons
    # (a quadratic-field cross product per edge dominated the single-finger tests).
    ylo, yhi = _rational_bounds(py)
    for i in range(n):
        if on_line is not None and i == on_line[0] % n:
            if 0 <= on_line[1] <= 1:
                return not strict
            continue
        a = vertices[i]
        b = vertices[(i + 1) % n]
        if ylo is not None:
            ay, by = a[1], b[1]
            if (ay < ylo and by < ylo) or (ay > yhi and by > yhi):
                continue
        c = cross(sub(b, a), sub(p, a))
        if c == 0 and min(a[0], b[0]) <= px <= max(a[0], b[0]) and min(a[1], b[1]) <= py <= max(a[1], b[1]):
            return not strict
        if (a[1] > py) != (b[1] > py):
            # Edge straddles the horizontal line through p: does it cross to the right?
            if (c > 0) == (b[1] > a[1]):
                inside = not inside
    return inside


def _inside_doubles(vertices, p, on_line) -> Optional[bool]:
    """:func:`point_in_polygon` (strict) for a point with ball coordinates, decided on double
    balls, or ``None``: every edge must be certainly above or below ``p``'s horizontal line, or
    certainly straddle it with a certain side (a cross product of certain sign); an edge that
    ``p`` may touch, or a vertex at ``p``'s height, leaves the exact test to decide."""
    from ..numbers._dball import dcmp, dmul, dq, dsign, dsub
    from ..numbers.ball import Ball, double_ball

    px, py = p
    if type(px) is not Ball or type(py) is not Ball:
        return None
    dx, dy = double_ball(px), double_ball(py)
    if dx is None or dy is None:
        return None
    n = len(vertices)
    skip = None if on_line is None else on_line[0] % n
    if skip is not None and 0 <= on_line[1] <= 1:
        return None  # on the boundary: the exact test says so
    data = _vertex_dballs(vertices, dq)
    if data is None:
        return None
    ys, xs, es = data
    inside = False
    for i in range(n):
        if i == skip:
            continue  # p lies on this edge's line outside the edge: it meets the ray nowhere
        ya, yb = ys[i], ys[(i + 1) % n]
        sa, sb = dcmp(ya, dy), dcmp(yb, dy)
        if sa is None or sb is None:
            return None
        if sa == sb:
            continue  # entirely above or below p's line: it can hold neither p nor a crossing
        ex, ey = es[i]
        c = dsub(dmul(ex, dsub(dy, ya)), dmul(ey, dsub(dx, xs[i])))
        sc = dsign(*c)
        if sc is None:
            return None
        if (sc > 0) == (sb > 0):  # b above p (so a below): the edge runs upwards
            inside = not inside
    return inside


#: ``id(vertices) -> (vertices, double balls)`` for the vertex tuples met last (the entry keeps
#: the tuple alive, so its id is not reused while cached; tuples are immutable).
_DVERTICES: dict = {}


def _vertex_dballs(vertices, dq):
    """The double balls of a vertex tuple's ys, xs and exact edge vectors (cached), or ``None``."""
    got = _DVERTICES.get(id(vertices))
    if got is not None and got[0] is vertices:
        return got[1]
    if type(vertices) is not tuple:
        return _vertex_dballs_of(vertices, dq)
    if len(_DVERTICES) >= 64:
        _DVERTICES.clear()
    data = _vertex_dballs_of(vertices, dq)
    _DVERTICES[id(vertices)] = (vertices, data)
    return data


def _vertex_dballs_of(vertices, dq):
    n = len(vertices)
    ys, xs, es = [], [], []
    for i in range(n):
        (ax, ay), (bx, by) = vertices[i], vertices[(i + 1) % n]
        y, x, ex, ey = dq(ay), dq(ax), dq(bx - ax), dq(by - ay)
        if y is None or x is None or ex is None or ey is None:
            return None
        ys.append(y)
        xs.append(x)
        es.append((ex, ey))
    return ys, xs, es


def _rational_bounds(x: Any) -> Tuple[Any, Any]:
    """``(lo, hi)`` rationals around an irrational engine number, ``(None, None)`` otherwise.

    Only types whose rational ends are exact certificates are used (quadratic and algebraic
    numbers, and balls); plain rationals need no filter.
    """
    if type(x) is int or type(x) is Rational:
        return None, None
    if hasattr(x, "enclosure"):
        lo, hi = x.enclosure(53)
        return lo, hi
    if hasattr(x, "bounds"):
        return x.bounds()
    return None, None


def convex_hull(points: Sequence[Vec]) -> List[Vec]:
    """Counter-clockwise convex hull (monotone chain), exact, collinear points dropped."""
    pts = sorted(set(points))
    if len(pts) <= 2:
        return pts
    lower: List[Vec] = []
    for p in pts:
        while len(lower) >= 2 and orientation(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: List[Vec] = []
    for p in reversed(pts):
        while len(upper) >= 2 and orientation(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


def _fmt(p: Vec) -> str:
    from ..numbers import rational_to_text

    return f"({rational_to_text(p[0])}, {rational_to_text(p[1])})"
