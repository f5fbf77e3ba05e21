"""The checker's own enumeration of escape candidates (exactgrasp/verify/critical.py).

Three independent references:

* the engine's enumeration (``exactgrasp.basket.critical.critical_values``), which implements
  the same conditions of ``proofs/escape_critical_values.md`` section 3 another way (half-angle
  quartic, its own Farkas test): every difference is a bug in one of them;
* a float brute force of the two-edge class: the contact curve sampled by the angle of
  ``p1 - p2``, its height's local extrema and the multipliers there;
* a float sampling of the lower halflink of a two-contact vertex point on a small sphere of
  configuration space, with the true (non-linearised) free space: two or more components is
  what section 2 calls "can merge".

Hand-made degenerate cases are pinned with ``@example``.

Both enumerations keep a plateau (both fingers on parallel edges, or on one edge) only where it is
level, meets the open square of contact parameters (a plateau reduced to a corner is a
vertex-vertex point, decided by that class) and is not hanging (both inward normals down).  The
agreement test still accepts a checker-only same-edge plateau whose centre of mass never comes
between the fingers (:func:`_hanging_same_edge_plateau`, checked independently) and flags any
other difference.
"""
from __future__ import annotations

import json
import itertools
import math
import os
import time

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, example, given, settings, strategies as st

from exactgrasp import load_scene, problem_of
from exactgrasp.api import depth
from exactgrasp.basket.critical import critical_values, distinct_heights
from exactgrasp.geometry.polygon import Polygon
from exactgrasp.geometry.problem import Contact, Problem
from exactgrasp.io.certificate import depth_certificate
from exactgrasp.numbers import Algebraic, Quadratic, Rational as Q
from exactgrasp.numbers.kernel import bounds, compare
from exactgrasp.testing import any_polygons, basket_scenes, catching_polygons
from exactgrasp.verify import verify
from exactgrasp.verify import critical as vc
from exactgrasp.verify.critical import CriticalLevel, LevelKind, critical_levels, distinct_levels
from exactgrasp.verify.escape import CRITICAL_KINDS

HERE = os.path.dirname(__file__)
EXAMPLES = os.path.join(HERE, "..", "examples")
WIDE = (Q(-10**6), Q(10**6))


def _problem(V, b, x1, x2, V2=None) -> Problem:
    P = Polygon.from_vertices(V)
    P2 = Polygon.from_vertices(V2) if V2 is not None else P
    b = (Q(b[0]), Q(b[1]))
    xs = ((Q(x1[0]), Q(x1[1])), (Q(x2[0]), Q(x2[1])))
    contacts = []
    for PP, x in zip((P, P2), xs):
        hits = PP.locate_on_boundary(x)
        assert hits, f"{x} is not on the boundary"
        contacts.append(Contact(*hits[0]))
    return Problem((P, P2), b, tuple(contacts), xs)


def _levels(p: Problem, lo=WIDE[0], hi=WIDE[1], stats=None):
    return critical_levels(p.polygons, p.center_of_mass, p.finger_points, lo, hi, stats)


def _hanging_same_edge_plateau(p: Problem, lv) -> bool:
    """Whether ``lv`` is a plateau of both fingers on one edge with no compressive point: the edge's
    inward normal turned *down* (the part hangs under the fingers), or the centre of mass's foot off
    the edge (it is never between the fingers).  The engine lists no same-edge
    plateau at all (a known deviation from section 3, reported): such values are accepted as mine
    only, after this independent check.  A compressive same-edge plateau's value is also that of an
    end of its compressive range (a single-finger-edge stance or a two-contact vertex point), so it
    is never a difference unless that end is filtered out (then the test reports it)."""
    f1, f2 = lv.features
    if lv.kind != LevelKind.CONTOUR_PLATEAU or p.polygons[0] is not p.polygons[1] or f1 != f2:
        return False
    P = p.polygons[0]
    a, e, n = P.vertex(f1[1]), P.edge_vector(f1[1]), P.inward_normal(f1[1])
    (x1, x2), b = p.finger_points, p.center_of_mass
    ub = ((b[0] - a[0]) * e[0] + (b[1] - a[1]) * e[1]) / (e[0] ** 2 + e[1] ** 2)
    if not 0 <= ub <= 1:
        return True   # the centre of mass is never between the fingers: the part tips either way
    d = (x1[0] - x2[0], x1[1] - x2[1])
    for t in (1, -1):
        g = (t * (e[0] * d[1] - e[1] * d[0]), t * (e[0] * d[0] + e[1] * d[1]))
        gn = math.hypot(float(g[0]), float(g[1]))
        h = float(x1[1]) - (float(g[0]) * float(a[0] - b[0]) + float(g[1]) * float(a[1] - b[1])) / gn
        if abs(h - float(lv.value)) < 1e-9 * (1 + abs(h)):
            return g[0] * n[0] + g[1] * n[1] < 0
    raise AssertionError(f"no rotation gives {lv.describe()}")


def _differences(p: Problem, eng, lo, hi):
    """``(only mine, only the engine's)`` distinct values in ``(lo, hi]`` (mine only: less the
    hanging same-edge plateaus, see :func:`_hanging_same_edge_plateau`)."""
    mine = distinct_levels(_levels(p, lo, hi))
    theirs = distinct_heights([c for c in eng if compare(c.height, lo) > 0 and compare(c.height, hi) <= 0])
    only_mine = [m for m in mine if not any(compare(m.value, h) == 0 for h in theirs)]
    only_mine = [m.describe() for m in only_mine
                 if not all(_hanging_same_edge_plateau(p, o) for o in _levels(p, lo, hi)
                            if compare(o.value, m.value) == 0)]
    only_theirs = [(c.kind.value, c.features, float(c.height)) for c in eng
                   if compare(c.height, lo) > 0 and compare(c.height, hi) <= 0
                   and not any(compare(c.height, m.value) == 0 for m in mine)]
    return only_mine, only_theirs


def _windows(p: Problem, heights, rnd, count=4):
    """The whole line, and random windows between candidate heights (ends on, just below and just
    above candidates: the half-open ends are exercised)."""
    b0 = p.center_of_mass[1]
    ends = sorted({bounds(h, 40)[0] for h in heights} | {b0 - 30, b0 + 30}, key=float)
    wins = [WIDE]
    for _ in range(count):
        a, c = sorted(rnd.sample(ends, 2), key=float) if len(ends) > 1 else (ends[0] - 1, ends[0] + 1)
        wins.append((a - Q(1, 10**6), c))
        wins.append((a + Q(1, 10**12), c + Q(1, 10**12)))
    exact = [h for h in heights if isinstance(h, type(Q(0)))]
    if exact:
        h = rnd.choice(exact)
        wins.append((h, h + 1))      # a rational candidate exactly at the open end: excluded
        wins.append((h - 1, h))      # ... and at the closed end: included
    return wins


def _check_against_engine(p: Problem, rnd, count: int = 4) -> int:
    eng = critical_values(p)
    heights = distinct_heights(eng)
    windows = _windows(p, heights, rnd, count)
    for lo, hi in windows:
        only_mine, only_theirs = _differences(p, eng, lo, hi)
        assert not only_mine and not only_theirs, (lo, hi, only_mine, only_theirs)
    return len(windows)


# -- problems --------------------------------------------------------------------------------

@st.composite
def problems(draw, polygons=None):
    """Any polygon, two fingers anywhere on its boundary, the centre of mass in the hull (no basket
    needed: the candidates are defined for every problem)."""
    P = Polygon.from_vertices(draw(polygons if polygons is not None else any_polygons()))

    def boundary_point():
        return P.point(draw(st.integers(0, P.n - 1)), Q(draw(st.integers(0, 7)), 8))

    x1, x2 = boundary_point(), boundary_point()
    assume(x1 != x2)
    cx, cy = P.centroid
    v = P.vertices[draw(st.integers(0, P.n - 1))]
    f = Q(draw(st.integers(0, 3)), 8)
    b = (cx + f * (v[0] - cx), cy + f * (v[1] - cy))
    return _problem(P.vertices, b, x1, x2)


SQUARE = [(0, 0), (2, 0), (2, 2), (0, 2)]
CUP = [(0, 0), (6, 0), (6, 4), (4, 4), (4, 1), (2, 1), (2, 4), (0, 4)]
L_BRACKET = [(0, 0), (3, 0), (3, 1), (1, 1), (1, 3), (0, 3)]
HEXAGON = [(0, 0), (2, -1), (4, 0), (4, 2), (2, 3), (0, 2)]       # symmetric under x -> 4 - x
DIAMOND = [(-2, 0), (0, -2), (2, 0), (0, 2)]

# Degenerate cases, each pinned below.
RESTING_SQUARE = _problem(SQUARE, (1, 1), (Q(1, 2), 0), (Q(3, 2), 0))      # both fingers on one edge: plateaus
CORNERS_SQUARE = _problem(SQUARE, (1, 1), (0, 0), (2, 0))                    # a vertex exactly at sigma0 of a vertex
SYMMETRIC = _problem(HEXAGON, (2, 1), (1, Q(-1, 2)), (3, Q(-1, 2)))        # mirrored stances tie exactly
L_CORNER = _problem(L_BRACKET, (1, Q(1, 2)), (2, 1), (Q(3, 2), 0))          # horizontal edge, centre above its end
# A convex tip with the other finger on its edge: two pieces of the free cone meet in a sliver.
SLIVER = _problem([(0, -4), (1, 0), (0, 0)], (Q(1, 3), Q(-4, 3)), (0, -4), (Q(1, 8), Q(-7, 2)))
# A hook on a vertical finger line: at (vertex 2, edge 4) the vertex's two half-planes meet below the
# level in a wedge about 6e-4 rad wide, thinner than the sampling grid (found by a dev-profile run).
HOOK_SLIVER = _problem([(0, 0), (0, 6), (-2, 6), (-2, 5), (-1, 5), (-1, 1), (-4, 1), (-4, 0)],
                       (Q(-6, 5), Q(5, 2)), (-1, Q(3, 2)), (-1, 6))
# Rectangles whose two-edge rectangles meet the rare path u2 = -F/E undefined (E(u1) = 0).
FALLBACKS = [
    _problem(SQUARE, (Q(3, 2), 1), (1, 2), (2, Q(3, 2))),
    _problem([(0, 0), (4, 0), (4, 2), (0, 2)], (2, Q(3, 4)), (2, 0), (4, Q(5, 4))),
    _problem(DIAMOND, (Q(-1, 2), 0), (Q(1, 2), Q(3, 2)), (1, -1)),
    _problem(CUP, (3, Q(4, 3)), (0, 4), (2, Q(13, 4))),
]


# -- the kinds --------------------------------------------------------------------------------

def test_kinds_are_the_certificate_kinds():
    assert tuple(k.value for k in LevelKind) == CRITICAL_KINDS
    assert set(CRITICAL_KINDS) == {"contour-stationary", "contour-plateau", "two-contact-vertex",
                                   "single-finger-edge", "single-finger-vertex"}


# -- agreement with the engine ------------------------------------------------------------------

@pytest.mark.slow  # the engine's whole enumeration per problem: about 15 s each
@settings(max_examples=4, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(problems(), st.randoms(use_true_random=False))
@example(RESTING_SQUARE, __import__("random").Random(0))
@example(CORNERS_SQUARE, __import__("random").Random(1))
@example(SYMMETRIC, __import__("random").Random(2))
@example(L_CORNER, __import__("random").Random(3))
def test_agrees_with_the_engine_on_every_window(p, rnd):
    _check_against_engine(p, rnd)


@pytest.mark.slow
@settings(max_examples=300, deadline=None, suppress_health_check=list(HealthCheck))
@given(basket_scenes(st.one_of(any_polygons(), catching_polygons()), kinds=("edge-edge", "vertex-edge")),
       st.randoms(use_true_random=False))
def test_agrees_with_the_engine_on_basket_scenes_slow(data, rnd):
    _check_against_engine(problem_of(load_scene(data)), rnd)


@pytest.mark.slow
@settings(max_examples=300, deadline=None, suppress_health_check=list(HealthCheck))
@given(problems(st.one_of(any_polygons(), catching_polygons())), st.randoms(use_true_random=False))
def test_agrees_with_the_engine_on_any_problem_slow(p, rnd):
    _check_against_engine(p, rnd)


@pytest.mark.parametrize("name", ["cup", "diamond", "hexagon", "notched-block"])
def test_agrees_with_the_engine_on_the_examples(name):
    import random

    _check_against_engine(problem_of(load_scene(os.path.join(EXAMPLES, f"{name}.json"))), random.Random(name), count=2)


@pytest.mark.parametrize("radii", [pytest.param(["1/4", "1/8"], marks=pytest.mark.slow), ["1/5", "0"]])
def test_agrees_with_the_engine_on_two_polygons(radii):
    """Disc fingers of unequal radii: finger i touches only its own c-obstacle polygon ``P_i``."""
    import random

    s = load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
                    "fingers": [["1", "-1"], ["3", "-1"]], "finger_radius": radii})
    p = problem_of(s)
    assert p.polygons[0] is not p.polygons[1]
    _check_against_engine(p, random.Random(7), count=1)


# -- a float brute force of the two-edge class ------------------------------------------------------

def _floats(p: Problem):
    P1, P2 = p.polygons
    return ([tuple(map(float, v)) for v in P1.vertices], [tuple(map(float, v)) for v in P2.vertices],
            tuple(map(float, p.center_of_mass)), [tuple(map(float, x)) for x in p.finger_points])


def _contour_extrema(p: Problem, j: int, k: int, samples: int = 6000):
    """Local extrema of the height on the contact curve of edges ``(j, k)`` (non-parallel), by the
    angle ``phi`` of ``w = p1 - p2 = sigma0 (cos phi, sin phi)``: ``[(U, kind, lam1, lam2, margin)]``
    with ``kind`` ``"max"``/``"min"`` and ``margin`` the least distance of ``u1, u2`` to 0 and 1."""
    V1, V2, b, (x1, x2) = _floats(p)
    a1, c1 = np.array(V1[j]), np.array(V1[(j + 1) % len(V1)])
    a2, c2 = np.array(V2[k]), np.array(V2[(k + 1) % len(V2)])
    e1, e2 = c1 - a1, c2 - a2
    d = np.array(x1) - np.array(x2)
    s0 = float(d @ d)
    M = np.array([[e1[0], -e2[0]], [e1[1], -e2[1]]])
    Minv = np.linalg.inv(M)
    n1, n2 = np.array([-e1[1], e1[0]]), np.array([-e2[1], e2[0]])
    N = np.array([[n1[0], n2[0]], [n1[1], n2[1]]])

    def at(phi):
        w = math.sqrt(s0) * np.array([np.cos(phi), np.sin(phi)])
        u = Minv @ (w - (a1 - a2)[:, None] if np.ndim(phi) else w - (a1 - a2))
        g = np.array([w[0] * d[1] - w[1] * d[0], w[0] * d[0] + w[1] * d[1]]) / s0
        p1 = a1[:, None] + e1[:, None] * u[0] if np.ndim(phi) else a1 + e1 * u[0]
        U = x1[1] - (g[0] * (p1[0] - b[0]) + g[1] * (p1[1] - b[1]))
        return u, g, U

    phis = np.linspace(0, 2 * np.pi, samples, endpoint=False)
    step = 2 * np.pi / samples
    u, g, U = at(phis)
    # An arc of the ellipse inside the square shorter than a few steps (a short edge against a long
    # one) is sampled again, 64 times over the run of samples near it and one step either side.
    near = (u[0] > -0.05) & (u[0] < 1.05) & (u[1] > -0.05) & (u[1] < 1.05)
    extra = []
    if near.any() and not near.all():
        first = int(np.flatnonzero(~near)[0])
        run = []
        # From a sample off the square, cyclically, back to it (a run may wrap past phi = 0).
        for i in list(range(first + 1, samples)) + list(range(first + 1)):
            if near[i]:
                run.append(i)
                continue
            if run and len(run) < 8:
                a = phis[run[0]] - step
                extra.append(np.linspace(a, a + (len(run) + 1) * step, 64))
            run = []
    if extra:
        phis = np.unique(np.concatenate([phis] + extra) % (2 * np.pi))
        samples = len(phis)
        u, g, U = at(phis)
    # Extrema of U along the whole ellipse (U is smooth on it), kept when inside the open square:
    # an extremum very close to a side has its sample neighbours outside.
    inside = (u[0] > -0.01) & (u[0] < 1.01) & (u[1] > -0.01) & (u[1] < 1.01)
    out = []
    for i in range(samples):
        im, ip = (i - 1) % samples, (i + 1) % samples
        if not inside[i]:
            continue
        dl, dr = U[i] - U[im], U[ip] - U[i]
        if dl * dr > 0:
            continue
        kind = "max" if dl > 0 or dr < 0 else "min"
        # Golden-section refinement of the extremum between the two neighbouring samples.
        lo = phis[im] - (2 * np.pi if im > i else 0.0)
        hi = phis[ip] + (2 * np.pi if ip < i else 0.0)
        sgn = -1.0 if kind == "max" else 1.0
        for _ in range(60):
            m1, m2 = lo + (hi - lo) * 0.382, lo + (hi - lo) * 0.618
            if sgn * at(m1)[2] < sgn * at(m2)[2]:
                hi = m2
            else:
                lo = m1
        uu, gg, UU = at((lo + hi) / 2)
        lam = np.linalg.solve(N, gg)
        margin = min(uu[0], 1 - uu[0], uu[1], 1 - uu[1])
        if margin <= 0:
            continue
        out.append((float(UU), kind, float(lam[0]), float(lam[1]), float(margin)))
    return out


def _two_edge_pairs(p: Problem):
    P1, P2 = p.polygons
    from exactgrasp.geometry.vector import cross

    return [(j, k) for j in range(P1.n) for k in range(P2.n) if cross(P1.edge_vector(j), P2.edge_vector(k)) != 0]


def _float_resolvable(p: Problem) -> bool:
    """Whether the float references below can see the problem at all: the part's diameter at least
    1e-3 of its coordinates (the tolerances are relative to those), and every edge and every
    vertex-to-edge gap at least 1e-4 of the diameter (the halflink sampling sphere and the contour
    sampling step are larger than a feature below that, which they then miss).  Slivers under it are
    pinned by hand (``SLIVER``, ``HOOK_SLIVER``); random ones are not a float reference's business."""
    from exactgrasp.geometry.polygon import point_segment_distance2

    for P in {id(P): P for P in p.polygons}.values():
        V = [tuple(map(float, v)) for v in P.vertices]
        scale = 1 + max(abs(c) for v in V for c in v)
        diam = max(math.dist(a, c) for a in V for c in V)
        if diam < 1e-3 * scale:
            return False
        for i in range(P.n):
            a, c = P.vertex(i), P.vertex(i + 1)
            for m in range(P.n):
                if m in (i, (i + 1) % P.n):
                    continue
                if float(point_segment_distance2(P.vertex(m), a, c)) < (1e-4 * diam) ** 2:
                    return False
            if math.dist(V[i], V[(i + 1) % P.n]) < 1e-4 * diam:
                return False
    return True


def _check_two_edges_by_brute_force(p: Problem) -> int:
    levels = _levels(p)
    scale = 1 + max(abs(float(c)) for P in p.polygons for v in P.vertices for c in v)
    tol = 1e-6 * scale
    checked = 0
    for j, k in _two_edge_pairs(p):
        mine = [float(lv.value) for lv in levels
                if lv.kind == LevelKind.CONTOUR_STATIONARY and lv.features == (("edge", j), ("edge", k))]
        brute = _contour_extrema(p, j, k)
        for U, kind, l1, l2, margin in brute:
            lam_scale = max(abs(l1), abs(l2), 1e-300)
            robust = margin > 1e-4 and min(abs(l1), abs(l2)) > 1e-4 * lam_scale
            if not robust:
                continue
            found = any(abs(U - m) <= tol for m in mine)
            if kind == "max" and l1 > 0 and l2 > 0:
                assert found, ("a compressive maximum is missing", j, k, U, l1, l2, mine)
                checked += 1
        for m in mine:
            near = [t for t in brute if abs(t[0] - m) <= 1e3 * tol]
            assert near, ("a stationary value the brute force does not see", j, k, m, brute)
            # Never a robust strict minimum nor a robust tension equilibrium.
            assert any(t[1] == "max" or t[4] < 1e-4 for t in near) or any(
                min(abs(t[2]), abs(t[3])) < 1e-4 * max(abs(t[2]), abs(t[3])) for t in near), (j, k, m, near)
            assert any(t[2] > -1e-6 and t[3] > -1e-6 for t in near), ("tension", j, k, m, near)
    return checked


# A flat triangle (height 3.8e-5 over a base of 0.16): its short edge against the long one keeps
# the contact curve inside the square for 1e-3 rad of the curve's angle, which the brute force's
# grid once stepped over (a value of the checker's it "did not see").
SHORT_ARC = problem_of(load_scene({
    "vertices": [["-727807689/5000000000", "0"], ["0", "-188653/5000000000"], ["468931/25000000", "0"]],
    "center_of_mass": ["-634021489/15000000000", "-188653/15000000000"],
    "fingers": [["-727807689/5000000000", "0"], ["-2183423067/20000000000", "-188653/20000000000"]]}))


@settings(max_examples=4, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(problems().filter(_float_resolvable))  # drawn parts the float reference can see; the slivers are pinned
@example(SYMMETRIC)
@example(FALLBACKS[1])
@example(FALLBACKS[2])
@example(SHORT_ARC)
def test_two_edge_stationary_points_match_a_brute_force(p):
    _check_two_edges_by_brute_force(p)


@pytest.mark.slow
@settings(max_examples=400, deadline=None, suppress_health_check=list(HealthCheck))
@given(problems(st.one_of(any_polygons(), catching_polygons())))
def test_two_edge_stationary_points_match_a_brute_force_slow(p):
    assume(_float_resolvable(p))
    _check_two_edges_by_brute_force(p)


# -- a float sampling of the lower halflink at two-contact vertex points ------------------------------

def _vertex_points(p: Problem):
    """The two-contact vertex points ``(p1, f1, p2, f2)`` in floats (found without the module)."""
    V1, V2, b, (x1, x2) = _floats(p)
    s0 = (x1[0] - x2[0]) ** 2 + (x1[1] - x2[1]) ** 2

    def on_edge(v, V, k):
        a, c = np.array(V[k]), np.array(V[(k + 1) % len(V)])
        e, va = c - a, np.array(v) - a
        A, B, C = e @ e, -2 * (va @ e), va @ va - s0
        disc = B * B - 4 * A * C
        if disc < 0:
            return []
        us = {(-B - math.sqrt(disc)) / (2 * A), (-B + math.sqrt(disc)) / (2 * A)}
        return [tuple(a + u * e) for u in us if 1e-9 < u < 1 - 1e-9]

    out = []
    for m, v in enumerate(V1):
        for k in range(len(V2)):
            out += [(v, ("vertex", m), q, ("edge", k)) for q in on_edge(v, V2, k)]
    for m2, v2 in enumerate(V2):
        for k in range(len(V1)):
            out += [(q, ("edge", k), v2, ("vertex", m2)) for q in on_edge(v2, V1, k)]
    for m, v in enumerate(p.polygons[0].vertices):
        for m2, v2 in enumerate(p.polygons[1].vertices):
            if (v[0] - v2[0]) ** 2 + (v[1] - v2[1]) ** 2 == p.sigma0_squared:
                out.append((tuple(map(float, v)), ("vertex", m), tuple(map(float, v2)), ("vertex", m2)))
    return out


def _halflink_components(p: Problem, q1, f1, q2, f2, eps=1e-6, resolutions=(120, 480, 1440)) -> int:
    """Components of ``{free, U < U(z)}`` on a small sphere around the pose ``z`` putting finger 1 at
    ``q1`` and finger 2 at ``q2``: the true local free space (each finger outside its feature's
    wedge or half-plane, the rotation not linearised), configurations ``(c, theta)`` scaled by the
    part's reach.  A lower halflink's pieces can meet in thin slivers, so a count above one is
    re-sampled finer before it is believed."""
    comps = 0
    for n_alpha in resolutions:
        comps = _sampled_components(p, q1, f1, q2, f2, n_alpha, 2 * n_alpha, eps)
        if comps <= 1:
            return comps
    # A sliver thinner than the finest grid (pieces that meet along a wedge of angular width
    # below pi / 1440) looks like a gap: the first-order model decides it by linear programs.
    linear = _linear_components(p, q1, f1, q2, f2)
    return comps if linear is None else min(comps, linear)


def _linear_components(p: Problem, q1, f1, q2, f2, margin=1e-9):
    """Components of the first-order lower halflink, derived in the world frame (not the module's
    wrench cones): each finger's feature gives half-planes for its body-frame velocity
    ``dr = J (dc, dtheta)``; a convex vertex is the union of its two edges' outsides.  Pieces are
    joined when a linear program finds a direction strictly inside both and strictly lower by more
    than ``margin``; ``None`` when some decision is within the margin (the model does not decide)."""
    from scipy.optimize import linprog

    V1, V2, b, (x1, x2) = _floats(p)
    d = np.array(x1) - np.array(x2)
    w = np.array(q1) - np.array(q2)
    th0 = math.atan2(d[1], d[0]) - math.atan2(w[1], w[0])
    c0, s0 = math.cos(th0), math.sin(th0)
    RT = np.array([[c0, s0], [-s0, c0]])
    dRT = np.array([[-s0, c0], [-c0, -s0]])
    cz = np.array(x1) - RT.T @ (np.array(q1) - np.array(b))

    def rows(Vs, x, f):
        """Per convex piece, the rows ``a`` with ``a . delta <= 0`` meaning "outside that edge"."""
        J = np.column_stack([-RT[:, 0], -RT[:, 1], dRT @ (np.array(x) - cz)])
        nV = len(Vs)

        def inward(k):
            a, c = np.array(Vs[k % nV]), np.array(Vs[(k + 1) % nV])
            e = c - a
            return np.array([-e[1], e[0]]) / np.linalg.norm(e)

        if f[0] == "edge":
            return [[inward(f[1]) @ J]]
        m = f[1]
        v = np.array(Vs[m])
        ep, en = v - np.array(Vs[(m - 1) % nV]), np.array(Vs[(m + 1) % nV]) - v
        r1, r2 = inward(m - 1) @ J, inward(m) @ J
        return [[r1], [r2]] if ep[0] * en[1] - ep[1] * en[0] > 0 else [[r1, r2]]

    def lowest(A):
        """max of -dcy over the piece's directions with a slack ``s``: A delta + s <= 0, s <= -dcy."""
        A = np.array(A)
        # Variables (dcx, dcy, dtheta, s): maximise s.
        Aub = np.hstack([A, np.ones((len(A), 1))])
        Aub = np.vstack([Aub, [0, 1, 0, 1]])
        r = linprog([0, 0, 0, -1], A_ub=Aub, b_ub=np.zeros(len(Aub)), bounds=[(-1, 1)] * 3 + [(None, 1)])
        return -r.fun if r.status == 0 else None

    pieces = [a + c for a, c in itertools.product(rows(V1, x1, f1), rows(V2, x2, f2))]
    live = []
    for A in pieces:
        v = lowest(A)
        if v is None or abs(v) <= margin:
            return None
        if v > 0:
            live.append(A)
    parent = list(range(len(live)))

    def find(i):
        while parent[i] != i:
            i = parent[i]
        return i

    for i, j in itertools.combinations(range(len(live)), 2):
        v = lowest(live[i] + live[j])
        if v is None or abs(v) <= margin:
            return None
        if v > 0:
            parent[find(i)] = find(j)
    return len({find(i) for i in range(len(live))})


def _sampled_components(p: Problem, q1, f1, q2, f2, n_alpha, n_beta, eps) -> int:
    from scipy import ndimage

    V1, V2, b, (x1, x2) = _floats(p)
    b = np.array(b)
    d = np.array(x1) - np.array(x2)
    w = np.array(q1) - np.array(q2)
    th0 = math.atan2(d[1], d[0]) - math.atan2(w[1], w[0])
    R0 = np.array([[math.cos(th0), -math.sin(th0)], [math.sin(th0), math.cos(th0)]])
    cz = np.array(x1) - R0 @ (np.array(q1) - b)
    rho = max(np.linalg.norm(np.array(q1) - b), np.linalg.norm(np.array(q2) - b), 1.0)
    al = (np.arange(n_alpha) + 0.5) * np.pi / n_alpha
    be = np.arange(n_beta) * 2 * np.pi / n_beta
    A, B = np.meshgrid(al, be, indexing="ij")
    dcx, dcy, dth = eps * rho * np.sin(A) * np.cos(B), eps * rho * np.sin(A) * np.sin(B), eps * np.cos(A)
    th = th0 + dth
    cx, cy = cz[0] + dcx, cz[1] + dcy
    cells = dcy < 0
    for (Vs, x, q, f) in ((V1, x1, q1, f1), (V2, x2, q2, f2)):
        # Body point of the finger, relative to its contact: b + R(theta)^T (x - c) - q.
        rx, ry = x[0] - cx, x[1] - cy
        px = b[0] + np.cos(th) * rx + np.sin(th) * ry - q[0]
        py = b[1] - np.sin(th) * rx + np.cos(th) * ry - q[1]
        nV = len(Vs)
        if f[0] == "edge":
            a, c = np.array(Vs[f[1]]), np.array(Vs[(f[1] + 1) % nV])
            inside = -(c - a)[1] * px + (c - a)[0] * py > 0
        else:
            m = f[1]
            v = np.array(Vs[m])
            ep, en = v - np.array(Vs[(m - 1) % nV]), np.array(Vs[(m + 1) % nV]) - v
            s1, s2 = -ep[1] * px + ep[0] * py > 0, -en[1] * px + en[0] * py > 0
            inside = (s1 & s2) if ep[0] * en[1] - ep[1] * en[0] > 0 else (s1 | s2)
        cells &= ~inside
    # 8-connectivity: a thin diagonal sliver of a piece stays one region on the grid.
    labels, count = ndimage.label(cells, structure=np.ones((3, 3), dtype=bool))
    parent = list(range(count + 1))

    def find(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    def join(a, c):
        if a and c:
            parent[find(a)] = find(c)

    for i in range(n_alpha):                      # the seam beta = 0 = 2 pi
        join(labels[i, 0], labels[i, -1])
    for row in (labels[0], labels[-1]):           # the rings around the poles close up
        ids = [int(v) for v in row if v]
        for v in ids[1:]:
            join(v, ids[0])
    sizes = {}
    for a, size in zip(range(1, count + 1), ndimage.sum(cells, labels, range(1, count + 1))):
        sizes[find(a)] = sizes.get(find(a), 0) + size
    # Isolated cells where a sliver crosses the grid at a shallow angle are sampling noise.
    return sum(1 for size in sizes.values() if size >= 1e-4 * n_alpha * n_beta)


def _check_vertex_points_by_sampling(p: Problem, count_kept: bool = False):
    """Soundness: a point whose sampled lower halflink has two components is listed; and count the
    listed points the sampling finds connected (the degenerate ones the module keeps)."""
    levels = [lv for lv in _levels(p) if lv.kind == LevelKind.TWO_CONTACT_VERTEX]
    V1, V2, b, (x1, x2) = _floats(p)
    kept_connected = 0
    for q1, f1, q2, f2 in _vertex_points(p):
        w = np.array(q1) - np.array(q2)
        d = np.array(x1) - np.array(x2)
        th = math.atan2(d[1], d[0]) - math.atan2(w[1], w[0])
        U = x1[1] - (math.sin(th) * (q1[0] - b[0]) + math.cos(th) * (q1[1] - b[1]))
        listed = any(lv.features == (f1, f2) and abs(float(lv.value) - U) < 1e-7 * (1 + abs(U)) for lv in levels)
        if listed and count_kept:
            kept_connected += _sampled_components(p, q1, f1, q2, f2, 120, 240, 1e-6) <= 1
        elif not listed:
            comps = _halflink_components(p, q1, f1, q2, f2)
            assert comps <= 1, ("a merge point is missing", f1, f2, U, comps)
    return kept_connected


@settings(max_examples=2, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(problems(st.one_of(any_polygons(), catching_polygons())))
@example(CORNERS_SQUARE)
@example(SLIVER)
@example(HOOK_SLIVER)
def test_vertex_points_with_a_disconnected_lower_halflink_are_listed(p):
    if p not in (CORNERS_SQUARE, SLIVER, HOOK_SLIVER):
        # A random sliver (a vertex 1e-6 of its 78 length from an edge) is below what the
        # halflink sampling resolves: it saw two components where the exact test sees one.
        assume(_float_resolvable(p))
    _check_vertex_points_by_sampling(p)


@pytest.mark.slow
@settings(max_examples=200, deadline=None, suppress_health_check=list(HealthCheck))
@given(problems(st.one_of(any_polygons(), catching_polygons())))
def test_vertex_points_with_a_disconnected_lower_halflink_are_listed_slow(p):
    assume(_float_resolvable(p))
    _check_vertex_points_by_sampling(p)


# -- hand-made cases -----------------------------------------------------------------------------------

def _with(levels, kind, features=None):
    return [lv for lv in levels if lv.kind == kind and (features is None or lv.features == features)]


def test_a_resting_square_has_its_plateaus_upright_not_hanging():
    """Both fingers on the bottom edge: upright the part slides at its own height (a plateau, b between
    the fingers somewhere on it: kept); upside down (the edge on top of the fingers) the normals turn
    down, the fingers would have to pull everywhere on it: nowhere compressive, dropped (section 2)."""
    levels = _levels(RESTING_SQUARE)
    plateaus = _with(levels, LevelKind.CONTOUR_PLATEAU, (("edge", 0), ("edge", 0)))
    assert sorted(lv.value for lv in plateaus) == [Q(1)]
    assert [_hanging_same_edge_plateau(RESTING_SQUARE, lv) for lv in plateaus] == [False]
    # Single-finger stances: each edge's midpoint on a finger, the other finger at a corner (free).
    assert sorted((lv.features for lv in _with(levels, LevelKind.SINGLE_EDGE)), key=repr) == sorted(
        [(("edge", j), None) for j in range(4)] + [(None, ("edge", j)) for j in range(4)], key=repr)
    assert all(lv.value == 1 for lv in _with(levels, LevelKind.SINGLE_EDGE))


def test_an_upright_plateau_is_kept_even_where_it_does_not_balance():
    """A parallelogram leaning right on its bottom edge: the centre of mass's foot is beyond the edge's
    end, so no point of the plateau balances (the part tips); upright, it is kept (a superset entry);
    hanging below the edge it is dropped (nowhere compressive)."""
    p = _problem([(0, 0), (2, 0), (5, 3), (3, 3)], (Q(5, 2), Q(3, 2)), (Q(1, 2), 0), (Q(3, 2), 0))
    assert sorted(lv.value for lv in _with(_levels(p), LevelKind.CONTOUR_PLATEAU, (("edge", 0), ("edge", 0)))) \
        == [Q(3, 2)]
    import random

    _check_against_engine(p, random.Random(11))


def test_two_corners_exactly_sigma0_apart_are_a_degenerate_vertex_point():
    """Fingers at the two bottom corners of a square of side sigma0: the vertex-vertex point is balanced
    by the two bottom normals alone (a rank-2 balance: degenerate, kept)."""
    levels = _levels(CORNERS_SQUARE)
    vv = _with(levels, LevelKind.TWO_CONTACT_VERTEX, (("vertex", 0), ("vertex", 1)))
    assert [lv.value for lv in vv] == [Q(1)]


def test_mirrored_stances_tie_exactly_and_merge():
    levels = _levels(SYMMETRIC)
    singles = _with(levels, LevelKind.SINGLE_EDGE)
    by_value = distinct_levels(singles)
    assert len(by_value) < len(singles)
    # Every value of a mirrored pair is the same exact number (one entry per distinct value).
    for lv in by_value:
        assert sum(compare(o.value, lv.value) == 0 for o in singles) >= 1
    values = distinct_levels(levels)
    assert all(compare(a.value, b.value) < 0 for a, b in zip(values, values[1:]))


def test_a_horizontal_edge_with_the_centre_above_its_concave_end():
    """The L-bracket's inner corner (1, 1) with the centre of mass straight below it in the body frame:
    upside down, the edge (3, 1)-(1, 1) is horizontal, facing up, the centre exactly above its end.
    The edge stance has its foot at u = 1 (closed end kept) and the vertex stance has its up
    direction on the boundary of the normal cone (closed cone kept): one value, 1/2 above finger."""
    levels = _levels(L_CORNER)
    x1y = L_CORNER.finger_points[0][1]
    edge = _with(levels, LevelKind.SINGLE_EDGE, (("edge", 2), None))
    vertex = _with(levels, LevelKind.SINGLE_VERTEX, (("vertex", 3), None))
    assert [lv.value for lv in edge] == [x1y + Q(1, 2)]
    assert [lv.value for lv in vertex] == [x1y + Q(1, 2)]


def test_a_concave_vertex_holds_the_centre_above_and_a_convex_one_below():
    # A chevron resting in its notch on finger 1 (the centre of mass straight above the notch).
    chevron = [(0, 0), (2, 2), (4, 0), (4, 1), (2, 3), (0, 1)]
    p = _problem(chevron, (2, Q(5, 2)), (2, 2), (Q(4), Q(1, 2)))
    levels = _levels(p)
    assert [lv.value for lv in _with(levels, LevelKind.SINGLE_VERTEX, (("vertex", 1), None))] == [Q(5, 2)]
    # The cup with its centre of mass level with the rim (on the hull): the rim corner (4, 4) has it
    # beside it on the closed cone's boundary, "below" in the frame where (v - b) is up.
    p = _problem(CUP, (3, 4), (4, 4), (6, 2))
    levels = _levels(p)
    assert [lv.value for lv in _with(levels, LevelKind.SINGLE_VERTEX, (("vertex", 3), None))] == [Q(3)]


def test_a_window_is_half_open():
    levels = distinct_levels(_levels(RESTING_SQUARE))
    values = [lv.value for lv in levels]
    assert Q(1) in values
    assert Q(1) not in [lv.value for lv in _levels(RESTING_SQUARE, Q(1), Q(2))]
    assert Q(1) in [lv.value for lv in _levels(RESTING_SQUARE, Q(0), Q(1))]


@pytest.mark.parametrize("cases", [FALLBACKS[:2], pytest.param(FALLBACKS[2:], marks=pytest.mark.slow)])
def test_the_rare_path_is_taken_and_agrees(cases):
    """Where ``u2 = -F(u1) / E(u1)`` is undefined at a root (E(r) = 0: both points of the curve above
    ``u1 = r`` solve the Lagrange system), the points are solved on the vertical line."""
    import random

    hit = 0
    for p in cases:
        stats = {}
        _levels(p, stats=stats)
        hit += stats.get("fallback", 0)
        _check_against_engine(p, random.Random(3))
        _check_two_edges_by_brute_force(p)
    assert hit >= len(cases)


def test_exact_helpers():
    r2 = Algebraic.sqrt(2)
    assert vc._psign([-2, 0, 1], r2) == 0                 # a root of the minimal polynomial
    assert vc._psign([-2, 0, 1, 0, 0, 1], r2) == 1        # x^5 + x^2 - 2 at sqrt 2: 4 sqrt 2 > 0
    assert vc._psign([Q(-141421356, 10**8), 1], r2) == 1
    assert vc._psign([Q(-141421357, 10**8), 1], r2) == -1
    assert vc._psign([1, 1], Quadratic(-1, 0, 1)) == 0
    assert vc._pmod([1, 0, 0, 1], [-2, 0, 1]) == [1, 2]   # x^3 + 1 = x (x^2 - 2) + 2x + 1
    # Roots of y^2 + B y + C with algebraic coefficients (B = -2 sqrt 2, C = 1): sqrt 2 -+ 1.
    roots = vc._alg_quadratic_roots(Q(1), -2 * r2, Algebraic.from_rational(1))
    assert [compare(r, w) for r, w in zip(roots, [r2 - 1, r2 + 1])] == [0, 0]
    # B = sqrt 2, C = 0: roots -sqrt 2 and 0; a negative discriminant: none.
    assert [compare(r, w) for r, w in zip(vc._alg_quadratic_roots(Q(1), r2, Algebraic.from_rational(0)),
                                          [-r2, 0])] == [0, 0]
    assert vc._alg_quadratic_roots(Q(1), r2, Algebraic.from_rational(1)) == []
    # An irrational discriminant: y^2 - sqrt 2 = 0 -> -+ 2^(1/4).
    roots = vc._alg_quadratic_roots(Q(1), Algebraic.from_rational(0), -r2)
    assert [compare(r * r * r * r, 2) for r in roots] == [0, 0] and roots[0] < 0 < roots[1]


def test_farkas_statuses():
    one, zero = Q(1), Q(0)
    t = (zero, one, zero)
    # Three independent generators with t strictly inside their cone, on a face, outside.
    assert vc._status([(one, one, one), (-one, one, one), (zero, one, -2 * one)], t) == "in"
    assert vc._status([(zero, one, one), (zero, one, -one), (one, zero, zero)], t) == "degenerate"
    assert vc._status([(one, zero, zero), (zero, zero, one), (-one, -one, zero)], t) == "out"
    assert vc._status([(zero, 2 * one, zero)], t) == "degenerate"     # one normal: rank 1


# -- end to end -----------------------------------------------------------------------------------

def _certificate(scene):
    return json.loads(json.dumps(depth_certificate(scene, depth(scene))))


@pytest.fixture(scope="module")
def diamond_certificate():
    return _certificate(load_scene(os.path.join(EXAMPLES, "diamond.json")))


def test_a_proved_depth_is_verified(diamond_certificate):
    rep = verify(diamond_certificate)
    assert rep.ok and rep.verdict == "verified", rep.failure
    assert "the bracket (lower, upper] holds exactly one critical value and it is the depth's level" in rep.checked
    assert not any("own enumeration" in u for u in rep.unchecked)


def test_a_bracket_holding_two_candidates_is_rejected():
    """An upper bound raised above the next candidate (still a valid box proof: the chain only needs
    to stay below the level) leaves two candidates in the bracket: no unique value, rejected."""
    s = problem_of(load_scene(os.path.join(EXAMPLES, "hexagon.json")))
    c = _certificate(s)
    level = Q(c["escape"]["upper"])
    above = sorted(h for h in distinct_heights(critical_values(s)) if compare(h, level) > 0)
    assert above
    c["escape"]["upper"] = str(bounds(above[0], 30)[1] + Q(1, 1000))
    rep = verify(c)
    assert not rep.ok and rep.verdict == "rejected"
    assert rep.failure.startswith("the bracket (lower, upper] holds exactly one critical value")
    assert "finds 2 in" in rep.failure


def _forge(cert, level, entry):
    """The certificate with its bracket widened to hold ``level`` and its ``depth`` and ``critical``
    point moved there (a consistent forgery: the box proofs stay valid, since walls only need to be
    above ``lower`` and the chain below ``upper``, and ``entry`` is a real pose at ``level``)."""
    from exactgrasp.io.certificate import exact_text

    h0 = Q(cert["h0"])
    lo_o, hi_o = bounds(level, 30)
    c = json.loads(json.dumps(cert))
    c["escape"]["lower"] = str(min(Q(cert["escape"]["lower"]), lo_o - 1))
    c["escape"]["upper"] = str(max(Q(cert["escape"]["upper"]), hi_o + 1))
    c["depth"] = exact_text(level - h0)
    c["critical"] = [entry]
    return c


def _forge_with_the_engine(cert, scene):
    """:func:`_forge` at the engine's candidate nearest to the depth (``None``: it has no other)."""
    from exactgrasp.io.certificate import _critical_entry

    p = problem_of(scene)
    h0 = Q(cert["h0"])
    level = Algebraic.from_text(cert["depth"]) + h0 if cert["depth"].startswith("root") else Q(cert["depth"]) + h0
    others = [c for c in critical_values(p) if compare(c.height, level) != 0]
    if not others:
        return None
    other = min(others, key=lambda c: abs(float(c.height) - float(level)))
    return _forge(cert, other.height, _critical_entry(other, p.polygons[0].n, p.polygons[1].n))


def test_a_depth_changed_to_another_candidate_in_the_bracket_is_rejected(diamond_certificate):
    """The diamond's other candidate: both fingers on edge 0 turned horizontal, the part hanging under
    them (a plateau at -1 - sqrt 2, the rotation by -135 degrees; finger 1 at u = 3/4 on it)."""
    from exactgrasp.io.certificate import exact_text

    r2 = Algebraic.sqrt(2)
    cs = exact_text(-r2 / 2)
    entry = {"kind": "contour-plateau", "height": exact_text(-1 - r2), "rotation": [cs, cs],
             "finger1": {"edge": 0, "u": "3/4"}, "finger2": None}
    rep = verify(_forge(diamond_certificate, -1 - r2, entry))
    assert not rep.ok and rep.verdict == "rejected"
    # Every other claim holds: the checker's enumeration is what rejects it.
    assert rep.failure.startswith("the bracket (lower, upper] holds exactly one critical value"), rep.failure
    assert "critical[0]: the pose's centre of mass is at the stated height" in rep.checked
    assert "depth + h0 lies in the proved bracket (lower, upper]" in rep.checked


@pytest.mark.slow
@pytest.mark.parametrize("name", ["cup", "hexagon", "notched-block", "disc-notched-block"])
def test_a_forged_depth_is_rejected_on_the_examples_slow(name):
    scene = load_scene(os.path.join(EXAMPLES, f"{name}.json"))
    forged = _forge_with_the_engine(_certificate(scene), scene)
    assert forged is not None
    rep = verify(forged)
    assert not rep.ok and rep.failure.startswith("the bracket (lower, upper] holds exactly one critical value"), \
        rep.failure
    assert "depth + h0 lies in the proved bracket (lower, upper]" in rep.checked


@pytest.mark.slow
@pytest.mark.parametrize("name", ["cup", "diamond", "hexagon", "notched-block", "disc-notched-block"])
def test_the_examples_are_verified_slow(name):
    rep = verify(_certificate(load_scene(os.path.join(EXAMPLES, f"{name}.json"))))
    assert rep.verdict == "verified", rep.failure


@pytest.mark.slow
@settings(max_examples=12, deadline=None, suppress_health_check=list(HealthCheck))
@given(basket_scenes(st.one_of(any_polygons(), catching_polygons())))
def test_random_proved_depths_are_verified_slow(data):
    scene = load_scene(data)
    res = depth(scene)
    cert = json.loads(json.dumps(depth_certificate(scene, res)))
    rep = verify(cert)
    assert rep.ok, rep.failure
    if cert.get("format") == "exactgrasp-certificate/3" and cert.get("depth") is not None:
        assert rep.verdict == "verified"


# -- speed ----------------------------------------------------------------------------------------

@pytest.mark.slow
@pytest.mark.parametrize("n, limit", [(8, 1.0), (32, 5.0)])
def test_speed_on_the_benchmark_families_slow(n, limit):
    import sys

    sys.path.insert(0, os.path.join(HERE, "..", "benchmarks"))
    from scenes import FAMILIES, scene_input, verified_scene

    for fam in FAMILIES:
        p = problem_of(load_scene(scene_input(verified_scene(fam, n))))
        b0 = p.center_of_mass[1]
        t = time.perf_counter()
        _levels(p, b0, b0 + 2)
        assert time.perf_counter() - t < limit, fam


# -- a known difference with the engine, pinned ------------------------------------------------------

# Two convex corners exactly sigma0 apart, the up direction sideways in the body frame: the engine
# lists both vertex-vertex points (heights -8.4608 and -6.4660); the checker's Farkas analysis finds
# the lower halflink connected, and so does the float sampling of the true free space.  The engine is
# looser here (a superset, not unsound); reported to the lead.
VV_SIDEWAYS = _problem([(1, -3), (Q(122, 41), Q(-483, 41)), (Q(282, 41), Q(-447, 41)), (Q(264, 41), Q(-367, 41)),
                        (Q(184, 41), Q(-385, 41)), (Q(139, 41), Q(-185, 41)), (Q(259, 41), Q(-158, 41)),
                        (Q(241, 41), Q(-78, 41))],
                       (Q(4259, 1148), Q(-7745, 1148)), (Q(1065, 164), Q(-377, 41)), (Q(601, 164), Q(-235, 41)))


def test_sideways_vertex_vertex_points_are_not_candidates():
    P = VV_SIDEWAYS.polygons[0]
    levels = _levels(VV_SIDEWAYS)
    for m1, m2 in ((1, 3), (3, 1)):
        assert not _with(levels, LevelKind.TWO_CONTACT_VERTEX, (("vertex", m1), ("vertex", m2)))
        q1, q2 = tuple(map(float, P.vertex(m1))), tuple(map(float, P.vertex(m2)))
        assert _halflink_components(VV_SIDEWAYS, q1, ("vertex", m1), q2, ("vertex", m2)) <= 1
    eng = [c for c in critical_values(VV_SIDEWAYS) if c.kind.value == "two-contact-vertex"
           and c.features in ((("vertex", 1), ("vertex", 3)), (("vertex", 3), ("vertex", 1)))]
    assert not eng   # the engine decides the face balance the same way (mechanics.wrench.interior_of_cone)
