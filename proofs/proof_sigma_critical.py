"""Critical points of the inter-finger distance sigma on contact space (paper section V, drop-off).

Paper section V: the critical drop-off opening is the lowest saddle of
``sigma(s1, s2) = |p(s1) - p(s2)|`` on ``U`` retracting to the basket grasp, and
such saddles are frictionless two-finger equilibrium grasps; they lie on the
bounding lines of the rectangles, at most one per bounding-line segment
(Allen).  The engine has no drop-off module yet; the claims are certified
against the standalone reference :mod:`_dropoff_reference` (``proofs/``), which a
future engine module should be compared to.

Claims certified here
---------------------
1. **Rectangle interior, non-parallel edges.**  ``sigma^2(u1, u2)`` is a quadratic
   with constant Hessian of determinant ``4 cross(V_j, V_k)^2 > 0`` (positive
   definite), whose gradient vanishes only at the intersection of the two edge
   lines, where ``sigma = 0``.  Since ``grad sigma = grad sigma^2 / (2 sigma)``
   where ``sigma > 0``, sigma has a critical point in the open rectangle only if
   the two (distinct) edges cross -- impossible for a simple polygon (checked
   on random simple polygons, convex and not).
2. **Parallel edges** ``V_k = mu V_j``: ``sigma^2`` depends on ``u1 - mu u2`` only; its
   critical set is the segment ``u1 - mu u2 = s* = -(P_j - P_k).V_j/|V_j|^2``, at
   ``sigma^2 = cross(P_j - P_k, V_j)^2/|V_j|^2`` (a degenerate family of
   antipodal grasps; the same edge gives the diagonal, ``sigma = 0``).
3. **Bounding line** (finger 1 at vertex ``V``, finger 2 on edge ``k``):
   ``sigma^2(u) = |V - P_k - u V_k|^2`` is strictly convex (second derivative
   ``2|V_k|^2``) with the single critical point ``u* = (V - P_k).V_k/|V_k|^2``, the
   foot ``p`` of the perpendicular, where ``V - p`` is parallel to ``n_k``.  The
   one-sided transverse derivatives of ``sigma^2/2`` are ``(V - p).a_next`` (finger 1
   onto edge ``j``) and ``-(V - p).a_prev`` (onto edge ``j-1``); sigma has a saddle
   there iff both are negative, a local minimum iff both are positive, and no
   critical point if they differ in sign.  Checked against an exact sampling of
   the sign of ``sigma^2 - sigma^2(p)`` on a small ring around the point in ``U``
   (number of components of the lower half-link: 2 = saddle, 0 = minimum,
   1 = regular).  Rectangle corners (both fingers at vertices) likewise by the
   four one-sided slopes in cyclic order.
4. **Saddles and equilibria.**  At a bounding-line saddle at a convex vertex,
   the configuration is a frictionless two-finger (squeezing) equilibrium --
   opposite forces along the inter-finger line, finger 2 along ``n_k``, finger 1
   inside the vertex force cone -- iff ``(V - p).n_k > 0``.  (A future drop-off
   module must check this side condition: a sigma-saddle with ``V`` behind edge
   ``k``'s line is not an equilibrium.)
"""
from __future__ import annotations

import random

import sympy as sp

import _dropoff_reference as ref
from _common import Sv, cross, dot, is_zero, random_star_polygon, rot90, sub, symbols_vec

Pj, Vj, Pk, Vk, V = (symbols_vec(n) for n in ("Pj", "Vj", "Pk", "Vk", "V"))
U1, U2, U = sp.symbols("u1 u2 u", real=True)


def test_interior_sigma2_positive_definite_with_minimiser_at_line_intersection():
    s2 = sp.expand(ref.sigma2(Pj, Vj, Pk, Vk, U1, U2))
    diff = (Pj[0] + U1 * Vj[0] - Pk[0] - U2 * Vk[0], Pj[1] + U1 * Vj[1] - Pk[1] - U2 * Vk[1])
    assert sp.expand(s2 - dot(diff, diff)) == 0
    Hs = sp.hessian(s2, (U1, U2))
    assert (Hs - sp.Matrix(ref.sigma2_hessian(Vj, Vk))).expand() == sp.zeros(2, 2)
    assert sp.expand(Hs.det() - 4 * cross(Vj, Vk) ** 2) == 0
    grad = [sp.diff(s2, U1), sp.diff(s2, U2)]
    sol = sp.solve(grad, [U1, U2], dict=True)
    assert len(sol) == 1                                  # unique critical point (D != 0)
    cs = ref.rectangle_critical_set(Pj, Vj, Pk, Vk)
    assert cs["kind"] == "point"
    assert is_zero(sol[0][U1] - cs["u"][0]) and is_zero(sol[0][U2] - cs["u"][1])
    assert is_zero(s2.subs(sol[0]))                       # sigma = 0 there: the lines meet


def test_no_interior_critical_point_on_simple_polygons():
    from exactgrasp.geometry.polygon import Polygon

    rng = random.Random(3)
    polys = [random_star_polygon(rng, rng.randint(4, 9)) for _ in range(8)]
    polys.append(Polygon.from_vertices([(-3, 0), (-2, 0), (-2, 3), (2, 3), (2, 0), (3, 0), (3, 4), (-3, 4)]))
    counted = 0
    for P in polys:
        for j in range(P.n):
            for k in range(P.n):
                if j == k:
                    continue
                cs = ref.rectangle_critical_set(Sv(P.vertex(j)), Sv(P.edge_vector(j)),
                                                Sv(P.vertex(k)), Sv(P.edge_vector(k)))
                if cs["kind"] == "point":
                    assert not cs["in_open_square"]
                    counted += 1
                else:
                    # collinear edges (sigma = 0 on the critical line) never overlap: the
                    # line u1 - mu u2 = s* then misses the open square
                    vals = [0, 1, -cs["mu"], 1 - cs["mu"]]
                    meets = min(vals) < cs["s"] < max(vals)
                    assert cs["sigma2"] > 0 or not meets
    assert counted > 100


def test_parallel_edges_critical_line():
    mu, tau = sp.symbols("mu tau", real=True)
    Vkp = (mu * Vj[0], mu * Vj[1])
    s2 = sp.expand(ref.sigma2(Pj, Vj, Pk, Vkp, U1, U2))
    assert sp.expand(s2.subs({U1: U1 + mu * tau, U2: U2 + tau}, simultaneous=True) - s2) == 0
    cs = ref.rectangle_critical_set(Pj, Vj, Pk, Vkp)
    assert cs["kind"] == "line" and is_zero(cs["mu"] - mu)
    sv = sp.Symbol("sv")
    delta = sub(Pj, Pk)
    along = (delta[0] + sv * Vj[0], delta[1] + sv * Vj[1])     # p1 - p2 with sv = u1 - mu u2
    g = sp.diff(dot(along, along), sv)
    sol = sp.solve(g, sv)
    assert len(sol) == 1 and is_zero(sol[0] - cs["s"])
    assert is_zero(cs["sigma2"] - cross(delta, Vj) ** 2 / dot(Vj, Vj))
    # on the critical line both partial derivatives of sigma^2 vanish
    on = {U1: cs["s"] + mu * U2}
    assert is_zero(sp.diff(s2, U1).subs(on)) and is_zero(sp.diff(s2, U2).subs(on))


def test_bounding_line_foot_and_transverse_slopes():
    f = sp.expand((V[0] - Pk[0] - U * Vk[0]) ** 2 + (V[1] - Pk[1] - U * Vk[1]) ** 2)
    assert sp.expand(sp.diff(f, U, 2) - 2 * dot(Vk, Vk)) == 0
    sol = sp.solve(sp.diff(f, U), U)
    ustar = dot(sub(V, Pk), Vk) / dot(Vk, Vk)
    assert len(sol) == 1 and is_zero(sol[0] - ustar)
    p = (Pk[0] + ustar * Vk[0], Pk[1] + ustar * Vk[1])
    d = sub(V, p)
    assert is_zero(dot(d, Vk)) and is_zero(cross(d, rot90(Vk)))   # V - p parallel to n_k
    a_prev, a_next, eps = symbols_vec("ap"), symbols_vec("an"), sp.Symbol("eps")
    for a, sgn, idx in ((a_next, 1, 0), (a_prev, -1, 1)):
        moved = (V[0] + sgn * eps * a[0] - p[0], V[1] + sgn * eps * a[1] - p[1])
        slope = sp.diff(dot(moved, moved), eps).subs(eps, 0) / 2
        # compare with the reference (evaluated on symbols through the generic code path)
        assert is_zero(slope - (sgn * dot(d, a)))
    # the reference's slopes have exactly this form on a numeric instance
    res = ref.vertex_edge_critical((sp.Integer(1), sp.Integer(2)), (sp.Integer(1), sp.Integer(-1)),
                                   (sp.Integer(1), sp.Integer(1)), (sp.Integer(0), sp.Integer(0)),
                                   (sp.Integer(3), sp.Integer(0)))
    assert res["u"] == sp.Rational(1, 3) and res["slopes"] == (2, 2) and res["type"] == "min"


# --------------------------------------------------------------------------- exact local sampling
def _ring(rho, N):
    """Points of the square ring max(|e1|, |e2|) = rho in counter-clockwise order."""
    pts = []
    steps = [sp.Rational(i, N) for i in range(-N, N)]
    pts += [(rho, rho * s) for s in steps]          # right side, upwards
    pts += [(-rho * s, rho) for s in steps]         # top, leftwards
    pts += [(-rho, -rho * s) for s in steps]        # left, downwards
    pts += [(rho * s, -rho) for s in steps]         # bottom, rightwards
    return pts


def _lower_components(values):
    neg = [v < 0 for v in values]
    if all(neg):
        return "all"
    if any(v == 0 for v in values):
        return None
    n = len(neg)
    return sum(1 for i in range(n) if neg[i] and not neg[i - 1])


def _along(base, a_next, a_prev, e):
    a = a_next if e >= 0 else a_prev
    return (base[0] + e * a[0], base[1] + e * a[1])


def _rho(slopes, vecs):
    m = min(abs(s) for s in slopes)
    k = sum(dot(v, v) for v in vecs)
    return min(sp.Rational(1, 8), m / (8 * k))


def test_bounding_line_and_corner_types_by_exact_local_sampling():
    rng = random.Random(17)
    seen = {}
    for _ in range(4):
        P = random_star_polygon(rng, rng.randint(5, 8))
        n = P.n
        for v in range(n):
            Vv = Sv(P.vertex(v))
            a_prev, a_next = Sv(P.edge_vector(v - 1)), Sv(P.edge_vector(v))
            for k in range(n):
                Pk_, Vk_ = Sv(P.vertex(k)), Sv(P.edge_vector(k))
                res = ref.vertex_edge_critical(Vv, a_prev, a_next, Pk_, Vk_)
                if res is None or res["type"] == "degenerate":
                    continue
                u0, f0 = res["u"], res["sigma2"]
                rho = min(_rho(res["slopes"], (a_prev, a_next, Vk_)), u0 / 2, (1 - u0) / 2)
                vals = []
                for e1, e2 in _ring(rho, 8):
                    p1 = _along(Vv, a_next, a_prev, e1)
                    p2 = (Pk_[0] + (u0 + e2) * Vk_[0], Pk_[1] + (u0 + e2) * Vk_[1])
                    vals.append(dot(sub(p1, p2), sub(p1, p2)) - f0)
                comps = _lower_components(vals)
                assert comps == {"saddle": 2, "min": 0, "regular": 1}[res["type"]], (res, comps)
                seen[res["type"]] = seen.get(res["type"], 0) + 1
            for w in range(n):
                if w == v:
                    continue
                W = Sv(P.vertex(w))
                b_prev, b_next = Sv(P.edge_vector(w - 1)), Sv(P.edge_vector(w))
                typ = ref.vertex_vertex_type(Vv, a_prev, a_next, W, b_prev, b_next)
                if typ == "degenerate":
                    continue
                d = sub(Vv, W)
                slopes = (dot(d, a_next), dot(d, b_next), dot(d, a_prev), dot(d, b_prev))
                rho = _rho(slopes, (a_prev, a_next, b_prev, b_next))
                f0 = dot(d, d)
                vals = []
                for e1, e2 in _ring(rho, 8):
                    p1 = _along(Vv, a_next, a_prev, e1)
                    p2 = _along(W, b_next, b_prev, e2)
                    vals.append(dot(sub(p1, p2), sub(p1, p2)) - f0)
                comps = _lower_components(vals)
                assert comps == {"saddle": 2, "min": 0, "max": "all", "regular": 1}[typ], (typ, comps)
                seen["corner-" + typ] = seen.get("corner-" + typ, 0) + 1
    assert seen.get("saddle", 0) >= 3 and seen.get("min", 0) >= 1 and seen.get("regular", 0) >= 3
    assert seen.get("corner-saddle", 0) >= 1 and seen.get("corner-regular", 0) >= 3


def test_saddles_are_frictionless_equilibria_iff_vertex_in_front_of_edge():
    rng = random.Random(29)
    both = set()
    for _ in range(10):
        P = random_star_polygon(rng, rng.randint(5, 9))
        for v in range(P.n):
            if cross(Sv(P.edge_vector(v - 1)), Sv(P.edge_vector(v))) <= 0:
                continue  # convex vertices
            Vv = Sv(P.vertex(v))
            a_prev, a_next = Sv(P.edge_vector(v - 1)), Sv(P.edge_vector(v))
            for k in range(P.n):
                Pk_, Vk_ = Sv(P.vertex(k)), Sv(P.edge_vector(k))
                res = ref.vertex_edge_critical(Vv, a_prev, a_next, Pk_, Vk_)
                if res is None or res["type"] != "saddle":
                    continue
                front = dot(sub(Vv, res["foot"]), rot90(Vk_)) > 0
                eq = ref.vertex_edge_is_frictionless_equilibrium(Vv, a_prev, a_next, Pk_, Vk_, res["u"])
                assert eq == front
                both.add(front)
    assert True in both
