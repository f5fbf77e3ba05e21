"""Coefficient builders for the sigma-contour inside one contact-space rectangle.

Paper section III, Eq. (1): with the fingers fixed at ``x1, x2`` (``w = x1 - x2``)
and finger ``i`` on edge ``e_j`` / ``e_k`` at affine parameters ``u1, u2``,
the part's orientation ``theta`` determines the contacts through

    [V_j, -V_k] (u1, u2)^T = R(theta)^T w - (P_j - P_k).

We write ``R(theta) = R0 R(phi)`` with ``R0`` a quarter turn (the *chart*,
chosen so the rectangle's arc avoids ``phi = pi``) and ``t = tan(phi/2)``, so
``cos phi = (1-t^2)/m``, ``sin phi = 2t/m`` with ``m = 1 + t^2``.  Then

    u_i(t)  = N_i(t) / (D m(t))                      (deg N_i <= 2)
    h(t)    = x1_y + H(t) / (D m(t)^2)               (deg H <= 4)
    h'(t)   = Q(t) / (D m(t)^3),  Q = H' m - 4 t H   (deg Q <= 4)
    lam_i(t)= L_i(t) / (m(t) cross(n_j, n_k))         (deg L_i <= 2)

where ``D = cross(V_k, V_j)``, ``h`` is the centre-of-mass height and
``lam`` the multipliers on the (non-unit) inward normals that balance the
force part of gravity.  The roots of ``Q`` are exactly the stationary points
of the height along the arc, i.e. the edge-edge equilibria (with feasible
``lam >= 0``); ``proofs/proof_contour_equilibrium.py`` checks these identities
symbolically against a derivation from the rigid-motion constraints.

The builders are generic over the coefficient field (rationals or floats).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Tuple

from ..geometry.vector import Vec, cross, sub
from ..numbers import Rational
from ..numbers.upoly import Poly, padd, pderiv, pmul, pscale, psub, trim

# The quarter-turn charts R0 = rot(q * 90 deg): cos and sin, exact integers.
QUARTER = ((1, 0), (0, 1), (-1, 0), (0, -1))


def quarter_inverse_apply(q: int, v: Vec) -> Vec:
    """``R0^T v`` for the quarter turn ``R0 = rot(q * 90 deg)``.

    Examples
    --------
    >>> quarter_inverse_apply(1, (0, 1))
    (1, 0)
    """
    # Selection and negation only: on balls a multiplication by 0 or 1 is still an
    # interval operation with a recipe node, and this runs at every contour vertex.
    q %= 4
    x, y = v
    if q == 0:
        return (x, y)
    if q == 1:
        return (y, -x)
    if q == 2:
        return (-x, -y)
    return (-y, x)


def rotated_inverse_numerator(v: Vec) -> Tuple[Poly, Poly]:
    """Numerators of ``R(phi)^T v`` (common denominator ``m = 1 + t^2``).

    ``R(phi)^T v = ((1-t^2) v_x + 2t v_y, -2t v_x + (1-t^2) v_y) / m``.

    Examples
    --------
    >>> rotated_inverse_numerator((1, 0))
    ([1, 0, -1], [0, -2])
    """
    vx, vy = v
    return (trim([vx, 2 * vy, -vx]), trim([vy, -2 * vx, -vy]))


M_POLY = [1, 0, 1]  # m(t) = 1 + t^2


@dataclass(frozen=True, init=False)
class ArcPolynomials:
    """All polynomials of the sigma0-contour in rectangle ``R_jk`` for one chart.

    Attributes
    ----------
    D : field element
        ``cross(V_k, V_j)``; nonzero (parallel pairs are handled by
        :mod:`exactgrasp.contact.linear`).
    N1, N2 : Poly
        ``u_i(t) = N_i(t) / (D m(t))``.
    H : Poly
        ``h(t) = x1_y + H(t) / (D m(t)^2)``.
    Q : Poly
        ``h'(t) = Q(t) / (D m(t)^3)``.
    L1, L2 : Poly
        ``lam_i(t) = L_i(t) / (m(t) Dn)`` with ``Dn = cross(n_j, n_k)``.
    Dn : field element
    G : tuple of Poly
        Numerators of the body-frame up direction ``g(t) = R(theta)^T e``.
    """

    j: int
    k: int
    chart: int
    D: Any
    Dn: Any
    N1: Poly
    N2: Poly
    H: Poly
    Q: Poly
    L1: Poly
    L2: Poly
    G: Tuple[Poly, Poly]
    x1_y: Any

    def __init__(self, j: int, k: int, chart: int, D: Any, Dn: Any, N1: Poly, N2: Poly, H: Poly, Q: Poly,
                 L1: Poly, L2: Poly, G: Tuple[Poly, Poly], x1_y: Any) -> None:
        # The fields written into the instance dict: a frozen dataclass's generated __init__
        # sets each of the thirteen through object.__setattr__ (one arc per rectangle crossed).
        self.__dict__.update(j=j, k=k, chart=chart, D=D, Dn=Dn, N1=N1, N2=N2, H=H, Q=Q, L1=L1, L2=L2, G=G,
                             x1_y=x1_y)

    def exit_polynomial(self, finger: int, value: int) -> Poly:
        """``N_i(t) - value * D m(t)``: zero where finger ``i`` reaches ``u = value``."""
        n = self.N1 if finger == 0 else self.N2
        return psub(n, pscale(value * self.D, M_POLY))


def arc_polynomials(P_j: Vec, V_j: Vec, P_k: Vec, V_k: Vec, w: Vec, com: Vec, x1_y: Any,
                    chart: int = 0, j: int = -1, k: int = -1) -> ArcPolynomials:
    """Build :class:`ArcPolynomials` for edges ``(P_j, V_j)``, ``(P_k, V_k)``.

    Parameters
    ----------
    P_j, V_j, P_k, V_k : vectors
        Start vertex and edge vector (body frame) of the two edges.
    w : vector
        ``x1 - x2`` in the world frame (fixed fingers).
    com : vector
        Centre of mass in the body frame.
    x1_y : field element
        Height of finger 1.
    chart : int
        Quarter-turn index ``q``; the orientation is ``theta = q pi/2 + phi``.

    Examples
    --------
    Two edges of the unit square's bottom-left corner, fingers a unit apart:

    >>> from exactgrasp.numbers import Rational as Q
    >>> a = arc_polynomials((Q(0), Q(0)), (Q(1), Q(0)), (Q(0), Q(1)), (Q(0), Q(-1)),
    ...                     (Q(1), Q(-1)), (Q(1, 2), Q(1, 2)), Q(0))
    >>> a.D, a.N1, a.N2
    (mpq(1,1), [mpq(1,1), mpq(-2,1), mpq(-1,1)], [mpq(0,1), mpq(-2,1), mpq(2,1)])
    """
    q = _MPQ  # the rational builder's test, unrolled: it runs once per rectangle crossed
    if (type(P_j[0]) is q and type(P_j[1]) is q and type(V_j[0]) is q and type(V_j[1]) is q
            and type(P_k[0]) is q and type(P_k[1]) is q and type(V_k[0]) is q and type(V_k[1]) is q
            and type(w[0]) is q and type(w[1]) is q and type(com[0]) is q and type(com[1]) is q):
        return _rational_arc(P_j, V_j, P_k, V_k, w, com, x1_y, chart, j, k)
    wq = quarter_inverse_apply(chart, w)
    eq = quarter_inverse_apply(chart, (0 * w[0], 0 * w[0] + 1))
    rw = rotated_inverse_numerator(wq)
    delta = sub(P_j, P_k)
    rhs = (psub(rw[0], pscale(delta[0], M_POLY)), psub(rw[1], pscale(delta[1], M_POLY)))
    D = cross(V_k, V_j)
    # Cramer on [V_j, -V_k]: u1 = cross(rhs, -V_k)/D, u2 = cross(V_j, rhs)/D.
    N1 = psub(pscale(-V_k[1], rhs[0]), pscale(-V_k[0], rhs[1]))
    N2 = psub(pscale(V_j[0], rhs[1]), pscale(V_j[1], rhs[0]))
    G = rotated_inverse_numerator(eq)
    rel = sub(com, P_j)
    g_dot_rel = padd(pscale(rel[0], G[0]), pscale(rel[1], G[1]))
    g_dot_v = padd(pscale(V_j[0], G[0]), pscale(V_j[1], G[1]))
    H = psub(pmul(pscale(D, g_dot_rel), M_POLY), pmul(g_dot_v, N1))
    # deg Q <= 4: the t^5 terms of H' m and 4 t H cancel identically
    # (proofs/proof_contour_equilibrium.py); dropping the term by construction
    # keeps a ball-valued t^5 coefficient from posing as an uncertain zero.
    Q = psub(pmul(pderiv(H), M_POLY), pmul([0, 4], H))[:5]
    n_j = (-V_j[1], V_j[0])
    n_k = (-V_k[1], V_k[0])
    Dn = cross(n_j, n_k)
    L1 = psub(pscale(n_k[1], G[0]), pscale(n_k[0], G[1]))
    L2 = psub(pscale(n_j[0], G[1]), pscale(n_j[1], G[0]))
    return ArcPolynomials(j, k, chart, D, Dn, trim(N1), trim(N2), trim(H), trim(Q),
                          trim(L1), trim(L2), (trim(G[0]), trim(G[1])), x1_y)


_MPQ = type(Rational(0))


def _rational_arc(P_j, V_j, P_k, V_k, w, com, x1_y, chart, j, k) -> ArcPolynomials:
    """:func:`arc_polynomials` on rational input, with the products expanded by hand.

    The same polynomials coefficient for coefficient (exact arithmetic does not depend on
    the order of the operations; ``tests/test_contour.py`` compares the two builders): the
    general builder's list operations cost more than the arithmetic on a contour walk.  The
    chart's up direction ``(ex, ey)`` is a unit axis vector, so ``g`` and the rows of
    ``L_i`` are selections and negations of coordinates (``g . x = (x . e, 2 x x e, -x . e)``
    up to the chart's signs), ``Dn = -D`` and ``L2 = -(g . V_j)``: eight rational products
    remain (the height's), besides the contour's own fourteen.
    """
    a, b = quarter_inverse_apply(chart, w)
    ex, ey = quarter_inverse_apply(chart, (0, 1))  # the body-frame up direction's chart image
    dx, dy = P_j[0] - P_k[0], P_j[1] - P_k[1]
    vjx, vjy = V_j
    vkx, vky = V_k
    # rhs = R(phi)^T (R0^T w) - delta m(t): coefficients of 1, t, t^2.
    r00, r01, r02 = a - dx, 2 * b, -a - dx
    r10, r11, r12 = b - dy, -2 * a, -b - dy
    D = vkx * vjy - vky * vjx
    N1 = _trimmed([vkx * r10 - vky * r00, vkx * r11 - vky * r01, vkx * r12 - vky * r02])
    N2 = _trimmed([vjx * r10 - vjy * r00, vjx * r11 - vjy * r01, vjx * r12 - vjy * r02])
    # g . x = (x0 ex + x1 ey) (1 - t^2) + 2 (x0 ey - x1 ex) t, for x = com - P_j, V_j, V_k.
    g, hh = _along(com[0] - P_j[0], com[1] - P_j[1], ex, ey)
    p, ss = _along(vjx, vjy, ex, ey)
    lk, mk = _along(vkx, vky, ex, ey)
    n0, n1, n2 = (N1 + [0, 0, 0])[:3]
    # H = D (g . rel) m - (g . V_j) N1, with (g . rel) m = (g, 2hh, 0, 2hh, -g) (g - g = 0).
    A, B = D * g, D * hh
    P0, P1, P2 = p * n0, p * n1, p * n2
    S0, S1, S2 = ss * n0, ss * n1, ss * n2
    H0 = A - P0
    H1 = 2 * B - (P1 + 2 * S0)
    H2 = -(P2 + 2 * S1 - P0)
    H3 = 2 * B - (2 * S2 - P1)
    H4 = -A + P2
    # Q = H' m - 4 t H, truncated to degree 4 (the t^5 terms cancel identically).
    Q = _trimmed([H1, 2 * H2 - 4 * H0, 3 * H3 - 3 * H1, 4 * H4 - 2 * H2, -H3])
    H = _trimmed([H0, H1, H2, H3, H4])
    L1 = _trimmed([lk, 2 * mk, -lk])
    L2 = _trimmed([-p, -2 * ss, p])
    G = (_trimmed([ex, 2 * ey, -ex]), _trimmed([ey, -2 * ex, -ey]))
    return ArcPolynomials(j, k, chart, D, -D, N1, N2, H, Q, L1, L2, G, x1_y)


def _along(x, y, ex, ey):
    """``(x ex + y ey, x ey - y ex)`` for a unit axis vector ``(ex, ey)`` (selection and negation)."""
    if ex == 0:
        return (y, x) if ey > 0 else (-y, -x)
    return (x, -y) if ex > 0 else (-x, y)


def _trimmed(q: list) -> list:
    while q and q[-1] == 0:
        q.pop()
    return q
