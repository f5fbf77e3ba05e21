"""Is a given pair of finger contacts an equilibrium, and is it a basket grasp?

Paper Definition 2 and Lemma II.2.  The contacts are those of the scene at
its grasp pose; vertex contacts push in the cone of the adjacent normals.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Dict, Optional, Tuple

from ..geometry.problem import Problem
from ..geometry.vector import cross
from ..mechanics.kinds import StanceKind
from ..mechanics.stability import Stability, Why, corner_stability, edge_stability, lemma_II2_value
from ..mechanics.wrench import E_UP, UP_WRENCH, contact_wrench, net_wrench, solve_multipliers
from ..numbers import Rational

#: How the point-finger status words each rule of the classifier.
REASONS = {
    Why.PARALLEL: "both fingers on horizontal edges: the part can slide at constant height",
    Why.ONE_LOADED: "one finger carries the whole load on a horizontal edge (a saddle)",
    Why.LEMMA_NEGATIVE: "Lemma II.2 value is negative: a strict local minimum of the potential",
    Why.LEMMA_POSITIVE: "Lemma II.2 value is positive: the part can roll off (a local maximum)",
    Why.LEMMA_ZERO: "Lemma II.2 value is zero: second-order degenerate",
    Why.CONVEX_VERTEX: "a point finger at a convex vertex does not hold a local minimum",
    Why.CONE_STRICT: "strictly inside the force cone of a concave vertex: a strict minimum",
    Why.CONE_BOTH: "both fingers in concave corners with balancing forces",
    Why.CONE_BOUNDARY: "on the boundary of the vertex force cone (a zero multiplier)",
}


@dataclass(frozen=True)
class GraspStatus:
    """Equilibrium and stability of the scene's finger contacts.

    Attributes
    ----------
    equilibrium : bool
    basket : bool
    stability : Stability
        ``basket``, ``unstable``, ``degenerate`` or ``not-equilibrium``.
    kind : StanceKind
        ``edge-edge``, ``vertex-edge``, ``edge-vertex`` or ``vertex-vertex``.
    features : tuple
    multipliers : tuple or None
        Multipliers on the non-unit normals (two per vertex contact).
    net_wrench : tuple or None
        For a non-equilibrium edge-edge pair: the unbalanced wrench
        ``(f_x, f_y, moment)`` left when the force part is balanced; otherwise None.
    lemma_value : exact or None
        Lemma II.2's expression for edge-edge stances.
    reason : str
        One sentence for a person.
    mode : str
        The number field it was decided in.
    filter : dict
        How its predicates were decided.
    """

    equilibrium: bool
    basket: bool
    stability: Stability
    kind: StanceKind
    features: Tuple[Tuple[str, int], Tuple[str, int]]
    multipliers: Optional[Tuple[Any, ...]]
    net_wrench: Optional[Tuple[Any, Any, Any]]
    lemma_value: Any
    reason: str
    mode: str = "exact"
    filter: Dict[str, int] = field(default_factory=dict, compare=False)


def grasp_status(problem: Problem) -> GraspStatus:
    """Classify the problem's two finger contacts (paper Definition 2).

    A problem whose reduction decided the status on the original part (disc fingers,
    decided exactly on the part by :mod:`exactgrasp.fingers.disc`) carries it; otherwise
    it is decided here on the point-finger problem.

    Examples
    --------
    >>> from exactgrasp import load_scene
    >>> from exactgrasp.geometry.problem import Problem
    >>> s = load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
    ...                 "fingers": [["1", "-1"], ["3", "-1"]]})
    >>> g = grasp_status(Problem.of_points(s))
    >>> g.equilibrium, g.basket, str(g.kind)
    (True, True, 'edge-edge')
    """
    if problem.grasp is not None:
        return problem.grasp
    P1, P2 = problem.polygons  # finger i touches P_i (the same polygon unless the reduction made two)
    b = problem.center_of_mass
    c1, c2 = problem.require_fingers()
    feats = (c1.features(), c2.features())
    kind = StanceKind.of(*feats)
    cols = []
    for P, c in ((P1, c1), (P2, c2)):
        if c.is_vertex:
            V = P.vertex(c.edge)
            cols.append(contact_wrench(V, P.inward_normal(c.edge - 1), b))
            cols.append(contact_wrench(V, P.inward_normal(c.edge), b))
        else:
            cols.append(contact_wrench(P.point(c.edge, c.u), P.inward_normal(c.edge), b))
    lam = solve_multipliers(cols, UP_WRENCH)
    if lam is None:
        residual = None
        if kind == StanceKind.EDGE_EDGE:
            n1, n2 = P1.inward_normal(c1.edge), P2.inward_normal(c2.edge)
            dn = cross(n1, n2)
            if dn != 0:
                l1 = cross(E_UP, n2) / dn
                l2 = cross(n1, E_UP) / dn
                residual = net_wrench(cols, [l1, l2], UP_WRENCH)
                why = ("the contact normals cannot push the part up with compressive forces "
                       f"(force balance needs multipliers {_t(l1)}, {_t(l2)})") if (l1 < 0 or l2 < 0) else (
                    f"forces balance but the moment does not (net moment {_t(residual[2])}): the normal "
                    "lines do not meet on the vertical through the centre of mass")
            else:
                why = "parallel contact normals cannot balance gravity here"
        else:
            why = "no compressive contact forces in the vertex cones balance gravity"
            residual = _vertex_residual(cols)
            if residual is not None:
                why += f" (balancing the forces alone leaves a net moment {_t(residual[2])})"
        return GraspStatus(False, False, Stability.NOT_EQUILIBRIUM, kind, feats, None, residual, None,
                           f"not an equilibrium: {why}")
    lam = tuple(lam)
    lemma = None
    if kind == StanceKind.EDGE_EDGE:
        n1, n2 = P1.inward_normal(c1.edge), P2.inward_normal(c2.edge)
        parallel = cross(n1, n2) == 0
        if not parallel and lam[0] != 0 and lam[1] != 0:
            lemma = lemma_II2_value(P1.point(c1.edge, c1.u), n1, P2.point(c2.edge, c2.u), n2, lam[0], lam[1], b)
        stab, why = edge_stability(parallel, lam, lemma)
    else:
        concave = all(P.turn(c.edge) < 0 for P, c in ((P1, c1), (P2, c2)) if c.is_vertex)
        stab, why = corner_stability(lam, cols, convex_point=not concave)
    return GraspStatus(True, stab is Stability.BASKET, stab, kind, feats, lam, None, lemma,
                       ("a basket grasp: " if stab is Stability.BASKET else "an equilibrium but not a basket: ")
                       + REASONS[why])


def _vertex_residual(cols):
    """The smallest net moment left by compressive forces that balance the force part alone.

    With a vertex contact the force part can be balanced by several pairs of
    columns (one per finger); each non-negative solution leaves a net wrench
    ``(0, 0, moment)``.  The one with the smallest ``|moment|`` is reported (exact);
    ``None`` when no compressive forces balance even the force part.
    """
    best = None
    for i in range(len(cols)):
        for k in range(i + 1, len(cols)):
            a, c = cols[i], cols[k]
            d = a[0] * c[1] - a[1] * c[0]
            if d == 0:
                continue
            # Cramer on la * a + lc * c = (0, 1) (force part only).
            la = -c[0] / d
            lc = a[0] / d
            if la < 0 or lc < 0:
                continue
            lam = [0] * len(cols)
            lam[i], lam[k] = la, lc
            w = net_wrench(cols, lam, UP_WRENCH)
            if best is None or abs(w[2]) < abs(best[2]):
                best = w
    return best


def _t(x) -> str:
    from ..numbers import rational_to_text
    from ..numbers.ball import Ball

    if isinstance(x, Ball):
        return rational_to_text(x.exact()) if x.has_exact else f"~{x.to_decimal(12)}"
    return rational_to_text(Rational(x))
