"""Single-finger saddle stances of the potential (paper Theorem 1, remark).

With one finger at ``x`` the part's configurations in contact form a 2-D
surface ``S_i``; its critical points of the centre-of-mass height are

* an **edge** ``e_j`` turned so that its inward normal points up, with the
  centre of mass straight above (or below) the contact: sliding along the
  edge is level and rotating mixes with it, so the Hessian is
  ``[[0, m], [m, -H]]`` with ``m != 0``: always a saddle;
* a **vertex** ``v`` with the centre of mass straight above or below it and the
  upward direction inside the cone of the two adjacent inward normals.
  Rotation about the vertex lowers the height iff the centre of mass is
  above; sliding onto either edge raises it iff the vertex is concave.  So a
  concave vertex with the centre of mass above, or a convex vertex with it
  below, is a saddle; a convex vertex with it above is a local maximum and a
  concave vertex with the centre of mass below a local minimum -- neither can
  be a puncture point (they are not index-1 critical points).

``proofs/proof_single_finger.py`` derives the heights and Hessians.  The
heights are ``x_y + (n_j . (b - P_j)) / |n_j|`` and ``x_y +- |b - V|``: exact
numbers in a quadratic field.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, List, Optional, Tuple

from ..geometry.polygon import Polygon, point_in_polygon
from ..geometry.vector import Vec, cross, dot, norm2, sub
from ..numbers.kernel import sqrt, times_sqrt
from ..numbers import Rational


@dataclass
class SingleStance:
    """A single-finger saddle stance of finger ``finger`` (0 or 1).

    Attributes
    ----------
    kind : str
        ``"edge"`` or ``"vertex"``.
    feature : int
        Edge or vertex index.
    u : Rational
        Contact parameter on the edge (0 for a vertex).
    height : Quadratic
        Centre-of-mass height at the stance.
    rotation : tuple
        ``(c, s)`` of the part's orientation there (exact, quadratic field).
    other_finger_body : tuple
        The other finger in body coordinates at that pose.
    free : bool
        Whether the other finger is outside the interior of *its* obstacle
        (``other_polygon``; the stance is a configuration of the free space);
        only free stances count.
    other_polygon : Polygon or None
        The other finger's obstacle when it differs from ``polygon`` (disc fingers of
        unequal radii); ``None``: the same polygon.
    """

    finger: int
    kind: str
    feature: int
    u: Rational
    height: Any
    polygon: Polygon
    cm_above: bool
    _free: Optional[bool] = None
    other_polygon: Optional[Polygon] = None
    #: What the pose is computed from, on first use: ``(up_body, contact, x_i, x_o, level_edge)``
    #: (``level_edge``: the edge whose line holds the other finger by construction, or None).
    _pose_input: Any = None
    _pose: Any = None

    def _pose_values(self):
        # Computed on demand: the search asks for the poses of the swept stances only, and
        # a pose costs a square root and its products (balls with recipes on the fast path).
        if self._pose is None:
            up_body, contact, x_i, x_o, edge = self._pose_input
            rot, p_o = _pose_check(self.polygon, up_body, contact, x_i, x_o)
            line = None
            if edge is not None:
                Pj, Vj = self.polygon.vertex(edge), self.polygon.edge_vector(edge)
                line = (edge, dot(sub(p_o, Pj), Vj) / norm2(Vj))
            self._pose = (rot, p_o, line)
        return self._pose

    @property
    def rotation(self) -> Tuple[Any, Any]:
        """``(c, s)`` of the part's orientation at the stance."""
        return self._pose_values()[0]

    @property
    def other_finger_body(self) -> Tuple[Any, Any]:
        """The other finger in body coordinates at the stance's pose."""
        return self._pose_values()[1]

    @property
    def on_edge_line(self) -> Optional[Tuple[int, Any]]:
        """``(edge, t)`` when the other finger lies on that edge's line by construction (an
        edge stance with level fingers: the edge is horizontal there), else ``None``."""
        return self._pose_values()[2]

    @property
    def free(self) -> bool:
        # Computed on demand: the exact point-in-polygon test costs O(n), and the
        # depth search asks only for the stances the fingers actually sweep.
        if self._free is None:
            obstacle = self.polygon if self.other_polygon is None else self.other_polygon
            self._free = not point_in_polygon(obstacle.vertices, self.other_finger_body, strict=True,
                                              on_line=self.on_edge_line)
        return self._free


def _pose_check(P: Polygon, up_body: Vec, contact: Vec, x_i: Vec, x_o: Vec):
    """Rotation sending ``up_body`` to +y, and the other finger in body coordinates there."""
    n2 = norm2(up_body)
    root = sqrt(n2)
    c = up_body[1] / root
    s = up_body[0] / root
    rel = sub(x_o, x_i)
    # p_o = R^T (x_o - x_i) + contact
    p_o = (c * rel[0] + s * rel[1] + contact[0], -s * rel[0] + c * rel[1] + contact[1])
    return (c, s), p_o


def _in_cone(a: Vec, c: Vec, r: Vec) -> bool:
    if cross(a, c) < 0:
        a, c = c, a
    return cross(a, r) >= 0 and cross(r, c) >= 0


def single_finger_stances(P: Polygon, b: Vec, x_i: Vec, x_o: Vec, finger: int,
                          other_polygon: Optional[Polygon] = None,
                          geometry: Optional[List[Tuple[Any, ...]]] = None) -> List[SingleStance]:
    """All single-finger saddle stances of finger ``finger`` at ``x_i`` (free or not).

    Finger ``finger`` touches ``P``; the other finger (at ``x_o``) must be outside
    ``other_polygon`` (default ``P``) for a stance to be free.  ``geometry``:
    :func:`stance_geometry` of ``(P, b)`` when the caller has it (the same for both fingers
    on one polygon).

    Examples
    --------
    A square resting on one finger: its bottom edge turned horizontal with the
    centre straight above is a saddle at height 1/2 above the finger.

    >>> from exactgrasp.numbers import Rational as Q
    >>> P = Polygon.from_vertices([(0, 0), (1, 0), (1, 1), (0, 1)])
    >>> st = single_finger_stances(P, (Q(1, 2), Q(1, 2)), (Q(0), Q(0)), (Q(5), Q(0)), 0)
    >>> [(s.kind, s.feature, str(s.height)) for s in st][:1]
    [('edge', 0, '1/2')]
    """
    other = None if other_polygon is None or other_polygon is P else other_polygon
    if geometry is None:
        geometry = stance_geometry(P, b)
    y = x_i[1]
    # Level fingers: an edge stance's edge is horizontal at its pose, so the other finger is on
    # its line (a fact about P; the other finger's own polygon has no such edge by construction).
    level = y == x_o[1] and other is None
    out: List[SingleStance] = []
    for kind, feature, u, rise, above, up, contact in geometry:
        if kind == "edge":
            out.append(SingleStance(finger, "edge", feature, u, y + rise, P, above, other_polygon=other,
                                    _pose_input=(up, contact, x_i, x_o, feature if level else None)))
        else:
            out.append(SingleStance(finger, "vertex", feature, u, y + rise, P, above, other_polygon=other,
                                    _pose_input=(up, contact, x_i, x_o, None)))
    return out


def stance_geometry(P: Polygon, b: Vec) -> List[Tuple[Any, ...]]:
    """The finger-independent part of :func:`single_finger_stances` on ``P`` with centre of mass ``b``.

    ``(kind, feature, u, rise, cm_above, up_body, contact)`` per stance in the order reported:
    every edge whose foot of the perpendicular from ``b`` lies on it (``rise`` the height of
    ``b`` above the contact once the edge is level), then every vertex with ``b`` above a
    concave one or below a convex one (the other cases are a local maximum or minimum of the
    height, not a saddle) and the upward direction inside its cone of normals (``rise``
    ``+-|b - V|``).  A stance's height is the finger's height plus ``rise``.
    """
    out: List[Tuple[Any, ...]] = []
    for j in range(P.n):
        Pj, Vj = P.vertex(j), P.edge_vector(j)
        rel = sub(b, Pj)
        # u = (rel . V_j) / |V_j|^2 in [0, 1], decided on the numerator (|V_j|^2 > 0): most
        # edges of a large part fail it, and a rational division costs more than the products.
        along, vv = dot(rel, Vj), norm2(Vj)
        if along < 0 or along > vv:
            continue
        u = along / vv
        above = cross(Vj, rel)  # = n . (b - P_j); zero when the centre of mass is on the edge's line
        out.append(("edge", j, u, times_sqrt(above / vv, vv), above >= 0, P.inward_normal(j), P.point(j, u)))
    for v in range(P.n):
        V = P.vertex(v)
        r = sub(b, V)
        r2 = norm2(r)
        if r2 == 0:
            continue
        above = P.turn(v) < 0
        up = r if above else (-r[0], -r[1])
        if _in_cone(P.inward_normal(v - 1), P.inward_normal(v), up):
            dist = sqrt(r2)
            out.append(("vertex", v, Rational(0), dist if above else -dist, above, up, V))
    return out
