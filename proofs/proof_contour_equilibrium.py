"""Height, its derivative and the edge-edge equilibria along the sigma0-contour (paper section III).

Claims certified here (all fully symbolic: 13 free inputs ``P_j, V_j, P_k, V_k,
w, b, x1`` and all four quarter-turn charts)
-------------------------------------------------------------------------------
Notation as in :mod:`exactgrasp.contact.arc`: ``theta = q pi/2 + phi``,
``t = tan(phi/2)``, ``m = 1 + t^2``, ``D = cross(V_k, V_j)``, engine normals
``n = rot90(V)`` (inward, non-unit), ``Dn = cross(n_j, n_k)``, ``g = R(theta)^T e``
the upward direction in the body frame.

1. **Height.**  Solving the rigid-motion constraints
   ``R(theta)(P_j + u1 V_j) + d = x1``, ``R(theta)(P_k + u2 V_k) + d = x2`` for
   ``(u1, u2, d)`` and evaluating the potential ``e.(R(theta) b + d)`` gives
   exactly ``x1_y + H(t) / (D m^2)``  (``H`` of
   :func:`~exactgrasp.contact.arc.arc_polynomials`, degree <= 4).
2. **Derivative.**  ``dh/dt = Q(t) / (D m^3)`` with ``Q = H' m - 4 t H``, and the
   ``t^5`` coefficient cancels identically, so ``deg Q <= 4``.
3. **Virtual work.**  Let ``lam(theta)`` solve the force part
   ``lam1 n_j + lam2 n_k = g`` and ``M(theta) = lam1 (p1 - b) x n_j + lam2 (p2 - b) x n_k``
   be the moment about the centre of mass of those contact forces.  Then
   ``dh/dtheta = -M(theta)`` along the contour: the height is stationary
   exactly where the moment part of equilibrium holds.
4. **The paper's determinant.**  With
   ``Det = det [[R n_j, R n_k, e], [(p1 - b) x n_j, (p2 - b) x n_k, 0]]``
   (the moment-part determinant of section III, contacts measured from the
   centre of mass), ``Det = D M`` and

       Q(t) = -2 m(t)^2 Det(theta(t))       (and Q = -2 D m^2 M).

   ``-2 m^2 <= -2`` never vanishes for real ``t``, so the real roots of ``Q``
   (with multiplicity) are exactly the zeros of the paper's determinant on
   the arc.  With unit normals the determinant is ``Det / (|V_j| |V_k|)``, so
   the factor becomes ``-2 m^2 |V_j| |V_k|``.
5. **Force balance.**  ``G / m = R(theta)^T e`` and
   ``(L1 n_j + L2 n_k) / (m Dn) = R(theta)^T e``: ``lam_i = L_i / (m Dn)`` are the
   multipliers on the engine's normals; ``deg L_i <= 2``; ``Dn = -D``.
6. **Second derivative at a stationary point.**  ``d^2h/dt^2 = Q'(r) / (D m(r)^3)``
   at a root ``r`` of ``Q``; this is the rule the tracer's
   ``_stationary_stance`` / ``slope_after`` use (sign of ``D`` times the sign of
   the first non-vanishing derivative of ``Q``).

Engine functions certified: :func:`exactgrasp.contact.arc.arc_polynomials`
(fields ``D, Dn, H, Q, L1, L2, G``), the sign conventions of
:class:`exactgrasp.contact.contour.ContourTracer` (``slope_after``,
``_stationary_stance``, ``height``).
"""
from __future__ import annotations

import sympy as sp

from _common import (T, E_UP, chart_cos_sin, com_height, cross, d_dtheta, degree_in, is_zero, mpq, poly,
                     rot90, rot_apply, rot_apply_T, solve_two_finger_motion, sub, symbols_vec)
from exactgrasp.contact.arc import arc_polynomials

Pj = symbols_vec("Pj")
Vj = symbols_vec("Vj")
Pk = symbols_vec("Pk")
Vk = symbols_vec("Vk")
W = symbols_vec("w")
B = symbols_vec("b")
X1 = symbols_vec("x1")
C, Sn = sp.symbols("c s", real=True)
M = 1 + T ** 2
NJ, NK = rot90(Vj), rot90(Vk)

_FP = {}


def _first_principles():
    """(u1, u2, d, h, dh/dtheta) as functions of (c, s) = (cos theta, sin theta), solved by sympy."""
    if not _FP:
        fp = solve_two_finger_motion([(Pj, Vj), (Pk, Vk)], [X1, sub(X1, W)], C, Sn)
        fp["h"] = com_height(B, C, Sn, fp["d"])
        fp["dh"] = sp.cancel(d_dtheta(fp["h"], C, Sn))
        _FP.update(fp)
    return _FP


def _arc(q):
    return arc_polynomials(Pj, Vj, Pk, Vk, W, B, X1[1], chart=q)


def _chart_subs(q):
    c, s = chart_cos_sin(q)
    return {C: c, Sn: s}


def test_height_first_principles_equals_engine_H():
    fp = _first_principles()
    for q in range(4):
        a = _arc(q)
        assert len(a.H) <= 5
        h = fp["h"].subs(_chart_subs(q))
        assert is_zero(h - (X1[1] + poly(a.H) / (a.D * M ** 2))), q
        # the tracer's height formula x1_y + g.(b - p1), g = R^T e = (s, c)
        u1 = fp["u1"]
        p1 = (Pj[0] + u1 * Vj[0], Pj[1] + u1 * Vj[1])
        g = rot_apply_T(C, Sn, E_UP)
        assert (g[0] - Sn, g[1] - C) == (0, 0)
        tracer_h = X1[1] + Sn * (B[0] - p1[0]) + C * (B[1] - p1[1])
        assert is_zero((tracer_h - fp["h"]).subs(_chart_subs(q)))


def test_Q_is_the_numerator_of_dh_dt_and_has_degree_at_most_4():
    fp = _first_principles()
    for q in range(4):
        a = _arc(q)
        # chain rule: dh/dt = dh/dtheta * dtheta/dt, theta = q pi/2 + 2 atan(t)
        dtheta_dt = sp.diff(q * sp.pi / 2 + 2 * sp.atan(T), T)
        assert is_zero(dtheta_dt - 2 / M)
        dh_dt = fp["dh"].subs(_chart_subs(q)) * dtheta_dt
        assert is_zero(dh_dt - poly(a.Q) / (a.D * M ** 3)), q
        if q == 0:  # and once by differentiating h(t) itself
            assert is_zero(sp.diff(fp["h"].subs(_chart_subs(q)), T) - poly(a.Q) / (a.D * M ** 3))
        # the t^5 coefficient of H' m - 4 t H is 4 H_4 - 4 H_4 = 0 identically
        full = sp.expand(sp.diff(poly(a.H), T) * M - 4 * T * poly(a.H))
        assert degree_in(full, T) <= 4
        assert sp.expand(full - poly(a.Q)) == 0
        assert len(a.Q) <= 5


def _force_multipliers_first_principles(c, s):
    """Solve lam1 n_j + lam2 n_k = R(theta)^T e for (lam1, lam2) with sympy."""
    l1, l2 = sp.symbols("l1_ l2_")
    g = rot_apply_T(c, s, E_UP)
    sol = sp.solve([l1 * NJ[0] + l2 * NK[0] - g[0], l1 * NJ[1] + l2 * NK[1] - g[1]], [l1, l2], dict=True)[0]
    return sol[l1], sol[l2]


def _moment(u1, u2, lam1, lam2):
    p1 = (Pj[0] + u1 * Vj[0], Pj[1] + u1 * Vj[1])
    p2 = (Pk[0] + u2 * Vk[0], Pk[1] + u2 * Vk[1])
    return lam1 * cross(sub(p1, B), NJ) + lam2 * cross(sub(p2, B), NK), p1, p2


def test_virtual_work_dh_dtheta_is_minus_the_moment():
    fp = _first_principles()
    lam1, lam2 = _force_multipliers_first_principles(C, Sn)
    Mom, _, _ = _moment(fp["u1"], fp["u2"], lam1, lam2)
    dh = fp["dh"]
    for q in (0, 1):  # any chart enforces c^2 + s^2 = 1
        assert is_zero((dh + Mom).subs(_chart_subs(q))), q


def test_Q_is_minus_2_m_squared_times_the_paper_moment_determinant():
    # generic rotation (c, s) and contact parameters first: Det = D M as an algebraic identity
    u1s, u2s = sp.symbols("u1s u2s")
    lam1, lam2 = _force_multipliers_first_principles(C, Sn)
    Mom, p1, p2 = _moment(u1s, u2s, lam1, lam2)
    Rnj, Rnk = rot_apply(C, Sn, NJ), rot_apply(C, Sn, NK)
    det = sp.Matrix([[Rnj[0], Rnk[0], E_UP[0]],
                     [Rnj[1], Rnk[1], E_UP[1]],
                     [cross(sub(p1, B), NJ), cross(sub(p2, B), NK), 0]]).det()
    rr = {C: sp.cos(sp.Symbol("th")), Sn: sp.sin(sp.Symbol("th"))}
    assert sp.simplify((det - cross(Vk, Vj) * Mom).subs(rr)) == 0
    # then on the engine's arc, every chart
    for q in range(4):
        a = _arc(q)
        on = {u1s: poly(a.N1) / (a.D * M), u2s: poly(a.N2) / (a.D * M), **_chart_subs(q)}
        mom_t = Mom.subs(on)
        det_t = det.subs(on)
        assert is_zero(poly(a.Q) + 2 * a.D * M ** 2 * mom_t), q
        assert is_zero(poly(a.Q) + 2 * M ** 2 * det_t), q


def test_Q_factor_with_unit_normals():
    # The determinant is linear in its first two columns, and replacing n_i by the
    # unit normal n_i/|n_i| scales column i by 1/|n_i| (both the force row entries
    # R n_i and the moment entry (p_i - b) x n_i are linear in n_i):
    # Det_unit = Det / (|V_j| |V_k|), hence Q = -2 m^2 |V_j| |V_k| Det_unit.
    kj, kk = sp.symbols("k_j k_k", positive=True)
    n1, n2, pp1, pp2 = symbols_vec("n1"), symbols_vec("n2"), symbols_vec("p1"), symbols_vec("p2")

    def det(a, b):
        Ra, Rb = rot_apply(C, Sn, a), rot_apply(C, Sn, b)
        return sp.Matrix([[Ra[0], Rb[0], 0], [Ra[1], Rb[1], 1],
                          [cross(sub(pp1, B), a), cross(sub(pp2, B), b), 0]]).det()

    assert sp.expand(det((kj * n1[0], kj * n1[1]), (kk * n2[0], kk * n2[1])) - kj * kk * det(n1, n2)) == 0


def test_L1_L2_G_give_the_force_balance():
    for q in range(4):
        a = _arc(q)
        c, s = chart_cos_sin(q)
        g = rot_apply_T(c, s, E_UP)
        assert is_zero(poly(a.G[0]) / M - g[0]) and is_zero(poly(a.G[1]) / M - g[1]), q
        assert is_zero(a.Dn - cross(NJ, NK)) and is_zero(a.Dn + a.D)
        assert len(a.L1) <= 3 and len(a.L2) <= 3
        lam1, lam2 = poly(a.L1) / (M * a.Dn), poly(a.L2) / (M * a.Dn)
        assert is_zero(lam1 * NJ[0] + lam2 * NK[0] - g[0]) and is_zero(lam1 * NJ[1] + lam2 * NK[1] - g[1])
        f1, f2 = _force_multipliers_first_principles(c, s)
        assert is_zero(lam1 - f1) and is_zero(lam2 - f2)


def test_second_derivative_at_a_root_of_Q():
    # d/dt [Q / (D m^3)] = Q'/(D m^3) - 6 t Q/(D m^4): at a root of Q only Q' remains,
    # so the sign of h'' at a simple root is sign(D) sign(Q'(r)) (m > 0); at a root of
    # odd order k the sign change of h' = Q/(D m^3) is that of D Q^(k)(r).
    Dsym = sp.Symbol("D", nonzero=True)
    Qf = sp.Function("Q")
    hp = Qf(T) / (Dsym * M ** 3)
    second = sp.diff(hp, T)
    assert sp.simplify(second - (sp.diff(Qf(T), T) / (Dsym * M ** 3) - 6 * T * Qf(T) / (Dsym * M ** 4))) == 0
    # and the slope sign rule of ContourTracer.slope_after: travel direction d, dh/d(travel) = d h'(t)
    from exactgrasp.contact.contour import ContourTracer
    from exactgrasp.geometry.polygon import Polygon
    P = Polygon.from_vertices([(0, 0), (4, 0), (3, 3), (1, 2)])
    tr = ContourTracer(P, P.centroid, P.point(0, mpq(sp.Rational(1, 2))), P.point(2, mpq(sp.Rational(1, 3))))
    a = tr.arc(0, 2)
    for t0 in (sp.Rational(-1, 3), sp.Rational(1, 7), sp.Rational(2, 5)):
        hq = poly(a.Q).subs(T, t0) / (a.D * (1 + t0 ** 2) ** 3)
        if hq == 0:
            continue
        for d in (1, -1):
            assert tr.slope_after(a, mpq(t0), d) == sp.sign(d * hq)
