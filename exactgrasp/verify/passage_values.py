"""The checker's own enumeration of the candidate drop-off openings.

``proofs/escape_critical_values.md`` (sections 2 and 4) and ``proofs/passage.md`` (section 5)
show that ``mu* = (sigma1 / sigma0)^2`` is ``1`` (the grasp opening) or a value at which two
components of a sublevel set of the opening ``lambda`` on the passage space merge, and that
every such value lies in a finite set, one family per stratum.  :func:`passage_values` lists
the candidates in a window, written from those files and first principles -- *not* from the
engine's enumeration (``exactgrasp.basket.sigma_critical``) -- and with its own formulations:

* **class 2, both fingers in contact, centre of mass off the wall** (``saddle``): the critical
  points of ``|p1 - p2|`` on contact space -- vertex-vertex pairs (0-D strata), a vertex and the
  foot of its perpendicular inside an edge (1-D, a minimum along the stratum), and the segment
  of common perpendiculars of two parallel edges that face each other (non-isolated: kept;
  parallel edges facing the same way have one convex normal part whose lower half is not
  empty along the segment, and the segment's ends are vertex strata, listed with them).  An isolated
  point is kept when its lower normal halflink is disconnected, decided by Farkas' lemma on
  the parts of the normal cone (section 2): with the forces in the body frame a part's lower
  half is empty exactly when its normals hold a frictionless *squeeze* (``p2 - p1`` in the cone
  of finger 1's normals, ``p1 - p2`` in finger 2's), and two parts meet unless their normals
  together hold one; a zero multiplier (the chord pointing along an inward normal of a vertex,
  on the boundary of its cone) is kept;
* **class 3, the centre of mass on a ray of the wall** (``wall-edge-edge``, ``wall-vertex``):
  both body points on one ray from ``b``; the stationary values of the distance between the
  two crossings over the ray's direction, from the generic quotient rule ``F' = 0`` of
  ``F = D^2`` in the slope (both parametrisations ``(1, m)`` and ``(m, 1)``, so no direction
  is at infinity), and every direction through a vertex;
* **class 4, a finger at the centre of mass** (``finger-at-com``, ``b`` not interior to that
  finger's polygon): the distance from ``b`` to the other polygon's vertices and to the feet of
  its perpendiculars inside edges.

Classes 3 and 4 are kept without a normal-cone filter (a superset).  Every decision is exact
(rationals and :class:`~exactgrasp.numbers.Algebraic` roots).
"""
from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations, product
from typing import Any, List, Optional, Sequence, Tuple

from ..geometry.polygon import point_in_polygon, segment_distance2
from ..geometry.vector import cross, dot, norm2, sub
from ..numbers import Rational
from ..numbers.algebraic import real_roots
from ..numbers.exactops import ratfun_at_exact
from ..numbers.kernel import compare
from ..numbers.upoly import padd, pderiv, pmul, psub, trim

__all__ = ["PassageValue", "passage_values", "saddle_values", "PASSAGE_KINDS"]

#: The certificate's names of the strata (``passage.critical[].kind``).
PASSAGE_KINDS = ("saddle", "wall-edge-edge", "wall-vertex", "finger-at-com")

Feature = Optional[Tuple[str, int]]


@dataclass(frozen=True)
class PassageValue:
    """One candidate ``mu = (sigma / sigma0)^2`` with its stratum and features (finger 1's on
    ``P1``, finger 2's on ``P2``; ``None`` where the class does not name one)."""

    mu: Any
    kind: str
    features: Tuple[Feature, Feature]

    def describe(self) -> str:
        from ._base import _text

        feats = " / ".join("-" if f is None else f"{f[0]} {f[1]}" for f in self.features)
        return f"{self.kind} ({feats}) mu = {_text(self.mu)}"


class _Window:
    def __init__(self, lo, hi, closed: bool) -> None:
        self.lo, self.hi, self.closed = lo, hi, closed

    def holds(self, v) -> bool:
        c = compare(v, self.lo)
        return (c >= 0 if self.closed else c > 0) and compare(v, self.hi) <= 0


def _cone3(d, normals: Sequence, vertex: bool) -> int:
    """Whether ``d != 0`` is a non-negative combination of a contact's ``normals``: ``1`` yes,
    ``-1`` no, ``0`` only with a zero multiplier on a vertex's normal (``d`` along one of them,
    on the boundary of the vertex's cone: the linear cones do not decide there).  At an edge
    contact ``d`` along the normal is the critical point's own condition, not a boundary case."""
    gens = list(dict.fromkeys(normals))
    if not vertex:
        n = gens[0]
        return 1 if cross(n, d) == 0 and dot(n, d) > 0 else -1
    for n in gens:
        if cross(n, d) == 0 and dot(n, d) > 0:
            return 0
    for a, c in combinations(gens, 2):
        det = cross(a, c)
        if det != 0 and cross(d, c) / det > 0 and cross(a, d) / det > 0:
            return 1
    return -1


def _parts(P, feature) -> Tuple[List[List[Any]], bool]:
    """The convex parts of the normal cone at a contact, as lists of inward normals, and whether
    the contact is degenerate by itself (a straight vertex)."""
    kind, i = feature
    if kind == "edge":
        return [[P.inward_normal(i)]], False
    a, c = P.inward_normal(i - 1), P.inward_normal(i)
    turn = cross(P.edge_vector(i - 1), P.edge_vector(i))
    if turn == 0:
        return [[a]], True
    if turn > 0:
        return [[a], [c]], False  # convex: the free cone is the union of two half-planes
    return [[a, c]], False  # concave: their intersection


def _merges(P1, f1, P2, f2, p1, p2) -> bool:
    """Whether the lower normal halflink at a two-contact critical point of the opening can be
    disconnected: ``proofs/escape_critical_values.md`` section 2, Farkas' lemma on the parts of
    the normal cone.  A decision resting on a zero multiplier is tried both ways (kept if either
    way disconnects it): the degenerate cases are kept."""
    d1, d2 = sub(p2, p1), sub(p1, p2)
    parts1, deg1 = _parts(P1, f1)
    parts2, deg2 = _parts(P2, f2)
    if deg1 or deg2:
        return True
    v1, v2 = f1[0] == "vertex", f2[0] == "vertex"

    def balance(n1, n2) -> int:
        # A squeeze: p2 - p1 in the cone of finger 1's normals and p1 - p2 in finger 2's.
        a, c = _cone3(d1, n1, v1), _cone3(d2, n2, v2)
        return -1 if -1 in (a, c) else (1 if a == c == 1 else 0)

    parts = [(a, c) for a in parts1 for c in parts2]
    own = [balance(*p) for p in parts]
    pairs = {(a, c): balance(parts[a][0] + parts[c][0], parts[a][1] + parts[c][1])
             for a, c in combinations(range(len(parts)), 2)}
    open_ = [("p", k) for k, v in enumerate(own) if v == 0] + [("q", k) for k, v in pairs.items() if v == 0]
    for choice in product((1, -1), repeat=len(open_)):
        pick = dict(zip(open_, choice))
        alive = [k for k, v in enumerate(own) if (pick[("p", k)] if v == 0 else v) == -1]
        if len(alive) < 2:
            continue
        root = {k: k for k in alive}
        for a, c in combinations(alive, 2):
            v = pairs[(a, c)]
            if (pick[("q", (a, c))] if v == 0 else v) == -1:
                root[_find(root, a)] = _find(root, c)
        if len({_find(root, a) for a in alive}) >= 2:
            return True
    return False


def _find(root, a):
    while root[a] != a:
        a = root[a]
    return a


def _class2(P1, P2, s0, win: _Window, out: List[PassageValue]) -> None:
    same = P1 is P2
    # A vertex and the foot of its perpendicular inside an edge (the vertex finger first as
    # finger 1, then as finger 2).
    for vf, Pv, Pe in ((0, P1, P2), (1, P2, P1)):
        for v in range(Pv.n):
            V = Pv.vertex(v)
            for k in range(Pe.n):
                a, e = Pe.vertex(k), Pe.edge_vector(k)
                u = dot(sub(V, a), e) / norm2(e)
                if not 0 < u < 1:
                    continue
                F = (a[0] + u * e[0], a[1] + u * e[1])
                mu = norm2(sub(V, F)) / s0
                if not win.holds(mu):
                    continue
                fv, fe = ("vertex", v), ("edge", k)
                if vf == 0:
                    keep = _merges(P1, fv, P2, fe, V, F)
                    feats = (fv, fe)
                else:
                    keep = _merges(P1, fe, P2, fv, F, V)
                    feats = (fe, fv)
                if keep:
                    out.append(PassageValue(mu, "saddle", feats))
    for v1 in range(P1.n):
        for v2 in range(P2.n):
            if same and v1 == v2:
                continue
            V1, V2 = P1.vertex(v1), P2.vertex(v2)
            if V1 == V2:
                continue
            mu = norm2(sub(V1, V2)) / s0
            if win.holds(mu) and _merges(P1, ("vertex", v1), P2, ("vertex", v2), V1, V2):
                out.append(PassageValue(mu, "saddle", (("vertex", v1), ("vertex", v2))))
    # Parallel edges with a common perpendicular chord inside both: a segment of critical points.
    for j in range(P1.n):
        ej, aj = P1.edge_vector(j), P1.vertex(j)
        for k in range(P2.n):
            if same and j == k:
                continue
            ek, ak = P2.edge_vector(k), P2.vertex(k)
            if cross(ej, ek) != 0:
                continue
            h = cross(ej, sub(ak, aj))
            if h == 0:
                continue
            if dot(P1.inward_normal(j), sub(ak, aj)) <= 0 or dot(P2.inward_normal(k), sub(aj, ak)) <= 0:
                # Not facing: along the segment's interior the normal cone is one convex part whose
                # lower half is not empty (connected); its ends are vertex strata, listed above.
                continue
            # Projections on ej's direction overlap (closed intervals).
            pa = sorted([Rational(0), norm2(ej)])
            pb = sorted([dot(sub(ak, aj), ej), dot(sub(P2.vertex(k + 1), aj), ej)])
            if max(pa[0], pb[0]) > min(pa[1], pb[1]):
                continue
            mu = h * h / norm2(ej) / s0
            if win.holds(mu):
                out.append(PassageValue(mu, "saddle", (("edge", j), ("edge", k))))


def _lin_sign(c0, c1, m) -> int:
    """Sign of ``c0 + c1 m`` at an exact ``m``."""
    if c1 == 0:
        return (c0 > 0) - (c0 < 0)
    s = compare(m, -c0 / c1)
    return s if c1 > 0 else -s


def _wall_edges(b, P1, j, P2, k, s0, win: _Window, out: List[PassageValue]) -> None:
    """Class 3, finger 1 on edge ``j`` of ``P1`` and finger 2 on edge ``k`` of ``P2``, both on one
    ray from ``b``: stationary values of the squared distance between the crossings."""
    aj, ej = P1.vertex(j), P1.edge_vector(j)
    ak, ek = P2.vertex(k), P2.edge_vector(k)
    nj, nk = (-ej[1], ej[0]), (-ek[1], ek[0])
    hf, hg = dot(nj, sub(aj, b)), dot(nk, sub(ak, b))
    if hf == 0 or hg == 0:
        return  # an edge line through b: its crossings are b itself (class 4) or the whole line
    found = []
    for u0, u1 in (((Rational(1), Rational(0)), (Rational(0), Rational(1))),
                   ((Rational(0), Rational(1)), (Rational(1), Rational(0)))):
        # u(m) = u0 + m u1: direction (1, m), then (m, 1).
        A = trim([dot(nj, u0), dot(nj, u1)])
        B = trim([dot(nk, u0), dot(nk, u1)])
        if not A or not B:
            continue
        N = trim(psub(pmul([hg], A), pmul([hf], B)))
        if not N:
            continue
        uu = trim([dot(u0, u0), 2 * dot(u0, u1), dot(u1, u1)])
        num = pmul(pmul(N, N), uu)
        den = pmul(pmul(A, A), pmul(B, B))
        dF = trim(psub(pmul(pderiv(num), den), pmul(num, pderiv(den))))
        if not dF:
            continue  # the distance is constant in the direction: its ends are vertex directions
        Aj = [dot(sub(b, aj), ej) * c for c in A]
        Rj = trim(padd(Aj, [hf * dot(u0, ej), hf * dot(u1, ej)]))
        Ak = [dot(sub(b, ak), ek) * c for c in B]
        Rk = trim(padd(Ak, [hg * dot(u0, ek), hg * dot(u1, ek)]))
        Ej, Ek = norm2(ej), norm2(ek)
        for m in real_roots(dF):
            sa = _lin_sign(A[0], A[1] if len(A) > 1 else 0, m)
            sb = _lin_sign(B[0], B[1] if len(B) > 1 else 0, m)
            sn = _lin_sign(N[0], N[1] if len(N) > 1 else 0, m)
            if sa == 0 or sb == 0 or sn == 0:
                continue
            if (hf > 0) - (hf < 0) != ((hg > 0) - (hg < 0)) * sa * sb:
                continue  # s_f = hf / A and s_g = hg / B on opposite sides of b
            ok = True
            for R, E, L, s in ((Rj, Ej, A, sa), (Rk, Ek, B, sb)):
                # The crossing's parameter on the edge is R / (L |e|^2): in [0, 1] when R / L >= 0
                # and (|e|^2 L - R) / L >= 0 (L's sign at m is s).
                R0, R1 = (R + [0, 0])[:2]
                L0, L1 = (L + [0, 0])[:2]
                if _lin_sign(R0, R1, m) * s < 0 or _lin_sign(E * L0 - R0, E * L1 - R1, m) * s < 0:
                    ok = False
                    break
            if not ok:
                continue
            mu = ratfun_at_exact(num, pmul(den, [s0]), m)
            if win.holds(mu):
                found.append(mu)
    for mu in found:
        out.append(PassageValue(mu.as_rational() if getattr(mu, "is_rational", False) else mu, "wall-edge-edge",
                                (("edge", j), ("edge", k))))


def _wall_vertex(b, Pv, v, Po, vfinger: int, s0, win: _Window, out: List[PassageValue]) -> None:
    """Class 3, the ray from ``b`` through vertex ``v`` of ``Pv`` (finger ``vfinger``'s polygon):
    the distance from the vertex to each crossing of the ray with ``Po``'s boundary."""
    V = Pv.vertex(v)
    u = sub(V, b)
    if u == (0, 0):
        return
    L2 = norm2(u)
    feats = (("vertex", v), None) if vfinger == 0 else (None, ("vertex", v))
    vals = []
    for k in range(Po.n):
        a, e = Po.vertex(k), Po.edge_vector(k)
        den = cross(u, e)
        w = sub(a, b)
        if den != 0:
            s = cross(w, e) / den
            r = cross(w, u) / den
            if s > 0 and 0 <= r <= 1 and s != 1:
                vals.append((s - 1) ** 2 * L2 / s0)
        if cross(w, u) == 0 and dot(w, u) > 0 and a != V:
            vals.append(norm2(sub(a, V)) / s0)
    for mu in vals:
        if win.holds(mu):
            out.append(PassageValue(mu, "wall-vertex", feats))


def _finger_at_com(b, Pat, Po, s0, win: _Window, out: List[PassageValue]) -> None:
    if point_in_polygon(Pat.vertices, b, strict=True):
        return
    for k in range(Po.n):
        a, e = Po.vertex(k), Po.edge_vector(k)
        u = dot(sub(b, a), e) / norm2(e)
        vals = [norm2(sub(a, b)) / s0]
        if 0 < u < 1:
            vals.append(cross(e, sub(b, a)) ** 2 / norm2(e) / s0)
        for mu in vals:
            if win.holds(mu):
                out.append(PassageValue(mu, "finger-at-com", (None, None)))


def saddle_values(Ps, s0, lo, hi, closed: bool = False) -> List[PassageValue]:
    """Class 2 alone (the two-finger saddles, degenerate points kept): the values
    :func:`passage_values` lists of kind ``"saddle"`` in the same window.

    The search uses it to make its own candidate list at least as fine as this enumeration's
    (a finer list is sound, ``proofs/passage.md`` section 5): a bracket the search certifies
    then never holds a second value here.

    Examples
    --------
    >>> from exactgrasp.geometry.polygon import Polygon
    >>> P = Polygon.from_vertices([(0, 0), (2, -2), (4, 0), (2, 2)])
    >>> sorted({str(v.mu) for v in saddle_values((P, P), Rational(4), Rational(1), Rational(3))})
    ['2']
    """
    out: List[PassageValue] = []
    _class2(Ps[0], Ps[1], s0, _Window(lo, hi, closed), out)
    return out


def passage_values(Ps, b, s0, lo, hi, closed: bool) -> List[PassageValue]:
    """The candidate values of ``mu = (sigma / sigma0)^2`` in ``[lo, hi]`` (``closed``) or ``(lo, hi]``.

    Parameters
    ----------
    Ps : (Polygon, Polygon)
        Finger 1's and finger 2's polygons (one object twice for point fingers), original frame.
    b : point
        The centre of mass.
    s0 : Rational
        ``sigma0^2``.
    lo, hi : exact numbers
        The window, as squared relative openings.
    closed : bool
        Include ``lo`` (then ``mu = 1``, the grasp opening, is a candidate when ``lo <= 1``).

    Returns
    -------
    list of PassageValue
        Every candidate in the window (repeated values for distinct strata).

    Notes
    -----
    ``proofs/escape_critical_values.md`` sections 2 and 4, ``proofs/passage.md`` section 5.

    Examples
    --------
    The diamond's four sides are two pairs of parallel edges facing each other at distance
    ``2 sqrt(2)`` (``mu = 2`` at the grasp opening 2): the minimum width.

    >>> from exactgrasp.geometry.polygon import Polygon
    >>> P = Polygon.from_vertices([(0, 0), (2, -2), (4, 0), (2, 2)])
    >>> vals = passage_values((P, P), (Rational(2), Rational(0)), Rational(4), Rational(1), Rational(3), False)
    >>> sorted({str(v.mu) for v in vals}), sorted({v.kind for v in vals})
    (['2'], ['saddle'])
    """
    P1, P2 = Ps
    win = _Window(lo, hi, closed)
    out: List[PassageValue] = []
    if closed and compare(lo, 1) <= 0 <= compare(hi, 1):
        out.append(PassageValue(Rational(1), "grasp-opening", (None, None)))
    _class2(P1, P2, s0, win, out)
    for j in range(P1.n):
        a1, c1 = P1.vertex(j), P1.vertex(j + 1)
        for k in range(P2.n):
            a2, c2 = P2.vertex(k), P2.vertex(k + 1)
            # The crossings are points of the two closed edges: their squared distance lies between
            # the edges' distance and their farthest end points' (rational bounds, only to skip).
            far = max(norm2(sub(p, q)) for p in (a1, c1) for q in (a2, c2)) / s0
            if compare(far, lo) < 0 or (not closed and compare(far, lo) == 0):
                continue
            if compare(segment_distance2(a1, c1, a2, c2) / s0, hi) > 0:
                continue
            _wall_edges(b, P1, j, P2, k, s0, win, out)
    for v in range(P1.n):
        _wall_vertex(b, P1, v, P2, 0, s0, win, out)
    for v in range(P2.n):
        _wall_vertex(b, P2, v, P1, 1, s0, win, out)
    _finger_at_com(b, P1, P2, s0, win, out)
    if P2 is not P1:
        _finger_at_com(b, P2, P1, s0, win, out)
    else:
        pass  # one polygon: the same distances for either finger at b
    return out
