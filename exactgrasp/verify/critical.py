"""The checker's own enumeration of the escape candidates: critical values of the height.

``proofs/escape_critical_values.md`` (sections 2 and 3) shows that the escape level ``c*`` of a
basket grasp is a value at which two components of a sublevel set of the height ``U`` of the
centre of mass merge, and that every such value is one of finitely many *candidates*, one
family per stratum of the free space (which finger touches which feature).  When boxes prove
``lower < c* <= upper`` and exactly one candidate lies in ``(lower, upper]``, that candidate is
``c*``.  :func:`critical_levels` lists the candidates in a window, written from that file and
first principles, *not* from the engine's enumeration (``exactgrasp.basket.critical``), and with
different formulations where there is a choice:

* two fingers on two edges: Lagrange conditions in the contact parameters ``(u1, u2)``.  The
  constraint ``G = |p1 - p2|^2 - sigma0^2`` and the height ``U`` are quadrics in ``(u1, u2)``
  (the rotation turning ``w = p1 - p2`` to ``d = x1 - x2`` has ``cos = w.d / sigma0^2``,
  ``sin = (w x d) / sigma0^2``, polynomial in ``w``), the stationary points are
  ``G = 0 = J = U_1 G_2 - U_2 G_1``; eliminating ``u2^2`` leaves ``u2`` a rational function of
  ``u1`` and a quartic in ``u1`` (the engine parametrises by the half-angle instead);
* every other quantity (``u2``, the multipliers, the second derivative along the curve, the
  height) is then a polynomial sign or a rational function at one algebraic ``u1``;
* vertex contacts: exact quadratic numbers and Farkas' lemma in wrench space, decided by
  Caratheodory bases and supporting planes (not by the engine's LP).

Every decision is exact (rationals, :class:`~exactgrasp.numbers.Quadratic`,
:class:`~exactgrasp.numbers.Algebraic`); rational interval bounds only prune (a feature pair
whose height range on the contact curve misses the window, a root whose height interval
misses it), and an undecided bound falls back to the exact value.  The feature pairs' distance
pre-test (some point of one at distance ``sigma0`` from some point of the other) is first put
to the certified double filter of ``_filter.py``, whose error bound is proved there: it rejects
only pairs the exact test rejects, and an undecided pair is tested exactly.
"""
from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum
from itertools import combinations, product
from typing import Any, Dict, List, Optional, Sequence, Tuple

from ..geometry.polygon import Polygon, point_in_polygon, point_segment_distance2, segment_distance2
from ..geometry.vector import cross, dot, norm2, rot90, sub
from ..numbers import Algebraic, Quadratic, Rational
from ..numbers.algebraic import real_roots
from ..numbers.exactops import quadratic_roots_exact
from ..numbers.kernel import OrderKey, compare, to_algebraic
from ..numbers.upoly import padd, peval, pmul, pscale, psub, trim
from ._filter import cover, pair_filter

__all__ = ["LevelKind", "CriticalLevel", "critical_levels", "distinct_levels"]

_MPQ = type(Rational(0))
_ZERO = Rational(0)
_ONE = Rational(1)


class LevelKind(StrEnum):
    """The strata of ``proofs/escape_critical_values.md`` section 3 (the names of
    ``exactgrasp.verify.escape.CRITICAL_KINDS``)."""

    CONTOUR_STATIONARY = "contour-stationary"  # class 4: a stationary point on a contact curve
    CONTOUR_PLATEAU = "contour-plateau"        # class 4: a curve piece of constant height
    TWO_CONTACT_VERTEX = "two-contact-vertex"  # class 5: a vertex contact with the other finger touching
    SINGLE_EDGE = "single-finger-edge"         # class 2
    SINGLE_VERTEX = "single-finger-vertex"     # class 3


Feature = Optional[Tuple[str, int]]


@dataclass(frozen=True)
class CriticalLevel:
    """One candidate critical value of the height.

    Attributes
    ----------
    value : Rational or Algebraic
        The height of the centre of mass there (absolute, exact).
    kind : LevelKind
    features : (feature, feature)
        Finger 1's and finger 2's feature, ``("edge" | "vertex", index)`` on the finger's own
        polygon, or ``None`` for a finger that touches nothing.
    """

    value: Any
    kind: LevelKind
    features: Tuple[Feature, Feature]

    def describe(self) -> str:
        """``kind (features) at value`` for failure messages."""
        v = self.value
        text = v.to_decimal(12) if isinstance(v, Algebraic) else str(v)
        feats = ", ".join("free" if f is None else f"{f[0]} {f[1]}" for f in self.features)
        return f"{self.kind.value} ({feats}) at {text}"


# -- exact helpers ------------------------------------------------------------------------

def _exact(v: Any) -> Any:
    """A rational stays a rational, anything else becomes an :class:`Algebraic`."""
    if type(v) is _MPQ or type(v) is int:
        return Rational(v)
    if isinstance(v, Quadratic):
        return Rational(v.a) if v.is_rational else v.to_algebraic()
    if isinstance(v, Algebraic) and v.is_rational:
        return v.as_rational()
    return v


def _sgn(v: Any) -> int:
    if type(v) is _MPQ or type(v) is int:
        return (v > 0) - (v < 0)
    return int(v.sign())


def _pmod(p: Sequence, m: Sequence) -> List[Any]:
    """Remainder of ``p`` modulo ``m`` (rational coefficients, ``m`` non-zero)."""
    r = [Rational(c) for c in trim(p)]
    m = [Rational(c) for c in trim(m)]
    lead = m[-1]
    while len(r) >= len(m):
        f = r[-1] / lead
        shift = len(r) - len(m)
        for i, c in enumerate(m):
            r[shift + i] -= f * c
        r = trim(r[:-1]) if r[-1] == 0 else trim(r)
    return r


def _ival_poly(p: Sequence, lo, hi) -> Tuple[Any, Any]:
    """A rational interval holding ``p([lo, hi])`` (Horner in interval arithmetic)."""
    a = b = _ZERO
    for c in reversed(p):
        prods = (a * lo, a * hi, b * lo, b * hi)
        a, b = min(prods) + c, max(prods) + c
    return a, b


def _psign(p: Sequence, r: Any) -> int:
    """Exact sign of the rational polynomial ``p`` at the exact number ``r``.

    An irrational algebraic ``r``: ``p(r) == 0`` iff its minimal polynomial divides ``p``;
    otherwise interval evaluation on ever tighter isolating intervals decides (it must).
    """
    p = trim(p)
    if not p:
        return 0
    if type(r) is _MPQ or type(r) is int:
        return _sgn(peval(p, r))
    if isinstance(r, Quadratic):
        return _sgn(peval(p, r)) if not r.is_rational else _sgn(peval(p, r.a))
    if r.is_rational:
        return _sgn(peval(p, r.as_rational()))
    rem = _pmod(p, r.poly)
    if not rem:
        return 0
    bits = 64
    while True:
        lo, hi = r.enclosure(bits)
        a, b = _ival_poly(rem, lo, hi)
        if a > 0:
            return 1
        if b < 0:
            return -1
        bits *= 2


def _ratfun(num: Sequence, den: Sequence, r: Any) -> Any:
    """``num(r) / den(r)`` exactly (``den(r) != 0``)."""
    if type(r) is _MPQ or type(r) is int or (isinstance(r, Algebraic) and r.is_rational):
        q = r.as_rational() if isinstance(r, Algebraic) else Rational(r)
        return peval(num, q) / peval(den, q)
    return r.apply_rational_function(list(num) or [0], list(den))


def _ratfun_bounds(num: Sequence, den: Sequence, r: Any, bits: int = 64) -> Optional[Tuple[Any, Any]]:
    """Rational bounds of ``num(r) / den(r)`` from an isolating interval of ``r`` (``None``: undecided)."""
    if type(r) is _MPQ or type(r) is int:
        v = peval(num, r) / peval(den, r)
        return v, v
    lo, hi = r.enclosure(bits)
    n0, n1 = _ival_poly(num, lo, hi)
    d0, d1 = _ival_poly(den, lo, hi)
    if d0 <= 0 <= d1:
        return None
    q = (n0 / d0, n0 / d1, n1 / d0, n1 / d1)
    return min(q), max(q)


# -- bivariate polynomials in (u1, u2): {(i, k): coefficient of u1^i u2^k} ------------------

Bi = Dict[Tuple[int, int], Any]


def _bi(c0, c1=0, c2=0) -> Bi:
    """``c0 + c1 u1 + c2 u2``."""
    out = {}
    for key, c in (((0, 0), c0), ((1, 0), c1), ((0, 1), c2)):
        if c != 0:
            out[key] = Rational(c)
    return out


def _badd(*ps: Bi) -> Bi:
    out: Bi = {}
    for p in ps:
        for key, c in p.items():
            out[key] = out.get(key, 0) + c
    return {k: c for k, c in out.items() if c != 0}


def _bscale(k, p: Bi) -> Bi:
    return {key: k * c for key, c in p.items() if k * c != 0}


def _bmul(p: Bi, q: Bi) -> Bi:
    out: Bi = {}
    for (i, k), a in p.items():
        for (j, l), c in q.items():
            key = (i + j, k + l)
            out[key] = out.get(key, 0) + a * c
    return {k: c for k, c in out.items() if c != 0}


def _bdiff(p: Bi, var: int) -> Bi:
    out: Bi = {}
    for (i, k), c in p.items():
        e = (i, k)[var]
        if e:
            out[(i - 1, k) if var == 0 else (i, k - 1)] = e * c
    return out


def _bcoeff(p: Bi, k: int) -> List[Any]:
    """The coefficient of ``u2^k`` as a univariate polynomial in ``u1``."""
    deg = max((i for (i, kk) in p if kk == k), default=-1)
    out = [_ZERO] * (deg + 1)
    for (i, kk), c in p.items():
        if kk == k:
            out[i] = c
    return trim(out)


def _bdeg2(p: Bi) -> int:
    return max((k for (_, k) in p), default=-1)


def _bsubst(p: Bi, num: Sequence, den: Sequence) -> Tuple[List[Any], int]:
    """``(den^m p(u1, num/den), m)`` with ``m`` the degree of ``p`` in ``u2``: a polynomial in ``u1``."""
    m = _bdeg2(p)
    if m < 0:
        return [], 0
    num_pows = [[_ONE]]
    den_pows = [[_ONE]]
    for _ in range(m):
        num_pows.append(pmul(num_pows[-1], num))
        den_pows.append(pmul(den_pows[-1], den))
    out: List[Any] = []
    for k in range(m + 1):
        ck = _bcoeff(p, k)
        if ck:
            out = padd(out, pmul(ck, pmul(num_pows[k], den_pows[m - k])))
    return out, m


def _beval(p: Bi, x: Any, y: Any) -> Any:
    acc: Any = _ZERO
    for (i, k), c in p.items():
        acc = acc + c * (x ** i if i else 1) * (y ** k if k else 1)
    return acc


def _bquad_range(p: Bi, c1, c2, h1, h2) -> Tuple[Any, Any]:
    """Exact range bounds of a polynomial of total degree <= 2 on ``[c1 +- h1] x [c2 +- h2]``
    (its Taylor expansion at the centre)."""
    v = _beval(p, c1, c2)
    g1 = _beval(_bdiff(p, 0), c1, c2)
    g2 = _beval(_bdiff(p, 1), c1, c2)
    a11, a12, a22 = p.get((2, 0), _ZERO), p.get((1, 1), _ZERO), p.get((0, 2), _ZERO)
    lin = abs(g1) * h1 + abs(g2) * h2
    cross_t = abs(a12) * h1 * h2
    s1, s2 = a11 * h1 * h1, a22 * h2 * h2
    lo = v - lin - cross_t + min(_ZERO, s1) + min(_ZERO, s2)
    hi = v + lin + cross_t + max(_ZERO, s1) + max(_ZERO, s2)
    return lo, hi


# -- the problem -----------------------------------------------------------------------------

class _Problem:
    """The data every class reads: polygons, centre of mass, fingers, window."""

    def __init__(self, Ps, b, x, lo, hi) -> None:
        self.Ps = Ps
        self.b = (Rational(b[0]), Rational(b[1]))
        self.x = tuple((Rational(p[0]), Rational(p[1])) for p in x)
        self.lo, self.hi = Rational(lo), Rational(hi)
        self.d = sub(self.x[0], self.x[1])
        self.s0 = norm2(self.d)
        self.out: List[CriticalLevel] = []
        # Certified double disks around every edge and vertex (``_filter.py``): they reject the
        # feature pairs with no two points at distance sigma0 before the exact test.
        self.filt = pair_filter(self.s0)
        if self.filt is not None:
            self.edge_disks = tuple(tuple(cover(P.edge(j)) for j in range(P.n)) for P in Ps)
            self.vertex_disks = tuple(tuple(cover([P.vertex(m)]) for m in range(P.n)) for P in Ps)

    def in_window(self, v) -> bool:
        return compare(v, self.lo) > 0 and compare(v, self.hi) <= 0

    def misses(self, lo_v, hi_v) -> bool:
        """Whether the rational range ``[lo_v, hi_v]`` misses the window ``(lo, hi]``."""
        return hi_v <= self.lo or lo_v > self.hi

    def add(self, value, kind: LevelKind, f1: Feature, f2: Feature) -> None:
        self.out.append(CriticalLevel(_exact(value), kind, (f1, f2)))

    def height_at(self, p1, g) -> Any:
        """``U`` at the pose putting finger 1 at body point ``p1`` with up direction ``g = R^T e_y``:
        ``x1_y - (R (p1 - b))_y = x1_y - g . (p1 - b)``."""
        return self.x[0][1] - (g[0] * (p1[0] - self.b[0]) + g[1] * (p1[1] - self.b[1]))

    def up_of(self, w) -> Tuple[Any, Any]:
        """The body-frame up direction ``R^T e_y = (sin, cos)`` of the rotation with ``R w = d``."""
        d, s0 = self.d, self.s0
        return ((w[0] * d[1] - w[1] * d[0]) / s0, (w[0] * d[0] + w[1] * d[1]) / s0)


# -- class 2: one finger on an edge ------------------------------------------------------------

def _single_edges(pb: _Problem) -> None:
    """Finger ``i`` on edge ``j``, its inward normal turned up, the centre of mass in line with the
    contact (``0 <= u <= 1``), the other finger not strictly inside its polygon."""
    b = pb.b
    for i in (0, 1):
        P = pb.Ps[i]
        xi = pb.x[i]
        k = 1 - i
        delta = sub(pb.x[k], xi)
        for j in range(P.n):
            a, e = P.vertex(j), P.edge_vector(j)
            n = rot90(e)
            L2 = norm2(e)
            ba = sub(b, a)
            u = dot(ba, e) / L2
            if u < 0 or u > 1:
                continue
            t = dot(ba, n) / L2          # b - p = t n, and R n = |n| e_y
            height = Quadratic(xi[1], t, L2)
            if not pb.in_window(height):
                continue
            p = (a[0] + u * e[0], a[1] + u * e[1])
            # R^T e_x = e / |e|, R^T e_y = n / |e|: the other finger's body point.
            ox = (delta[0] * e[0] + delta[1] * n[0]) / L2
            oy = (delta[0] * e[1] + delta[1] * n[1]) / L2
            pk = (Quadratic(p[0], ox, L2), Quadratic(p[1], oy, L2))
            if point_in_polygon(pb.Ps[k].vertices, pk, strict=True):
                continue
            feats = [None, None]
            feats[i] = ("edge", j)
            pb.add(height, LevelKind.SINGLE_EDGE, feats[0], feats[1])


# -- class 3: one finger at a vertex -------------------------------------------------------------

def _in_closed_cone(dv, n1, n2) -> bool:
    """``dv`` is a non-negative combination of the non-parallel ``n1, n2``."""
    det = cross(n1, n2)
    alpha = cross(dv, n2) / det
    beta = cross(n1, dv) / det
    return alpha >= 0 and beta >= 0


def _single_vertices(pb: _Problem) -> None:
    """Finger ``i`` at vertex ``v``, the centre of mass straight above (concave ``v``) or below
    (convex ``v``) it, the up direction in the cone of the two inward normals, the other finger free."""
    b = pb.b
    for i in (0, 1):
        P = pb.Ps[i]
        xi = pb.x[i]
        k = 1 - i
        delta = sub(pb.x[k], xi)
        for m in range(P.n):
            v = P.vertex(m)
            r = sub(b, v)
            feats = [None, None]
            feats[i] = ("vertex", m)
            r2 = norm2(r)
            if r2 == 0:
                # The centre of mass at the vertex: U = x_i,y along the whole stratum (degenerate: kept).
                if pb.in_window(xi[1]):
                    pb.add(xi[1], LevelKind.SINGLE_VERTEX, feats[0], feats[1])
                continue
            n1, n2 = P.inward_normal(m - 1), P.inward_normal(m)
            if P.is_convex_vertex(m):
                up = (-r[0], -r[1])      # centre below the vertex
                height = Quadratic(xi[1], -1, r2)
            else:
                up = r                   # centre above the vertex
                height = Quadratic(xi[1], 1, r2)
            if not _in_closed_cone(up, n1, n2):
                continue
            if not pb.in_window(height):
                continue
            # Unit up direction g = up / |r|; R^T e_x = (g_y, -g_x).
            gx = Quadratic(0, up[0] / r2, r2)
            gy = Quadratic(0, up[1] / r2, r2)
            pk = (v[0] + delta[0] * gy + delta[1] * gx, v[1] - delta[0] * gx + delta[1] * gy)
            if point_in_polygon(pb.Ps[k].vertices, pk, strict=True):
                continue
            pb.add(height, LevelKind.SINGLE_VERTEX, feats[0], feats[1])


# -- class 5: a vertex contact and a second contact ----------------------------------------------

_IN, _OUT, _DEGENERATE = "in", "out", "degenerate"


def _vec3_cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _vec3_dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _det3(a, b, c):
    return _vec3_dot(a, _vec3_cross(b, c))


def _balanced(gens: Sequence, t) -> bool:
    """``t`` is a non-negative combination of ``gens`` (Caratheodory: of independent ones)."""
    for g in gens:
        if all(_sgn(c) == 0 for c in _vec3_cross(g, t)) and _sgn(_vec3_dot(g, t)) > 0:
            return True
    for g, h in combinations(gens, 2):
        m = _vec3_cross(g, h)
        if all(_sgn(c) == 0 for c in m) or _sgn(_vec3_dot(m, t)) != 0:
            continue
        # t = alpha g + beta h: alpha m = t x h, beta m = g x t (m != 0).
        mm = _vec3_dot(m, m)
        alpha = _vec3_dot(_vec3_cross(t, h), m) / mm
        beta = _vec3_dot(_vec3_cross(g, t), m) / mm
        if _sgn(alpha) >= 0 and _sgn(beta) >= 0:
            return True
    for g, h, k in combinations(gens, 3):
        det = _det3(g, h, k)
        if _sgn(det) == 0:
            continue
        c = (_det3(t, h, k) / det, _det3(g, t, k) / det, _det3(g, h, t) / det)
        if all(_sgn(x) >= 0 for x in c):
            return True
    return False


def _status(gens: Sequence, t) -> str:
    """Whether the lower part of the cone ``{delta : nu . delta <= 0, nu in gens}`` is empty robustly
    (``t`` interior to the cone of ``gens``), non-empty (``t`` outside it) or degenerate (on its
    boundary: the linearisation does not decide)."""
    if not _balanced(gens, t):
        return _OUT
    rank3 = any(_sgn(_det3(g, h, k)) != 0 for g, h, k in combinations(gens, 3))
    if not rank3:
        return _DEGENERATE
    for g, h in combinations(gens, 2):
        m = _vec3_cross(g, h)
        if all(_sgn(c) == 0 for c in m):
            continue
        signs = {_sgn(_vec3_dot(m, q)) for q in gens} - {0}
        if len(signs) <= 1 and _sgn(_vec3_dot(m, t)) == 0:
            return _DEGENERATE  # t on a supporting plane through two generators: a face
    return _IN


def _normal_choices(P: Polygon, feature: Tuple[str, int]):
    """The convex pieces of one finger's linearised free cone: lists of inward normals (body frame)."""
    kind, idx = feature
    if kind == "edge":
        return [[P.inward_normal(idx)]]
    n1, n2 = P.inward_normal(idx - 1), P.inward_normal(idx)
    if P.is_convex_vertex(idx):
        return [[n1], [n2]]       # a union of two half-planes
    return [[n1, n2]]             # their intersection


def _may_merge(pb: _Problem, p1, f1, p2, f2, g) -> bool:
    """Whether the lower normal halflink at a two-contact vertex point can be disconnected
    (section 2, "Normal cones"): the pieces of the free cone whose lower parts are non-empty, joined
    when they meet, form two or more components; any degenerate decision keeps the point."""
    b = pb.b

    def wrench(n, p):
        return (n[0], n[1], cross(sub(p, b), n))

    t = (g[0], g[1], _ZERO)
    pieces = []
    for c1, c2 in product(_normal_choices(pb.Ps[0], f1), _normal_choices(pb.Ps[1], f2)):
        pieces.append([wrench(n, p1) for n in c1] + [wrench(n, p2) for n in c2])
    live = []
    for gens in pieces:
        st = _status(gens, t)
        if st == _DEGENERATE:
            return True
        if st == _OUT:
            live.append(gens)
    if len(live) < 2:
        return False
    parent = list(range(len(live)))

    def find(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    for a, c in combinations(range(len(live)), 2):
        st = _status(live[a] + live[c], t)
        if st == _DEGENERATE:
            return True
        if st == _OUT:
            parent[find(a)] = find(c)
    return len({find(a) for a in range(len(live))}) >= 2


def _vertex_contacts(pb: _Problem) -> None:
    """Class 5: the points with a finger at a vertex and ``|p1 - p2| = sigma0``."""
    P1, P2 = pb.Ps
    s0 = pb.s0
    points = []
    filt = pb.filt
    if filt is not None:
        (E1, E2), (V1, V2) = pb.edge_disks, pb.vertex_disks
        skip = filt.excluded
    for m in range(P1.n):
        v = P1.vertex(m)
        for k in range(P2.n):
            if filt is not None and skip(V1[m], E2[k]):
                continue
            a, e = P2.vertex(k), P2.edge_vector(k)
            if not _sigma_on_segment(v, a, P2.vertex(k + 1), s0):
                continue
            va = sub(v, a)
            for u, _ in quadratic_roots_exact([norm2(va) - s0, -2 * dot(va, e), norm2(e)]):
                if compare(u, 0) > 0 and compare(u, 1) < 0:
                    points.append((v, ("vertex", m), (a[0] + u * e[0], a[1] + u * e[1]), ("edge", k)))
        for m2 in range(P2.n):
            if filt is not None and skip(V1[m], V2[m2]):
                continue
            v2 = P2.vertex(m2)
            if norm2(sub(v, v2)) == s0:
                points.append((v, ("vertex", m), v2, ("vertex", m2)))
    for k in range(P1.n):
        a, e = P1.vertex(k), P1.edge_vector(k)
        for m2 in range(P2.n):
            if filt is not None and skip(E1[k], V2[m2]):
                continue
            v2 = P2.vertex(m2)
            if not _sigma_on_segment(v2, a, P1.vertex(k + 1), s0):
                continue
            va = sub(v2, a)
            for u, _ in quadratic_roots_exact([norm2(va) - s0, -2 * dot(va, e), norm2(e)]):
                if compare(u, 0) > 0 and compare(u, 1) < 0:
                    points.append(((a[0] + u * e[0], a[1] + u * e[1]), ("edge", k), v2, ("vertex", m2)))
    for p1, f1, p2, f2 in points:
        g = pb.up_of(sub(p1, p2))
        height = pb.height_at(p1, g)
        if not pb.in_window(height):
            continue
        if _may_merge(pb, p1, f1, p2, f2, g):
            pb.add(height, LevelKind.TWO_CONTACT_VERTEX, f1, f2)


def _sigma_on_segment(v, a, c, s0) -> bool:
    """Whether some point of the closed segment ``ac`` is at squared distance ``s0`` from ``v``."""
    return point_segment_distance2(v, a, c) <= s0 <= max(norm2(sub(v, a)), norm2(sub(v, c)))


# -- class 4: both fingers on edge interiors --------------------------------------------------------

def _two_edges(pb: _Problem, j: int, k: int, stats: Dict[str, int]) -> None:
    P1, P2 = pb.Ps
    a1, c1 = P1.edge(j)
    a2, c2 = P2.edge(k)
    s0 = pb.s0
    if pb.filt is not None and pb.filt.excluded(pb.edge_disks[0][j], pb.edge_disks[1][k]):
        stats["filtered"] = stats.get("filtered", 0) + 1
        return
    dmin = segment_distance2(a1, c1, a2, c2)
    dmax = max(norm2(sub(p, q)) for p in (a1, c1) for q in (a2, c2))
    if not dmin <= s0 <= dmax:
        return
    e1, e2 = sub(c1, a1), sub(c2, a2)
    if cross(e1, e2) == 0:
        _parallel(pb, j, k, a1, e1, a2, e2)
        return
    d, b = pb.d, pb.b
    # w = p1 - p2 and v = p1 - b, linear in (u1, u2).
    wx = _bi(a1[0] - a2[0], e1[0], -e2[0])
    wy = _bi(a1[1] - a2[1], e1[1], -e2[1])
    vx = _bi(a1[0] - b[0], e1[0])
    vy = _bi(a1[1] - b[1], e1[1])
    wxd = _badd(_bscale(d[1], wx), _bscale(-d[0], wy))     # w x d = sigma0^2 sin
    wdd = _badd(_bscale(d[0], wx), _bscale(d[1], wy))      # w . d = sigma0^2 cos
    U = _badd(_bi(pb.x[0][1]), _bscale(-1 / s0, _badd(_bmul(wxd, vx), _bmul(wdd, vy))))
    G = _badd(_bmul(wx, wx), _bmul(wy, wy), _bi(-s0))
    if _prune_pair(pb, U, G):
        stats["pruned"] = stats.get("pruned", 0) + 1
        return
    stats["solved"] = stats.get("solved", 0) + 1
    U1, U2, G1, G2 = _bdiff(U, 0), _bdiff(U, 1), _bdiff(G, 0), _bdiff(G, 1)
    J = _badd(_bmul(U1, G2), _bscale(-1, _bmul(U2, G1)))
    A = G[(0, 2)]
    Jr = _badd(_bscale(A, J), _bscale(-J.get((0, 2), _ZERO), G))   # no u2^2 term left
    if _bdeg2(Jr) > 1:
        raise ArithmeticError("internal: the eliminated Lagrange condition kept a u2^2 term")
    E, F = _bcoeff(Jr, 1), _bcoeff(Jr, 0)
    B, C = _bcoeff(G, 1), _bcoeff(G, 0)
    R = padd(padd(pscale(A, pmul(F, F)), pscale(-1, pmul(B, pmul(F, E)))), pmul(C, pmul(E, E)))
    n1, n2 = P1.inward_normal(j), P2.inward_normal(k)
    feats = (("edge", j), ("edge", k))
    if not R:
        # R == 0 iff J = (D / A) G, i.e. U constant on the whole ellipse, U = h + kappa G.  U has no
        # u2^2 term and G has |e2|^2 u2^2, so kappa = 0 and U would be constant on the plane: its
        # u1^2 coefficient d_y |e1|^2 / sigma0^2 forces d_y = 0, its u2 and u1 u2 terms force
        # (e2 x d, e2 . d) to be orthogonal to e1, i.e. e1 parallel to e2 -- not this branch.
        raise ArithmeticError(f"internal: the Lagrange system of edges {j}, {k} vanishes identically")
    # Multipliers: lambda_1 n1 + lambda_2 n2 = g = (w x d, w . d) / sigma0^2.
    L1 = _badd(_bscale(n2[1], wxd), _bscale(-n2[0], wdd))    # sigma0^2 (g x n2)
    L2 = _badd(_bscale(n1[0], wdd), _bscale(-n1[1], wxd))    # sigma0^2 (n1 x g)
    s12 = _sgn(cross(n1, n2))
    # Second derivative of U along G = 0 at a stationary point, times |grad G|^2 (tau = rot grad G).
    tau1, tau2 = G2, _bscale(-1, G1)
    HU = (2 * U.get((2, 0), _ZERO), U.get((1, 1), _ZERO), 2 * U.get((0, 2), _ZERO))
    HG = (2 * G.get((2, 0), _ZERO), G.get((1, 1), _ZERO), 2 * G.get((0, 2), _ZERO))

    def quad(H):
        return _badd(_bscale(H[0], _bmul(tau1, tau1)), _bscale(2 * H[1], _bmul(tau1, tau2)),
                     _bscale(H[2], _bmul(tau2, tau2)))

    grad2 = _badd(_bmul(G1, G1), _bmul(G2, G2))
    Q = _badd(_bmul(grad2, quad(HU)), _bscale(-1, _bmul(_badd(_bmul(U1, G1), _bmul(U2, G2)), quad(HG))))
    point = _ContourPoint(U, G, J, L1, L2, s12, Q)
    negF = pscale(-1, F)
    for r in real_roots(R):
        if compare(r, 0) <= 0 or compare(r, 1) >= 0:
            continue
        r = r.as_rational() if r.is_rational else r
        sE = _psign(E, r)
        if sE == 0:
            stats["fallback"] = stats.get("fallback", 0) + 1
            for h in point.on_vertical(pb, r):
                pb.add(h, LevelKind.CONTOUR_STATIONARY, *feats)
            continue
        # u2 = -F / E at r, strictly inside (0, 1).
        if _psign(negF, r) * sE <= 0 or _psign(psub(negF, E), r) * sE >= 0:
            continue
        if _signed_subst(L1, negF, E, r, sE) * s12 < 0 or _signed_subst(L2, negF, E, r, sE) * s12 < 0:
            continue
        if _signed_subst(Q, negF, E, r, sE) > 0:
            continue  # a strict minimum along the curve: it opens a component, merges none
        U0, Uc = _bcoeff(U, 0), _bcoeff(U, 1)
        num = psub(pmul(U0, E), pmul(Uc, F))
        bnd = _ratfun_bounds(num, E, r)
        if bnd is not None and pb.misses(*bnd):
            continue
        h = _ratfun(num, E, r)
        if pb.in_window(h):
            pb.add(h, LevelKind.CONTOUR_STATIONARY, *feats)


def _signed_subst(p: Bi, num, den, r, sden) -> int:
    """Sign of ``p(r, num(r) / den(r))`` given the sign of ``den(r)``."""
    poly, m = _bsubst(p, num, den)
    return _psign(poly, r) * (sden ** m if m else 1)


class _ContourPoint:
    """The polynomials of one two-edge rectangle, evaluated at exact points (the rare path where
    ``u2`` is not a rational function of ``u1``: both points of the curve above one ``u1``)."""

    def __init__(self, U, G, J, L1, L2, s12, Q) -> None:
        self.U, self.G, self.J, self.L1, self.L2, self.s12, self.Q = U, G, J, L1, L2, s12, Q

    def on_vertical(self, pb: _Problem, r) -> List[Any]:
        out = []
        A = self.G[(0, 2)]
        if type(r) is _MPQ:
            Bv, Cv = peval(_bcoeff(self.G, 1), r), peval(_bcoeff(self.G, 0), r)
            roots = [u for u, _ in quadratic_roots_exact([Cv, Bv, A])]
            x = r
        else:
            x = to_algebraic(r)
            Bv = _alg_poly(_bcoeff(self.G, 1), x)
            Cv = _alg_poly(_bcoeff(self.G, 0), x)
            roots = _alg_quadratic_roots(A, Bv, Cv)
        for y in roots:
            if compare(y, 0) <= 0 or compare(y, 1) >= 0:
                continue
            if isinstance(x, Algebraic):
                y = to_algebraic(y)
            if _sgn(_beval(self.J, x, y)) != 0 or _sgn(_beval(self.G, x, y)) != 0:
                continue
            if _sgn(_beval(self.L1, x, y)) * self.s12 < 0 or _sgn(_beval(self.L2, x, y)) * self.s12 < 0:
                continue
            if _sgn(_beval(self.Q, x, y)) > 0:
                continue
            h = _beval(self.U, x, y)
            if pb.in_window(h):
                out.append(h)
        return out


def _alg_poly(p: Sequence, x: Algebraic) -> Any:
    return x.apply_rational_function(list(p) or [0], [1]) if p else Rational(0)


def _alg_quadratic_roots(A, Bv, Cv) -> List[Any]:
    """Real roots of ``A y^2 + Bv y + Cv`` with algebraic ``Bv, Cv`` and rational ``A > 0``."""
    disc = to_algebraic(Bv * Bv - 4 * A * Cv)
    s = disc.sign()
    if s < 0:
        return []
    if s == 0:
        return [to_algebraic(-Bv / (2 * A))]
    if disc.is_rational:
        root = Algebraic.sqrt(disc.as_rational())
    else:
        m = disc.poly
        lifted = [0] * (2 * len(m) - 1)
        for i, c in enumerate(m):
            lifted[2 * i] = c
        root = next(y for y in real_roots(lifted) if y.sign() > 0 and compare(y * y, disc) == 0)
    return [to_algebraic((-Bv - root) / (2 * A)), to_algebraic((-Bv + root) / (2 * A))]


def _prune_pair(pb: _Problem, U: Bi, G: Bi, depth: int = 5) -> bool:
    """Whether the height on ``G = 0`` inside the closed unit square provably misses the window
    (subdivision with exact Taylor range bounds)."""
    stack = [(Rational(1, 2), Rational(1, 2), Rational(1, 2), 0)]
    while stack:
        c1, c2, h, lvl = stack.pop()
        g0, g1 = _bquad_range(G, c1, c2, h, h)
        if g0 > 0 or g1 < 0:
            continue
        u0, u1 = _bquad_range(U, c1, c2, h, h)
        if pb.misses(u0, u1):
            continue
        if lvl == depth:
            return False
        q = h / 2
        for s1, s2 in ((-1, -1), (-1, 1), (1, -1), (1, 1)):
            stack.append((c1 + s1 * q, c2 + s2 * q, q, lvl + 1))
    return True


def _parallel(pb: _Problem, j, k, a1, e1, a2, e2) -> None:
    """Parallel edges (``e2 = kappa e1``; also both fingers on one edge): the curve is one or two
    segments ``u1 - kappa u2 = s`` at a fixed rotation on which ``U`` is linear; a candidate only
    where it is constant (a *plateau*).

    A plateau is a non-isolated critical set: section 2 keeps it unless its forces are nowhere
    compressive, which for parallel edges is decided by the normals alone (both pointing down:
    one finger must pull everywhere on it).
    """
    kappa = dot(e2, e1) / norm2(e1)
    w0 = sub(a1, a2)
    # The open segment {0 < u1 < 1, 0 < (u1 - s) / kappa < 1} is non-empty iff s is strictly
    # between -max(0, kappa) and 1 - min(0, kappa).
    lo_s, hi_s = -max(_ZERO, kappa), 1 - min(_ZERO, kappa)
    ab = sub(a1, pb.b)
    for s, _ in quadratic_roots_exact([norm2(w0) - pb.s0, 2 * dot(w0, e1), norm2(e1)]):
        if compare(s, lo_s) <= 0 or compare(s, hi_s) >= 0:
            continue
        w = (w0[0] + s * e1[0], w0[1] + s * e1[1])
        g = pb.up_of(w)
        if _sgn(g[0] * e1[0] + g[1] * e1[1]) != 0:
            continue  # (R e1)_y != 0: the height changes along the segment
        # Both inward normals pointing down (the part hangs below both edges): the finger
        # forces (multipliers lambda_i along n_i) must sum to the weight, up, so one of them
        # pulls everywhere on the plateau -- nowhere compressive, and the sublevel sets flow
        # off it into the free space: no merge (section 2).  Every other plateau is kept.
        n1, n2 = (-e1[1], e1[0]), (-e2[1], e2[0])
        if _sgn(n1[0] * g[0] + n1[1] * g[1]) < 0 and _sgn(n2[0] * g[0] + n2[1] * g[1]) < 0:
            continue
        h = pb.x[0][1] - (g[0] * ab[0] + g[1] * ab[1])
        if pb.in_window(h):
            pb.add(h, LevelKind.CONTOUR_PLATEAU, ("edge", j), ("edge", k))


# -- the enumeration --------------------------------------------------------------------------------

def critical_levels(Ps, b, x, lo, hi, stats: Optional[Dict[str, int]] = None) -> List[CriticalLevel]:
    """Every candidate critical value ``c`` of the height with ``lo < c <= hi``.

    The candidates of ``proofs/escape_critical_values.md`` section 3 (classes 2-5), derived
    there from stratified Morse theory (section 2); the list is a superset of the values at which
    two components of a sublevel set of the height can merge.

    Parameters
    ----------
    Ps : (Polygon, Polygon)
        ``P1, P2`` (counter-clockwise, exact; ``P1 is P2`` for point fingers); finger ``i``
        touches only ``Ps[i]``.  Body frame = world frame at the grasp pose.
    b : rational vector
        The centre of mass.
    x : (vector, vector)
        The finger points (world frame).
    lo, hi : rational
        The window ``(lo, hi]`` of absolute heights.
    stats : dict, optional
        Filled with counts (``pruned``/``solved`` two-edge rectangles, ``fallback`` points,
        ``filtered``: edge pairs the certified double filter of ``_filter.py`` rejected).

    Returns
    -------
    list of CriticalLevel
        In no particular order, one entry per critical point (equal values may repeat; see
        :func:`distinct_levels`).

    Examples
    --------
    A square standing on a corner between two fingers: every stance in ``(-1, 3]`` (an edge turned
    horizontal on one finger with the centre of mass above it, both fingers on that edge sliding,
    a corner with the other finger on an edge) has the centre at ``sqrt(2) - 1``: one value.

    >>> from exactgrasp.geometry.polygon import Polygon
    >>> from exactgrasp.numbers import Rational as Q
    >>> P = Polygon.from_vertices([(0, -2), (2, 0), (0, 2), (-2, 0)])
    >>> levels = critical_levels((P, P), (Q(0), Q(0)), ((Q(-1), Q(-1)), (Q(1), Q(-1))), Q(-1), Q(3))
    >>> sorted({lv.kind.value for lv in levels})
    ['contour-plateau', 'single-finger-edge', 'two-contact-vertex']
    >>> [str(lv.value.to_decimal(6)) for lv in distinct_levels(levels)]
    ['0.414214']
    """
    pb = _Problem(Ps, b, x, lo, hi)
    if stats is None:
        stats = {}
    _single_edges(pb)
    _single_vertices(pb)
    _vertex_contacts(pb)
    P1, P2 = Ps
    for j in range(P1.n):
        for k in range(P2.n):
            _two_edges(pb, j, k, stats)
    return pb.out


def distinct_levels(levels: Sequence[CriticalLevel]) -> List[CriticalLevel]:
    """The levels sorted by value with exactly equal values merged (the first entry kept).

    Examples
    --------
    >>> from exactgrasp.numbers import Rational as Q
    >>> lv = [CriticalLevel(Q(1), LevelKind.SINGLE_EDGE, (("edge", 0), None)),
    ...       CriticalLevel(Q(1), LevelKind.SINGLE_EDGE, (None, ("edge", 2)))]
    >>> len(distinct_levels(lv))
    1
    """
    out: List[CriticalLevel] = []
    for lv in sorted(levels, key=lambda c: OrderKey(c.value)):
        if not out or compare(lv.value, out[-1].value) != 0:
            out.append(lv)
    return out
