"""Lemma II.2 (local-minimum test of edge-edge stances) is the second-derivative test on the contour.

Paper section II, Lemma II.2: an edge-edge equilibrium stance is a local
minimum of the potential when

    L = -lam_1 (rho_1 + r_1) - lam_2 (rho_2 + r_2) + y_cm < 0

(unit normals ``n_i``, ``lam_1 n_1 + lam_2 n_2 = e``, ``p = c_i + rho_i n_i`` the
intersection of the normal lines, ``y_cm`` the height of the centre of mass
above ``p``, ``r_i`` finger radii).

Claims certified here
---------------------
1. **Point fingers.**  Solve the rigid-motion constraints (fingers fixed at
   the contacts ``c_1, c_2`` of an equilibrium stance, contacts on the two edge
   lines) for the contour through the stance, with the stance at
   ``theta = 0``.  Then ``dh/dtheta = 0`` there and

       d^2 h / d theta^2 = -L,

   where ``L`` is :func:`exactgrasp.mechanics.stability.lemma_II2_value` (engine's
   non-unit normals ``n~ = rot90(V)``); fully symbolic.  So ``L < 0`` iff the
   height has a strict local minimum along the contour (the 1-D stratum ``S``
   of the paper's Remark), and the Lemma and the tracer's second-derivative
   test are one statement.
2. In the engine's chart parameter ``t = tan(phi/2)``, with the stance at
   ``t = t0``:  ``d^2h/dt^2 (t0) = -4 L / m(t0)^2`` (checked in charts 0, 1, 3, where
   the stance sits at ``t0 = 0, -1, 1``).  **Note:** the engine's docstring
   (``exactgrasp/statics/stability.py``, "``h''(theta) = -4 L``") states the
   ``t``-derivative at ``t0 = 0``; with respect to the angle the factor is
   ``-1``.  The sign relation, which is all the engine uses, holds either way.
3. **Non-unit normals.**  The engine's ``L`` (``lam~ rho~ |n~|^2`` products) equals
   the paper's unit-normal expression identically.
4. **Disc fingers.**  A disc finger of radius ``r_i`` centred at the fixed
   ``x_i`` touches edge ``e_i`` iff its centre lies on the edge line moved
   outward by ``r_i`` (``P - r_i n^ + u V``); the contour is the one of these
   offset lines.  From first principles, ``d^2h/dtheta^2 = -L_disc`` with

       L_disc = lemma_II2_value(c1, n~1, c2, n~2, lam~1, lam~2, b,
                                radius_terms=(lam~1 |n~1| r1, lam~2 |n~2| r2))

   (``c_i`` the true contacts), i.e. the radius enters as
   ``-lam^_i r_i = -lam~_i |n~_i| r_i``, exactly the paper's ``-lam_i r_{O_i}``;
   equivalently ``L_disc`` is the point-finger value at the disc centres on the
   offset lines.  The sign relation (``L_disc < 0`` iff local minimum) holds.
5. On random exact instances the engine's contour tracer
   (``ContourTracer._stationary_stance``, root of ``Q`` at the stance) and
   :func:`exactgrasp.grasp_status` (Lemma II.2 sign) classify the same stance
   identically (``min`` <-> ``basket``, ``max`` <-> ``unstable``).
"""
from __future__ import annotations

import random

import sympy as sp

from _common import (E_UP, T, S, Sv, chart_cos_sin, com_height, d_dtheta, is_zero, mpq, poly, random_star_polygon,
                     rot90, scale, solve_two_finger_motion, sub, symbols_vec, unit_from_param)
from exactgrasp.contact.arc import arc_polynomials
from exactgrasp.mechanics.stability import lemma_II2_value

C, Sn = sp.symbols("c s", real=True)
AT0 = {C: 1, Sn: 0}


def _normal_intersection(c1, n1, c2, n2):
    r1, r2 = sp.symbols("rho1_ rho2_")
    sol = sp.solve([c1[0] + r1 * n1[0] - c2[0] - r2 * n2[0], c1[1] + r1 * n1[1] - c2[1] - r2 * n2[1]],
                   [r1, r2], dict=True)[0]
    return (sp.cancel(c1[0] + sol[r1] * n1[0]), sp.cancel(c1[1] + sol[r1] * n1[1])), sol[r1], sol[r2]


def _multipliers(n1, n2):
    l1, l2 = sp.symbols("l1_ l2_")
    sol = sp.solve([l1 * n1[0] + l2 * n2[0] - E_UP[0], l1 * n1[1] + l2 * n2[1] - E_UP[1]], [l1, l2], dict=True)[0]
    return sol[l1], sol[l2]


def _theta_derivatives(lines, fingers, b):
    fp = solve_two_finger_motion(lines, fingers, C, Sn)
    h = com_height(b, C, Sn, fp["d"])
    h1 = d_dtheta(h, C, Sn)
    h2 = d_dtheta(h1, C, Sn)
    return h.subs(AT0), h1.subs(AT0), h2.subs(AT0)


# generic point-finger stance: contacts c1, c2, edge vectors Vj, Vk, CM height b_y;
# equilibrium (moment part) <=> b on the vertical through the normals' intersection p
c1, c2 = symbols_vec("c1"), symbols_vec("c2")
Vj, Vk = symbols_vec("Vj"), symbols_vec("Vk")
by = sp.Symbol("b_y", real=True)
NJ, NK = rot90(Vj), rot90(Vk)


def _point_stance():
    p, _, _ = _normal_intersection(c1, NJ, c2, NK)
    b = (p[0], by)
    lam1, lam2 = _multipliers(NJ, NK)
    return b, lam1, lam2


def test_point_fingers_hessian_along_contour_is_minus_L():
    b, lam1, lam2 = _point_stance()
    h0, h1, h2 = _theta_derivatives([(c1, Vj), (c2, Vk)], [c1, c2], b)
    assert is_zero(h0 - by)
    assert is_zero(h1)  # equilibrium => stationary along the contour
    L = lemma_II2_value(c1, NJ, c2, NK, lam1, lam2, b)
    assert is_zero(h2 + L)


def test_engine_chart_second_derivative_is_minus_4L_over_m_squared():
    b, lam1, lam2 = _point_stance()
    L = lemma_II2_value(c1, NJ, c2, NK, lam1, lam2, b)
    w = sub(c1, c2)
    # the stance (theta = 0) sits at phi = -q pi/2, t0 = tan(-q pi/4)
    for q, t0 in ((0, 0), (1, -1), (3, 1)):
        cq, sq = chart_cos_sin(q)
        assert (cq.subs(T, t0), sq.subs(T, t0)) == (1, 0)
        a = arc_polynomials(c1, Vj, c2, Vk, w, b, c1[1], chart=q)
        h = c1[1] + poly(a.H) / (a.D * (1 + T ** 2) ** 2)
        assert is_zero(sp.diff(h, T).subs(T, t0))
        assert is_zero(poly(a.Q).subs(T, t0))
        htt = sp.diff(h, T, 2).subs(T, t0)
        assert is_zero(htt + 4 * L / (1 + t0 ** 2) ** 2), q
    # hence, at t0 = 0, d^2h/dt^2 = -4 L while d^2h/dtheta^2 = -L (dtheta/dt = 2 there)


def test_engine_nonunit_form_equals_paper_unit_form():
    aj, ak, lj, lk = sp.symbols("a_j a_k l_j l_k", positive=True)
    bx = sp.Symbol("b_x", real=True)
    tj, tk = unit_from_param(aj), unit_from_param(ak)
    nhj, nhk = rot90(tj), rot90(tk)             # unit normals
    Vjl, Vkl = scale(lj, tj), scale(lk, tk)     # |V| = l
    nj, nk = rot90(Vjl), rot90(Vkl)             # engine normals, |n~| = l
    b = (bx, by)
    # paper: unit normals, lam on unit normals, rho unit signed distances, y_cm above p
    p, rho1, rho2 = _normal_intersection(c1, nhj, c2, nhk)
    lam1, lam2 = _multipliers(nhj, nhk)
    L_paper = -lam1 * rho1 - lam2 * rho2 + (b[1] - p[1])
    lt1, lt2 = _multipliers(nj, nk)
    assert is_zero(lt1 * lj - lam1) and is_zero(lt2 * lk - lam2)   # lam^ = lam~ |n~|
    assert is_zero(lemma_II2_value(c1, nj, c2, nk, lt1, lt2, b) - L_paper)


def test_disc_fingers_hessian_is_minus_L_with_radius_terms():
    aj, ak, lj, lk, r1, r2 = sp.symbols("a_j a_k l_j l_k r_1 r_2", positive=True)
    tj, tk = unit_from_param(aj), unit_from_param(ak)
    Vjl, Vkl = scale(lj, tj), scale(lk, tk)
    nj, nk = rot90(Vjl), rot90(Vkl)             # engine normals, |n~_i| = l_i
    nhj, nhk = rot90(tj), rot90(tk)
    p, _, _ = _normal_intersection(c1, nj, c2, nk)   # disc centres lie on the same normal lines
    b = (p[0], by)
    o1, o2 = sub(c1, scale(r1, nhj)), sub(c2, scale(r2, nhk))   # disc centres (fixed)
    # contour of the offset lines: the centre of disc i stays on  P_i - r_i n^_i + u V_i
    h0, h1, h2 = _theta_derivatives([(o1, Vjl), (o2, Vkl)], [o1, o2], b)
    assert is_zero(h1)
    lam1, lam2 = _multipliers(nj, nk)
    L_disc = lemma_II2_value(c1, nj, c2, nk, lam1, lam2, b, radius_terms=(lam1 * lj * r1, lam2 * lk * r2))
    assert is_zero(h2 + L_disc)
    # the same number is the point-finger value at the centres (offset edges)
    assert is_zero(lemma_II2_value(o1, nj, o2, nk, lam1, lam2, b) - L_disc)
    # and the radius term lowers L: L_disc = L_point - lam^1 r1 - lam^2 r2
    L_point = lemma_II2_value(c1, nj, c2, nk, lam1, lam2, b)
    assert is_zero(L_point - L_disc - lam1 * lj * r1 - lam2 * lk * r2)


def _equilibrium_stances(rng, count):
    """Random exact edge-edge equilibrium stances from the engine's layout pieces."""
    from exactgrasp.statics.layout import _edge_edge

    out = []
    tries = 0
    while len(out) < count and tries < 200:
        tries += 1
        P = random_star_polygon(rng, rng.randint(4, 7))
        b = P.centroid
        for j in range(P.n):
            for k in range(P.n):
                if j == k:
                    continue
                for pc in _edge_edge(P, b, j, k):
                    if pc.start == pc.end or pc.stability == "degenerate":
                        continue
                    f = sp.Rational(rng.randint(1, 9), 10)
                    u1 = S(pc.start[0][1]) + f * (S(pc.end[0][1]) - S(pc.start[0][1]))
                    u2 = S(pc.start[1][1]) + f * (S(pc.end[1][1]) - S(pc.start[1][1]))
                    if 0 < u1 < 1 and 0 < u2 < 1:
                        out.append((P, b, j, k, u1, u2))
    return out[:count]


def test_tracer_and_grasp_status_agree_on_random_stances():
    from exactgrasp import grasp_status, load_scene
    from exactgrasp.contact.contour import ContourTracer
    from exactgrasp.numbers import rational_to_text

    rng = random.Random(7)
    stances = _equilibrium_stances(rng, 14)
    assert len(stances) >= 10
    seen = set()
    for P, b, j, k, u1, u2 in stances:
        x1, x2 = P.point(j, mpq(u1)), P.point(k, mpq(u2))
        a = arc_polynomials(P.vertex(j), P.edge_vector(j), P.vertex(k), P.edge_vector(k),
                            sub(x1, x2), b, x1[1], chart=0, j=j, k=k)
        assert poly(a.Q).subs(T, 0) == 0            # stationary exactly at the stance
        tr = ContourTracer(P, b, x1, x2)
        st = tr._stationary_stance(a, mpq(0), 0)
        assert st is not None
        # first principles: second derivative in theta = -L
        nj, nk = Sv(P.inward_normal(j)), Sv(P.inward_normal(k))
        lam1, lam2 = _multipliers(nj, nk)
        L = lemma_II2_value(Sv(x1), nj, Sv(x2), nk, lam1, lam2, Sv(b))
        _, h1, h2 = _theta_derivatives([(Sv(P.vertex(j)), Sv(P.edge_vector(j))),
                                        (Sv(P.vertex(k)), Sv(P.edge_vector(k)))], [Sv(x1), Sv(x2)], Sv(b))
        assert h1 == 0 and h2 == -L
        txt = lambda v: [rational_to_text(v[0]), rational_to_text(v[1])]
        scene = load_scene({"vertices": [txt(v) for v in P.vertices], "center_of_mass": txt(b),
                            "fingers": [txt(x1), txt(x2)]})
        g = grasp_status(scene)
        assert g.equilibrium
        expected = {"min": "basket", "max": "unstable"}[st.role]
        assert g.stability == expected, (st.role, g.stability, L)
        assert (L < 0) == (st.role == "min")
        seen.add(st.role)
    assert seen == {"min", "max"}
