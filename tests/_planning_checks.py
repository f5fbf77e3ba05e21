"""Independent exact checks of planned grasps (used by the planning tests).

An equilibrium is re-derived here from the contact geometry, not read from the planner:
the multipliers are solved from the force balance (edge-edge) or the full 3x3 wrench system
(a vertex contact), and the moment residual, Lemma II.2's sign and the opening are
substituted at the planner's exact points (rational or in one quadratic field).
"""
from __future__ import annotations

from exactgrasp.geometry.vector import cross, norm2, sub
from exactgrasp.mechanics.stability import lemma_II2_value
from exactgrasp.mechanics.wrench import UP_WRENCH, contact_wrench, det3, net_wrench
from exactgrasp.numbers import Quadratic

E = (0, 1)


def _z(x):
    return (x.a == 0 and x.b == 0) if isinstance(x, Quadratic) else x == 0


def on_edge(P, e, u, p):
    a, b = P.edge(e)
    assert 0 <= u <= 1
    assert _z(cross(sub(b, a), sub(p, a)))


def assert_exact_basket(P, b, g):
    """``g`` (a PlannedGrasp) is an exact basket equilibrium at its stated points."""
    (e1, u1), (e2, u2) = g.contacts
    p1, p2 = g.points
    on_edge(P, e1, u1, p1)
    on_edge(P, e2, u2, p2)
    (k1, _), (k2, _) = g.features
    if k1 == "edge" and k2 == "edge":
        n1, n2 = P.inward_normal(e1), P.inward_normal(e2)
        d = cross(n1, n2)
        lam1, lam2 = cross(E, n2) / d, cross(n1, E) / d
        assert lam1 > 0 and lam2 > 0
        cols = [contact_wrench(p1, n1, b), contact_wrench(p2, n2, b)]
        assert all(_z(x) for x in net_wrench(cols, (lam1, lam2), UP_WRENCH))
        assert lemma_II2_value(p1, n1, p2, n2, lam1, lam2, b) < 0
        return
    # a vertex contact: two normals at the vertex, one on the other finger's edge
    if k1 == "vertex":
        v, q, ke = g.features[0][1], p2, e2
    else:
        v, q, ke = g.features[1][1], p1, e1
    V = P.vertex(v)
    cols = [contact_wrench(V, P.inward_normal(v - 1), b), contact_wrench(V, P.inward_normal(v), b),
            contact_wrench(q, P.inward_normal(ke), b)]
    D = det3(*cols)
    lam = [det3(UP_WRENCH, cols[1], cols[2]) / D, det3(cols[0], UP_WRENCH, cols[2]) / D,
           det3(cols[0], cols[1], UP_WRENCH) / D]
    assert all(x > 0 for x in lam) and P.turn(v) < 0
    assert all(_z(x) for x in net_wrench(cols, lam, UP_WRENCH))


def opening_squared(g):
    p1, p2 = g.points
    return norm2(sub(p2, p1))
