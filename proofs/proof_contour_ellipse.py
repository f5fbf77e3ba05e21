"""The sigma0-contour inside one contact-space rectangle (paper section III, Lemma III.1, Eq. (1)).

Claims certified here
---------------------
Let finger 1 touch edge ``e_j = {P_j + u1 V_j}`` and finger 2 edge
``e_k = {P_k + u2 V_k}`` (body frame; ``u_i`` affine edge parameters, the
paper's arclength is ``s_i = S_j + |V_j| u_i``), the fingers being fixed at
``x1, x2`` with ``w = x1 - x2``.  The part's configurations keeping both
contacts are the rigid motions ``x -> R(theta) x + d`` with

    R(theta) (P_j + u1 V_j) + d = x1,   R(theta) (P_k + u2 V_k) + d = x2.     (*)

1. (Eq. 1) Eliminating ``d``: ``[V_j, -V_k] (u1, u2)^T = R(theta)^T w - (P_j - P_k)``.
   For non-parallel edges (``D = cross(V_k, V_j) != 0``) and every quarter-turn
   chart ``theta = q pi/2 + phi``, ``t = tan(phi/2)``, ``m = 1 + t^2``, the
   solution of (*) is ``u_i = N_i(t) / (D m)`` with the polynomials ``N_1, N_2``
   (degree <= 2) built by :func:`exactgrasp.contact.arc.arc_polynomials`;
   identically in all 13 inputs.  The paper's form with unit tangents
   ``A = [t_j, -t_k]`` and arclengths gives the same contacts.
2. (Lemma III.1, elliptic case) ``sigma^2(u1, u2) = |p(u1) - p(u2)|^2`` is a
   quadratic with Hessian ``2 [[|V_j|^2, -V_j.V_k], [-V_j.V_k, |V_k|^2]]`` of
   determinant ``4 D^2``: positive definite for non-parallel edges, so each
   contour in ``R_jk`` is (a piece of) an ellipse, in ``(u1, u2)`` and in
   ``(s1, s2)``.  The engine's curve ``t -> (N_1, N_2)/(D m)`` lies on the
   ``sigma0 = |w|`` ellipse and is a bijection onto it minus the one point of the
   chart's singular orientation ``phi = pi`` (a point of the ellipse determines
   ``R(theta)^T w = p1 - p2`` and hence the rotation, and
   :func:`exactgrasp.contact.contour._t_from_rotation` maps it back to ``t``).
3. (Lemma III.1, linear case) For parallel edges ``V_k = mu V_j`` (including
   ``j = k``, ``mu = 1``), (*) forces ``cross(V_j, R^T w - (P_j - P_k)) = 0``
   (the orientation is fixed) and ``u1 - mu u2 = V_j.(R^T w - (P_j - P_k))/|V_j|^2``
   (a straight segment of direction ``(mu, 1)``), which is what
   :meth:`ContourTracer.is_linear` / ``_line_direction`` use; the height then
   changes at the constant rate whose sign ``_line_slope`` reports.
   (The paper writes ``s_1 + s_2 = c``; that is right for anti-parallel edges,
   ``mu < 0``.  For co-directed parallel edges and for the same edge,
   ``mu > 0``, the invariant is ``s_1 - s_2``.)
4. :meth:`ContourTracer.chart_for` returns a chart whose singular orientation
   ``phi = pi`` is not on the rectangle's contour, and at least two of the four
   charts always qualify (checked from first principles on random instances).
"""
from __future__ import annotations

import random

import sympy as sp

from _common import (T, S, Sv, chart_cos_sin, cross, dot, is_zero, mpq, mpqv, poly, random_star_polygon,
                     rot_apply_T, same, solve_two_finger_motion, sub, symbols_vec, unit_from_param)
from exactgrasp.contact.arc import arc_polynomials
from exactgrasp.contact.contour import ContourPoint, ContourTracer, _t_from_rotation

Pj = symbols_vec("Pj")
Vj = symbols_vec("Vj")
Pk = symbols_vec("Pk")
Vk = symbols_vec("Vk")
W = symbols_vec("w")
B = symbols_vec("b")
X1 = symbols_vec("x1")
C, Sn = sp.symbols("c s", real=True)
M = 1 + T ** 2
D_SYM = cross(Vk, Vj)


def _arc(q):
    return arc_polynomials(Pj, Vj, Pk, Vk, W, B, X1[1], chart=q)


def test_eq1_first_principles_equals_engine_N_all_charts():
    x2 = sub(X1, W)
    fp = solve_two_finger_motion([(Pj, Vj), (Pk, Vk)], [X1, x2], C, Sn)
    for q in range(4):
        a = _arc(q)
        assert same(a.D, D_SYM)
        c, s = chart_cos_sin(q)
        for key, N in (("u1", a.N1), ("u2", a.N2)):
            assert len(N) <= 3  # degree <= 2 in t
            assert is_zero(fp[key].subs({C: c, Sn: s}) - poly(N) / (a.D * M)), (q, key)


def test_engine_curve_satisfies_contact_constraint_identically():
    # p(s1) - p(s2) = R(theta)^T w, substituted directly (no solving).
    for q in range(4):
        a = _arc(q)
        c, s = chart_cos_sin(q)
        u1, u2 = poly(a.N1) / (a.D * M), poly(a.N2) / (a.D * M)
        p1 = (Pj[0] + u1 * Vj[0], Pj[1] + u1 * Vj[1])
        p2 = (Pk[0] + u2 * Vk[0], Pk[1] + u2 * Vk[1])
        rw = rot_apply_T(c, s, W)
        assert is_zero(p1[0] - p2[0] - rw[0]) and is_zero(p1[1] - p2[1] - rw[1])


def test_paper_eq1_with_unit_tangents_and_arclength():
    # t_j, t_k unit tangents (rational parametrisation), edge lengths l_j, l_k,
    # s_i the arclength from the initial vertex: (s1, s2) = A^{-1}(R^T w + p_k - p_j).
    aj, ak, lj, lk = sp.symbols("a_j a_k l_j l_k", positive=True)
    tj, tk = unit_from_param(aj), unit_from_param(ak)
    Vjl = (lj * tj[0], lj * tj[1])
    Vkl = (lk * tk[0], lk * tk[1])
    A = sp.Matrix([[tj[0], -tk[0]], [tj[1], -tk[1]]])
    c, s = chart_cos_sin(0)
    rw = rot_apply_T(c, s, W)
    s12 = A.LUsolve(sp.Matrix([rw[0] + Pk[0] - Pj[0], rw[1] + Pk[1] - Pj[1]]))
    a = arc_polynomials(Pj, Vjl, Pk, Vkl, W, B, X1[1], chart=0)
    assert is_zero(s12[0] - lj * poly(a.N1) / (a.D * M))
    assert is_zero(s12[1] - lk * poly(a.N2) / (a.D * M))


def test_sigma_squared_is_positive_definite_quadratic_and_contour_is_ellipse():
    u1, u2 = sp.symbols("u1 u2", real=True)
    diff = (Pj[0] + u1 * Vj[0] - Pk[0] - u2 * Vk[0], Pj[1] + u1 * Vj[1] - Pk[1] - u2 * Vk[1])
    sigma2 = sp.expand(dot(diff, diff))
    Hs = sp.hessian(sigma2, (u1, u2))
    gram = sp.Matrix([[dot(Vj, Vj), -dot(Vj, Vk)], [-dot(Vj, Vk), dot(Vk, Vk)]])
    assert (Hs - 2 * gram).expand() == sp.zeros(2, 2)
    assert sp.expand(Hs.det() - 4 * D_SYM ** 2) == 0      # > 0 iff non-parallel
    assert sp.expand(Hs.trace() - 2 * (dot(Vj, Vj) + dot(Vk, Vk))) == 0  # > 0
    # The engine's curve is on the sigma0 = |w| level set, in every chart.
    for q in range(4):
        a = _arc(q)
        on = sigma2.subs({u1: poly(a.N1) / (a.D * M), u2: poly(a.N2) / (a.D * M)})
        assert is_zero(on - dot(W, W)), q


def test_engine_curve_is_a_bijection_onto_the_ellipse():
    # From a contour point (u1, u2) the rotation is determined: v = p1 - p2 = R^T w
    # gives c = w.v/|w|^2, s = cross(v, w)/|w|^2; the engine's inverse chart map
    # _t_from_rotation returns the parameter t we started from.
    for q in range(4):
        a = _arc(q)
        u1, u2 = poly(a.N1) / (a.D * M), poly(a.N2) / (a.D * M)
        v = (Pj[0] + u1 * Vj[0] - Pk[0] - u2 * Vk[0], Pj[1] + u1 * Vj[1] - Pk[1] - u2 * Vk[1])
        w2 = dot(W, W)
        c = sp.cancel(dot(W, v) / w2)
        s = sp.cancel(cross(v, W) / w2)
        cq, sq = chart_cos_sin(q)
        assert is_zero(c - cq) and is_zero(s - sq)
        assert is_zero(_t_from_rotation(q, cq, sq) - T)


def test_linear_case_parallel_edges_symbolic():
    mu = sp.Symbol("mu", real=True, nonzero=True)
    Vkp = (mu * Vj[0], mu * Vj[1])
    u1, u2 = sp.symbols("u1 u2", real=True)
    delta = sub(Pj, Pk)
    rw = rot_apply_T(C, Sn, W)
    resid = (delta[0] + u1 * Vj[0] - u2 * Vkp[0] - rw[0], delta[1] + u1 * Vj[1] - u2 * Vkp[1] - rw[1])
    # cross with V_j eliminates (u1, u2): the orientation alone must satisfy it.
    elim = sp.expand(cross(Vj, resid))
    assert not elim.has(u1) and not elim.has(u2)
    assert is_zero(elim + cross(Vj, sub(rw, delta)))
    # dot with V_j: u1 - mu u2 = V_j.(R^T w - delta)/|V_j|^2.
    along = sp.expand(dot(Vj, resid))
    assert is_zero(along - dot(Vj, Vj) * (u1 - mu * u2) + dot(Vj, sub(rw, delta)))
    # The orientation condition is  a cos(theta) + b sin(theta) = const  with
    # (a, b) = (cross(V_j, w), -V_j.w) != 0 for w != 0: at most two orientations.
    cf = sp.Poly(sp.expand(elim), C, Sn)
    assert same(cf.coeff_monomial(C), -cross(Vj, W))
    assert same(cf.coeff_monomial(Sn), dot(Vj, W))


def _parallel_polygon():
    from exactgrasp.geometry.polygon import Polygon
    # horizontal edges 0, 2, 4, 6 and vertical edges 1, 3, 5, 7: anti-parallel pairs (0, 2), (1, 3),
    # co-directed pairs (2, 4), (2, 6), (3, 7), and same-edge pairs (0, 0), (4, 4)
    return Polygon.from_vertices([(0, 0), (4, 0), (4, 3), (2, 3), (2, 2), (1, 2), (1, 3), (0, 3)])


def test_linear_case_engine_direction_and_slope():
    P = _parallel_polygon()
    b = (mpq(sp.Rational(3, 2)), mpq(sp.Rational(4, 3)))
    checked = 0
    for (j, k) in [(0, 2), (1, 3), (2, 4), (2, 6), (0, 0), (3, 1), (3, 7), (4, 4)]:
        Vj_, Vk_ = Sv(P.edge_vector(j)), Sv(P.edge_vector(k))
        if cross(Vj_, Vk_) != 0:
            continue
        mu = dot(Vk_, Vj_) / dot(Vj_, Vj_)
        u1, u2 = sp.Rational(1, 3), sp.Rational(2, 3)
        if j == k:
            u2 = sp.Rational(5, 6)
        x1 = tuple(S(v) for v in P.point(j, mpq(u1)))
        x2 = tuple(S(v) for v in P.point(k, mpq(u2)))
        tr = ContourTracer(P, b, mpqv(x1), mpqv(x2))
        assert tr.is_linear(j, k)
        for d in (1, -1):
            du = tuple(S(v) for v in tr._line_direction(j, k, d))
            assert same(du[0] - mu * du[1], 0) and du[1] == d
            # first principles: along du the contacts stay on the fingers at fixed theta = 0
            eps = sp.Rational(1, 10)
            nu1, nu2 = u1 + eps * du[0], u2 + eps * du[1]
            p1 = (S(P.vertex(j)[0]) + nu1 * Vj_[0], S(P.vertex(j)[1]) + nu1 * Vj_[1])
            p2 = (S(P.vertex(k)[0]) + nu2 * Vk_[0], S(P.vertex(k)[1]) + nu2 * Vk_[1])
            assert sub(p1, p2) == sub(x1, x2)  # R = I: p1 - p2 = w, so a translation d = x1 - p1 works
            # height of the CM: e.(b + d) with d = x1 - p1; its change has the sign _line_slope reports
            dh = (S(b[1]) + x1[1] - p1[1]) - S(b[1])
            cp = ContourPoint((j, mpq(u1)), (k, mpq(u2)), mpq(1), mpq(0))
            assert tr._line_slope(j, tr._line_direction(j, k, d), cp) == sp.sign(dh)
        # the paper's "s1 + s2 = c" holds exactly for anti-parallel edges
        if mu < 0:
            lj, lk = sp.sqrt(dot(Vj_, Vj_)), sp.sqrt(dot(Vk_, Vk_))
            ds1, ds2 = lj * du[0], lk * du[1]
            assert sp.simplify(ds1 + ds2) == 0
        else:
            lj, lk = sp.sqrt(dot(Vj_, Vj_)), sp.sqrt(dot(Vk_, Vk_))
            assert sp.simplify(lj * du[0] - lk * du[1]) == 0
        checked += 1
    assert checked == 8


def _solve_u_at(Pj_, Vj_, Pk_, Vk_, w, c, s):
    rw = rot_apply_T(c, s, w)
    rhs = sub(rw, sub(Pj_, Pk_))
    Dv = cross(Vk_, Vj_)
    return cross(rhs, (-Vk_[0], -Vk_[1])) / Dv, cross(Vj_, rhs) / Dv


def test_chart_for_avoids_the_singular_orientation():
    rng = random.Random(20240611)
    quarter = [(1, 0), (0, 1), (-1, 0), (0, -1)]
    checked = 0
    for _ in range(6):
        P = random_star_polygon(rng, rng.randint(4, 7))
        n = P.n
        ea, eb = rng.sample(range(n), 2)
        x1 = P.point(ea, mpq(sp.Rational(rng.randint(1, 5), 6)))
        x2 = P.point(eb, mpq(sp.Rational(rng.randint(1, 5), 6)))
        tr = ContourTracer(P, P.centroid, x1, x2)
        w = Sv(sub(x1, x2))
        for j in range(n):
            for k in range(n):
                Pj_, Vj_, Pk_, Vk_ = Sv(P.vertex(j)), Sv(P.edge_vector(j)), Sv(P.vertex(k)), Sv(P.edge_vector(k))
                if cross(Vk_, Vj_) == 0:
                    continue
                usable = []
                for q in range(4):
                    # phi = pi: theta = q pi/2 + pi, i.e. R = -R0.
                    c0, s0 = quarter[q]
                    u1, u2 = _solve_u_at(Pj_, Vj_, Pk_, Vk_, w, -c0, -s0)
                    usable.append(not (0 <= u1 <= 1 and 0 <= u2 <= 1))
                assert sum(usable) >= 2, (j, k)
                assert usable[tr.chart_for(j, k)]
                checked += 1
    assert checked > 50
