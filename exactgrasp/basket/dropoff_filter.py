"""Certified, vectorised screens of the drop-off (numpy, doubles): saddle candidates and line patterns.

**Line patterns** (:func:`line_signs`): the five signs that decide a bounding line's high
intervals (:func:`exactgrasp.basket.sigma_space.intervals_of`) for a whole row of lines at
once; a line gets its pattern when every completion of the signs the doubles leave
undecided gives the same pattern, and is decided exactly otherwise.

**Saddle candidates** (:func:`screen`):

The saddles of ``sigma`` (:func:`exactgrasp.basket.dropoff._saddles`, paper section V) are
found among all vertex-edge, vertex-vertex and parallel edge-edge pairs: ``O(n^2)`` exact
tests, most of which fail on a large part.  Every condition of those tests is the sign of
a polynomial in the input coordinates; here each is evaluated for all pairs at once in
double precision with a proven error bound (the running bounds of
:class:`exactgrasp.statics.prefilter._Tracked`), and each pair gets one of three verdicts:

* **out** -- some condition certainly fails: the exact test would reject the pair;
* **sure** -- every condition certainly holds: the pair is a saddle (its exact data --
  the foot parameter ``u`` and ``sigma^2`` -- are still computed exactly);
* otherwise **open** -- the exact test decides, as without the filter.

So the saddles found, their exact values and their order are those of the exact loops.

The conditions (``w = V - P_k``, ``g = w . e_k``, ``L = |e_k|^2``; exact identities, ``L > 0``):

* vertex ``v`` against edge ``k``: ``0 < g < L`` (the foot inside the edge), the vertex
  convex (exact, per vertex), ``L (w . a) - g (e_k . a) < 0`` for ``a = e_v`` and
  ``a = -e_(v-1)`` (``r . a < 0`` with ``r = w - (g/L) e_k`` the chord), ``w . n_k > 0``
  (the vertex on the inner side of edge ``k``) and ``L |w|^2 - g^2 - sigma0^2 L >= 0``
  (``|r|^2 >= sigma0^2``);
* vertices ``v1, v2`` (``r = V1 - V2``): ``|r|^2 >= sigma0^2``, the four chord derivatives
  ``r . e1_(v1)``, ``-r . e1_(v1-1)``, ``r . e2_(v2)``, ``-r . e2_(v2-1)`` of one strict
  sign, and ``-r`` in vertex ``v1``'s cone of inward normals, ``r`` in ``v2``'s (two cross
  products each, oriented by the exact sign of the vertex's turn);
* edges ``j, k``: ``e_j x e_k = 0`` (parallel), the rest exactly.
"""
from __future__ import annotations

from typing import Any, List, Optional, Tuple

import numpy as np

from ..geometry.polygon import Polygon
from ..statics.prefilter import _BLOCK, _Tracked

__all__ = ["SaddleScreen", "screen", "line_signs"]


def _col(t: _Tracked) -> _Tracked:
    return _Tracked(t.v[None, :], t.e[None, :])


def _row(t: _Tracked, blk: slice) -> _Tracked:
    return _Tracked(t.v[blk, None], t.e[blk, None])


class SaddleScreen:
    """The verdicts of the module docstring for one pair of polygons.

    Attributes
    ----------
    foot : list of (open, sure) boolean arrays, shape (n_vertex_polygon, n_edge_polygon)
        Vertex-edge pairs, one entry per finger order (``[0]``: vertices of ``P1``
        against edges of ``P2``; ``[1]``: vertices of ``P2`` against edges of ``P1``).
        ``open`` includes ``sure``.
    corner : (open, sure) boolean arrays, shape (n1, n2)
    parallel : boolean array, shape (n1, n2)
        Edge pairs that may be parallel.
    """

    def __init__(self, foot, corner, parallel) -> None:
        self.foot, self.corner, self.parallel = foot, corner, parallel


def _exact_vectors(P: Polygon):
    n = P.n
    X = _Tracked.of([x for x, _ in P.vertices])
    Y = _Tracked.of([y for _, y in P.vertices])
    ex = _Tracked.of([P.edge_vector(j)[0] for j in range(n)])
    ey = _Tracked.of([P.edge_vector(j)[1] for j in range(n)])
    L = _Tracked.of([P.edge_length2(j) for j in range(n)])
    turn = np.array([(lambda t: (t > 0) - (t < 0))(P.turn(v)) for v in range(n)], dtype=int)
    return X, Y, ex, ey, L, turn


def _prev(t: _Tracked) -> _Tracked:
    return _Tracked(np.roll(t.v, 1), np.roll(t.e, 1))


def _foot(Pv, Pe, s0: _Tracked, same: bool) -> Tuple[np.ndarray, np.ndarray]:
    Xv, Yv, exv, eyv, _, turn = Pv
    Xe, Ye, exe, eye, Le, _ = Pe
    nv, ne = len(Xv.v), len(Xe.v)
    ax, ay = exv, eyv
    bx, by = -_prev(exv), -_prev(eyv)
    open_ = np.zeros((nv, ne), dtype=bool)
    sure = np.zeros((nv, ne), dtype=bool)
    Pkx, Pky, Vkx, Vky, L = _col(Xe), _col(Ye), _col(exe), _col(eye), _col(Le)
    rows = max(1, _BLOCK // max(ne, 1))
    for start in range(0, nv, rows):
        blk = slice(start, min(nv, start + rows))
        wx, wy = _row(Xv, blk) - Pkx, _row(Yv, blk) - Pky
        g = wx * Vkx + wy * Vky
        lg = L - g
        rax, ray, rbx, rby = _row(ax, blk), _row(ay, blk), _row(bx, blk), _row(by, blk)
        c_a = L * (wx * rax + wy * ray) - g * (Vkx * rax + Vky * ray)
        c_b = L * (wx * rbx + wy * rby) - g * (Vkx * rbx + Vky * rby)
        c_n = wy * Vkx - wx * Vky
        c_s = L * (wx * wx + wy * wy) - g * g - s0 * L
        convex = (turn[blk] > 0)[:, None]
        out = (g.negative() | lg.negative() | c_a.positive() | c_b.positive() | c_n.negative() | c_s.negative()
               | ~convex)
        ok = g.positive() & lg.positive() & c_a.negative() & c_b.negative() & c_n.positive() & c_s.positive() & convex
        open_[blk] = ~out
        sure[blk] = ok
    if same:
        v = np.arange(nv)
        open_[v, v] = sure[v, v] = False
        open_[v, (v - 1) % ne] = sure[v, (v - 1) % ne] = False
    return open_, sure


def _corner(P1, P2, s0: _Tracked, same: bool) -> Tuple[np.ndarray, np.ndarray]:
    X1, Y1, e1x, e1y, _, turn1 = P1
    X2, Y2, e2x, e2y, _, turn2 = P2
    n1, n2 = len(X1.v), len(X2.v)
    e1px, e1py = _prev(e1x), _prev(e1y)
    e2px, e2py = _prev(e2x), _prev(e2y)
    # Inward normal n = (-e_y, e_x); vertex v's cone is spanned by n_(v-1) and n_v, ordered
    # counter-clockwise by the sign of the turn at v (cross(n_(v-1), n_v) = cross(e_(v-1), e_v)).
    def cone(ex, ey, epx, epy, turn):
        ax, ay = -epy, epx        # n_(v-1)
        cx, cy = -ey, ex          # n_v
        flip = turn < 0
        ax2 = _Tracked(np.where(flip, cx.v, ax.v), np.where(flip, cx.e, ax.e))
        ay2 = _Tracked(np.where(flip, cy.v, ay.v), np.where(flip, cy.e, ay.e))
        cx2 = _Tracked(np.where(flip, ax.v, cx.v), np.where(flip, ax.e, cx.e))
        cy2 = _Tracked(np.where(flip, ay.v, cy.v), np.where(flip, ay.e, cy.e))
        return ax2, ay2, cx2, cy2

    a1x, a1y, c1x, c1y = cone(e1x, e1y, e1px, e1py, turn1)
    a2x, a2y, c2x, c2y = cone(e2x, e2y, e2px, e2py, turn2)
    cols = [_col(t) for t in (X2, Y2, e2x, e2y, e2px, e2py, a2x, a2y, c2x, c2y)]
    X2c, Y2c, e2xc, e2yc, e2pxc, e2pyc, a2xc, a2yc, c2xc, c2yc = cols
    open_ = np.zeros((n1, n2), dtype=bool)
    sure = np.zeros((n1, n2), dtype=bool)
    rows = max(1, _BLOCK // max(n2, 1))
    for start in range(0, n1, rows):
        blk = slice(start, min(n1, start + rows))
        rx, ry = _row(X1, blk) - X2c, _row(Y1, blk) - Y2c
        s2 = rx * rx + ry * ry
        c_s = s2 - s0
        ts = [rx * _row(e1x, blk) + ry * _row(e1y, blk),
              -(rx * _row(e1px, blk) + ry * _row(e1py, blk)),
              rx * e2xc + ry * e2yc,
              -(rx * e2pxc + ry * e2pyc)]
        pos = [t.positive() for t in ts]
        neg = [t.negative() for t in ts]
        # -r in v1's cone: cross(a1, -r) >= 0, cross(-r, c1) >= 0; r in v2's cone likewise.
        k1 = -(_row(a1x, blk) * ry - _row(a1y, blk) * rx)
        k2 = -(rx * _row(c1y, blk) - ry * _row(c1x, blk))
        k3 = a2xc * ry - a2yc * rx
        k4 = rx * c2yc - ry * c2xc
        ks = [k1, k2, k3, k4]
        mixed = (pos[0] | pos[1] | pos[2] | pos[3]) & (neg[0] | neg[1] | neg[2] | neg[3])
        out = c_s.negative() | mixed | k1.negative() | k2.negative() | k3.negative() | k4.negative()
        one_sign = (pos[0] & pos[1] & pos[2] & pos[3]) | (neg[0] & neg[1] & neg[2] & neg[3])
        ok = c_s.positive() & one_sign & np.logical_and.reduce([k.positive() for k in ks])
        open_[blk] = ~out
        sure[blk] = ok
    if same:
        v = np.arange(n1)
        open_[v, v] = sure[v, v] = False
    return open_, sure


def _parallel(P1, P2, same: bool) -> np.ndarray:
    _, _, e1x, e1y, _, _ = P1
    _, _, e2x, e2y, _, _ = P2
    n1, n2 = len(e1x.v), len(e2x.v)
    maybe = np.zeros((n1, n2), dtype=bool)
    cx, cy = _col(e2x), _col(e2y)
    rows = max(1, _BLOCK // max(n2, 1))
    for start in range(0, n1, rows):
        blk = slice(start, min(n1, start + rows))
        c = _row(e1x, blk) * cy - _row(e1y, blk) * cx
        maybe[blk] = ~(c.positive() | c.negative())
    if same:
        v = np.arange(n1)
        maybe[v, v] = False
    return maybe


def screen(P1: Polygon, P2: Polygon, s0: Any) -> Optional[SaddleScreen]:
    """The :class:`SaddleScreen` of finger 1's polygon ``P1`` and finger 2's ``P2`` at ``sigma0^2 = s0``.

    ``None`` when the input does not fit in doubles (then every pair is tested exactly).

    Examples
    --------
    >>> from exactgrasp.numbers import Rational
    >>> sq = Polygon.from_vertices([(0, 0), (2, 0), (2, 2), (0, 2)])
    >>> f = screen(sq, sq, Rational(1))
    >>> bool(f.corner[1][0, 2]), bool(f.corner[0][0, 1]), bool(f.parallel[0, 2])  # diagonal, side, opposite
    (False, False, True)
    """
    try:
        A = _exact_vectors(P1)
        B = A if P2 is P1 else _exact_vectors(P2)
        t0 = _Tracked.of([s0])
    except OverflowError:
        return None
    for t in A[:5] + B[:5]:
        if not np.all(np.isfinite(t.v)) or not np.all(np.isfinite(t.e)):
            return None
    same = P2 is P1
    foot: List[Tuple[np.ndarray, np.ndarray]] = [_foot(A, B, t0, same)]
    if not same:
        foot.append(_foot(B, A, t0, False))
    return SaddleScreen(foot, _corner(A, B, t0, same), _parallel(A, B, same))


# -- line patterns ---------------------------------------------------------------------
_UNKNOWN = 3  # sign code for "not certified" (codes 0, 1, 2 are the signs -1, 0, +1)


def _sign_codes(t: _Tracked) -> np.ndarray:
    return np.where(t.positive(), 2, np.where(t.negative(), 0, _UNKNOWN)).astype(np.int8)


_TABLE = None


def _pattern_table() -> np.ndarray:
    """Pattern id for every code of ``(disc, f(0), f(1), h, 1 - h)`` with undecided signs.

    Index ``disc * 256 + sfa * 64 + sfb * 16 + sh0 * 4 + sh1`` (disc code 0: <= 0, 1: > 0,
    2: undecided); -1 when the completions of the undecided signs disagree.
    """
    global _TABLE
    if _TABLE is None:
        from itertools import product

        from .sigma_space import _signs_pattern

        table = np.full(3 * 256, -1, dtype=np.int32)
        for d, a, b, h0, h1 in product(range(3), range(4), range(4), range(4), range(4)):
            opts = [(x,) if x != _UNKNOWN else (0, 1, 2) for x in (a, b, h0, h1)]
            discs = (d == 1,) if d != 2 else (False, True)
            got = {_signs_pattern(dp, sa - 1, sb - 1, s0 - 1, s1 - 1)
                   for dp in discs for sa, sb, s0, s1 in product(*opts)}
            table[d * 256 + a * 64 + b * 16 + h0 * 4 + h1] = got.pop() if len(got) == 1 else -1
        _TABLE = table
    return _TABLE


def line_signs(cs, kind: str, i: int) -> np.ndarray:
    """Pattern ids of the lines ``H(i, v)`` for every vertex ``v`` of ``P2`` (``kind = "H"``) or
    ``V(i, k)`` for every edge ``k`` of ``P2`` (``"V"``); -1 where the doubles leave the
    pattern undecided (the caller decides it exactly).  See the module docstring.

    Examples
    --------
    >>> from exactgrasp.basket.sigma_space import ContactSpaceSigma, _PATTERNS
    >>> from exactgrasp.numbers import Rational
    >>> sq = Polygon.from_vertices([(0, 0), (2, 0), (2, 2), (0, 2)])
    >>> row = line_signs(ContactSpaceSigma(sq, Rational(1)), "H", 0)
    >>> [_PATTERNS[p] for p in row][2]    # edge 0 against vertex 2: sigma^2 >= 1 all along
    ((0, 1, False, False),)
    """
    P, P2 = cs.P, cs.P2
    n2 = P2.n
    try:
        X2, Y2, e2x, e2y, _, _ = _cached_vectors(cs, P2)
        px, py = _Tracked.of([P.vertex(i)[0]]), _Tracked.of([P.vertex(i)[1]])
        s0 = _Tracked.of([cs.s0])
        if kind == "H":
            e = P.edge_vector(i)
            bx, by = _Tracked.of([e[0]]), _Tracked.of([e[1]])
            c2 = _Tracked.of([P.edge_length2(i)])
        else:
            bx, by = -e2x, -e2y
            c2 = _cached_length2(cs, P2)
    except OverflowError:
        return np.full(n2, -1, dtype=np.int32)
    return _line_patterns(px, py, X2, Y2, bx, by, c2, s0)


def _line_patterns(px, py, X2, Y2, bx, by, c2, s0) -> np.ndarray:
    """Pattern ids of the quadratics ``|p + h b - X2|^2 - s0`` in ``h`` over ``[0, 1]`` (tracked
    doubles, elementwise with broadcasting); -1 where the doubles leave a sign undecided."""
    ax, ay = px - X2, py - Y2
    c0 = ax * ax + ay * ay
    c1 = (ax * bx + ay * by).scaled(2.0)
    f0 = c0 - s0
    disc = c1 * c1 - (c2 * f0).scaled(4.0)
    fb = f0 + c1 + c2
    d = np.where(disc.positive(), 1, np.where(disc.negative(), 0, 2)).astype(np.int32)
    # h = -c1 / (2 c2) with c2 > 0: sign(h) = sign(-c1), sign(1 - h) = sign(2 c2 + c1).
    idx = (d * 256 + _sign_codes(f0).astype(np.int32) * 64 + _sign_codes(fb).astype(np.int32) * 16
           + _sign_codes(-c1).astype(np.int32) * 4 + _sign_codes(c2.scaled(2.0) + c1).astype(np.int32))
    finite = np.isfinite(disc.v) & np.isfinite(disc.e) & np.isfinite(fb.e) & np.isfinite(c1.e)
    return np.where(finite, _pattern_table()[idx], -1).astype(np.int32)


def line_signs_rows(cs, kind: str, rows: range) -> np.ndarray:
    """:func:`line_signs` for the rows ``i`` in ``rows`` at once: an array ``(len(rows), n2)``.

    The same elementwise double operations on the same operands as row by row (the row's
    scalars broadcast along the row), so the same verdicts; one numpy pass instead of one
    per row.

    Examples
    --------
    >>> from exactgrasp.basket.sigma_space import ContactSpaceSigma
    >>> from exactgrasp.numbers import Rational
    >>> sq = Polygon.from_vertices([(0, 0), (2, 0), (2, 2), (0, 2)])
    >>> cs = ContactSpaceSigma(sq, Rational(1))
    >>> bool((line_signs_rows(cs, "V", range(4))[2] == line_signs(cs, "V", 2)).all())
    True
    """
    P, P2 = cs.P, cs.P2
    n2 = P2.n
    m = len(rows)
    try:
        X2, Y2, e2x, e2y, L2, _ = _cached_vectors(cs, P2)
        X1, Y1, e1x, e1y, L1, _ = _cached_first(cs, P)
        s0 = _Tracked.of([cs.s0])
    except OverflowError:
        return np.full((m, n2), -1, dtype=np.int32)
    sel = np.arange(rows.start, rows.stop, rows.step)
    px, py = _pick(X1, sel), _pick(Y1, sel)
    X2, Y2 = _col(X2), _col(Y2)
    if kind == "H":
        bx, by, c2 = _pick(e1x, sel), _pick(e1y, sel), _pick(L1, sel)
    else:
        bx, by, c2 = -_col(e2x), -_col(e2y), _col(L2)
    out = _line_patterns(px, py, X2, Y2, bx, by, c2, s0)
    return np.broadcast_to(out, (m, n2))


def _pick(t: _Tracked, sel: np.ndarray) -> _Tracked:
    return _Tracked(t.v[sel, None], t.e[sel, None])


def _cached_first(cs, P):
    """Finger 1's polygon as tracked doubles (the same conversions as the row screens')."""
    if getattr(cs, "_vectors1", None) is None:
        cs._vectors1 = _cached_vectors(cs, P) if P is cs.P2 else _exact_vectors(P)
    return cs._vectors1


def _cached_vectors(cs, P):
    if cs._vectors is None:
        cs._vectors = _exact_vectors(P)
    return cs._vectors


def _cached_length2(cs, P):
    return _cached_vectors(cs, P)[4]

