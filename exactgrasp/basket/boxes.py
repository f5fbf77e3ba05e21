"""Certified subdivision of the part's configuration space into boxes proved free, proved blocked, or mixed.

A configuration of the part is ``(c, theta)``: ``c`` the world position of the centre of
mass, ``theta`` the rotation relative to the grasp pose, so a body point ``p`` is at
``R(theta) (p - b) + c`` and the height is ``U = c_y``, a coordinate.  The rotation is
parametrised without trigonometry by two charts of the half-angle tangent,
``theta = 2 atan t`` (chart 0) and ``theta = pi + 2 atan t`` (chart 1), ``t`` in ``[-1, 1]``;
they glue exactly (chart 0 at ``t = 1`` is chart 1 at ``t = -1`` and chart 1 at ``t = 1`` is
chart 0 at ``t = -1``), so the angular direction is periodic.  A box is
``[cx] x [cy] x [t]`` in one chart, a cell of a *k-d tree* over a square domain ``D`` of
``c``-positions that holds every configuration where the part can touch a finger: each split
halves one coordinate (the one that decides most), so a box hugging a contact surface can be
thin across it and long along it.  Every box coordinate is a dyadic rational with few bits,
exactly representable as a double.

The predicates (``proofs/box_filter.md``).  Finger ``i``'s body-frame position is
``p_i = b + R(theta)^T (x_i - c)``; for edge ``j`` of its polygon (start ``a_j``, edge vector
``e_j``, inward normal ``n_j = rot90(e_j)``) the *normal* and *tangential* coordinates
``g = n_j . (p_i - a_j)``, ``s = e_j . (p_i - a_j)`` vary over the box, around their values at
the box centre ``(c_m, theta_m)``, by at most

    r = |w_x| h_x + |w_y| h_y + dtheta |n_j| L,    w = R(theta_m) n_j   (resp. e_j)

(``h`` the box's half sizes, ``dtheta = 2 h_t >= |theta - theta_m|``, ``L = |x_i - c_m| +
|h|`` bounding ``|x_i - c|``; ``c`` enters linearly, the rotation by a Lipschitz bound).  The
finger *misses* edge ``j`` over the box when ``|g| > r`` or ``s`` stays off ``[0, |e_j|^2]``.
Hence

* **free**: for both fingers every edge is missed and the centre's position ``m`` is outside
  ``P_i`` (the image of the box is connected and never crosses the boundary);
* **blocked**: for some finger every edge is missed and ``m`` is inside ``P_i``; or each
  finger meets only one edge ``j``, ``k`` (strictly inside it, Lemma 4) and the sum of the two
  unit-normal coordinates ``g_j / |n_j| + g_k / |n_k|`` stays positive over the box, bounded
  with the two fingers' rotation terms together (the *pair test*, Lemma 5: it decides the
  thin walls where the two fingers' obstacles meet, which neither finger decides alone);
* **mixed**: neither was proved.

The classification is a certified double-precision filter: every test keeps a margin of
``2^-40 M`` times the edge's length (``M`` the largest coordinate magnitude), far above the
rounding error of the few operations involved; what it cannot decide is *mixed*, never a
guess.  The certificate checker (:mod:`exactgrasp.verify.escape`) re-decides every box it
relies on in exact rational arithmetic.

Escape: a box is an *upper target* when, proved free, every configuration in it has each
polygon ``P_i`` wholly below its finger or wholly beside it (a vertical descent from there never
meets a finger, and ends with the part wholly below both fingers); it is a *lower target* when
it touches the boundary of ``D`` or may contain a configuration with the part wholly below
both fingers.

Storage is in numpy arrays (keys, classes, heights, targets, the coordinate to split next) and
the *adjacency* of the leaves (closed boxes sharing a point, across the chart seam too), one
row of neighbours per leaf (:class:`Adjacency`): a split reads and extends only the rows of
the boxes involved, and the searches of :mod:`exactgrasp.basket.proved` read their sparse
graphs off the rows.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

from ..geometry.polygon import Polygon
from ..geometry.problem import Problem
from ..numbers import Rational

__all__ = ["Adjacency", "BoxTree", "FREE", "BLOCKED", "MIXED", "Domain", "sqrt_upper", "rotation_of", "X", "Y", "T",
           "MAX_LEVEL"]

FREE, BLOCKED, MIXED = 1, 2, 0
#: The coordinates a split can halve.
X, Y, T = 0, 1, 2

#: Relative margin of every float test (times the problem's coordinate scale ``M``).
MARGIN = 2.0 ** -40
#: The pair test's margin, in units of the float filter's (``proofs/box_filter.md`` §3): it
#: also covers the checker's rational stand-ins for the unit normals' lengths.
PAIR_MARGIN = 64.0
#: No coordinate is halved more often than this (cells of ``size / 2^MAX_LEVEL``).
MAX_LEVEL = 40


def _dyadic_up(q: Rational) -> Rational:
    """The smallest power of two ``>= q`` (``q > 0``)."""
    p = Rational(1)
    while p < q:
        p *= 2
    while p / 2 >= q:
        p /= 2
    return p


def _dyadic_floor(q: Rational, unit: Rational) -> Rational:
    """``q`` rounded down to a multiple of ``unit``."""
    return Rational(math.floor(q / unit)) * unit


def sqrt_upper(q: Rational) -> Rational:
    """A rational upper bound of ``sqrt(q)``, within about 2^-40 relative (``q >= 0``).

    Examples
    --------
    >>> r = sqrt_upper(Rational(2)); r * r >= 2 and r < Rational(1415, 1000)
    True
    """
    q = Rational(q)
    if q == 0:
        return Rational(0)
    num, den = int(q.numerator), int(q.denominator)
    k = max(0, 40 - (num * den).bit_length() // 2)
    r = math.isqrt((num * den) << (2 * k))
    return Rational(r + 1, den << k)


@dataclass(frozen=True)
class Domain:
    """The square ``[x0, x0 + size] x [y0, y0 + size]`` of centre-of-mass positions (dyadic rationals).

    Examples
    --------
    >>> from exactgrasp import load_scene, problem_of
    >>> d = Domain.of(problem_of(load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
    ...                                       "fingers": [["1", "-1"], ["3", "-1"]]})))
    >>> d.size, d.x0 <= -2 and d.x0 + d.size >= 6
    (mpq(8,1), True)
    """

    x0: Rational
    y0: Rational
    size: Rational

    @staticmethod
    def of(problem: Problem) -> "Domain":
        """The smallest dyadic square holding every centre position at which the part can touch a finger.

        ``R`` bounds the distance from the centre of mass to every vertex of both polygons; a
        configuration whose centre is more than ``R`` from both fingers in ``x`` or in ``y``
        touches neither, and outside the square (the fingers' bounding box grown by
        ``17 R / 16``) the part is wholly beside, above or below both fingers.
        """
        b = problem.center_of_mass
        R2 = max(((v[0] - b[0]) ** 2 + (v[1] - b[1]) ** 2) for P in problem.polygons for v in P.vertices)
        R = sqrt_upper(Rational(R2)) * Rational(17, 16)
        xs = [x[0] for x in problem.finger_points]
        ys = [x[1] for x in problem.finger_points]
        lo_x, hi_x = min(xs) - R, max(xs) + R
        lo_y, hi_y = min(ys) - R, max(ys) + R
        size = _dyadic_up(max(hi_x - lo_x, hi_y - lo_y))
        while True:
            unit = size / (1 << 16)
            x0 = _dyadic_floor((lo_x + hi_x) / 2 - size / 2, unit)
            y0 = _dyadic_floor((lo_y + hi_y) / 2 - size / 2, unit)
            if x0 <= lo_x and y0 <= lo_y and x0 + size >= hi_x and y0 + size >= hi_y:
                return Domain(x0, y0, size)
            size *= 2


def rotation_of(chart: int, t) -> Tuple:
    """``(cos theta, sin theta)`` of chart ``chart`` at half-angle tangent ``t`` (exact for rational ``t``).

    Examples
    --------
    >>> rotation_of(0, Rational(1, 2)), rotation_of(1, Rational(0))
    ((mpq(3,5), mpq(4,5)), (mpq(-1,1), mpq(0,1)))
    """
    m = 1 + t * t
    c, s = (1 - t * t) / m, (2 * t) / m
    return (c, s) if chart == 0 else (-c, -s)


#: A box key: ``(Lx, I, Ly, J, Lt, K)``.
Key = Tuple[int, int, int, int, int, int]


def child_keys(key: Key, dim: int) -> Tuple[Key, Key]:
    """The two halves of a box split along ``dim`` (lower half first)."""
    Lx, I, Ly, J, Lt, K = key
    if dim == X:
        return (Lx + 1, 2 * I, Ly, J, Lt, K), (Lx + 1, 2 * I + 1, Ly, J, Lt, K)
    if dim == Y:
        return (Lx, I, Ly + 1, 2 * J, Lt, K), (Lx, I, Ly + 1, 2 * J + 1, Lt, K)
    return (Lx, I, Ly, J, Lt + 1, 2 * K), (Lx, I, Ly, J, Lt + 1, 2 * K + 1)


#: The two root boxes: chart 0 and chart 1, each the whole domain times ``t`` in ``[-1, 1]``.
ROOTS: Tuple[Key, Key] = ((0, 0, 0, 0, 0, 0), (0, 0, 0, 0, 0, 1))

_FIELDS = ("Lx", "Ly", "Lt", "I", "J", "K", "cls", "cylo", "cyhi", "lower_target", "upper_target", "alive",
           "hint", "thint", "born", "sdim", "kid")


def _ranges(starts: np.ndarray, lens: np.ndarray) -> np.ndarray:
    """The positions ``starts[k] .. starts[k] + lens[k] - 1`` for every ``k``, concatenated."""
    total = int(lens.sum())
    if total == 0:
        return np.zeros(0, dtype=np.int64)
    # int32 positions while they fit (a graph of every arc is read this way each round: half
    # the memory and traffic of int64 temporaries, which set a long proof's peak).
    dt = np.int32 if len(starts) == 0 or int(starts.max()) + total < 2 ** 31 else np.int64
    offs = np.cumsum(lens, dtype=np.int64) - lens
    return np.repeat((starts - offs).astype(dt), lens) + np.arange(total, dtype=dt)


def _stable_order(keys: np.ndarray) -> np.ndarray:
    """``np.argsort(keys, kind="stable")`` for non-negative integer keys below ``2^32``, as a
    two-pass radix sort on 16-bit halves (numpy's stable sort is a radix sort only for
    16-bit keys, a merge sort otherwise: several times slower on the adjacency's batches)."""
    if len(keys) == 0 or int(keys.max()) >= 1 << 32 or int(keys.min()) < 0:
        return np.argsort(keys, kind="stable")
    low = np.argsort((keys & 0xFFFF).astype(np.uint16), kind="stable")
    return low[np.argsort((keys[low] >> 16).astype(np.uint16), kind="stable")]


#: Raw arcs read per slice by :meth:`Adjacency._read` (bounds its temporaries).
CSR_CHUNK = 1 << 22


class Adjacency:
    """The undirected adjacency of a tree's leaves, one row of neighbour ids per node.

    Rows live in one pooled array, each with spare room (half its live length again when it
    is laid out), so adding arcs costs their number and a split touches only the rows of the
    boxes involved -- never a scan of every edge.  An arc to a box split since is *stale*: it
    stays in its row until the row is laid out again (then it is dropped) and every reader
    filters it against ``alive``.  The searches' graphs are read off the rows in node order,
    already grouped as compressed sparse rows (no sort).  Storage only: which boxes are
    adjacent is decided by the trees (``_touch``, ``proofs/box_filter.md``,
    ``proofs/passage.md``).

    Examples
    --------
    >>> alive = np.array([True, True, True, False])
    >>> a = Adjacency()
    >>> a.add(np.array([0, 0, 1]), np.array([1, 3, 2]), alive)
    >>> sorted(a.neighbours(np.array([0, 1]), alive).tolist())   # the arc 0 - 3 is stale
    [0, 1, 2]
    >>> [e.tolist() for e in a.edges(alive)]
    [[0, 1], [1, 2]]
    """

    def __init__(self, pool: int = 1 << 18) -> None:
        self._min_pool = pool
        self.start = np.zeros(1024, dtype=np.int64)
        self.deg = np.zeros(1024, dtype=np.int64)
        self.cap = np.zeros(1024, dtype=np.int64)
        # int32 ids: the pool is the largest array of a long proof (2^31 leaves are far beyond
        # any box budget).
        self.pool = np.zeros(pool, dtype=np.int32)
        self.end = 0
        self._edges: Optional[Tuple[np.ndarray, np.ndarray]] = None

    def _nodes(self, n: int) -> None:
        cap = len(self.start)
        if n <= cap:
            return
        new = max(n, 2 * cap)
        for name in ("start", "deg", "cap"):
            b = np.zeros(new, dtype=np.int64)
            b[:cap] = getattr(self, name)
            setattr(self, name, b)

    def _read(self, rows: np.ndarray, on: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
        """The arcs of ``rows`` (in order) to nodes of the mask ``on``, concatenated, and how many
        each row kept.

        Rows are read a slice at a time: the raw rows (stale arcs included) and their positions
        are several times what is kept, and read whole (a search's graph, a repack) they set a
        long proof's peak memory.  A row's kept arcs are counted off a running sum (no source
        column, no sort)."""
        deg = self.deg[rows]
        counts = np.zeros(len(rows), dtype=np.int64)
        parts = []
        ends = np.cumsum(deg)
        total = int(ends[-1]) if len(ends) else 0
        cut = np.searchsorted(ends, np.arange(CSR_CHUNK, total, CSR_CHUNK), side="right")
        for lo, hi in zip(np.concatenate([[0], cut]).tolist(), np.concatenate([cut, [len(rows)]]).tolist()):
            if lo >= hi:
                continue
            d = deg[lo:hi]
            # np.take / np.compress: the same elements as fancy indexing, without its general
            # machinery (a third less time on the millions of arcs a search's graph reads).
            dst = np.take(self.pool, _ranges(self.start[rows[lo:hi]], d))
            keep = np.take(on, dst)
            # int32 while it fits (a slice holds about CSR_CHUNK arcs): half the running sum's traffic.
            run = np.zeros(len(dst) + 1, dtype=np.int32 if len(dst) < 2 ** 31 else np.int64)
            np.cumsum(keep, out=run[1:])
            e = np.cumsum(d)
            counts[lo:hi] = run[e] - run[e - d]
            parts.append(np.compress(keep, dst))
        return (np.concatenate(parts) if parts else np.zeros(0, dtype=self.pool.dtype)), counts

    def _make_room(self, rows: np.ndarray, counts: np.ndarray, alive: np.ndarray) -> None:
        """Room for ``counts[k]`` more arcs in each row ``rows[k]`` (distinct): the rows that lack
        it are laid out again at the pool's end (stale arcs dropped, half again as much room),
        or, when the pool is full, every live row is repacked into a fresh pool."""
        over = self.deg[rows] + counts > self.cap[rows]
        if not over.any():
            return
        r, extra = rows[over], counts[over]
        if self.deg[r].any():
            old, deg = self._read(r, alive)
        else:
            # New boxes only (the children of a split): nothing to carry over.
            old, deg = np.zeros(0, dtype=np.int32), np.zeros(len(r), dtype=np.int64)
        cap = np.maximum(4, (3 * (deg + extra)) // 2 + 2)
        need = int(cap.sum())
        if self.end + need > len(self.pool):
            self._repack(alive, rows, counts)
            return
        start = self.end + np.cumsum(cap) - cap
        self.pool[_ranges(start, deg)] = old
        self.start[r], self.cap[r], self.deg[r] = start, cap, deg
        self.end += need

    def _repack(self, alive: np.ndarray, rows: np.ndarray, counts: np.ndarray) -> None:
        """A fresh pool holding the live rows (stale arcs dropped), each with room for a quarter
        more and row ``rows[k]`` for ``counts[k]`` more besides."""
        self._nodes(len(alive))
        n = len(alive)
        mark = alive & (self.cap[:n] > 0)
        mark[rows] = True
        live = np.flatnonzero(mark)
        old, deg = self._read(live, alive)
        extra = np.zeros(n, dtype=np.int64)
        extra[rows] = counts
        want = deg + extra[live]
        cap = want + np.maximum(2, want // 4)
        total = int(cap.sum())
        # Room to grow by twice as much again, and the pool never shrinks by a repack: repacks
        # stay rare (each costs the live arcs once), amortised O(1) per arc.
        pool = np.zeros(max(self._min_pool, 3 * total, len(self.pool)), dtype=np.int32)
        start = np.cumsum(cap) - cap
        pool[_ranges(start, deg)] = old
        dead = np.flatnonzero(~alive & (self.cap[:n] > 0))
        self.start[dead] = self.deg[dead] = self.cap[dead] = 0
        self.start[live], self.cap[live], self.deg[live] = start, cap, deg
        self.pool, self.end = pool, total

    def add(self, u: np.ndarray, v: np.ndarray, alive: np.ndarray) -> None:
        """Add the undirected edges ``u[k] -- v[k]`` (new ones; ``alive`` the leaves' mask)."""
        if len(u) == 0:
            return
        src = np.concatenate([u, v]).astype(np.int64)
        dst = np.concatenate([v, u]).astype(np.int64)
        self._nodes(max(int(src.max()) + 1, len(alive)))
        order = _stable_order(src)
        src, dst = src[order], dst[order]
        first = np.flatnonzero(np.concatenate([[True], src[1:] != src[:-1]]))
        rows = src[first]
        counts = np.diff(np.append(first, len(src)))
        self._make_room(rows, counts, alive)
        rank = np.arange(len(src), dtype=np.int64) - np.repeat(first, counts)
        self.pool[self.start[src] + self.deg[src] + rank] = dst
        self.deg[rows] += counts
        self._edges = None

    def arcs(self, ids: np.ndarray, alive: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
        """``(src, dst)``: the arcs from the nodes ``ids`` to live nodes, grouped by ``ids``' order."""
        ids = np.asarray(ids, dtype=np.int64)
        self._nodes(len(alive))
        deg = self.deg[ids]
        dst = np.take(self.pool, _ranges(self.start[ids], deg))
        src = np.repeat(ids, deg)
        keep = np.take(alive, dst)
        return np.compress(keep, src), np.compress(keep, dst)

    def neighbours(self, ids: np.ndarray, alive: np.ndarray) -> np.ndarray:
        """The live neighbours of the nodes ``ids`` (with repeats)."""
        return self.arcs(ids, alive)[1]

    def csr(self, mask: np.ndarray, alive: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
        """``(indptr, indices)`` of the graph on the nodes of ``mask`` (``len(mask)`` rows)."""
        m = len(mask)
        ids = np.flatnonzero(mask)
        self._nodes(m)
        indices, kept = self._read(ids, mask & alive[:m])
        counts = np.zeros(m, dtype=np.int64)
        counts[ids] = kept
        # int32, as the pool: scipy's graph searches take int32 indices, and int64 ones are
        # copied down again (with a scan of their contents) every time a graph is built.
        indptr = np.zeros(m + 1, dtype=np.int32 if len(indices) < 2 ** 31 else np.int64)
        np.cumsum(counts, out=indptr[1:])
        return indptr, indices

    def edges(self, alive: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
        """The live undirected edges ``(u, v)``, each once (``u < v``)."""
        if self._edges is None:
            self._nodes(len(alive))
            src, dst = self.arcs(np.flatnonzero(alive & (self.cap[:len(alive)] > 0)), alive)
            keep = src < dst
            self._edges = (src[keep], dst[keep].astype(np.int64))
        return self._edges


def _meet(La: np.ndarray, Ia: np.ndarray, Lb: np.ndarray, Ib: np.ndarray) -> np.ndarray:
    """Whether the closed dyadic intervals ``[Ia, Ia + 1] / 2^La`` and ``[Ib, Ib + 1] / 2^Lb``
    share a point (on the finer level's integers: exact)."""
    Lc = np.maximum(La, Lb)
    sa, sb = np.left_shift(1, Lc - La), np.left_shift(1, Lc - Lb)
    return np.maximum(Ia * sa, Ib * sb) <= np.minimum((Ia + 1) * sa, (Ib + 1) * sb)


def _meet_angle(La: np.ndarray, Ka: np.ndarray, Lb: np.ndarray, Kb: np.ndarray) -> np.ndarray:
    """:func:`_meet` for angular cells ``K`` of ``2^(L+1)`` over both charts: the angle is
    periodic, so the intervals may also meet one period apart."""
    Lc = np.maximum(La, Lb)
    sa, sb = np.left_shift(1, Lc - La), np.left_shift(1, Lc - Lb)
    period = np.left_shift(1, Lc + 1)
    a0, a1 = Ka * sa, (Ka + 1) * sa
    b0, b1 = Kb * sb, (Kb + 1) * sb
    ang = np.zeros(len(a0), dtype=bool)
    for shift in (0, 1, -1):
        ang |= np.maximum(a0, b0 + shift * period) <= np.minimum(a1, b1 + shift * period)
    return ang


def _meet_along(axes, a: np.ndarray, b: np.ndarray, dims: np.ndarray) -> np.ndarray:
    """Whether boxes ``a[k]`` and ``b[k]`` meet along coordinate ``dims[k]`` alone; ``axes[d]`` is
    ``(levels, indices, meet)`` of coordinate ``d`` (``meet``: :func:`_meet` or
    :func:`_meet_angle`).  For a child ``a[k]`` of a leaf adjacent to ``b[k]``, split along
    ``dims[k]``, this is whether the closed boxes share a point: the child's box is its parent's
    except along that coordinate."""
    ok = np.ones(len(a), dtype=bool)
    for dim, (Lv, Iv, meet) in enumerate(axes):
        k = np.flatnonzero(dims == dim)
        if len(k):
            ak, bk = a[k], b[k]
            ok[k] = meet(np.take(Lv, ak), np.take(Iv, ak), np.take(Lv, bk), np.take(Iv, bk))
    return ok


#: Parents halved per batch of :func:`_halve`: the batch's temporaries (arcs, candidate pairs,
#: classification) grow with it, several hundred bytes per arc; one batch of 1.5 million boxes
#: once needed gigabytes.  The children's ids do not depend on it.
HALVE_CHUNK = 1 << 14


def _halve(tree, ids: np.ndarray, dims: np.ndarray, keys: np.ndarray) -> np.ndarray:
    """Split the leaves ``ids`` of ``tree`` (a :class:`BoxTree` or :class:`PassageTree`) along
    ``dims``; ``keys`` holds their integer keys as (level, index) column pairs, one per
    coordinate.  Returns the children (two per box, in order), linked to each other and to the
    parents' neighbours they touch (``tree._touch``, which holds each tree's own adjacency rule).

    Only the parents' own rows of the adjacency are read: the cost is that of the boxes
    involved, not of the whole subdivision.  Large batches are halved in chunks of
    ``HALVE_CHUNK`` parents, in order (a parent split in an earlier chunk is an ordinary
    neighbour's parent to a later one), so the memory of one call stays bounded.
    """
    if len(ids) > HALVE_CHUNK:
        return np.concatenate([_halve(tree, ids[k:k + HALVE_CHUNK], dims[k:k + HALVE_CHUNK],
                                      keys[k:k + HALVE_CHUNK]) for k in range(0, len(ids), HALVE_CHUNK)])
    parents = np.zeros(tree.n, dtype=bool)
    parents[ids] = True
    # Every edge at a parent: once from each parent end (an edge between two parents twice).
    x, y = tree.adj.arcs(ids, tree.alive)
    kids = np.repeat(keys, 2, axis=0)
    half = np.tile(np.array([0, 1], dtype=np.int64), len(ids))
    dd = np.repeat(dims, 2)
    for dim in range(keys.shape[1] // 2):
        sel = dd == dim
        kids[sel, 2 * dim] += 1
        kids[sel, 2 * dim + 1] = kids[sel, 2 * dim + 1] * 2 + half[sel]
    tree.alive[ids] = False
    tree.live -= len(ids)
    child = tree._add(kids)
    # The tree lives in the rows: a split row records its coordinate (+1) and its first child
    # (the second is the next row), so no key dictionary is kept (memory and time per box).
    tree.sdim[ids] = dims + 1
    tree.kid[ids] = child[::2]
    tree.born[child] = dd
    base = np.full(tree.n, -1, dtype=np.int64)
    base[ids] = child[::2]
    us, vs = [child[::2]], [child[1::2]]
    both = parents[y]
    xa, ya = x[~both], y[~both]
    cu = (base[xa][:, None] + np.arange(2)[None, :]).ravel()
    cv = np.repeat(ya, 2)
    # A child lies in its parent, which touches ``ya``: only the split coordinate is tested.
    ok = tree._touch_along(cu, cv, tree.born[cu])
    us.append(cu[ok])
    vs.append(cv[ok])
    xb, yb = x[both], y[both]
    one = xb < yb
    xb, yb = xb[one], yb[one]
    if len(xb):
        cu = np.repeat(base[xb], 4) + np.tile(np.array([0, 0, 1, 1]), len(xb))
        cv = np.repeat(base[yb], 4) + np.tile(np.array([0, 1, 0, 1]), len(xb))
        ok = tree._touch(cu, cv)
        us.append(cu[ok])
        vs.append(cv[ok])
    tree.adj.add(np.concatenate(us), np.concatenate(vs), tree.alive)
    return child


class BoxTree:
    """The adaptive k-d subdivision (see the module docstring) of one problem's configuration space.

    A box is a key ``(Lx, I, Ly, J, Lt, K)``: ``cx`` cell ``I`` of ``2^Lx``, ``cy`` cell ``J`` of
    ``2^Ly``, angular cell ``K`` of ``2^(Lt+1)`` over both charts (chart ``K >> Lt``).  Leaves
    have integer ids into the arrays of ``_FIELDS``; ``hint`` is the coordinate whose halving
    helps the classification most, ``thint`` the one for the target tests.  ``adj`` holds the
    leaves' adjacency (:meth:`edges` lists the adjacent pairs, :meth:`neighbours` and
    :meth:`graph` read rows of it).
    """

    def __init__(self, problem: Problem, domain: Optional[Domain] = None) -> None:
        self.problem = problem
        self.domain = domain or Domain.of(problem)
        self.polygons = problem.polygons
        self.b = problem.center_of_mass
        self.x = problem.finger_points
        d = self.domain
        coords = [abs(float(v)) for P in self.polygons for p in P.vertices for v in p]
        coords += [abs(float(d.x0)), abs(float(d.y0)), abs(float(d.x0 + d.size)), abs(float(d.y0 + d.size))]
        coords += [abs(float(v)) for x in self.x for v in x]
        self.M = max(coords + [1.0])
        self.err = MARGIN * self.M
        self._poly_arrays = [_arrays(P) for P in self.polygons]
        # Per edge the unit normal's line (-e_y, e_x, -n . a) / |n|, and the slack of the
        # classification's candidate test (:meth:`_classify`): its margin over every edge plus
        # 2^-30 M for the rounding of a matrix product of coordinates at most 4 M.
        self._unit_lines = []
        self._line_slack = []
        for A, E, _, N in self._poly_arrays:
            nx, ny = -E[:, 1] / N, E[:, 0] / N
            self._unit_lines.append(np.stack([nx, ny, -(nx * A[:, 0] + ny * A[:, 1])]))
            self._line_slack.append(float(np.max(self.err * (N + 1.0) / N)) * (1.0 + 2.0 ** -20)
                                    + 2.0 ** -30 * self.M)
        self._verts = [np.array([[float(v[0] - self.b[0]), float(v[1] - self.b[1])] for v in P.vertices])
                       for P in self.polygons]
        self._vlen = [np.hypot(V[:, 0], V[:, 1]) for V in self._verts]
        #: Both fingers' polygon is the same (the classification then tests both at once).
        self._shared = self.polygons[0] is self.polygons[1] or \
            tuple(self.polygons[0].vertices) == tuple(self.polygons[1].vertices)
        self.n = 0
        cap = 1024
        for name in _FIELDS:
            setattr(self, name, np.zeros(cap, dtype=_dtype(name)))
        #: Live leaves (the rows of split boxes stay, with ``sdim`` and ``kid``).
        self.live = 0
        #: The leaves' adjacency (:class:`Adjacency`).
        self.adj = Adjacency()
        self._tracked: Dict[Tuple, Tuple[int, List[int]]] = {}
        ids = self._add(np.array(ROOTS, dtype=np.int64))
        self.adj.add(np.array([ids[0]]), np.array([ids[1]]), self.alive)

    # -- storage -----------------------------------------------------------------------------
    def _grow(self, need: int) -> None:
        cap = len(self.Lx)
        if need <= cap:
            return
        new = max(need, 2 * cap)
        for name in _FIELDS:
            a = getattr(self, name)
            b = np.zeros(new, dtype=a.dtype)
            b[:cap] = a
            setattr(self, name, b)

    def _add(self, keys: np.ndarray) -> np.ndarray:
        m = len(keys)
        self._grow(self.n + m)
        ids = np.arange(self.n, self.n + m)
        for col, name in enumerate(("Lx", "I", "Ly", "J", "Lt", "K")):
            getattr(self, name)[ids] = keys[:, col]
        # In chunks: the classification holds (boxes x edges) arrays.
        step = max(256, (1 << 18) // max(1, max(P.n for P in self.polygons)))
        for s0 in range(0, m, step):
            k = keys[s0:s0 + step]
            sl = ids[s0:s0 + step]
            cls, lt, ut, lo, hi, hint, thint = self._classify(k[:, 0], k[:, 1], k[:, 2], k[:, 3], k[:, 4], k[:, 5])
            self.cls[sl], self.lower_target[sl], self.upper_target[sl] = cls, lt, ut
            self.cylo[sl], self.cyhi[sl] = lo, hi
            self.hint[sl], self.thint[sl] = hint, thint
        self.alive[ids] = True
        self.live += m
        self.n += m
        return ids

    def edges(self) -> Tuple[np.ndarray, np.ndarray]:
        """The live adjacent pairs ``(u, v)`` (each once)."""
        return self.adj.edges(self.alive[:self.n])

    def neighbours(self, ids) -> np.ndarray:
        """The leaves adjacent to the leaves ``ids`` (with repeats; ``ids`` themselves may recur)."""
        return self.adj.neighbours(np.asarray(ids, dtype=np.int64), self.alive[:self.n])

    def graph(self, mask: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
        """``(indptr, indices)``: the adjacency restricted to the leaves of ``mask`` (over ids
        ``0 .. len(mask) - 1``), as compressed sparse rows."""
        return self.adj.csr(mask & self.alive[:len(mask)], self.alive[:len(mask)])

    def key(self, idx: int) -> Key:
        return (int(self.Lx[idx]), int(self.I[idx]), int(self.Ly[idx]), int(self.J[idx]), int(self.Lt[idx]),
                int(self.K[idx]))

    def size(self) -> int:
        return self.live

    def leaves(self) -> np.ndarray:
        return np.flatnonzero(self.alive[:self.n])

    def levels(self, ids) -> np.ndarray:
        """The finest of the three levels of each box (for resolution limits)."""
        return np.maximum(np.maximum(self.Lx[ids], self.Ly[ids]), self.Lt[ids])

    def can_split(self, idx: int, dim: int) -> bool:
        return int((self.Lx, self.Ly, self.Lt)[dim][idx]) < MAX_LEVEL

    def exhausted(self, idx: int) -> bool:
        """Whether the box is at the resolution limit along every coordinate."""
        return not any(self.can_split(idx, d) for d in (X, Y, T))

    # -- geometry of a key ------------------------------------------------------------------
    def bounds(self, key: Key) -> Tuple:
        """Exact ``(cx_lo, cx_hi, cy_lo, cy_hi, chart, t_lo, t_hi)`` of a box."""
        Lx, i, Ly, j, Lt, K = key
        d = self.domain
        hx = d.size / (1 << Lx)
        hy = d.size / (1 << Ly)
        chart = K >> Lt
        kk = K - (chart << Lt)
        ht = Rational(2, 1 << Lt)
        return (d.x0 + i * hx, d.x0 + (i + 1) * hx, d.y0 + j * hy, d.y0 + (j + 1) * hy, chart,
                -1 + kk * ht, -1 + (kk + 1) * ht)

    def centres(self, ids) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Float ``(cx, cy, theta)`` of the boxes' centres (for ordering searches only)."""
        d = self.domain
        hx = float(d.size) / np.exp2(self.Lx[ids])
        hy = float(d.size) / np.exp2(self.Ly[ids])
        cx = float(d.x0) + (self.I[ids] + 0.5) * hx
        cy = float(d.y0) + (self.J[ids] + 0.5) * hy
        chart = self.K[ids] >> self.Lt[ids]
        tm = -1.0 + (self.K[ids] - (chart << self.Lt[ids]) + 0.5) * 2.0 / np.exp2(self.Lt[ids])
        return cx, cy, 2 * np.arctan(tm) + np.pi * chart

    def _classify(self, Lx, I, Ly, J, Lt, K):
        n = len(Lx)
        d = self.domain
        size = float(d.size)
        wx = size / np.exp2(Lx)
        wy = size / np.exp2(Ly)
        cylo = float(d.y0) + J * wy
        cyhi = cylo + wy
        cx = float(d.x0) + (I + 0.5) * wx
        cy = cylo + 0.5 * wy
        ax, ay = wx / 2, wy / 2
        chart = K >> Lt
        kk = K - (chart << Lt)
        wt = 2.0 / np.exp2(Lt)
        tm = -1.0 + (kk + 0.5) * wt
        dth = wt  # |theta - theta_m| <= 2 |t - t_m| <= 2 (wt / 2)
        m = 1 + tm * tm
        sgn = np.where(chart == 0, 1.0, -1.0)
        co, si = sgn * (1 - tm * tm) / m, sgn * 2 * tm / m
        err = self.err
        hd = np.hypot(ax, ay)
        free = np.ones(n, dtype=bool)
        blocked = np.zeros(n, dtype=bool)
        # Per box, how much each coordinate's half-width contributes to the undecided edges.
        contrib = np.zeros((n, 3))
        bx, by = float(self.b[0]), float(self.b[1])
        # Per finger, for the pair test: the one edge it may meet (-1: none or several may),
        # its signed normal coordinate at the centre, and the finger's lever.
        gov, gsig, levers = [], [], []
        rows = []
        for f in (0, 1):
            xf = self.x[f]
            vx, vy = float(xf[0]) - cx, float(xf[1]) - cy
            lever = np.hypot(vx, vy) + hd
            levers.append(lever)
            # m = b + R^T v
            rows.append((bx + co * vx + si * vy, by - si * vx + co * vy, lever))
        if self._shared:
            # One polygon for both fingers: its edges are tested on the two fingers' rows at
            # once (the same doubles row by row, half the calls).
            two = [np.concatenate([a, b]) for a, b in zip(rows[0], rows[1])]
            both = self._edge_tests(0, *two, *(np.concatenate([v, v]) for v in (co, si, ax, ay, dth)))
            tests = [[v[:n] for v in both], [v[n:] for v in both]]
        else:
            tests = [self._edge_tests(f, *rows[f], co, si, ax, ay, dth) for f in (0, 1)]
        for missed, inside, ok, j, gs, s0, s1, s2 in tests:
            free &= missed & ~inside
            blocked |= missed & inside
            gov.append(np.where(ok, j, -1))
            gsig.append(gs)
            # Which half-width to halve: the largest share of r over the undecided edges.
            contrib[:, 0] += s0 * ax
            contrib[:, 1] += s1 * ay
            contrib[:, 2] += s2
        pair, near, terms = self._pair_blocked(gov, gsig, levers, co, si, ax, ay, dth)
        blocked |= pair & ~free
        cls = np.where(blocked, BLOCKED, np.where(free, FREE, MIXED)).astype(np.int8)
        hint = np.argmax(contrib, axis=1).astype(np.int8)
        if len(near):
            # A box on a thin wall (both fingers governed, their depths summing positive) that
            # the pair test does not decide yet: its own bound says which half-width keeps it
            # from deciding -- the rotation's when the edges face each other, while the fingers'
            # own contributions would pick a translation, which the pair's sum cancels.
            und = cls[near] == MIXED
            hint[near[und]] = np.argmax(terms[und], axis=1)
        lower = np.ones(n, dtype=bool)
        upper = free.copy()
        tcontrib = np.zeros((n, 3))
        touches = (I == 0) | (J == 0) | (I == np.exp2(Lx) - 1) | (J == np.exp2(Ly) - 1)
        # Per polygon (one when the fingers share it) the vertices' extents over the box.
        spans: Dict[int, Tuple] = {}
        for f in (0, 1):
            key = 0 if self._shared else f
            V = self._verts[f]
            if key not in spans:
                rot = dth[:, None] * self._vlen[f][None, :]
                # World vertex positions at the centre: c + R_m (v - b).
                vy_ = cy[:, None] + si[:, None] * V[None, :, 0] + co[:, None] * V[None, :, 1]
                # Filled in for the free boxes (the only ones that can be upper targets) as the
                # first finger's test asks; the second asks for fewer.
                spans[key] = (rot, vy_, (vy_ - ay[:, None] - rot).max(axis=1), np.zeros(n, dtype=bool),
                              np.zeros(n), np.zeros(n), np.zeros(n))
            rot, vy_, top_low, known, top_high, x_high, x_low = spans[key]
            xf, yf = float(self.x[f][0]), float(self.x[f][1])
            lower &= top_low < yf + err
            up = np.flatnonzero(upper)
            if len(up):
                new = up[~known[up]]
                if len(new):
                    r_, ax_ = rot[new], ax[new][:, None]
                    vx_ = cx[new][:, None] + co[new][:, None] * V[None, :, 0] - si[new][:, None] * V[None, :, 1]
                    top_high[new] = (vy_[new] + ay[new][:, None] + r_).max(axis=1)
                    x_high[new] = (vx_ + ax_ + r_).max(axis=1)
                    x_low[new] = (vx_ - ax_ - r_).min(axis=1)
                    known[new] = True
                below = top_high[up] < yf - err
                beside = (x_high[up] < xf - err) | (x_low[up] > xf + err)
                upper[up] = below | beside
            tcontrib[:, 0] += ax
            tcontrib[:, 1] += ay
            # max_v (dth |v - b|) = dth max_v |v - b| (rounding is monotone).
            tcontrib[:, 2] += dth * self._vlen[f].max()
        lower |= touches
        thint = np.argmax(tcontrib, axis=1).astype(np.int8)
        return cls, lower, upper, cylo, cyhi, hint, thint

    def _edge_tests(self, f, px, py, lever, co, si, ax, ay, dth):
        """Finger ``f``'s edge tests on rows of boxes (body position ``(px, py)`` of the finger at
        the box centre, its lever, the centre's rotation, half sizes and angular width).

        Returns per row: whether every edge is missed, whether the centre is inside (where
        every edge is missed), whether the finger is governed by one edge (Lemma 4), that
        edge, its signed normal coordinate (where governed), and the three half-widths'
        shares of the met edges' bounds (the split coordinate's contributions).
        """
        n = len(px)
        err = self.err
        A, E, E2, Nlen = self._poly_arrays[f]
        # Edge-frame coordinates of m, and the world images w = R_m n, w' = R_m e.  With
        # n = rot90(e) = (-e_y, e_x): R_m n = (-(R_m e)_y, (R_m e)_x), so |w_x| = |w'_y| and
        # |w_y| = |w'_x| (the same doubles: negation and commutation are exact).
        ex, ey = E[:, 0], E[:, 1]
        # A box meets few of the edges: every test below runs on the pairs (box, edge) that
        # pass a cheaper necessary condition (a superset of the pairs that meet), and the
        # tests on those pairs are the same expressions on the same doubles as on every
        # pair.  The condition: the unit-normal distance of m from the edge's line is at
        # most h_x + h_y + dth L plus the margin, the normal test's bound with |w_x|, |w_y|
        # <= |n|; the distances come from one matrix product, whose rounding (and that of
        # the bound) the slack covers many times over.
        cand = np.abs(np.stack([px, py, np.ones(n)], axis=1) @ self._unit_lines[f])
        reach = (ax + ay + dth * lever) * (1.0 + 2.0 ** -20) + self._line_slack[f]
        r_, c_ = np.nonzero(cand <= reach[:, None])
        ec, eyc = ex[c_], ey[c_]
        dxc = px[r_] - A[c_, 0]
        dyc = py[r_] - A[c_, 1]
        gsc = -eyc * dxc + ec * dyc
        Sc = ec * dxc + eyc * dyc
        cor, sir = co[r_], si[r_]
        aex = np.abs(cor * ec - sir * eyc)
        aey = np.abs(sir * ec + cor * eyc)
        rot = dth[r_] * Nlen[c_] * lever[r_]
        tol = err * (Nlen[c_] + 1.0)
        axr, ayr = ax[r_], ay[r_]
        rg = aey * axr + aex * ayr + rot
        rg += tol
        rs = aex * axr + aey * ayr + rot
        mt = (np.abs(gsc) <= rg) & (Sc + rs + tol >= 0) & (Sc - rs - tol <= E2[c_])
        rm, cm = r_[mt], c_[mt]
        count = np.bincount(rm, minlength=n)
        missed = count == 0
        # The crossing test only where it decides (every edge missed).
        inside = np.zeros(n, dtype=bool)
        sel = np.flatnonzero(missed)
        if len(sel):
            inside[sel] = _inside(px[sel], py[sel], A, E)
        # Governed by edge j (proofs/box_filter.md, Lemma 4): only j may be met, the
        # tangential coordinate stays strictly inside the edge, and the centre is not on
        # the inner side of j's line while outside the polygon.
        one = count == 1
        # Per box its first met edge (edge 0 where none is).
        j = np.zeros(n, dtype=np.int64)
        firsts = np.flatnonzero(np.concatenate([[True], rm[1:] != rm[:-1]])) if len(rm) else rm
        j[rm[firsts]] = cm[firsts]
        # The tangential data of the governed boxes, from their one met pair.
        k1 = np.flatnonzero(mt)
        k1 = k1[one[rm]]
        b1 = r_[k1]
        ok = np.zeros(n, dtype=bool)
        sj, rsj, tj = Sc[k1], rs[k1], tol[k1]
        gb = gsc[k1]
        okb = (sj - rsj - tj > 0) & (sj + rsj + tj < E2[c_[k1]])
        posb = okb & (gb > tj)
        okb &= gb < -tj
        ok[b1] = okb
        sel = b1[posb]
        if len(sel):
            ok[sel] = _inside(px[sel], py[sel], A, E)
        # The normal coordinate at the centre, of the governed boxes only (the pair test's).
        gs = np.zeros(n)
        gs[b1] = gb
        shares = [np.bincount(rm, weights=v[mt], minlength=n) for v in (aey, aex, rot)]
        many = np.flatnonzero(count >= 3)
        if len(many):
            # Three terms or more: their sum is rounded as the sum over every edge of the
            # (0 or 1) x term products is, row by row (``einsum``'s order; with two terms or
            # fewer every order rounds alike), so the split coordinate is the same double.
            at = np.full(n, -1, dtype=np.int64)
            at[many] = np.arange(len(many))
            on = at[rm] >= 0
            ri, ci = at[rm[on]], cm[on]
            W = np.zeros((len(many), len(E)))
            W[ri, ci] = 1.0
            for out, v in zip(shares, (aey, aex, rot)):
                D = np.zeros((len(many), len(E)))
                D[ri, ci] = v[mt][on]
                out[many] = np.einsum("ij,ij->i", W, D)
        return (missed, inside, ok, j, gs, *shares)

    def _pair_blocked(self, gov, gsig, levers, co, si, ax, ay, dth) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The pair test (``proofs/box_filter.md``, Lemma 5): both fingers governed by edges
        ``j``, ``k`` and ``g_j / |n_j| + g_k / |n_k| > 0`` over the box, so one finger is inside.

        Returns the mask of boxes it blocks, and for the boxes where both fingers are governed
        and the sum is positive at the centre (where halving can decide the test), their ids and
        the bound's three terms (``x``, ``y``, rotation), which steer the split (not the claim).

        The bound keeps the two fingers' rotation terms together: with ``u = n_j / |n_j| +
        n_k / |n_k|`` the sum is ``(R n_j / |n_j|) . (x_1 - x_2) + (R u) . (x_2 - c)`` plus a
        constant, and ``u`` is short when the two edges face each other (a thin wall between
        the fingers' obstacles), where each finger alone stays undecided at every box size.
        """
        both = np.flatnonzero((gov[0] >= 0) & (gov[1] >= 0))
        out = np.zeros(len(co), dtype=bool)
        if len(both) == 0:
            return out, both, np.zeros((0, 3))
        j, k = gov[0][both], gov[1][both]
        _, E0, _, N0 = self._poly_arrays[0]
        _, E1, _, N1 = self._poly_arrays[1]
        n0 = np.stack([-E0[j, 1], E0[j, 0]], axis=1) / N0[j][:, None]
        n1 = np.stack([-E1[k, 1], E1[k, 0]], axis=1) / N1[k][:, None]
        u = n0 + n1
        c_, s_ = co[both], si[both]
        wx, wy = c_ * u[:, 0] - s_ * u[:, 1], s_ * u[:, 0] + c_ * u[:, 1]
        x0, x1 = self.x
        sep = math.hypot(float(x0[0]) - float(x1[0]), float(x0[1]) - float(x1[1]))
        val = gsig[0][both] / N0[j] + gsig[1][both] / N1[k]
        rterm = dth[both] * (sep + np.hypot(u[:, 0], u[:, 1]) * levers[1][both])
        xterm, yterm = np.abs(wx) * ax[both], np.abs(wy) * ay[both]
        bound = rterm + xterm + yterm
        out[both] = val - bound > PAIR_MARGIN * self.err
        return out, both[val > 0], np.stack([xterm, yterm, rterm], axis=1)[val > 0]

    # -- refinement --------------------------------------------------------------------------
    def split(self, ids: Sequence[int], dims: Optional[Sequence[int]] = None) -> np.ndarray:
        """Replace the leaves ``ids`` by their two halves along ``dims`` (default: each box's
        ``hint``); one batch.  Returns the children's ids (two per split box, in order).

        The two halves are adjacent; a half is adjacent to a neighbour of its parent exactly
        when their closed boxes share a point, and to a half of a split neighbour likewise
        (decided on the integer keys, vectorised).  A box at the resolution limit along the
        chosen coordinate is halved along the next coordinate that is not, or left alone.
        """
        ids = np.asarray(ids if isinstance(ids, np.ndarray) else list(ids), dtype=np.int64)
        if dims is None:
            dims = self.hint[ids] if len(ids) else np.zeros(0, dtype=np.int8)
        dims = np.asarray(dims, dtype=np.int64)
        # The first occurrence of each live box, in order; the first coordinate from its
        # requested one (cyclically) that is not at the resolution limit.
        _, first = np.unique(ids, return_index=True)
        first = np.sort(first)
        ids, dims = ids[first], dims[first]
        live = self.alive[ids]
        ids, dims = ids[live], dims[live]
        levels = np.stack([self.Lx[ids], self.Ly[ids], self.Lt[ids]], axis=1)
        rows = np.arange(len(ids))
        chosen = np.full(len(ids), -1, dtype=np.int64)
        for k in range(3):
            d = (dims + k) % 3
            ok = (chosen < 0) & (levels[rows, d] < MAX_LEVEL)
            chosen[ok] = d[ok]
        keep = chosen >= 0
        ids, dims = ids[keep], chosen[keep]
        if len(ids) == 0:
            return np.zeros(0, dtype=np.int64)
        keys = np.stack([self.Lx[ids], self.I[ids], self.Ly[ids], self.J[ids], self.Lt[ids], self.K[ids]], axis=1)
        return _halve(self, ids, dims, keys)

    def _touch(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Whether the closed boxes ``a[k]`` and ``b[k]`` share a point (vectorised; periodic angle)."""
        ok = np.ones(len(a), dtype=bool)
        tk = np.take
        for Lv, Iv in ((self.Lx, self.I), (self.Ly, self.J)):
            ok &= _meet(tk(Lv, a), tk(Iv, a), tk(Lv, b), tk(Iv, b))
        return ok & _meet_angle(tk(self.Lt, a), tk(self.K, a), tk(self.Lt, b), tk(self.K, b))

    def _touch_along(self, a: np.ndarray, b: np.ndarray, dims: np.ndarray) -> np.ndarray:
        """:meth:`_touch` for pairs where ``a[k]`` is a child, split along ``dims[k]``, of a
        leaf adjacent to ``b[k]`` (:func:`_meet_along`)."""
        axes = ((self.Lx, self.I, _meet), (self.Ly, self.J, _meet), (self.Lt, self.K, _meet_angle))
        return _meet_along(axes, np.asarray(a, dtype=np.int64), np.asarray(b, dtype=np.int64),
                           np.asarray(dims, dtype=np.int64))

    def uniform(self, rounds: int) -> None:
        """Halve every leaf along each coordinate ``rounds`` times (``8^rounds`` boxes per chart)."""
        for _ in range(rounds):
            for dim in (X, Y, T):
                leaves = self.leaves()
                self.split(leaves, np.full(len(leaves), dim))

    def leaves_containing(self, cx: Rational, cy: Rational, chart: int, t: Rational) -> List[int]:
        """The leaves whose closed box contains the configuration (several on shared faces).

        Remembered: a point asked for again is answered from the leaves found last time,
        updated only where they were split since.
        """
        point = (cx, cy, chart, t)
        known = self._tracked.get(point)
        if known is not None and known[0] == self.n:
            return list(known[1])
        if known is not None:
            out: List[int] = []
            stack = list(known[1])
            seen = set()
            while stack:
                r = stack.pop()
                if r in seen:
                    continue
                seen.add(r)
                if self.alive[r]:
                    out.append(r)
                elif self.sdim[r]:
                    k = int(self.kid[r])
                    stack.extend(c for c in (k, k + 1) if _holds(self.bounds(self.key(c)), point))
            self._tracked[point] = (self.n, out)
            return list(out)
        out = self._descend(point)
        self._tracked[point] = (self.n, out)
        return list(out)

    def _descend(self, point) -> List[int]:
        cx, cy, chart, t = point
        out = []
        stack = [chart]  # the roots are rows 0 and 1, one per chart
        while stack:
            r = stack.pop()
            b = self.bounds(self.key(r))
            if not (b[0] <= cx <= b[1] and b[2] <= cy <= b[3] and b[4] == chart and b[5] <= t <= b[6]):
                continue
            if self.alive[r]:
                out.append(r)
            elif self.sdim[r]:
                k = int(self.kid[r])
                stack.extend((k, k + 1))
        return out


def _holds(b, point) -> bool:
    cx, cy, chart, t = point
    return b[0] <= cx <= b[1] and b[2] <= cy <= b[3] and b[4] == chart and b[5] <= t <= b[6]


def _dtype(name: str):
    if name in ("cls", "hint", "thint", "born"):
        return np.int8
    if name in ("cylo", "cyhi"):
        return np.float64
    if name in ("lower_target", "upper_target", "alive"):
        return bool
    return np.int64


def _arrays(P: Polygon):
    V = np.array([[float(x), float(y)] for x, y in P.vertices])
    E = np.roll(V, -1, axis=0) - V
    E2 = (E * E).sum(axis=1)
    return V, E, E2, np.sqrt(E2)


def _inside(px: np.ndarray, py: np.ndarray, A: np.ndarray, E: np.ndarray) -> np.ndarray:
    """Whether points are inside a polygon (crossing parity; wrong only within rounding of the
    boundary, where the edge tests already fail)."""
    ay = A[None, :, 1]
    by = ay + E[None, :, 1]
    # The crossings are counted on the edges that straddle each point's height only (the same
    # doubles as on every edge: a point's count adds nothing elsewhere).
    r, c = np.nonzero((ay > py[:, None]) != (by > py[:, None]))
    ey = E[:, 1]
    with np.errstate(divide="ignore", invalid="ignore"):
        slope = E[:, 0] / np.where(ey == 0, 1.0, ey)
    xint = A[c, 0] + (py[r] - A[c, 1]) * slope[c]
    cross = px[r] < xint
    return (np.bincount(r[cross], minlength=len(px)) % 2) == 1


# ======================================================================================
# The passage tree: boxes of (c, theta, lambda) for the drop-off opening.
# ======================================================================================
#: The coordinates a passage split can halve: centre x, centre y, angle, opening.
PX, PY, PT, PL = 0, 1, 2, 3


@dataclass(frozen=True)
class PassageDomain:
    """The passage box domain, in the *normalised frame* of a drop-off problem.

    The normalised frame puts the fixed finger at the origin and the opening finger at
    ``(lambda, 0)``, the finger line on ``y = 0`` and the basket side at ``y > 0`` (a
    similarity of the plane: angles, hence rotations, unchanged).  Centre positions range over
    ``[x0, x0 + size] x [-size/2, size/2]`` and openings over ``[1, 1 + width]`` (dyadic
    rationals); outside the square no finger touches the part for any opening in range.

    Examples
    --------
    >>> d = PassageDomain.of(Rational(3, 2), Rational(5))
    >>> d.x0 <= -Rational(3, 2) and d.x0 + d.size >= 5 + Rational(3, 2), d.width
    (True, mpq(4,1))
    """

    x0: Rational
    size: Rational
    width: Rational

    @staticmethod
    def of(reach: Rational, lam_top: Rational) -> "PassageDomain":
        """The domain for a part of reach ``reach`` (about its centre of mass, normalised units)
        and openings up to at least ``lam_top``."""
        R = reach * Rational(17, 16)
        width = _dyadic_up(max(lam_top - 1, Rational(1, 64)))
        lo_x, hi_x = -R, 1 + width + R
        size = _dyadic_up(max(hi_x - lo_x, 2 * R))
        while True:
            unit = size / (1 << 16)
            x0 = _dyadic_floor((lo_x + hi_x) / 2 - size / 2, unit)
            if x0 <= lo_x and x0 + size >= hi_x and size / 2 >= R:
                return PassageDomain(x0, size, width)
            size *= 2


#: A passage key: ``(Lx, I, Ly, J, Lt, K, Ll, Q)``.
PKey = Tuple[int, int, int, int, int, int, int, int]

_PFIELDS = ("Lx", "I", "Ly", "J", "Lt", "K", "Ll", "Q", "cls", "lam_lo", "lam_hi", "lower_target",
            "upper_target", "alive", "hint", "born", "upper_side", "boundary", "sdim", "kid")


def passage_child_keys(key: PKey, dim: int) -> Tuple[PKey, PKey]:
    """The two halves of a passage box split along ``dim`` (lower half first)."""
    k = list(key)
    a, b = list(key), list(key)
    a[2 * dim] += 1
    b[2 * dim] += 1
    a[2 * dim + 1] = 2 * k[2 * dim + 1]
    b[2 * dim + 1] = 2 * k[2 * dim + 1] + 1
    return tuple(a), tuple(b)


#: The four root boxes: chart 0/1 times the two sides of the finger line (``y`` level 1).
PASSAGE_ROOTS: Tuple[PKey, ...] = ((0, 0, 1, 0, 0, 0, 0, 0), (0, 0, 1, 1, 0, 0, 0, 0),
                                   (0, 0, 1, 0, 0, 1, 0, 0), (0, 0, 1, 1, 0, 1, 0, 0))


class PassageTree:
    """The adaptive 4-D k-d subdivision of the drop-off's passage space (normalised frame).

    A configuration is ``(c, theta, lambda)``: centre of mass ``c`` (normalised frame, see
    :class:`PassageDomain`), rotation ``theta`` relative to the grasp (two charts of
    ``t = tan(theta/2)`` as :class:`BoxTree`), opening ``lambda``.  Finger 1 (fixed, at the
    origin) has body position ``b + R^T (0 - c)``, finger 2 ``b + R^T ((lambda, 0) - c)``: each
    is the 3-D point-in-polygon predicate of :class:`BoxTree` with an interval finger offset
    (finger 2's ``x`` offset ranges over ``lambda - c_x``, half-width ``h_lambda + h_x``).
    ``polygons[i]`` is the polygon finger ``i`` must stay out of; ``b`` the centre of mass.

    * ``cls``: free / blocked / mixed as :class:`BoxTree` (``proofs/box_filter.md``);
    * ``upper_target``: every pose in the box has every vertex of both polygons strictly below
      the finger line (the part has passed);
    * ``lower_target``: the box may hold such a pose, or it lies below the line and touches the
      domain's side (beyond which the far side is reachable freely);
    * ``upper_side``: the box lies on the basket side ``y >= 0`` (``y = 0`` is a grid plane);
    * ``boundary``: the box touches the domain's side (``x`` or ``y`` extreme).

    Adjacency (``edges``) is "the closed boxes share a point", except across ``y = 0``: boxes on
    opposite sides are adjacent only when their shared face holds a point with ``0 < x <
    lambda`` (the gap; the centre of mass crosses the finger line only there).

    Examples
    --------
    >>> from exactgrasp.geometry.polygon import Polygon
    >>> P = Polygon.from_vertices([(-1, 1), (1, 1), (1, 3), (-1, 3)])
    >>> tr = PassageTree((P, P), (Rational(0), Rational(2)), PassageDomain.of(Rational(2), Rational(3)))
    >>> tr.size(), sorted(set(tr.cls[:tr.n].tolist())) == [0]
    (4, True)
    """

    def __init__(self, polygons, b, domain: PassageDomain) -> None:
        self.polygons = polygons
        self.b = b
        self.domain = domain
        d = domain
        coords = [abs(float(v)) for P in polygons for p in P.vertices for v in p]
        coords += [abs(float(d.x0)), abs(float(d.x0 + d.size)), float(d.size), float(1 + d.width)]
        self.M = max(coords + [1.0])
        self.err = MARGIN * self.M
        self._poly_arrays = [_arrays(P) for P in polygons]
        self._verts = [np.array([[float(v[0] - b[0]), float(v[1] - b[1])] for v in P.vertices]) for P in polygons]
        self._vlen = [np.hypot(V[:, 0], V[:, 1]) for V in self._verts]
        #: Per polygon, a float upper bound of the largest distance of a vertex from ``b``.
        self._reach = [float(L.max()) * (1 + 2.0 ** -40) for L in self._vlen]
        self.n = 0
        for name in _PFIELDS:
            setattr(self, name, np.zeros(1024, dtype=_pdtype(name)))
        #: Live leaves (the rows of split boxes stay, with ``sdim`` and ``kid``).
        self.live = 0
        #: The leaves' adjacency (:class:`Adjacency`; the gap rule applied when arcs are added).
        self.adj = Adjacency()
        ids = self._add(np.array(PASSAGE_ROOTS, dtype=np.int64))
        a = np.array([0, 0, 0, 1, 1, 2], dtype=np.int64)
        c = np.array([1, 2, 3, 2, 3, 3], dtype=np.int64)
        ok = self._touch(ids[a], ids[c])
        self.adj.add(ids[a][ok], ids[c][ok], self.alive)

    # -- storage ---------------------------------------------------------------------------
    def _grow(self, need: int) -> None:
        cap = len(self.Lx)
        if need <= cap:
            return
        new = max(need, 2 * cap)
        for name in _PFIELDS:
            a = getattr(self, name)
            b = np.zeros(new, dtype=a.dtype)
            b[:cap] = a
            setattr(self, name, b)

    def _add(self, keys: np.ndarray) -> np.ndarray:
        m = len(keys)
        self._grow(self.n + m)
        ids = np.arange(self.n, self.n + m)
        for col, name in enumerate(("Lx", "I", "Ly", "J", "Lt", "K", "Ll", "Q")):
            getattr(self, name)[ids] = keys[:, col]
        step = max(256, (1 << 18) // max(1, max(P.n for P in self.polygons)))
        for s0 in range(0, m, step):
            sl = ids[s0:s0 + step]
            out = self._classify(sl)
            (self.cls[sl], self.lower_target[sl], self.upper_target[sl], self.lam_lo[sl], self.lam_hi[sl],
             self.hint[sl], self.upper_side[sl], self.boundary[sl]) = out
        self.alive[ids] = True
        self.live += m
        self.n += m
        return ids

    def edges(self) -> Tuple[np.ndarray, np.ndarray]:
        """The live adjacent pairs ``(u, v)`` (each once; the gap rule applied)."""
        return self.adj.edges(self.alive[:self.n])

    neighbours = BoxTree.neighbours
    graph = BoxTree.graph

    def key(self, idx: int) -> PKey:
        return tuple(int(getattr(self, f)[idx]) for f in ("Lx", "I", "Ly", "J", "Lt", "K", "Ll", "Q"))

    def size(self) -> int:
        return self.live

    def leaves(self) -> np.ndarray:
        return np.flatnonzero(self.alive[:self.n])

    def can_split(self, idx: int, dim: int) -> bool:
        return int((self.Lx, self.Ly, self.Lt, self.Ll)[dim][idx]) < MAX_LEVEL

    def exhausted(self, idx: int) -> bool:
        return not any(self.can_split(idx, d) for d in (PX, PY, PT, PL))

    def bounds(self, key: PKey) -> Tuple:
        """Exact ``(x_lo, x_hi, y_lo, y_hi, chart, t_lo, t_hi, lam_lo, lam_hi)`` of a box."""
        Lx, i, Ly, j, Lt, K, Ll, q = key
        d = self.domain
        hx, hy, hl = d.size / (1 << Lx), d.size / (1 << Ly), d.width / (1 << Ll)
        chart = K >> Lt
        kk = K - (chart << Lt)
        ht = Rational(2, 1 << Lt)
        y0 = -d.size / 2
        return (d.x0 + i * hx, d.x0 + (i + 1) * hx, y0 + j * hy, y0 + (j + 1) * hy, chart,
                -1 + kk * ht, -1 + (kk + 1) * ht, 1 + q * hl, 1 + (q + 1) * hl)

    def float_bounds(self, ids) -> Tuple[np.ndarray, ...]:
        """Float ``(x_lo, x_hi, lam_lo, lam_hi)`` (exact: dyadic with few bits)."""
        d = self.domain
        wx = float(d.size) / np.exp2(self.Lx[ids])
        xlo = float(d.x0) + self.I[ids] * wx
        wl = float(d.width) / np.exp2(self.Ll[ids])
        llo = 1.0 + self.Q[ids] * wl
        return xlo, xlo + wx, llo, llo + wl

    def float_pose_ranges(self, ids) -> Tuple[np.ndarray, ...]:
        """Float ``(x_lo, x_hi, y_lo, y_hi, theta_lo, theta_hi)`` of the boxes (for guidance
        only: ``theta = 2 atan t`` in chart 0, ``pi + 2 atan t`` in chart 1, so ``theta`` lies
        in ``[-pi/2, 3 pi/2]``)."""
        d = self.domain
        size = float(d.size)
        xlo, xhi, _, _ = self.float_bounds(ids)
        wy = size / np.exp2(self.Ly[ids])
        ylo = -size / 2 + self.J[ids] * wy
        Lt, K = self.Lt[ids].astype(np.int64), self.K[ids].astype(np.int64)
        chart = K >> Lt
        wt = 2.0 / np.exp2(Lt)
        tlo = -1.0 + (K - (chart << Lt)) * wt
        return (xlo, xhi, ylo, ylo + wy, 2 * np.arctan(tlo) + np.pi * chart,
                2 * np.arctan(tlo + wt) + np.pi * chart)

    def _classify(self, ids):
        Lx, I, Ly, J, Lt, K, Ll, Q = (getattr(self, f)[ids] for f in ("Lx", "I", "Ly", "J", "Lt", "K", "Ll", "Q"))
        n = len(ids)
        d = self.domain
        size = float(d.size)
        wx, wy, wl = size / np.exp2(Lx), size / np.exp2(Ly), float(d.width) / np.exp2(Ll)
        xlo = float(d.x0) + I * wx
        ylo = -size / 2 + J * wy
        llo = 1.0 + Q * wl
        cx, cy, lm = xlo + wx / 2, ylo + wy / 2, llo + wl / 2
        ax, ay, al = wx / 2, wy / 2, wl / 2
        chart = K >> Lt
        kk = K - (chart << Lt)
        wt = 2.0 / np.exp2(Lt)
        tm = -1.0 + (kk + 0.5) * wt
        dth = wt
        m = 1 + tm * tm
        sgn = np.where(chart == 0, 1.0, -1.0)
        co, si = sgn * (1 - tm * tm) / m, sgn * 2 * tm / m
        err = self.err
        free = np.ones(n, dtype=bool)
        blocked = np.zeros(n, dtype=bool)
        contrib = np.zeros((n, 4))
        bx, by = float(self.b[0]), float(self.b[1])
        for f in (0, 1):
            # The finger's offset from the centre: (0 - c) or (lambda - c_x, -c_y).
            vx = (lm if f else 0.0) - cx
            vy = -cy
            hxf = ax + (al if f else 0.0)
            hd = np.hypot(hxf, ay)
            lever = np.hypot(vx, vy) + hd
            px = bx + co * vx + si * vy
            py = by - si * vx + co * vy
            A, E, E2, Nlen = self._poly_arrays[f]
            dx = px[:, None] - A[None, :, 0]
            dy = py[:, None] - A[None, :, 1]
            ex, ey = E[None, :, 0], E[None, :, 1]
            nx, ny = -ey, ex
            G = nx * dx + ny * dy
            S = ex * dx + ey * dy
            wnx = co[:, None] * nx - si[:, None] * ny
            wny = si[:, None] * nx + co[:, None] * ny
            wex = co[:, None] * ex - si[:, None] * ey
            wey = si[:, None] * ex + co[:, None] * ey
            rot = dth[:, None] * Nlen[None, :] * lever[:, None]
            rg = np.abs(wnx) * hxf[:, None] + np.abs(wny) * ay[:, None] + rot
            rs = np.abs(wex) * hxf[:, None] + np.abs(wey) * ay[:, None] + rot
            tol = err * (Nlen[None, :] + 1.0)
            meets = (np.abs(G) <= rg + tol) & (S + rs + tol >= 0) & (S - rs - tol <= E2[None, :])
            # A finger farther from the centre than the polygon's reach misses it altogether
            # (|p - b| = |v| >= |v_m| - hd).
            far = np.hypot(vx, vy) - hd > self._reach[f] + err * 4
            meets &= ~far[:, None]
            missed = ~meets.any(axis=1)
            inside = _inside(px, py, A, E) & ~far
            free &= missed & ~inside
            blocked |= missed & inside
            wsum = np.where(meets, 1.0, 0.0)
            contrib[:, 0] += (wsum * np.abs(wnx)).sum(axis=1) * ax
            contrib[:, 1] += (wsum * np.abs(wny)).sum(axis=1) * ay
            contrib[:, 2] += (wsum * rot).sum(axis=1)
            if f:
                contrib[:, 3] += (wsum * np.abs(wnx)).sum(axis=1) * al
        cls = np.where(blocked, BLOCKED, np.where(free, FREE, MIXED)).astype(np.int8)
        hint = np.argmax(contrib, axis=1).astype(np.int8)
        # Passed: every vertex of both polygons strictly below the line y = 0.
        all_below = np.ones(n, dtype=bool)
        may_be_below = np.ones(n, dtype=bool)
        for f in (0, 1):
            V = self._verts[f]
            rot = dth[:, None] * self._vlen[f][None, :]
            vy_ = cy[:, None] + si[:, None] * V[None, :, 0] + co[:, None] * V[None, :, 1]
            all_below &= ((vy_ + ay[:, None] + rot).max(axis=1) < -err) | (cy + ay + self._reach[f] < -err)
            may_be_below &= ((vy_ - ay[:, None] - rot).max(axis=1) < err) & (cy - ay - self._reach[f] < err)
        upper_side = J >= np.left_shift(1, Ly - 1)
        boundary = (I == 0) | (J == 0) | (I == np.left_shift(1, Lx) - 1) | (J == np.left_shift(1, Ly) - 1)
        lower = may_be_below | (boundary & ~upper_side)
        return cls, lower, all_below & free, llo, llo + wl, hint, upper_side, boundary

    # -- refinement --------------------------------------------------------------------------
    def split(self, ids: Sequence[int], dims: Optional[Sequence[int]] = None) -> np.ndarray:
        """Replace the leaves ``ids`` by their halves along ``dims`` (default: the hint); as
        :meth:`BoxTree.split`, adjacency decided on the integer keys plus the gap rule."""
        ids = np.asarray(list(ids), dtype=np.int64)
        if dims is None:
            dims = self.hint[ids] if len(ids) else np.zeros(0, dtype=np.int8)
        pick: Dict[int, int] = {}
        for i, dm in zip(ids.tolist(), np.asarray(dims, dtype=np.int64).tolist()):
            if not self.alive[i] or i in pick:
                continue
            for k in range(4):
                dd = (dm + k) % 4
                if self.can_split(i, dd):
                    pick[i] = dd
                    break
        if not pick:
            return np.zeros(0, dtype=np.int64)
        ids = np.fromiter(pick.keys(), dtype=np.int64, count=len(pick))
        dims = np.fromiter(pick.values(), dtype=np.int64, count=len(pick))
        cols = ("Lx", "I", "Ly", "J", "Lt", "K", "Ll", "Q")
        keys = np.stack([getattr(self, c)[ids] for c in cols], axis=1)
        return _halve(self, ids, dims, keys)

    def _touch(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Whether boxes ``a[k]``, ``b[k]`` are adjacent: the closed boxes share a point and, on
        opposite sides of ``y = 0``, the shared face has a point with ``0 < x < lambda``."""
        a = np.asarray(a, dtype=np.int64)
        b = np.asarray(b, dtype=np.int64)
        ok = np.ones(len(a), dtype=bool)
        for Lv, Iv in ((self.Lx, self.I), (self.Ly, self.J), (self.Ll, self.Q)):
            ok &= _meet(Lv[a], Iv[a], Lv[b], Iv[b])
        ok &= _meet_angle(self.Lt[a], self.K[a], self.Lt[b], self.K[b])
        self._gap_rule(a, b, np.flatnonzero(ok & (self.upper_side[a] != self.upper_side[b])), ok)
        return ok

    def _gap_rule(self, a: np.ndarray, b: np.ndarray, cross: np.ndarray, ok: np.ndarray) -> None:
        """For the pairs ``cross`` (boxes on opposite sides of ``y = 0`` that share a point), set
        ``ok`` to whether the shared face holds a point with ``0 < x < lambda``."""
        if len(cross):
            # Dyadic bounds with few bits: exact in double precision.
            xa0, xa1, la0, la1 = self.float_bounds(a[cross])
            xb0, xb1, lb0, lb1 = self.float_bounds(b[cross])
            A0, A1 = np.maximum(xa0, xb0), np.minimum(xa1, xb1)
            L1 = np.minimum(la1, lb1)
            ok[cross] = (A1 > 0) & (A0 < L1)

    def _touch_along(self, a: np.ndarray, b: np.ndarray, dims: np.ndarray) -> np.ndarray:
        """:meth:`_touch` for pairs where ``a[k]`` is a child, split along ``dims[k]``, of a
        leaf adjacent to ``b[k]``.

        The child's box is its parent's except along the split coordinate, so the closed boxes
        share a point exactly when they overlap along that coordinate.  The gap rule reads only
        the ``x`` and opening ranges and the sides of ``y = 0`` (a grid plane: a box's side is
        its parent's): it is re-tested only after an ``x`` or opening split.
        """
        a = np.asarray(a, dtype=np.int64)
        b = np.asarray(b, dtype=np.int64)
        dims = np.asarray(dims, dtype=np.int64)
        axes = ((self.Lx, self.I, _meet), (self.Ly, self.J, _meet), (self.Lt, self.K, _meet_angle),
                (self.Ll, self.Q, _meet))  # PX, PY, PT, PL
        ok = _meet_along(axes, a, b, dims)
        self._gap_rule(a, b, np.flatnonzero(ok & ((dims == PX) | (dims == PL)) &
                                            (self.upper_side[a] != self.upper_side[b])), ok)
        return ok

    def uniform(self, rounds: int, dims: Sequence[int] = (PX, PY, PT, PL)) -> None:
        """Halve every leaf along each of ``dims``, ``rounds`` times."""
        for _ in range(rounds):
            for dim in dims:
                leaves = self.leaves()
                self.split(leaves, np.full(len(leaves), dim))

    def _normalised(self, x, chart: int, t, lam) -> Tuple:
        """The point's coordinates in units of the root boxes (``x``, ``t`` and ``lambda`` in
        ``[0, 1]`` over the domain): a box at level ``L`` with index ``i`` holds the coordinate
        ``u`` exactly when ``i <= u 2^L <= i + 1`` (the exact bounds test, on integers)."""
        d = self.domain
        return ((Rational(x) - d.x0) / d.size, chart, (Rational(t) + 1) / 2, (Rational(lam) - 1) / d.width)

    def _descend(self, X, chart: int, Tn, Lm, ylo, yhi) -> List[Tuple[int, int]]:
        """``(J, id)`` of the leaves whose closed box holds the point ``(X, chart, Tn, Lm)``
        (normalised) and meets the normalised heights ``[ylo, yhi]``."""
        out = []
        # The roots are rows 0 .. 3, in the order of PASSAGE_ROOTS.
        stack = [r for r, k in enumerate(PASSAGE_ROOTS) if (k[5] >> k[4]) == chart]
        alive, sdim, kid = self.alive, self.sdim, self.kid
        while stack:
            r = stack.pop()
            Lx, i, Ly, j, Lt, K, Ll, q = self.key(r)
            if (K >> Lt) != chart:
                continue
            kk = K - (chart << Lt)
            u = X * (1 << Lx)
            if u < i or u > i + 1:
                continue
            w = Tn * (1 << Lt)
            if w < kk or w > kk + 1:
                continue
            w = Lm * (1 << Ll)
            if w < q or w > q + 1:
                continue
            if yhi * (1 << Ly) < j or ylo * (1 << Ly) > j + 1:
                continue
            if alive[r]:
                out.append((Ly, j, r))
            elif sdim[r]:
                k = int(kid[r])
                stack.extend((k, k + 1))
        return out

    def leaves_containing(self, x: Rational, y: Rational, chart: int, t: Rational, lam: Rational) -> List[int]:
        """The leaves whose closed box contains the configuration."""
        X, chart, Tn, Lm = self._normalised(x, chart, t, lam)
        Y = (Rational(y) + self.domain.size / 2) / self.domain.size
        return [i for _, _, i in self._descend(X, chart, Tn, Lm, Y, Y)]

    def leaves_on_column(self, x: Rational, y_lo: Rational, y_hi: Rational, chart: int, t: Rational,
                         lam: Rational) -> List[int]:
        """The leaves whose closed box meets the segment ``{(x, y, chart, t, lam) : y_lo <= y <= y_hi}``
        (a vertical motion of the part at a fixed rotation and opening), top first."""
        X, chart, Tn, Lm = self._normalised(x, chart, t, lam)
        d = self.domain
        ylo = (Rational(y_lo) + d.size / 2) / d.size
        yhi = (Rational(y_hi) + d.size / 2) / d.size
        out = self._descend(X, chart, Tn, Lm, ylo, yhi)
        # Top first: by the box's upper edge (j + 1) / 2^Ly, compared exactly.
        out.sort(key=lambda z: -Rational(z[1] + 1, 1 << z[0]))
        return [i for _, _, i in out]


def _pdtype(name: str):
    if name in ("cls", "hint", "born"):
        return np.int8
    if name in ("lam_lo", "lam_hi"):
        return np.float64
    if name in ("lower_target", "upper_target", "alive", "upper_side", "boundary"):
        return bool
    return np.int64


__all__ += ["PassageTree", "PassageDomain", "PX", "PY", "PT", "PL", "passage_child_keys", "PASSAGE_ROOTS"]
