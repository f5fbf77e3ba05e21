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
"""
from __future__ import annotations

from typing import Any, Optional, Sequence, Tuple

import numpy as np

_U = 2.0 ** -53


class PairFilter:
    """Which edge pairs, vertex-edge pairs and vertex pairs may hold an equilibrium.

    Parameters
    ----------
    vertices : sequence of (x, y)
        Exact rational vertices (counter-clockwise).

    Attributes
    ----------
    edge_pair : ndarray of bool, shape (n, n)
        ``+y`` may lie in the cone of the inward normals of edges ``a`` and ``c``.
    single_up : ndarray of bool, shape (n,)
        The inward normal of the edge may point straight up.
    horizontal : ndarray of bool, shape (n,)
        The edge may be horizontal.

    Examples
    --------
    >>> f = PairFilter([(0, 0), (2, -2), (4, 0), (2, 2)])   # a diamond
    >>> bool(f.edge_pair[0, 1]), bool(f.edge_pair[2, 3])     # the two lower edges / the two upper
    (True, False)
    """

    def __init__(self, vertices: Sequence[Tuple[Any, Any]]) -> None:
        X = np.array([[float(x), float(y)] for x, y in vertices], dtype=float)
        n = len(X)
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

    # -- candidate sets ---------------------------------------------------------------
    def vertex_edge(self, v: int) -> Optional[np.ndarray]:
        """Edges ``k`` for which vertex ``v`` and edge ``k`` may balance gravity (force part)."""
        if not self.valid:
            return None
        p = (v - 1) % self.n
        m = self.edge_pair[p] | self.edge_pair[v] | self.single_up
        if self.vertex_cone[v]:
            m = np.ones(self.n, dtype=bool)
        return m

    def vertex_vertex(self, v: int) -> Optional[np.ndarray]:
        """Vertices ``w`` for which the vertex pair ``(v, w)`` may balance gravity (force part)."""
        if not self.valid:
            return None
        if self.vertex_cone[v]:
            return np.ones(self.n, dtype=bool)
        p = (v - 1) % self.n
        e = self.edge_pair[p] | self.edge_pair[v]  # v's normals against each edge
        return self.vertex_cone | e | np.roll(e, 1)  # w's edges are w - 1 and w


def pair_filter(polygon) -> PairFilter:
    """The :class:`PairFilter` of a polygon in any number field (its exact input values).

    Examples
    --------
    >>> from exactgrasp.geometry.polygon import Polygon
    >>> f = pair_filter(Polygon.from_vertices([(0, 0), (2, 0), (2, 1), (0, 1)]))
    >>> bool(f.edge_pair[0, 1]), bool(f.edge_pair[1, 2])   # bottom + right side; right side + top
    (True, False)
    """
    from ..modes import exact_value

    return PairFilter([(exact_value(x), exact_value(y)) for x, y in polygon.vertices])
