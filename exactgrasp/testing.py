"""Hypothesis strategies for valid scenes and basket grasps, for exactgrasp's tests and yours.

Every strategy builds valid input *by construction* (no filtering of random
junk), so shrinking stays fast and failures are readable:

* :func:`convex_polygons` -- convex hulls of integer points;
* :func:`star_polygons` -- star-shaped (often non-convex) polygons: rational
  points on rays in strictly increasing angular order around the origin;
* :func:`symmetric_polygons` -- mirror-symmetric parts (exact ties);
* :func:`polygons_with_horizontal_edges` -- trapezoids and cups with horizontal edges;
* :func:`polygons_with_collinear_vertices` -- extra vertices on edges (merged by validation);
* :func:`cup_polygons`, :func:`l_brackets`, :func:`hooks`, :func:`notched_polygons` -- the
  non-convex parts that catch a falling part again (cavities, overhangs, notches), in any
  rational orientation (:func:`rotated`);
* :func:`scenes` -- a polygon plus (optionally) a shifted centre of mass;
* :func:`basket_scenes` -- scenes whose fingers form a basket grasp drawn from
  the exact layout.

Failing examples can be written as scene JSON with :func:`scene_json` and fed
to the command line.  :func:`assert_agree` compares a fast-path (``auto`` /
``float``) result with the exact one; use it to property-test the fast path,
or with exactgrasp as the oracle for another grasp planner.

Testing another planner: draw scenes here and check its answers with the
``grasp_oracle`` pytest fixture (:mod:`exactgrasp.conform.pytest_plugin`,
installed with exactgrasp) or :class:`exactgrasp.conform.GraspOracle`.  The
oracle only caches exact answers, so one fixture serves every example (hence
the suppressed health check); each new scene's escape is proved, so keep the
examples few or pass a proof budget::

    @pytest.mark.grasp_oracle(budget_seconds=5)
    @settings(max_examples=20, deadline=None,
              suppress_health_check=[HealthCheck.function_scoped_fixture])
    @given(scene=basket_scenes())
    def test_my_planner(grasp_oracle, scene):
        grasp_oracle.check(my_planner(scene), scene)   # {"basket", "depth", "sigma1", ...}

Examples
--------
>>> from hypothesis import given, settings
>>> @settings(max_examples=5, deadline=None)
... @given(convex_polygons())
... def check(vertices):
...     from exactgrasp.geometry.polygon import Polygon
...     assert Polygon.from_vertices(vertices).is_convex
>>> check()
"""
from __future__ import annotations

import json
from typing import Any, Dict, List, Tuple

from hypothesis import strategies as st

from .numbers import Rational, rational_to_text

# Rational unit vectors (Pythagorean triples), sorted by angle: exact directions.
_TRIPLES = [(3, 4, 5), (5, 12, 13), (8, 15, 17), (7, 24, 25), (20, 21, 29), (12, 35, 37), (9, 40, 41)]


def _unit_directions() -> List[Tuple[Rational, Rational]]:
    import math

    dirs = set()
    for a, b, c in _TRIPLES:
        for x, y in ((a, b), (b, a)):
            for sx in (1, -1):
                for sy in (1, -1):
                    dirs.add((Rational(sx * x, c), Rational(sy * y, c)))
    for d in ((1, 0), (0, 1), (-1, 0), (0, -1)):
        dirs.add((Rational(d[0]), Rational(d[1])))
    # Sorting by angle uses floats only to order a fixed table (not a decision on input).
    return sorted(dirs, key=lambda d: math.atan2(float(d[1]), float(d[0])))


DIRECTIONS = _unit_directions()


def _coord(big: bool):
    if big:
        return st.integers(-10**12, 10**12).map(lambda v: Rational(v, 10**10))
    return st.integers(-12, 12).map(Rational)


@st.composite
def convex_polygons(draw, min_vertices: int = 3, max_vertices: int = 8, big: bool = False):
    """Vertex lists (counter-clockwise) of convex polygons: hulls of random points."""
    from .geometry.polygon import convex_hull

    pts = draw(st.lists(st.tuples(_coord(big), _coord(big)), min_size=min_vertices, max_size=3 * max_vertices,
                        unique=True))
    hull = convex_hull(pts)
    if len(hull) < 3:
        # Degenerate draw: fall back to a fixed triangle scaled by the draw (still valid).
        s = Rational(draw(st.integers(1, 5)))
        hull = [(Rational(0), Rational(0)), (2 * s, Rational(0)), (s, 2 * s)]
    return hull[:max_vertices] if len(hull) <= max_vertices else _subsample(hull, max_vertices)


def _subsample(hull, m):
    step = len(hull) / m
    return [hull[int(i * step)] for i in range(m)]


@st.composite
def star_polygons(draw, min_vertices: int = 4, max_vertices: int = 9):
    """Star-shaped polygons around the origin (simple by construction; often non-convex)."""
    m = draw(st.integers(min_vertices, max_vertices))
    idx = sorted(draw(st.lists(st.integers(0, len(DIRECTIONS) - 1), min_size=m, max_size=m, unique=True)))
    # Consecutive directions must turn by less than pi for the origin to be inside.
    dirs = [DIRECTIONS[i] for i in idx]
    radii = draw(st.lists(st.integers(2, 12), min_size=m, max_size=m))
    pts = [(r * d[0], r * d[1]) for r, d in zip(radii, dirs)]
    from .geometry.vector import cross

    for i in range(m):
        if cross(dirs[i], dirs[(i + 1) % m]) <= 0:
            # A gap of half a turn or more: close it with a vertex on the bisecting table direction.
            return [(Rational(3), Rational(0)), (Rational(0), Rational(3)), (Rational(-3), Rational(0)),
                    (Rational(0), Rational(-3))]
    return pts


@st.composite
def symmetric_polygons(draw):
    """Polygons symmetric under x -> -x (exact ties between mirrored stances)."""
    k = draw(st.integers(1, 3))
    ys = sorted(draw(st.lists(st.integers(-8, 8), min_size=k, max_size=k, unique=True)))
    xs = draw(st.lists(st.integers(1, 8), min_size=k, max_size=k))
    top = draw(st.integers(ys[-1] + 1, ys[-1] + 8))
    bottom = draw(st.integers(-12, ys[0] - 1))
    right = [(Rational(0), Rational(bottom))] + [(Rational(x), Rational(y)) for x, y in zip(xs, ys)]
    right += [(Rational(0), Rational(top))]
    left = [(-x, y) for x, y in reversed(right[1:-1])]
    return right + left


@st.composite
def polygons_with_horizontal_edges(draw):
    """Trapezoids, rectangles and cups: horizontal (and parallel) edges on purpose."""
    kind = draw(st.sampled_from(["trapezoid", "rectangle", "cup"]))
    w = Rational(draw(st.integers(2, 10)))
    h = Rational(draw(st.integers(1, 10)))
    if kind == "rectangle":
        return [(Rational(0), Rational(0)), (w, Rational(0)), (w, h), (Rational(0), h)]
    if kind == "trapezoid":
        a = Rational(draw(st.integers(-3, 3)))
        b = Rational(draw(st.integers(-3, 3)))
        if w + b - a <= 0:
            b = a + 1 - w
        return [(Rational(0), Rational(0)), (w, Rational(0)), (w + b, h), (a, h)]
    t = Rational(draw(st.integers(1, 3)))
    return [(Rational(0), Rational(0)), (t, Rational(0)), (t, h), (t + w, h), (t + w, Rational(0)),
            (2 * t + w, Rational(0)), (2 * t + w, h + t), (Rational(0), h + t)]


@st.composite
def polygons_with_collinear_vertices(draw, polygons=None):
    """A polygon with extra vertices inserted on its edges (validation merges them back)."""
    verts = list(draw(polygons if polygons is not None else convex_polygons()))
    for _ in range(draw(st.integers(1, 2))):
        i = draw(st.integers(0, len(verts) - 1))
        a, b = verts[i], verts[(i + 1) % len(verts)]
        f = Rational(draw(st.integers(1, 7)), 8)
        verts.insert(i + 1, (Rational(a[0]) + f * (Rational(b[0]) - Rational(a[0])),
                             Rational(a[1]) + f * (Rational(b[1]) - Rational(a[1]))))
    return verts


def _rotation(draw):
    """A rational rotation ``(c, s)``: a quarter turn times a Pythagorean one (or the identity)."""
    q = draw(st.integers(0, 3))
    cq, sq = ((1, 0), (0, 1), (-1, 0), (0, -1))[q]
    if draw(st.booleans()):
        a, b, c = draw(st.sampled_from(_TRIPLES))
        ca, sa = Rational(a, c), Rational(b, c)
        if draw(st.booleans()):
            sa = -sa
    else:
        ca, sa = Rational(1), Rational(0)
    return (cq * ca - sq * sa, sq * ca + cq * sa)


def rotated(vertices, rot, shift=(0, 0)):
    """The vertices turned by the rational rotation ``rot = (c, s)`` and shifted (exact)."""
    c, s = rot
    return [(c * x - s * y + shift[0], s * x + c * y + shift[1]) for x, y in vertices]


@st.composite
def oriented(draw, shape):
    """``shape`` (a strategy of vertex lists) in a random rational orientation and position."""
    verts = draw(shape)
    shift = (Rational(draw(st.integers(-3, 3))), Rational(draw(st.integers(-3, 3))))
    return rotated(verts, _rotation(draw), shift)


@st.composite
def _cup(draw):
    # A U (open at the top) of outer width w, height h, wall t, floor f; its inverse is drawn by
    # orientation (upside down is a quarter turn twice).
    w = Rational(draw(st.integers(4, 12)))
    h = Rational(draw(st.integers(2, 10)))
    t = Rational(draw(st.integers(1, 3)), draw(st.sampled_from([1, 2])))
    f = Rational(draw(st.integers(1, 3)), draw(st.sampled_from([1, 2])))
    if 2 * t >= w or f >= h:
        t, f = w / 4, h / 4
    return [(Rational(0), Rational(0)), (w, Rational(0)), (w, h), (w - t, h), (w - t, f), (t, f), (t, h),
            (Rational(0), h)]


def cup_polygons():
    """Cups and upturned cups (U shapes: a cavity between two walls) in any rational orientation."""
    return oriented(_cup())


@st.composite
def _l_bracket(draw):
    a = Rational(draw(st.integers(3, 12)))
    b = Rational(draw(st.integers(3, 12)))
    t = Rational(draw(st.integers(1, 2)))
    u = Rational(draw(st.integers(1, 2)))
    return [(Rational(0), Rational(0)), (a, Rational(0)), (a, u), (t, u), (t, b), (Rational(0), b)]


def l_brackets():
    """L-shaped brackets (two arms meeting in a concave corner) in any rational orientation."""
    return oriented(_l_bracket())


@st.composite
def _hook(draw):
    # A J: a stem, a foot and an upturned tip (a notch that holds a finger from below).
    w = Rational(draw(st.integers(4, 10)))
    h = Rational(draw(st.integers(4, 12)))
    t = Rational(draw(st.integers(1, 2)))
    g = Rational(draw(st.integers(1, 3)))  # the tip's height
    if g + t >= h or 2 * t >= w:
        g, t = h / 4, Rational(1)
    return [(Rational(0), Rational(0)), (w, Rational(0)), (w, g + t), (w - t, g + t), (w - t, t),
            (t, t), (t, h), (Rational(0), h)]


def hooks():
    """Hooks (J shapes) in any rational orientation."""
    return oriented(_hook())


@st.composite
def _notched(draw):
    # A convex polygon with a notch cut into one edge: rectangular or V-shaped.
    w = Rational(draw(st.integers(6, 12)))
    h = Rational(draw(st.integers(3, 10)))
    a = Rational(draw(st.integers(1, int(w) - 3)))
    nw = Rational(draw(st.integers(1, 2)))
    d = Rational(draw(st.integers(1, max(1, int(h) - 2))))
    if draw(st.booleans()):
        notch = [(a, h), (a, h - d), (a + nw, h - d), (a + nw, h)]
    else:
        notch = [(a, h), (a + nw / 2, h - d), (a + nw, h)]
    top = [p for p in reversed(notch)]
    return [(Rational(0), Rational(0)), (w, Rational(0)), (w, h)] + top + [(Rational(0), h)]


def notched_polygons():
    """Rectangles with a rectangular or V notch in one side, in any rational orientation."""
    return oriented(_notched())


def catching_polygons():
    """The non-convex families that can catch a part again: cups, L-brackets, hooks, notched parts."""
    return st.one_of(cup_polygons(), l_brackets(), hooks(), notched_polygons())


def any_polygons():
    """Any of the polygon families above (small and huge coordinates)."""
    return st.one_of(convex_polygons(), convex_polygons(big=True), star_polygons(), symmetric_polygons(),
                     polygons_with_horizontal_edges(), polygons_with_collinear_vertices(), catching_polygons())


@st.composite
def scenes(draw, polygons=None, shifted_com: bool = True):
    """Scene mappings (public format) without fingers; the centre of mass may be shifted."""
    from .geometry.polygon import Polygon

    verts = draw(polygons if polygons is not None else any_polygons())
    P = Polygon.from_vertices(verts)
    data: Dict[str, Any] = {"vertices": [[rational_to_text(x), rational_to_text(y)] for x, y in P.vertices]}
    if shifted_com and draw(st.booleans()):
        # A convex combination of the centroid and a vertex stays in the hull.
        cx, cy = P.centroid
        v = P.vertices[draw(st.integers(0, P.n - 1))]
        f = Rational(draw(st.integers(0, 3)), 8)
        data["center_of_mass"] = [rational_to_text(cx + f * (v[0] - cx)), rational_to_text(cy + f * (v[1] - cy))]
    return data


@st.composite
def basket_scenes(draw, polygons=None, kinds=("edge-edge", "vertex-edge")):
    """Scenes whose two fingers form a basket grasp, drawn from the exact layout.

    Generates a scene, computes its layout, and picks a point of a basket
    piece (an interior point of an edge-edge segment or of a vertex-edge
    interval) as the finger contacts.  Draws without a basket are rejected
    with ``hypothesis.assume``.
    """
    from hypothesis import assume

    from .api import grasp_status, layout
    from .scene import load_scene

    data = draw(scenes(polygons))
    scene = load_scene(data)
    pieces = [p for p in layout(scene).pieces
              if p.stability == "basket" and p.kind in kinds and p.start != p.end]
    assume(pieces)
    piece = draw(st.sampled_from(pieces))
    f = Rational(draw(st.integers(1, 7)), 8)
    (e1, a1), (e2, a2) = piece.start
    (_, b1), (_, b2) = piece.end
    u1, u2 = a1 + f * (b1 - a1), a2 + f * (b2 - a2)
    P = scene.polygon
    pts = [P.point(e1, u1), P.point(e2, u2)]
    data = dict(data)
    data["vertices"] = [[rational_to_text(x), rational_to_text(y)] for x, y in P.vertices]
    data["fingers"] = [[rational_to_text(p[0]), rational_to_text(p[1])] for p in pts]
    s = load_scene(data)
    assume(grasp_status(s).basket)
    return data


def scene_json(data: Dict[str, Any]) -> str:
    """The scene as a JSON document for ``exactgrasp depth FILE``."""
    return json.dumps(data, indent=1)


# ----------------------------------------------------------------------------- agreement
def _num_agree(exact: Any, other: Any, rel_tol: float, where: str) -> None:
    """``other`` equals ``exact`` (exact or auto numbers) or encloses it (float balls)."""
    from .numbers.kernel import compare
    from .numbers.ball import Ball

    if exact is None or other is None:
        assert exact is None and other is None, f"{where}: {exact!r} vs {other!r}"
        return
    if isinstance(other, Ball) and not other.has_exact:
        lo, hi = other.bounds()
        assert compare(lo, exact) <= 0 <= compare(hi, exact), \
            f"{where}: float enclosure {other!r} misses the exact value {float(exact)!r}"
        scale = max(1.0, abs(float(exact)))
        assert abs(float(other) - float(exact)) <= rel_tol * scale, \
            f"{where}: {float(other)!r} vs exact {float(exact)!r}"
        return
    if isinstance(other, Ball):
        other = other.exact()
    assert compare(exact, other) == 0, f"{where}: {exact} != {other}"


def _contacts_agree(a, b, rel_tol: float, where: str) -> None:
    for i, (ca, cb) in enumerate(zip(a, b)):
        assert ca[0] == cb[0], f"{where}: finger {i + 1} edge {ca[0]} vs {cb[0]}"
        _num_agree(ca[1], cb[1], rel_tol, f"{where} finger {i + 1} u")


def assert_agree(exact_result: Any, other_result: Any, rel_tol: float = 1e-9) -> None:
    """Assert that a fast-path result agrees with the exact path's result.

    Works for :func:`~exactgrasp.layout`, :func:`~exactgrasp.depth`,
    :func:`~exactgrasp.drop_off` and :func:`~exactgrasp.grasp_status` results.
    The combinatorics must be identical (stance kinds, features, stabilities,
    the limiting stance, the saddle); numbers must be *exactly* equal when the
    other result carries exact values (``auto`` mode) and, for ``float``
    results, the interval must contain the exact value and its midpoint be
    within ``rel_tol`` (relative, absolute below 1).

    Examples
    --------
    >>> from exactgrasp import load_scene, depth
    >>> s = load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
    ...                 "fingers": [["1/2", "-1/2"], ["7/2", "-1/2"]]})
    >>> assert_agree(depth(s), depth(s, mode="auto"))
    """
    from .basket.depth import DepthResult
    from .basket.dropoff import DropOffResult
    from .statics.grasp import GraspStatus
    from .statics.layout import Layout

    e, o = exact_result, other_result
    assert type(e) is type(o), f"result types differ: {type(e).__name__} vs {type(o).__name__}"
    if isinstance(e, Layout):
        ke = [(p.kind, p.features, p.stability) for p in e.pieces]
        ko = [(p.kind, p.features, p.stability) for p in o.pieces]
        assert ke == ko, f"layout pieces differ: {sorted(set(ke) ^ set(ko))[:4]}"
        for i, (pe, po) in enumerate(zip(e.pieces, o.pieces)):
            _contacts_agree(pe.start, po.start, rel_tol, f"piece {i} start")
            _contacts_agree(pe.end, po.end, rel_tol, f"piece {i} end")
        return
    if isinstance(e, GraspStatus):
        assert (e.stability, e.kind, e.features, e.equilibrium, e.basket) == \
               (o.stability, o.kind, o.features, o.equilibrium, o.basket), "grasp status differs"
        if e.lemma_value is not None or o.lemma_value is not None:
            _num_agree(e.lemma_value, o.lemma_value, rel_tol, "lemma value")
        return
    assert e.basket == o.basket, f"basket: {e.basket} vs {o.basket}"
    if isinstance(e, DepthResult):
        for name in ("depth", "fast_depth", "first_puncture", "h0", "sigma0"):
            _num_agree(getattr(e, name), getattr(o, name), rel_tol, name)
        le = [(c.source, getattr(c.stance, "kind", None), getattr(c.stance, "features", None)) for c in e.limiting]
        lo = [(c.source, getattr(c.stance, "kind", None), getattr(c.stance, "features", None)) for c in o.limiting]
        assert le == lo, f"limiting stances differ: {le} vs {lo}"
        # float mode leaves the escape certificate undecided (None); when both decided, they agree
        if e.escape_certified is not None and o.escape_certified is not None:
            assert e.escape_certified == o.escape_certified, "escape certificate differs"
            if e.depth_upper_bound is not None or o.depth_upper_bound is not None:
                _num_agree(e.depth_upper_bound, o.depth_upper_bound, rel_tol, "depth upper bound")
        return
    if isinstance(e, DropOffResult):
        for name in ("sigma0", "sigma1", "margin"):
            _num_agree(getattr(e, name), getattr(o, name), rel_tol, name)
        se = [(s.kind, s.features) for s in e.saddles]
        so = [(s.kind, s.features) for s in o.saddles]
        assert se == so, f"saddles differ: {se} vs {so}"
        return
    raise TypeError(f"assert_agree does not know {type(e).__name__}")


def disc_centers_float(scene) -> List[List[float]]:
    """The two disc centres of a loaded scene as doubles (for float references such as a brute force).

    A centre-form contact gives its rational centre; an edge contact ``p`` gives
    ``p + r n / |n|`` with the edge's outward normal ``n`` (irrational in general, hence
    doubles).

    Examples
    --------
    >>> from exactgrasp import load_scene
    >>> s = load_scene({"vertices": [["0", "0"], ["4", "0"], ["4", "4"], ["0", "4"]],
    ...                 "fingers": [["1", "0"], ["3", "0"]], "finger_radius": "1/2"})
    >>> disc_centers_float(s)
    [[1.0, -0.5], [3.0, -0.5]]
    """
    import math

    from .fingers.disc import exact_disc_center

    out = []
    for i in range(2):
        k = exact_disc_center(scene, i)
        if k[0] == "rational":
            out.append([float(k[1][0]), float(k[1][1])])
        else:
            _, p, o, r = k
            n = math.hypot(float(o[0]), float(o[1]))
            out.append([float(p[0]) + float(r) * float(o[0]) / n, float(p[1]) + float(r) * float(o[1]) / n])
    return out
