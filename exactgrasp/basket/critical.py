"""Every critical value of the height on the free configuration space: the escape candidates.

The depth of a basket (the least rise of the centre of mass along a collision-free path
from the grasp to "the part is wholly below both fingers") is, by stratified Morse theory,
a critical value of the height ``U`` on the strata of the free space ``F`` (the proof and
the list of strata are in ``proofs/escape_critical_values.md``).  With point fingers at
``x1, x2`` touching the polygons ``P1, P2`` (a :class:`~exactgrasp.geometry.problem.Problem`),
``F`` is stratified by which fingers touch which features, and ``U`` can change the topology
of its sublevel sets only at:

* **contour stationary points** -- both fingers on edges (a 1-D stratum: the
  ``sigma0``-level set of contact space, *every* component of it, not only the grasp's
  contour), ``dU = 0`` along it, not a strict minimum along it (a minimum opens a new
  component, it merges none), and the multipliers of the two normals non-negative (the
  normal Morse data of a convex wedge is trivial otherwise);
* **contour plateaus** -- parallel edges: the contour is a segment at fixed orientation,
  critical only where the height is constant along it;
* **two-contact vertex points** -- a finger at a vertex while the other touches the
  boundary (0-D strata: every one is a stratified critical point); only those whose lower
  link is disconnected can merge components: a point finger at a concave vertex never does
  (the free space is locally a convex cone), a convex one does iff gravity is balanced by
  the three (or four) contact normals together but by no choice of one normal per convex
  vertex (Farkas' lemma on the linearised free cone; :func:`_merges`);
* **single-finger edge stances** -- one finger on an edge whose inward normal points up,
  the centre of mass straight above or below the contact, the other finger free;
* **single-finger vertex stances** -- one finger at a vertex with the centre of mass
  straight above or below it, the other finger free, and the up direction in the vertex's
  normal cone (concave vertex with the centre above, convex vertex with the centre below).

The list is a superset of the values at which components of a sublevel set of ``U`` can
merge; :mod:`exactgrasp.basket.proved` brackets the escape level between two certified
bounds and takes the only candidate inside.  Every value is exact (rationals, quadratic
fields, roots of the contour quartic) in the active number field.
"""
from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum
from typing import Any, List, Optional, Tuple

from ..contact.arc import M_POLY
from ..contact.contour import ContourTracer
from ..geometry.polygon import Polygon, point_in_polygon
from ..geometry.problem import Problem
from ..geometry.vector import Vec, cross, dot, norm2, sub
from ..numbers import Rational
from ..mechanics.wrench import contact_wrench, interior_of_cone, solve_multipliers
from ..numbers.kernel import (OrderKey, compare, poly_sign_at, quadratic_roots, ratfun_at, real_roots, sign, sqrt,
                              vanishing_order)
from ..numbers.ball import Ball, ball_ratfun
from ..numbers.upoly import pmul, pscale, trim

__all__ = ["CriticalKind", "Critical", "critical_values", "distinct_heights", "merges"]


class CriticalKind(StrEnum):
    """The stratum a critical point of the height lies on (see the module docstring)."""

    CONTOUR_STATIONARY = "contour-stationary"
    CONTOUR_PLATEAU = "contour-plateau"
    TWO_CONTACT_VERTEX = "two-contact-vertex"
    SINGLE_EDGE = "single-finger-edge"
    SINGLE_VERTEX = "single-finger-vertex"


@dataclass
class Critical:
    """A critical point of the height on the free space.

    Attributes
    ----------
    kind : CriticalKind
    height : exact number
        The centre-of-mass height there.
    features : tuple
        ``(finger 1's feature, finger 2's feature)`` for two-contact points (``None`` for a
        finger that does not touch); a feature is ``("edge" | "vertex", index)`` on the
        finger's own polygon.
    rotation : (c, s)
        The part's rotation relative to the grasp pose.
    contacts : tuple
        ``((edge, u) or None, (edge, u) or None)``: where each finger touches.
    """

    kind: CriticalKind
    height: Any
    features: Tuple[Any, Any]
    rotation: Tuple[Any, Any]
    contacts: Tuple[Any, Any]


def _height(x1_y: Any, rot: Tuple[Any, Any], b: Vec, p1: Vec) -> Any:
    """Centre-of-mass height with finger 1 at ``x1`` touching body point ``p1``: ``x1_y + (R (b - p1))_y``."""
    c, s = rot
    r = sub(b, p1)
    return x1_y + s * r[0] + c * r[1]


def _rotation_onto(chord: Vec, w: Vec, w2: Any) -> Tuple[Any, Any]:
    """The rotation ``R`` with ``R chord = w`` for ``|chord| = |w|`` (``w2 = |w|^2``)."""
    return (dot(chord, w) / w2, cross(chord, w) / w2)


def _sigma2_range_meets(P1: Polygon, j: int, P2: Polygon, k: int, s2: Any) -> bool:
    """Whether ``|p1 - p2|^2 = s2`` has a solution with finger 1 on edge ``j`` and finger 2 on edge ``k``.

    ``|p1 - p2|^2`` is a convex quadratic on the unit square: its maximum is at a corner and
    its minimum at the unconstrained minimiser or on a side (exact rational arithmetic).
    """
    A = sub(P1.vertex(j), P2.vertex(k))
    Vj, Vk = P1.edge_vector(j), P2.edge_vector(k)
    corners = [norm2((A[0] + a * Vj[0] - c * Vk[0], A[1] + a * Vj[1] - c * Vk[1])) for a in (0, 1) for c in (0, 1)]
    if max(corners) < s2:
        return False
    if min(corners) <= s2:
        return True
    # All corners above: the minimum may still dip below s2 inside the square or on a side.
    jj, jk, kk = dot(Vj, Vj), dot(Vj, Vk), dot(Vk, Vk)
    aj, ak = dot(A, Vj), dot(A, Vk)
    det = jj * kk - jk * jk
    if det != 0:
        u1 = (-aj * kk + jk * ak) / det
        u2 = (jj * ak - jk * aj) / det
        if 0 <= u1 <= 1 and 0 <= u2 <= 1:
            return norm2((A[0] + u1 * Vj[0] - u2 * Vk[0], A[1] + u1 * Vj[1] - u2 * Vk[1])) <= s2
    for fixed, free_vec, base in (((0,), Vj, A), ((1,), Vj, (A[0] - Vk[0], A[1] - Vk[1])),
                                  ((0,), (-Vk[0], -Vk[1]), A), ((1,), (-Vk[0], -Vk[1]), (A[0] + Vj[0], A[1] + Vj[1]))):
        vv = dot(free_vec, free_vec)
        u = -dot(base, free_vec) / vv
        if 0 < u < 1 and norm2((base[0] + u * free_vec[0], base[1] + u * free_vec[1])) <= s2:
            return True
    return False


def _contour_stationary(problem: Problem, tracer: ContourTracer, x1_y: Any, s2: Any) -> List[Critical]:
    P1, P2 = problem.polygons
    out: List[Critical] = []
    for j in range(P1.n):
        for k in range(P2.n):
            if P2 is P1 and j == k:
                # Both fingers on one edge: a linear contour at a fixed orientation, a plateau
                # when that edge is level there (proofs/escape_critical_values.md section 3).
                out.extend(_plateaus(problem, j, k, x1_y, s2, same_edge=True))
                continue
            if not _sigma2_range_meets(P1, j, P2, k, s2):
                continue
            if tracer.is_linear(j, k):
                out.extend(_plateaus(problem, j, k, x1_y, s2))
                continue
            a = tracer.arc(j, k)
            Q = trim(a.Q)
            den_u = pscale(a.D, M_POLY)
            den_h = pscale(a.D, pmul(M_POLY, M_POLY))
            if not Q:
                # The height is one constant on the whole ellipse (a rational function with zero
                # derivative): record it once, at t = 0 if that point is in the rectangle.
                roots = [Rational(0)]
            else:
                roots = real_roots(Q)
            sDn = sign(a.Dn)
            for r in roots:
                if _off_unit(a.N1, den_u, r) or _off_unit(a.N2, den_u, r):
                    continue  # a contact parameter proved off its edge (enclosure): no exact value needed
                u1 = ratfun_at(a.N1, den_u, r)
                u2 = ratfun_at(a.N2, den_u, r)
                if compare(u1, 0) < 0 or compare(u1, 1) > 0 or compare(u2, 0) < 0 or compare(u2, 1) > 0:
                    continue
                if Q and (poly_sign_at(a.L1, r) * sDn < 0 or poly_sign_at(a.L2, r) * sDn < 0):
                    continue  # no compressive multipliers: the normal Morse data is trivial
                if Q:
                    order, sgn = vanishing_order(Q, r)
                    if order % 2 == 1 and sgn * sign(a.D) > 0:
                        continue  # a strict minimum along the contour: it merges no components
                h = a.x1_y + ratfun_at(a.H, den_h, r)
                pt = tracer.point_on_arc(a, r)
                out.append(Critical(CriticalKind.CONTOUR_STATIONARY, h, (("edge", j), ("edge", k)), (pt.c, pt.s),
                                    ((j, u1), (k, u2))))
    return out


def _off_unit(num, den, r) -> bool:
    """Whether ``num(r) / den(r)`` is proved outside ``[0, 1]`` by an arb enclosure of ``r``
    (``False`` when the enclosure does not decide it: the caller then decides exactly)."""
    v = ball_ratfun(list(num) or [0], list(den), r if type(r) is Ball else Ball.float(r)).v
    # arb comparisons hold only when certain: an undecided (or unbounded) enclosure is False.
    return bool(v < 0 or v > 1)


def _plateaus(problem: Problem, j: int, k: int, x1_y: Any, s2: Any, same_edge: bool = False) -> List[Critical]:
    """Parallel edges: the contour is a segment at a fixed orientation; critical only where level.

    A plateau of both fingers on one edge whose inward normal points down (the part hangs
    below it) is skipped: the two forces would have to pull everywhere on it, so no
    components merge there (section 2).
    """
    P1, P2 = problem.polygons
    b = problem.center_of_mass
    x1, x2 = problem.finger_points
    w = sub(x1, x2)
    Vj, Vk = P1.edge_vector(j), P2.edge_vector(k)
    A = sub(P1.vertex(j), P2.vertex(k))
    mu = dot(Vk, Vj) / dot(Vj, Vj)  # V_k = mu V_j
    out: List[Critical] = []
    # chord = A + (u1 - mu u2) V_j; |chord|^2 = s2 is a quadratic in v = u1 - mu u2.
    for v, _ in quadratic_roots([dot(A, A) - s2, 2 * dot(A, Vj), dot(Vj, Vj)]):
        # The segment {u1 - mu u2 = v} must meet the open unit square: v strictly between the
        # corner values.  A segment that only touches a corner is a single pose with both fingers
        # at vertices -- a 0-D stratum, decided by the vertex-vertex class, not a plateau.
        corner_vs = [a - mu * c for a in (0, 1) for c in (0, 1)]
        if compare(v, min(corner_vs)) <= 0 or compare(v, max(corner_vs)) >= 0:
            continue
        chord = (A[0] + v * Vj[0], A[1] + v * Vj[1])
        rot = _rotation_onto(chord, w, norm2(w))
        c, s = rot
        if sign(s * Vj[0] + c * Vj[1]) != 0:
            continue  # the height changes along the segment: no critical point inside it
        if sign(mu) > 0 and sign(c * Vj[0] - s * Vj[1]) < 0:
            continue  # both inward normals (rot90 V_j, rot90 V_k, one direction) against the body's up (s, c): hanging below
        # A point of the segment in the square: u2 at a corner-feasible value.
        u1, u2 = _point_on_segment(v, mu)
        out.append(Critical(CriticalKind.CONTOUR_PLATEAU, _height(x1_y, rot, b, P1.point(j, u1)),
                            (("edge", j), ("edge", k)), rot, ((j, u1), (k, u2))))
    return out


def _point_on_segment(v: Any, mu: Any) -> Tuple[Any, Any]:
    """A point ``(u1, u2)`` of the unit square with ``u1 - mu u2 = v`` (``v`` between the corner values)."""
    for u2 in (Rational(0), Rational(1)):
        u1 = v + mu * u2
        if compare(u1, 0) >= 0 and compare(u1, 1) <= 0:
            return u1, u2
    for u1 in (Rational(0), Rational(1)):
        u2 = (u1 - v) / mu
        if compare(u2, 0) >= 0 and compare(u2, 1) <= 0:
            return u1, u2
    raise AssertionError("the segment misses the square")  # excluded by the corner test


def _vertex_points(problem: Problem, x1_y: Any, s2: Any, screen: bool = True) -> List[Critical]:
    """0-D strata on the sigma0-set: a finger at a vertex, the other on an edge or a vertex
    (without ``screen``, also those whose lower link is connected: see :func:`merges`)."""
    P1, P2 = problem.polygons
    b = problem.center_of_mass
    x1, x2 = problem.finger_points
    w = sub(x1, x2)
    w2 = norm2(w)
    out: List[Critical] = []
    for vf in (0, 1):  # the finger at the vertex
        Pv, Pe = (P1, P2) if vf == 0 else (P2, P1)
        for v in range(Pv.n):
            V = Pv.vertex(v)
            for k in range(Pe.n):
                Pk, Vk = Pe.vertex(k), Pe.edge_vector(k)
                D = sub(V, Pk)
                # |V - Pk - u Vk|^2 = s2, strictly inside the edge (its ends are vertex-vertex points).
                coeffs = [dot(D, D) - s2, -2 * dot(D, Vk), dot(Vk, Vk)]
                if not _may_cross(coeffs):
                    continue
                for u, _ in quadratic_roots(coeffs):
                    if compare(u, 0) <= 0 or compare(u, 1) >= 0:
                        continue
                    p = (Pk[0] + u * Vk[0], Pk[1] + u * Vk[1])
                    if vf == 0:
                        chord, p1, feats, cts = sub(V, p), V, (("vertex", v), ("edge", k)), ((v, Rational(0)), (k, u))
                    else:
                        chord, p1, feats, cts = sub(p, V), p, (("edge", k), ("vertex", v)), ((k, u), (v, Rational(0)))
                    rot = _rotation_onto(chord, w, w2)
                    if screen and not _merges(problem, feats, cts, rot):
                        continue
                    out.append(Critical(CriticalKind.TWO_CONTACT_VERTEX, _height(x1_y, rot, b, p1), feats, rot, cts))
    for v1 in range(P1.n):
        V1 = P1.vertex(v1)
        for v2 in range(P2.n):
            if P2 is P1 and v1 == v2:
                continue
            V2 = P2.vertex(v2)
            if norm2(sub(V1, V2)) != s2:
                continue
            rot = _rotation_onto(sub(V1, V2), w, w2)
            feats, cts = (("vertex", v1), ("vertex", v2)), ((v1, Rational(0)), (v2, Rational(0)))
            if not screen or _merges(problem, feats, cts, rot):
                out.append(Critical(CriticalKind.TWO_CONTACT_VERTEX, _height(x1_y, rot, b, V1), feats, rot, cts))
    return out


def _may_cross(coeffs) -> bool:
    """Whether the convex quadratic ``f(u) = c0 + c1 u + c2 u^2`` (``c2 > 0``) can vanish in ``(0, 1)``.

    Exact comparisons only: ``f`` has no root in ``(0, 1)`` when it is negative at both ends
    (convex: then negative on the whole interval) or positive at both ends with its minimum,
    if inside, positive too.  Most vertex--edge pairs are thus dismissed before the roots are
    computed (an exact quadratic field each).
    """
    c0, c1, c2 = coeffs
    f0 = sign(c0)
    f1 = sign(c0 + c1 + c2)
    if f0 < 0 and f1 < 0:
        return False
    if f0 > 0 and f1 > 0:
        # The vertex u* = -c1 / (2 c2) and f(u*) = c0 - c1^2 / (4 c2).
        inside = compare(-c1, 0) > 0 and compare(-c1, 2 * c2) < 0
        return inside and sign(4 * c0 * c2 - c1 * c1) <= 0
    return True


def _merges(problem: Problem, feats, cts, rot) -> bool:
    """Whether a 0-D point's lower link can be disconnected (else it merges no components).

    Linearised at the point, the free space is the intersection over the fingers of: a half
    space (a finger on an edge), an intersection of two (a concave vertex) or a union of two
    (a convex vertex).  Distributing the unions writes it as a union of convex cones ``T_i``,
    each cut out by a set of contact normals; the part of ``T_i`` below the point's height is
    non-empty iff gravity is *not* balanced by those normals with non-negative multipliers
    (Farkas), and two parts meet iff the union of their normals does not balance it.  The
    point can merge components only if the non-empty parts are not all connected.  A balance
    on the boundary of a cone (:func:`~exactgrasp.mechanics.wrench.interior_of_cone`) is a
    degenerate, second-order case: then the point is kept.
    """
    P = problem.polygons
    b = problem.center_of_mass
    c, s = rot
    target = (s, c, 0 * c)  # the body-frame up direction: the force the contacts must supply
    choices = []  # per finger: a list of alternative sets of wrench columns (a union)
    for f in (0, 1):
        kind, idx = feats[f]
        Pf = P[f]
        if kind == "edge":
            e, u = cts[f]
            choices.append([[contact_wrench(Pf.point(e, u), Pf.inward_normal(e), b)]])
            continue
        V = Pf.vertex(idx)
        ca = contact_wrench(V, Pf.inward_normal(idx - 1), b)
        cc = contact_wrench(V, Pf.inward_normal(idx), b)
        choices.append([[ca, cc]] if Pf.turn(idx) < 0 else [[ca], [cc]])
    cones = [a + c_ for a in choices[0] for c_ in choices[1]]

    def balanced(cols) -> Optional[bool]:
        if solve_multipliers(cols, target) is None:
            return False
        return True if interior_of_cone(cols, target) else None  # None: on a face, degenerate

    if len(cones) == 1:
        # An intersection of half-spaces: a convex cone, its lower part is connected -- unless
        # gravity is balanced on a face of it, where the second order decides: kept.
        return balanced(cones[0]) is None

    parts = []
    for cols in cones:
        bal = balanced(cols)
        if bal is None:
            return True
        if not bal:
            parts.append(cols)
    if len(parts) < 2:
        return False
    # Connected components of the non-empty parts under "their union does not balance gravity".
    comp = list(range(len(parts)))
    for i in range(len(parts)):
        for k in range(i + 1, len(parts)):
            bal = balanced(parts[i] + parts[k])
            if bal is None:
                return True
            if not bal:
                a_, b_ = comp[i], comp[k]
                comp = [a_ if x == b_ else x for x in comp]
    return len(set(comp)) > 1


def _in_cone(a: Vec, c: Vec, r: Vec) -> bool:
    """``r`` in the closed cone spanned by ``a`` and ``c`` (angle below pi)."""
    if cross(a, c) < 0:
        a, c = c, a
    return cross(a, r) >= 0 and cross(r, c) >= 0


def _single(problem: Problem) -> List[Critical]:
    """Single-finger edge and vertex stances with the other finger free (see the module docstring)."""
    P1, P2 = problem.polygons
    b = problem.center_of_mass
    x1, x2 = problem.finger_points
    out: List[Critical] = []
    for i, (P, Po, xi, xo) in enumerate(((P1, P2, x1, x2), (P2, P1, x2, x1))):
        def free(rot, contact) -> bool:
            c, s = rot
            rel = sub(xo, xi)
            po = (c * rel[0] + s * rel[1] + contact[0], -s * rel[0] + c * rel[1] + contact[1])
            return not point_in_polygon(Po.vertices, po, strict=True)

        def record(kind, feature, rot, contact, height):
            feats = (feature, None) if i == 0 else (None, feature)
            cts = (contact, None) if i == 0 else (None, contact)
            out.append(Critical(kind, height, feats, rot, cts))

        for j in range(P.n):
            Pj, Vj = P.vertex(j), P.edge_vector(j)
            rel = sub(b, Pj)
            u = dot(rel, Vj) / norm2(Vj)
            if not 0 <= u <= 1:
                continue
            n = P.inward_normal(j)
            root = sqrt(norm2(n))
            rot = (n[1] / root, n[0] / root)  # turns the inward normal to +y
            contact = P.point(j, u)
            if not free(rot, contact):
                continue
            # (R V_j)_y = 0 (the edge is horizontal there): the height is that of b - P_j.
            height = xi[1] + rot[1] * rel[0] + rot[0] * rel[1]
            record(CriticalKind.SINGLE_EDGE, ("edge", j), rot, (j, u), height)
        for v in range(P.n):
            V = P.vertex(v)
            r = sub(b, V)
            if norm2(r) == 0:
                continue
            a, c_ = P.inward_normal(v - 1), P.inward_normal(v)
            concave = P.turn(v) < 0
            # Concave vertex: centre above, up in the normal cone (the lower normal link is
            # empty); convex vertex: centre below, up in the normal cone (the two lower pieces
            # of the union of half-planes are disjoint).  proofs/escape_critical_values.md, 3.3.
            for above in ((True,) if concave else (False,)):
                up = r if above else (-r[0], -r[1])
                if not _in_cone(a, c_, up):
                    continue
                root = sqrt(norm2(up))
                rot = (up[1] / root, up[0] / root)
                if not free(rot, V):
                    continue
                dist = sqrt(norm2(r))
                record(CriticalKind.SINGLE_VERTEX, ("vertex", v), rot, (v, Rational(0)),
                       xi[1] + (dist if above else -dist))
    return out


def critical_values(problem: Problem, screen: bool = True) -> List[Critical]:
    """All candidate critical points of the height on the free space of ``problem``.

    Parameters
    ----------
    problem : Problem
        A point-finger problem with two fingers (``exactgrasp.problem_of(scene)``).
    screen : bool
        Drop the two-contact vertex points whose lower link is connected (they merge no
        components; an exact Farkas test each).  ``False`` keeps them -- a larger superset,
        for callers that apply :func:`merges` only to the few candidates they use.

    Returns
    -------
    list of Critical
        In no particular order; :func:`distinct_heights` sorts and merges their values.

    Notes
    -----
    ``proofs/escape_critical_values.md`` derives the strata and the conditions; the contour
    polynomials are those of ``proofs/proof_contour_equilibrium.py`` and the single-finger
    stances those of ``proofs/proof_single_finger.py``.

    Examples
    --------
    >>> from exactgrasp import load_scene, problem_of
    >>> p = problem_of(load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
    ...                             "fingers": [["1", "-1"], ["3", "-1"]]}))
    >>> hs = distinct_heights(critical_values(p))
    >>> [h.to_decimal(6) if hasattr(h, "to_decimal") else str(h) for h in hs]
    ['0.414214']
    """
    b = problem.center_of_mass
    x1, x2 = problem.finger_points
    P1, P2 = problem.polygons
    tracer = ContourTracer(P1, b, x1, x2, P2)
    s2 = problem.sigma0_squared
    out = _contour_stationary(problem, tracer, x1[1], s2)
    out += _vertex_points(problem, x1[1], s2, screen)
    out += _single(problem)
    return out


def merges(problem: Problem, crit: Critical) -> bool:
    """Whether a candidate can merge components of a sublevel set (``proofs/escape_critical_values.md``
    section 2): :func:`critical_values`' screen, for one candidate.

    Every kind but the two-contact vertex points is screened where it is found; a vertex point
    merges only if its lower link can be disconnected (Farkas' lemma on the linearised cone).

    Examples
    --------
    >>> from exactgrasp import load_scene, problem_of
    >>> p = problem_of(load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
    ...                             "fingers": [["1", "-1"], ["3", "-1"]]}))
    >>> all(merges(p, c) for c in critical_values(p))
    True
    """
    if crit.kind != CriticalKind.TWO_CONTACT_VERTEX:
        return True
    return _merges(problem, crit.features, crit.contacts, crit.rotation)


def distinct_heights(crits: List[Critical]) -> List[Any]:
    """The distinct heights of ``crits``, ascending (exact ties merged).

    Examples
    --------
    >>> distinct_heights([])
    []
    """
    hs = sorted((c.height for c in crits), key=OrderKey)
    out: List[Any] = []
    for h in hs:
        if not out or compare(h, out[-1]) != 0:
            out.append(h)
    return out


def between(heights: List[Any], lo: Any, hi: Any) -> List[Any]:
    """The heights ``h`` with ``lo < h <= hi`` (``hi`` may be ``None``: unbounded)."""
    return [h for h in heights if compare(h, lo) > 0 and (hi is None or compare(h, hi) <= 0)]


def nearest_gaps(heights: List[Any], h: Any) -> Tuple[Optional[Any], Optional[Any]]:
    """The candidates just below and just above ``h`` (``None`` where there is none)."""
    below = [x for x in heights if compare(x, h) < 0]
    above = [x for x in heights if compare(x, h) > 0]
    return (below[-1] if below else None), (above[0] if above else None)
