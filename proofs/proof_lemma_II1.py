"""Lemma II.1: edge-edge equilibrium stances form straight segments in each contact-space rectangle.

Paper section II, Lemma II.1 (with the wrench of gravity ``-grad U = -(e, R b x e)``).
At the part's fixed pose (body frame = world frame), finger 1 on edge ``j`` at
``c1 = P_j + u1 V_j`` and finger 2 on edge ``k`` at ``c2 = P_k + u2 V_k`` push along
the inward normals ``n = rot90(V)`` (non-unit) with multipliers ``lam_i >= 0``;
the weight is normalised to 1.

Claims certified here
---------------------
1. **Force part.**  ``lam1 n_j + lam2 n_k = e`` has the unique solution
   ``lam1 = cross(e, n_k)/Dn``, ``lam2 = cross(n_j, e)/Dn`` (``Dn = cross(n_j, n_k) != 0``);
   it does not depend on ``(u1, u2)``, so feasibility ``lam >= 0`` is decided
   per rectangle.
2. **Moment part.**  Zero net moment, ``sum (c_i - b) x (lam_i n_i) = 0`` (from
   zero net moment about the origin together with the force part), is the
   *affine* equation ``alpha u1 + beta u2 = gamma`` with
   ``alpha = lam1 |V_j|^2``, ``beta = lam2 |V_k|^2``,
   ``gamma = -(lam1 (P_j - b) x n_j + lam2 (P_k - b) x n_k)``,
   exactly the coefficients used by :func:`exactgrasp.statics.layout._edge_edge`.
   Its solution set in ``[0, 1]^2`` is a segment (possibly a point or empty);
   the arclength ``s_i`` is affine in ``u_i``, so in ``U`` the stances form
   piecewise linear curves (Lemma II.1).
3. Lemma II.2's ``L`` (:func:`~exactgrasp.mechanics.stability.lemma_II2_value`) is
   affine in ``(u1, u2)``, so along a segment it changes sign at most once and
   the engine's single exact split point is correct.
4. On random exact polygons, for every ordered pair of edges, the pieces
   returned by ``_edge_edge`` are exactly the clipped segment computed here
   independently (endpoints, multipliers, exact equilibrium at every endpoint)
   and each piece's stability is the sign of ``L`` on it.  A piece with a zero
   multiplier (one finger on an upward horizontal edge carrying the load) is
   ``unstable``: the loaded finger alone is at an edge stance, a nondegenerate
   saddle of the height on its contact surface (``proof_single_finger.py``),
   whose descent directions come in opposite pairs; along one of each pair
   the unloaded finger's gap opens to first order (generically), so the height
   decreases inside the free space.
"""
from __future__ import annotations

import random

import sympy as sp

from _common import (E_UP, S, Sv, cross, dot, is_zero, random_star_polygon, rot90, sub, symbols_vec)
from exactgrasp.statics.layout import _edge_edge
from exactgrasp.mechanics.stability import lemma_II2_value

Pj, Vj, Pk, Vk, B = (symbols_vec(n) for n in ("Pj", "Vj", "Pk", "Vk", "b"))
U1, U2 = sp.symbols("u1 u2", real=True)
NJ, NK = rot90(Vj), rot90(Vk)


def _force_part(nj, nk):
    l1, l2 = sp.symbols("l1_ l2_")
    sol = sp.solve([l1 * nj[0] + l2 * nk[0] - E_UP[0], l1 * nj[1] + l2 * nk[1] - E_UP[1]], [l1, l2], dict=True)
    assert len(sol) == 1
    return sol[0][l1], sol[0][l2]


def test_force_part_has_unique_multipliers():
    lam1, lam2 = _force_part(NJ, NK)
    dn = cross(NJ, NK)
    assert is_zero(lam1 - cross(E_UP, NK) / dn) and is_zero(lam2 - cross(NJ, E_UP) / dn)
    assert not lam1.has(U1) and not lam2.has(U2)


def test_moment_part_is_affine_with_the_engine_coefficients():
    lam1, lam2 = _force_part(NJ, NK)
    c1 = (Pj[0] + U1 * Vj[0], Pj[1] + U1 * Vj[1])
    c2 = (Pk[0] + U2 * Vk[0], Pk[1] + U2 * Vk[1])
    f1 = (lam1 * NJ[0], lam1 * NJ[1])
    f2 = (lam2 * NK[0], lam2 * NK[1])
    gravity = (0, -1)
    # net moment about the world origin of both contact forces and the weight at b
    net = cross(c1, f1) + cross(c2, f2) + cross(B, gravity)
    # with the force part, this is the moment about the centre of mass
    about_cm = cross(sub(c1, B), f1) + cross(sub(c2, B), f2)
    assert is_zero(net - about_cm)
    alpha = lam1 * dot(Vj, Vj)
    beta = lam2 * dot(Vk, Vk)
    gamma = -(lam1 * cross(sub(Pj, B), NJ) + lam2 * cross(sub(Pk, B), NK))
    assert is_zero(about_cm - (alpha * U1 + beta * U2 - gamma))


def test_lemma_value_is_affine_in_contact_parameters():
    lam1, lam2 = _force_part(NJ, NK)
    c1 = (Pj[0] + U1 * Vj[0], Pj[1] + U1 * Vj[1])
    c2 = (Pk[0] + U2 * Vk[0], Pk[1] + U2 * Vk[1])
    L = sp.cancel(sp.together(lemma_II2_value(c1, NJ, c2, NK, lam1, lam2, B)))
    for a, b in ((U1, U1), (U1, U2), (U2, U2)):
        assert is_zero(sp.diff(L, a, b))


# --------------------------------------------------------------------------- random instances
def _independent_segment(Pj_, Vj_, Pk_, Vk_, b, lam1, lam2):
    """The set {alpha u1 + beta u2 = gamma} cut to [0, 1]^2, from the raw wrench equations."""
    u1, u2 = sp.symbols("uu1 uu2")
    c1 = (Pj_[0] + u1 * Vj_[0], Pj_[1] + u1 * Vj_[1])
    c2 = (Pk_[0] + u2 * Vk_[0], Pk_[1] + u2 * Vk_[1])
    nj, nk = rot90(Vj_), rot90(Vk_)
    moment = sp.expand(lam1 * cross(sub(c1, b), nj) + lam2 * cross(sub(c2, b), nk))
    pts = set()
    for var, other in ((u1, u2), (u2, u1)):
        for val in (0, 1):
            eq = moment.subs(var, val)
            if eq.has(other):
                o = sp.solve(eq, other)[0]
                if 0 <= o <= 1:
                    pts.add((sp.Integer(val), o) if var == u1 else (o, sp.Integer(val)))
            elif eq == 0:  # the whole side
                for ov in (0, 1):
                    pts.add((sp.Integer(val), sp.Integer(ov)) if var == u1 else (sp.Integer(ov), sp.Integer(val)))
    if not pts:
        return None
    return min(pts), max(pts), moment, (u1, u2)


def _lemma_independent(c1, nj, c2, nk, lam1, lam2, b):
    """Lemma II.2 from its definition: p = c_i + rho~_i n~_i, lam^ rho^ = lam~ rho~ |n~|^2."""
    r1, r2 = sp.symbols("r1_ r2_")
    sol = sp.solve([c1[0] + r1 * nj[0] - c2[0] - r2 * nk[0], c1[1] + r1 * nj[1] - c2[1] - r2 * nk[1]], [r1, r2],
                   dict=True)[0]
    p_y = c1[1] + sol[r1] * nj[1]
    return -lam1 * sol[r1] * dot(nj, nj) - lam2 * sol[r2] * dot(nk, nk) + (b[1] - p_y)


def test_edge_edge_pieces_match_independent_derivation():
    from exactgrasp.geometry.polygon import Polygon

    rng = random.Random(11)
    nonempty = 0
    splits = 0
    zero_multiplier = 0
    polygons = [random_star_polygon(rng, rng.randint(4, 7)) for _ in range(5)]
    # fixed parts with horizontal edges (a zero multiplier: one finger carries the load)
    polygons += [Polygon.from_vertices([(0, 0), (4, 0), (4, 2), (0, 2)]),
                 Polygon.from_vertices([(0, 0), (6, 0), (5, 3), (3, 1), (1, 3)])]
    for P in polygons:
        for b_engine in (P.centroid, P.vertex(0)):
            b = Sv(b_engine)
            for j in range(P.n):
                for k in range(P.n):
                    if j == k:
                        continue
                    pieces = _edge_edge(P, b_engine, j, k)
                    Pj_, Vj_ = Sv(P.vertex(j)), Sv(P.edge_vector(j))
                    Pk_, Vk_ = Sv(P.vertex(k)), Sv(P.edge_vector(k))
                    nj, nk = rot90(Vj_), rot90(Vk_)
                    if cross(nj, nk) == 0:
                        assert pieces == []
                        continue
                    lam1, lam2 = _force_part(nj, nk)
                    if lam1 < 0 or lam2 < 0:
                        assert pieces == []
                        continue
                    seg = _independent_segment(Pj_, Vj_, Pk_, Vk_, b, lam1, lam2)
                    if seg is None:
                        assert pieces == []
                        continue
                    A, Bp, moment, (u1, u2) = seg
                    assert pieces, (j, k)
                    nonempty += 1
                    ends = [((S(p.start[0][1]), S(p.start[1][1])), (S(p.end[0][1]), S(p.end[1][1]))) for p in pieces]
                    assert {ends[0][0], ends[-1][1]} == {A, Bp}
                    for e0, e1 in zip(ends, ends[1:]):
                        assert e0[1] == e1[0]  # consecutive pieces
                    for p, (s0, s1) in zip(pieces, ends):
                        assert p.features == (("edge", j), ("edge", k)) and p.kind == "edge-edge"
                        assert (S(p.multipliers[0]), S(p.multipliers[1])) == (lam1, lam2)
                        for pt in (s0, s1):
                            assert 0 <= pt[0] <= 1 and 0 <= pt[1] <= 1
                            assert moment.subs({u1: pt[0], u2: pt[1]}) == 0   # exact equilibrium
                        mid = ((s0[0] + s1[0]) / 2, (s0[1] + s1[1]) / 2)
                        c1 = (Pj_[0] + mid[0] * Vj_[0], Pj_[1] + mid[0] * Vj_[1])
                        c2 = (Pk_[0] + mid[1] * Vk_[0], Pk_[1] + mid[1] * Vk_[1])
                        L = _lemma_independent(c1, nj, c2, nk, lam1, lam2, b)
                        if lam1 == 0 or lam2 == 0:
                            expected = "unstable"
                            zero_multiplier += 1
                        else:
                            expected = "basket" if L < 0 else ("unstable" if L > 0 else "degenerate")
                        assert p.stability == expected, (j, k, p, L)
                        if p.stability == "degenerate" and s0 == s1:
                            splits += 1
    assert nonempty >= 30 and splits >= 5 and zero_multiplier >= 2
