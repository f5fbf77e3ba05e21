"""Certified, vectorised pruning of the layout's candidate pairs (numpy, doubles).

A two-finger equilibrium needs gravity's reaction ``+y`` in the cone of the
contact normals (the force part of the balance).  For every pair of edges
the test "``+y`` is in the cone of ``n_a, n_c``" is decided here for all
pairs at once in double precision with a proven error bound; a pair is
*pruned* only when the doubles prove the test fails, never on a guess.  The
exact (or filtered) code then runs only on the pairs that survive, so the
layout is output-sensitive in practice while staying exact: the set of
stances it returns is unchanged (``tests/test_layout.py`` compares pruned
and unpruned layouts).

Error bound.  Inputs are rationals rounded to the nearest double
(``|x^ - x| <= u |x|``, ``u = 2^-53``); rounding is monotone, so the sign of
a coordinate difference is certain when the two doubles differ.  A normal
component ``n = x_{j+1} - x_j`` is computed with ``|n^ - n| <= 3u s`` where
``s = |x^_j| + |x^_{j+1}|``, and the cross product
``d = a_x c_y - a_y c_x`` of two such normals within
``10 u (s_ax s_cy + s_ay s_cx)`` (first-order terms ``8u``, the rest covers
the products, the subtraction and the bound's own rounding).  ``|d^|``
above that bound certifies ``sign(d)``.

Moment part.  Beyond the force cone, the moment balance is tested for all
pairs too, with the running error bounds of :class:`_Tracked` (every double
carries an absolute bound on its distance to the exact value, propagated
through ``+ - *`` by the standard first-order-free formulas, inflated once at
the test).  A pair is pruned only on a certificate that the exact code would
find no stance:

* edge-edge: the moment ``lam_1 m_j(u1) + lam_2 m_k(u2)`` (``m`` the third
  wrench component, affine in ``u``) has one strict sign at the four corners of
  the unit square (paper Lemma II.1: the stances are its zero set);
* vertex-edge: the 3x3 determinant ``D(u)`` keeps one strict sign on ``[0, 1]``
  (so the solution is Cramer's everywhere) and two of the Cramer numerators,
  signed by ``D``, have a non-negative combination negative at ``u = 0`` and
  ``u = 1`` (then they are never both ``>= 0``: Helly in one dimension);
* vertex-vertex: each of the four column triples is regular with a Cramer
  component of certain negative sign (Caratheodory: a feasible system has a
  non-negative basic solution on an independent triple, and a regular
  triple's solution is unique).
"""
from __future__ import annotations

from typing import Any, List, Optional, Sequence, Tuple

import numpy as np

from ..numbers.doubles import scale_exponent, scaled
from ..numbers.kernel import exact_value

_U = 2.0 ** -53
_TINY = 2.0 ** -1000     # absorbs underflow of the error terms (a bound that large never certifies)
_INFLATE = 1.0 + 2.0 ** -40  # rounding of the error bounds' own arithmetic
_BLOCK = 1 << 18         # elements per row block of the n x n tables (memory stays O(n) blocks)


class _Tracked:
    """Doubles with absolute error bounds: ``|v - exact| <= e`` elementwise."""

    __slots__ = ("v", "e")

    def __init__(self, v: np.ndarray, e: np.ndarray) -> None:
        self.v, self.e = v, e

    @staticmethod
    def of(values: Sequence[float]) -> "_Tracked":
        # The doubles of (scaled) rationals: each within one unit in the last place of the
        # exact value (truncating or nearest), or within _TINY when it underflowed.
        v = np.array(values, dtype=float)
        return _Tracked(v, 2 * _U * np.abs(v) + _TINY)

    def __getitem__(self, idx) -> "_Tracked":
        return _Tracked(self.v[idx], self.e[idx])

    def __add__(self, o: "_Tracked") -> "_Tracked":
        v = self.v + o.v
        return _Tracked(v, self.e + o.e + _U * np.abs(v) + _TINY)

    def __sub__(self, o: "_Tracked") -> "_Tracked":
        v = self.v - o.v
        return _Tracked(v, self.e + o.e + _U * np.abs(v) + _TINY)

    def __neg__(self) -> "_Tracked":
        return _Tracked(-self.v, self.e)

    def __mul__(self, o: "_Tracked") -> "_Tracked":
        v = self.v * o.v
        return _Tracked(v, np.abs(self.v) * o.e + np.abs(o.v) * self.e + self.e * o.e
                        + _U * np.abs(v) + _TINY)

    def scaled(self, c: np.ndarray) -> "_Tracked":
        """``c * self`` for doubles ``c`` taken as exact multipliers."""
        v = c * self.v
        return _Tracked(v, np.abs(c) * self.e + _U * np.abs(v) + _TINY)

    def positive(self) -> np.ndarray:
        return self.v > self.e * _INFLATE

    def negative(self) -> np.ndarray:
        return self.v < -self.e * _INFLATE


def _cross3(a: Sequence[_Tracked], b: Sequence[_Tracked]) -> List[_Tracked]:
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def _dot_table(rows: Sequence[_Tracked], cols: Sequence[_Tracked], block: slice) -> _Tracked:
    """``rows[v] . cols[k]`` for ``v`` in ``block`` and every ``k`` (3-vectors, tracked).

    Error: the inputs' bounds propagate as in :meth:`_Tracked.__mul__`; the three
    products and two additions in doubles add at most ``4u sum |a_r c_r|``
    (``gamma_3 < 4u`` for a sum of three rounded products).
    """
    val = err = mag = None
    for r in range(3):
        av, ae = rows[r].v[block, None], rows[r].e[block, None]
        cv, ce = cols[r].v[None, :], cols[r].e[None, :]
        p = av * cv
        q = np.abs(av) * ce + np.abs(cv) * ae + ae * ce
        if val is None:
            val, err, mag = p, q, np.abs(p)
        else:
            val += p
            err += q
            mag += np.abs(p)
    return _Tracked(val, err + 4 * _U * mag + 4 * _TINY)


def _never_both_nonnegative(p0: _Tracked, p1: _Tracked, q0: _Tracked, q1: _Tracked) -> np.ndarray:
    """Certified: no ``u`` in [0, 1] has ``p(u) >= 0`` and ``q(u) >= 0`` (``p, q`` affine, given at 0 and 1).

    The certificate is a combination ``mu p + (1 - mu) q`` negative at both ends
    (any pair of non-negative doubles is a valid one).  ``mu`` is the value that
    equalises the two end values, the minimiser of the larger one when it lies
    in (0, 1); the ends ``mu = 0, 1`` are the one-function tests, done apart.
    """
    a0, a1 = p0.v - q0.v, p1.v - q1.v
    with np.errstate(divide="ignore", invalid="ignore"):
        mu = np.where(a0 != a1, (q1.v - q0.v) / (a0 - a1), 0.5)
    mu = np.clip(np.nan_to_num(mu, nan=0.5), 0.0, 1.0)
    nu = 1.0 - mu
    h0 = p0.scaled(mu) + q0.scaled(nu)
    h1 = p1.scaled(mu) + q1.scaled(nu)
    return h0.negative() & h1.negative()


class PairFilter:
    """Which edge pairs, vertex-edge pairs and vertex pairs may hold an equilibrium.

    Parameters
    ----------
    vertices : sequence of (x, y)
        Exact rational vertices (counter-clockwise).
    com : (x, y), optional
        Exact centre of mass; enables the moment tests.

    Attributes
    ----------
    edge_pair : ndarray of bool, shape (n, n)
        ``+y`` may lie in the cone of the inward normals of edges ``a`` and ``c``.
    single_up : ndarray of bool, shape (n,)
        The inward normal of the edge may point straight up.
    horizontal : ndarray of bool, shape (n,)
        The edge may be horizontal.
    edge_edge : ndarray of bool, shape (n, n)
        ``edge_pair`` and, given ``com``, the moment balance may hold on the rectangle.
    vertex_edge_moment, vertex_vertex_moment : ndarray of bool, shape (n, n), or None
        Given ``com``: the vertex-edge / vertex-vertex wrench system may have a
        non-negative solution (``None`` without ``com``).

    Examples
    --------
    >>> f = PairFilter([(0, 0), (2, -2), (4, 0), (2, 2)])   # a diamond
    >>> bool(f.edge_pair[0, 1]), bool(f.edge_pair[2, 3])     # the two lower edges / the two upper
    (True, False)
    """

    def __init__(self, vertices: Sequence[Tuple[Any, Any]], com: Optional[Tuple[Any, Any]] = None) -> None:
        # Every test below is the sign of a polynomial that is homogeneous in the coordinates
        # (vertices and centre of mass together), so an exact power-of-two scaling into [-1, 1]
        # changes no sign; after it no double overflows and what underflows is within _TINY.
        coords = [c for p in vertices for c in p] + (list(com) if com is not None else [])
        k = scale_exponent(coords)
        flat = scaled(coords, k)
        n = len(vertices)
        X = np.array(flat[: 2 * n], dtype=float).reshape(n, 2) if n else np.zeros((0, 2))
        self._scaled = (X, tuple(flat[2 * n:]) if com is not None else None)
        self.n = n
        self.valid = bool(np.all(np.isfinite(X))) and n >= 3
        if not self.valid:
            return
        Xn = np.roll(X, -1, axis=0)
        # Inward normal of edge j: rot90(P_{j+1} - P_j) = (y_j - y_{j+1}, x_{j+1} - x_j).
        nx = X[:, 1] - Xn[:, 1]
        ny = Xn[:, 0] - X[:, 0]
        sx = np.abs(X[:, 1]) + np.abs(Xn[:, 1])
        sy = np.abs(X[:, 0]) + np.abs(Xn[:, 0])
        # Signs of coordinate differences are exact when the doubles differ.
        nx_sign = np.sign(nx)
        ny_sign = np.sign(ny)
        nx_certain = X[:, 1] != Xn[:, 1]
        ny_certain = X[:, 0] != Xn[:, 0]
        self.horizontal = ~nx_certain  # n_x = 0 <=> the edge is horizontal
        self.single_up = (~nx_certain) & ~(ny_certain & (ny_sign < 0))
        d = nx[:, None] * ny[None, :] - ny[:, None] * nx[None, :]
        bound = 10 * _U * (sx[:, None] * sy[None, :] + sy[:, None] * sx[None, :]) + 1e-300
        d_certain = np.abs(d) > bound
        d_sign = np.sign(d)
        # lambda_a = -c_x / d >= 0 and lambda_c = a_x / d >= 0 (Cramer on [n_a, n_c] lambda = e_y).
        la_neg = nx_certain[None, :] & (-nx_sign[None, :] * d_sign < 0)
        lc_neg = nx_certain[:, None] & (nx_sign[:, None] * d_sign < 0)
        excluded = d_certain & (la_neg | lc_neg)
        self.edge_pair = ~excluded
        prev = np.roll(np.arange(n), 1)
        self.vertex_cone = self.edge_pair[prev, np.arange(n)] | self.single_up[prev] | self.single_up
        self.edge_edge = self.edge_pair
        self.vertex_edge_moment = self.vertex_vertex_moment = None
        if com is not None:
            self._moment_tests()

    def _moment_tests(self) -> None:
        """The moment part for all pairs (see the module docstring); fills the ``*_moment`` masks."""
        n = self.n
        X, com = self._scaled
        xs = _Tracked.of(X[:, 0])
        ys = _Tracked.of(X[:, 1])
        bx, by = _Tracked.of([com[0]] * n), _Tracked.of([com[1]] * n)
        nxt = np.roll(np.arange(n), -1)
        prv = np.roll(np.arange(n), 1)
        # Inward normal of edge j and the wrench (n, (c - b) x n) of contacts at its two ends.
        nx, ny = ys - ys[nxt], xs[nxt] - xs
        rx0, ry0 = xs - bx, ys - by
        rx1, ry1 = rx0[nxt], ry0[nxt]
        m0 = rx0 * ny - ry0 * nx
        m1 = rx1 * ny - ry1 * nx
        c0 = (nx, ny, m0)
        c1 = (nx, ny, m1)
        # Vertex v pushes along n_{v-1} and n_v at P_v (moment arms from P_v, i.e. rx0, ry0).
        nxp, nyp = nx[prv], ny[prv]
        a = (nxp, nyp, rx0 * nyp - ry0 * nxp)
        bcol = (nx, ny, m0)
        zero = _Tracked(np.zeros(n), np.zeros(n))
        one = _Tracked(np.ones(n), np.zeros(n))
        e = (zero, one, zero)
        A = _cross3(a, bcol)        # det[a, b, x] = A . x
        B1 = _cross3(e, bcol)       # det[e, b, x]
        B2 = _cross3(a, e)          # det[a, e, x]
        rows = max(1, _BLOCK // max(n, 1))
        ee = np.array(self.edge_pair, copy=True)
        ve = np.ones((n, n), dtype=bool)
        vv = np.ones((n, n), dtype=bool)
        for start in range(0, n, rows):
            blk = slice(start, min(n, start + rows))
            ee[blk] &= ~self._edge_edge_excluded(nx, m0, m1, blk)
            ve[blk] = ~self._vertex_edge_excluded(A, B1, B2, c0, c1, blk)
            vv[blk] = ~self._vertex_vertex_excluded(A, B1, B2, a, bcol, blk)
        self.edge_edge = ee
        self.vertex_edge_moment = ve
        # Row v1 holds the two triples with both columns of v1, row v2 the other two:
        # the pair is excluded only when all four are, i.e. it survives in either order.
        self.vertex_vertex_moment = vv | vv.T

    @staticmethod
    def _edge_edge_excluded(nx: _Tracked, m0: _Tracked, m1: _Tracked, blk: slice) -> np.ndarray:
        # Scaled by det[n_j, n_k]: lam_1 ~ -n_k,x and lam_2 ~ n_j,x; the moment
        # -n_k,x m_j(u1) + n_j,x m_k(u2) is affine on the square: test its corners.
        def col(t: _Tracked) -> _Tracked:
            return _Tracked(t.v[None, :], t.e[None, :])

        def row(t: _Tracked) -> _Tracked:
            t = t[blk]
            return _Tracked(t.v[:, None], t.e[:, None])

        lk = -col(nx)
        lj = row(nx)
        corners = [lk * row(mj) + lj * col(mk) for mj in (m0, m1) for mk in (m0, m1)]
        pos = np.logical_and.reduce([c.positive() for c in corners])
        neg = np.logical_and.reduce([c.negative() for c in corners])
        return pos | neg

    @staticmethod
    def _vertex_edge_excluded(A, B1, B2, c0, c1, blk: slice) -> np.ndarray:
        D0, D1 = _dot_table(A, c0, blk), _dot_table(A, c1, blk)
        s_pos = D0.positive() & D1.positive()
        s_neg = D0.negative() & D1.negative()
        regular = s_pos | s_neg
        sgn = np.where(s_neg, -1.0, 1.0)
        # Cramer numerators at u = 0 and 1, signed by D: lambda_i >= 0 iff g_i >= 0.
        N3 = A[1][blk]
        n3 = _Tracked(N3.v[:, None] * np.ones(D0.v.shape[1]), N3.e[:, None] * np.ones(D0.v.shape[1]))
        g = [(_dot_table(B1, c0, blk).scaled(sgn), _dot_table(B1, c1, blk).scaled(sgn)),
             (_dot_table(B2, c0, blk).scaled(sgn), _dot_table(B2, c1, blk).scaled(sgn)),
             (n3.scaled(sgn), n3.scaled(sgn))]
        out = np.zeros(D0.v.shape, dtype=bool)
        for i in range(3):
            out |= g[i][0].negative() & g[i][1].negative()
            for k in range(i + 1, 3):
                out |= _never_both_nonnegative(g[i][0], g[i][1], g[k][0], g[k][1])
        return regular & out

    @staticmethod
    def _vertex_vertex_excluded(A, B1, B2, a, bcol, blk: slice) -> np.ndarray:
        # Triples (a1, b1, a2) and (a1, b1, b2) of vertex v1 = row with a column of v2;
        # the other two triples are the same tables with the roles swapped (vv & vv.T).
        out = None
        for x in (a, bcol):
            D = _dot_table(A, x, blk)
            Dp, Dn = D.positive(), D.negative()
            regular = Dp | Dn
            sgn = np.where(Dn, -1.0, 1.0)
            N1 = _dot_table(B1, x, blk).scaled(sgn)
            N2 = _dot_table(B2, x, blk).scaled(sgn)
            N3 = A[1][blk]
            n3 = _Tracked(N3.v[:, None] * sgn, N3.e[:, None] * np.ones(sgn.shape[1]))
            bad = regular & (N1.negative() | N2.negative() | n3.negative())
            out = bad if out is None else out & bad
        return out

    # -- candidate sets ---------------------------------------------------------------
    def vertex_edge(self, v: int) -> Optional[np.ndarray]:
        """Edges ``k`` for which vertex ``v`` and edge ``k`` may balance gravity."""
        if not self.valid:
            return None
        p = (v - 1) % self.n
        m = self.edge_pair[p] | self.edge_pair[v] | self.single_up
        if self.vertex_cone[v]:
            m = np.ones(self.n, dtype=bool)
        if self.vertex_edge_moment is not None:
            m = m & self.vertex_edge_moment[v]
        return m

    def vertex_vertex(self, v: int) -> Optional[np.ndarray]:
        """Vertices ``w`` for which the vertex pair ``(v, w)`` may balance gravity (force part)."""
        if not self.valid:
            return None
        if self.vertex_cone[v]:
            m = np.ones(self.n, dtype=bool)
            return m if self.vertex_vertex_moment is None else m & self.vertex_vertex_moment[v]
        p = (v - 1) % self.n
        e = self.edge_pair[p] | self.edge_pair[v]  # v's normals against each edge
        m = self.vertex_cone | e | np.roll(e, 1)  # w's edges are w - 1 and w
        if self.vertex_vertex_moment is not None:
            m = m & self.vertex_vertex_moment[v]
        return m


def pair_filter(polygon, com=None) -> PairFilter:
    """The :class:`PairFilter` of a polygon in any number field (its exact input values).

    With the centre of mass ``com`` the moment part is tested too.

    Examples
    --------
    >>> from exactgrasp.geometry.polygon import Polygon
    >>> f = pair_filter(Polygon.from_vertices([(0, 0), (2, 0), (2, 1), (0, 1)]))
    >>> bool(f.edge_pair[0, 1]), bool(f.edge_pair[1, 2])   # bottom + right side; right side + top
    (True, False)
    """
    c = None if com is None else (exact_value(com[0]), exact_value(com[1]))
    return PairFilter([(exact_value(x), exact_value(y)) for x, y in polygon.vertices], c)
