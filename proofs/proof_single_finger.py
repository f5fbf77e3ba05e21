"""Single-finger critical stances of the potential (paper section III, Theorem 1 and its Remark).

One point finger fixed at ``x`` (world); the part touches it with a boundary
feature.  The configurations in contact form the 2-D surface ``S_i = bdy(CO_i)``;
its sheets are parametrised by the orientation ``theta`` and the contact
parameter ``u``.  The potential is the centre-of-mass height.

Claims certified here
---------------------
**Edge sheet** (finger on edge ``e_j = P_j + u V_j``).  From
``R(theta)(P_j + u V_j) + d = x``:  ``h(theta, u) = x_y + g.(b - P_j - u V_j)`` with
``g = R(theta)^T e``.

1. ``dh/du = -g.V_j``, ``dh/dtheta = g'.(b - P_j - u V_j)``, ``g' = dg/dtheta``.
   The critical points are ``g = +-n^_j`` and ``u* = (b - P_j).V_j / |V_j|^2``.
   Only ``g = +n^_j`` is an equilibrium (the contact multiplier is
   ``lam = (g.n)/|n|^2``, negative for ``g = -n^``: the finger would have to pull),
   so only it is a critical point of the potential on the free space.
2. Its height is ``x_y + n_j.(b - P_j)/|n_j|`` (``n_j.(b - P_j) = cross(V_j, b - P_j)``)
   and the Hessian in ``(u, theta)`` is ``[[0, m], [m, -H]]`` with ``m = -|V_j|`` and
   ``H = h - x_y``: determinant ``-|V_j|^2 < 0``, always a saddle.
   (This holds for ``H = 0`` too; the engine skips a CM exactly on the edge
   line, a degenerate input that cannot occur for a CM strictly inside the part.)

**Vertex** (finger at vertex ``V``, adjacent inward normals ``n_a = n_{v-1}``,
``n_b = n_v``, ``turn = cross(V_{v-1}, V_v)``, ``> 0`` convex).

3. Along the vertex curve ``h(theta) = x_y + g.(b - V)``: critical iff
   ``g = +-(b - V)/|b - V|`` (CM straight above / below), height ``x_y +- |b - V|``,
   ``d^2h/dtheta^2 = -+|b - V|``: a maximum in ``theta`` if the CM is above, a
   minimum if below.  Equilibrium needs ``g`` in the cone of ``n_a, n_b``.
4. Writing ``g = alpha n_a + beta n_b`` (``alpha, beta >= 0``), sliding the contact
   off the vertex onto edge ``v`` changes the height at rate ``-alpha turn`` and
   onto edge ``v-1`` at rate ``-beta turn``: both sheets rise from a concave
   vertex and both fall from a convex one.
5. Stratified Morse index = (index along the vertex curve) + (normal index).
   At a concave vertex the free space is locally the *intersection* of the two
   sheets' sides and both sheets rise: normal index 0.  At a convex vertex it is
   the *union*; both sheets fall, the lower half-link in the normal slice has two
   components: normal index 1.  Hence: concave + CM above = saddle, concave +
   below = local minimum, convex + below = saddle, convex + above = local
   maximum -- the rule of :func:`exactgrasp.basket.single.single_finger_stances`
   (``concave != above`` are skipped).

6. On random exact polygons, ``single_finger_stances`` returns exactly the
   saddles enumerated here from first principles (feature, ``u``, exact height,
   CM above/below), with a rotation ``(c, s)`` that turns the contact's force
   direction to ``+y`` and the other finger correctly expressed in body
   coordinates.
"""
from __future__ import annotations

import random

import sympy as sp

from _common import (S, Sv, com_height, cross, d_dtheta, dot, is_zero, mpq, quadratic_sign_equal,
                     random_star_polygon, rot90, rot_apply, scale, sub, symbols_vec, unit_from_param)
from exactgrasp.basket.single import single_finger_stances

C, Sn = sp.symbols("c s", real=True)
U = sp.Symbol("u", real=True)
X = symbols_vec("x")
B = symbols_vec("b")
PJ = symbols_vec("P")


def _sheet_height(body_point):
    """h on a single-finger sheet: solve R(theta) p + d = x for d, then e.(R b + d)."""
    dx, dy = sp.symbols("dx_ dy_")
    Rp = rot_apply(C, Sn, body_point)
    sol = sp.solve([Rp[0] + dx - X[0], Rp[1] + dy - X[1]], [dx, dy], dict=True)[0]
    return com_height(B, C, Sn, (sol[dx], sol[dy]))


def _at_up(direction_unit):
    """(c, s) of the orientation with g = R^T e = direction_unit: g = (s, c)."""
    return {Sn: direction_unit[0], C: direction_unit[1]}


def test_edge_sheet_critical_points_height_and_hessian():
    a, ell = sp.Symbol("a", real=True), sp.Symbol("l", positive=True)
    tau = unit_from_param(a)
    V = scale(ell, tau)
    nhat = rot90(tau)
    n = rot90(V)
    h = _sheet_height((PJ[0] + U * V[0], PJ[1] + U * V[1]))
    g = (Sn, C)  # R^T e
    assert is_zero(h - (X[1] + dot(g, sub(sub(B, PJ), scale(U, V)))))
    hu = sp.diff(h, U)
    ht = d_dtheta(h, C, Sn)
    ustar = dot(sub(B, PJ), V) / dot(V, V)
    for sgn in (1, -1):
        at = _at_up(scale(sgn, nhat))
        assert is_zero(hu.subs(at))                        # g = +-n^ kills dh/du for every u
        sol = sp.solve(sp.together(ht.subs(at)), U)
        assert len(sol) == 1 and is_zero(sol[0] - ustar)   # dh/dtheta = 0 iff u = u*
        # multiplier of the contact force lam n = g (weight 1)
        lam = dot(scale(sgn, nhat), n) / dot(n, n)
        assert is_zero(lam - sgn / ell)                    # > 0 only for g = +n^
    at = _at_up(nhat)
    hstar = h.subs(at).subs(U, ustar)
    assert is_zero(hstar - (X[1] + dot(n, sub(B, PJ)) / ell))
    assert is_zero(dot(n, sub(B, PJ)) - cross(V, sub(B, PJ)))    # the engine's "above"
    huu = sp.diff(h, U, 2)
    hut = d_dtheta(hu, C, Sn)
    htt = d_dtheta(ht, C, Sn)
    Hs = [[huu.subs(at).subs(U, ustar), hut.subs(at).subs(U, ustar)],
          [hut.subs(at).subs(U, ustar), htt.subs(at).subs(U, ustar)]]
    assert Hs[0][0] == 0
    assert is_zero(Hs[0][1] + ell)                         # m = -|V_j| != 0
    assert is_zero(Hs[1][1] + (hstar - X[1]))              # -H
    det = Hs[0][0] * Hs[1][1] - Hs[0][1] * Hs[1][0]
    assert is_zero(det + ell ** 2)                         # < 0: a saddle, whatever H


def test_vertex_curve_and_sheet_slopes():
    V = symbols_vec("V")
    Va, Vb = symbols_vec("Va"), symbols_vec("Vb")     # edge vectors V_{v-1}, V_v
    na, nb = rot90(Va), rot90(Vb)
    turn = cross(Va, Vb)
    # along the vertex curve
    h = _sheet_height(V)
    ht = d_dtheta(h, C, Sn)
    assert is_zero(ht - dot((C, -Sn), sub(B, V)))     # g' . (b - V), g' = (c, -s)
    htt = d_dtheta(ht, C, Sn)
    assert is_zero(htt + dot((Sn, C), sub(B, V)))     # -g . (b - V)
    # critical iff g parallel to b - V:  g' is g turned by -90 degrees
    assert is_zero(dot((C, -Sn), (Sn, C)))
    r = (sp.Symbol("r", positive=True), sp.Integer(0))  # |b - V| along a unit direction (below)
    aa = sp.Symbol("a", real=True)
    u_dir = unit_from_param(aa)
    for sgn in (1, -1):
        bpt = (V[0] + r[0] * u_dir[0], V[1] + r[0] * u_dir[1])   # b = V + r u_dir
        at = _at_up(scale(sgn, u_dir))
        hb = h.subs({B[0]: bpt[0], B[1]: bpt[1]})
        assert is_zero(d_dtheta(hb, C, Sn).subs(at))
        assert is_zero(hb.subs(at) - (X[1] + sgn * r[0]))                 # height x_y +- |b - V|
        assert is_zero(d_dtheta(d_dtheta(hb, C, Sn), C, Sn).subs(at) + sgn * r[0])  # -+|b - V|
    # sheet slopes leaving the vertex, with g = alpha n_a + beta n_b
    alpha, beta = sp.symbols("alpha beta", nonnegative=True)
    g = (alpha * na[0] + beta * nb[0], alpha * na[1] + beta * nb[1])
    hb_sheet = X[1] + dot(g, sub(sub(B, V), scale(U, Vb)))      # finger on edge v at u >= 0
    ha_sheet = X[1] + dot(g, sub(B, sub(V, scale(U, Va))))      # finger on edge v-1, u = distance back
    assert is_zero(sp.diff(hb_sheet, U) + alpha * turn)
    assert is_zero(sp.diff(ha_sheet, U) + beta * turn)
    # and these sheets are the first-principles height with R^T e = g (any rotation)
    hsheet = _sheet_height((V[0] + U * Vb[0], V[1] + U * Vb[1]))
    assert is_zero(sp.diff(hsheet, U) + dot((Sn, C), Vb))


def test_morse_classification_table():
    # index = tangential (1 iff CM above) + normal (1 iff convex); saddle iff index 1.
    for concave in (True, False):
        for above in (True, False):
            index = (1 if above else 0) + (0 if concave else 1)
            engine_keeps = concave == above     # single.py: "if concave != above: continue"
            assert engine_keeps == (index == 1)


def _first_principles_saddles(P, b, x):
    """All single-finger saddle stances, enumerated from claims 1-5 (sympy numbers)."""
    out = []
    n_ = P.n
    for j in range(n_):
        Pj, Vj = Sv(P.vertex(j)), Sv(P.edge_vector(j))
        n = rot90(Vj)
        u = dot(sub(b, Pj), Vj) / dot(Vj, Vj)
        above = dot(n, sub(b, Pj))
        if 0 <= u <= 1 and above != 0:
            out.append(("edge", j, u, x[1] + above / sp.sqrt(dot(n, n)), above > 0, n))
    for v in range(n_):
        V = Sv(P.vertex(v))
        r = sub(b, V)
        if dot(r, r) == 0:
            continue
        na, nb = rot90(Sv(P.edge_vector(v - 1))), rot90(Sv(P.edge_vector(v)))
        concave = cross(Sv(P.edge_vector(v - 1)), Sv(P.edge_vector(v))) < 0
        for above in (True, False):
            up = r if above else scale(-1, r)
            al, be = sp.symbols("al_ be_")
            sol = sp.solve([al * na[0] + be * nb[0] - up[0], al * na[1] + be * nb[1] - up[1]], [al, be], dict=True)[0]
            if sol[al] < 0 or sol[be] < 0:
                continue        # not an equilibrium: e outside the vertex force cone
            index = (1 if above else 0) + (0 if concave else 1)
            if index != 1:
                continue
            dist = sp.sqrt(dot(r, r))
            out.append(("vertex", v, sp.Integer(0), x[1] + (dist if above else -dist), above, up))
    return out


def test_engine_single_finger_stances_match_first_principles():
    from exactgrasp.numbers.kernel import sign

    rng = random.Random(5)
    kinds = set()
    for trial in range(10):
        P = random_star_polygon(rng, rng.randint(4, 8))
        # the centroid, and (for a CM below convex vertices) points anywhere in a box
        b_engine = P.centroid if trial % 2 == 0 else (mpq(sp.Rational(rng.randint(-150, 150), 3)),
                                                     mpq(sp.Rational(rng.randint(-150, 150), 3)))
        x_i = (mpq(sp.Rational(rng.randint(-5, 5), 2)), mpq(sp.Rational(rng.randint(-5, 5), 2)))
        x_o = (x_i[0] + 3, x_i[1] - 1)
        b = Sv(b_engine)
        got = single_finger_stances(P, b_engine, x_i, x_o, 0)
        want = _first_principles_saddles(P, b, Sv(x_i))
        assert len(got) == len(want), (trial, got, want)
        for st, w in zip(sorted(got, key=lambda s: (s.kind, s.feature, s.cm_above)),
                         sorted(want, key=lambda w: (w[0], w[1], w[4]))):
            kind, feat, u, height, above, up = w
            assert (st.kind, st.feature, S(st.u), st.cm_above) == (kind, feat, u, above)
            assert quadratic_sign_equal(st.height, height)
            kinds.add((kind, above))
            # the rotation sends the force direction `up` to +y: R^T e = (s, c) = up/|up|
            c, s = st.rotation
            up2 = mpq(dot(up, up))
            for comp, val in ((s, up[0]), (c, up[1])):
                assert sign(comp) == sp.sign(val)
                assert sign(comp * comp * up2 - mpq(val * val)) == 0
            assert sign(c * c + s * s - 1) == 0
            # other finger in body coordinates: R (p_o - contact) = x_o - x_i
            contact = P.point(feat, mpq(u)) if kind == "edge" else P.vertex(feat)
            rel = (st.other_finger_body[0] - contact[0], st.other_finger_body[1] - contact[1])
            Rrel = (c * rel[0] - s * rel[1], s * rel[0] + c * rel[1])
            assert sign(Rrel[0] - (x_o[0] - x_i[0])) == 0 and sign(Rrel[1] - (x_o[1] - x_i[1])) == 0
    assert ("edge", True) in kinds and ("vertex", True) in kinds and ("vertex", False) in kinds
