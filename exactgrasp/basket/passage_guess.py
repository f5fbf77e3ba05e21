"""A voxel guess at the drop-off opening: where the proved passage search should look first.

The proof (:mod:`exactgrasp.basket.proved_dropoff`) settles the drop-off opening by one seal in
the gap of candidate values below it and one chain in the gap above it; which gap it tries first
decides how long it takes, never what it proves.  A seal above the answer and a chain below it
can never succeed and each costs its whole share of the time, so a good first guess matters.

This module guesses with a plain voxel planner, in doubles: the passage space at one opening
``lambda`` (normalised frame, :class:`~exactgrasp.basket.boxes.PassageDomain`) is cut into a
regular grid of centre positions and rotations; a cell is *free* when, at its centre pose, no
finger lies inside its polygon; free cells are joined across shared faces (across the finger
line only inside the gap, where the centre of mass may cross), the free cells on the domain's
side on the basket side are joined to each other (the outer region), and the planner asks
whether the cell of the lift's end reaches a cell whose pose has every vertex below the finger
line, or a free cell on the domain's side below it.  It is a guess: a passage narrower than a
cell is missed, a wall thinner than one is crossed; the proof that follows does not depend on it.
"""
from __future__ import annotations

import math
from typing import Optional, Sequence, Tuple

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import breadth_first_order, connected_components

__all__ = ["VoxelPassage"]

#: Cell evaluations (cells x polygon vertices) one opening may cost: about 0.1 s of numpy.
WORK = 12_000_000


def _inside(px: np.ndarray, py: np.ndarray, V: np.ndarray) -> np.ndarray:
    """Crossing-number point-in-polygon for arrays of points (doubles; a point on the boundary
    goes either way, which a guess may do)."""
    out = np.zeros(px.shape, dtype=bool)
    n = len(V)
    for k in range(n):
        ax, ay = V[k]
        bx, by = V[(k + 1) % n]
        if ay == by:
            continue
        cond = (ay > py) != (by > py)
        xs = ax + (py - ay) * (bx - ax) / (by - ay)
        out ^= cond & (px < xs)
    return out


class VoxelPassage:
    """The voxel planner of one drop-off problem in its normalised frame.

    Parameters
    ----------
    polygons : pair of vertex arrays
        The polygons finger 1 (fixed, at the origin) and finger 2 (at ``(lambda, 0)``) must stay
        out of, at the grasp pose in the normalised frame (doubles).
    b : pair of floats
        The centre of mass at the grasp pose (normalised frame).
    x0, size : floats
        The domain of centre positions, ``[x0, x0 + size] x [-size/2, size/2]``.
    start : (x, y, theta)
        A pose of the part free of both fingers at the grasp opening (the lift's end).

    Examples
    --------
    A unit square held between fingers at the origin and ``(1, 0)``, its centre of mass above the
    line: it passes once the gap is wider than its width (1), not before.

    >>> sq = np.array([[-0.5, 0.01], [0.5, 0.01], [0.5, 1.01], [-0.5, 1.01]])
    >>> v = VoxelPassage((sq, sq), (0.0, 0.51), -2.0, 6.0, (0.5, 1.6, 0.0))
    >>> v.passes(0.9), v.passes(1.8)
    (False, True)
    """

    def __init__(self, polygons: Tuple[np.ndarray, np.ndarray], b: Tuple[float, float], x0: float, size: float,
                 start: Tuple[float, float, float], cells: Optional[int] = None) -> None:
        self.V = [np.asarray(P, dtype=float) for P in polygons]
        self.b = np.asarray(b, dtype=float)
        nv = max(len(P) for P in self.V)
        if cells is None:
            cells = int(max(16, min(64, (WORK / (2 * nv)) ** (1 / 3))))
        self.N = cells + cells % 2  # even: the finger line y = 0 is a plane of the grid
        self.M = self.N
        self.x0, self.size = float(x0), float(size)
        self.start = start
        N, M = self.N, self.M
        h = self.size / N
        self.xs = self.x0 + (np.arange(N) + 0.5) * h
        self.ys = -self.size / 2 + (np.arange(N) + 0.5) * h
        self.ths = -math.pi + (np.arange(M) + 0.5) * (2 * math.pi / M)
        X, Y, T = np.meshgrid(self.xs, self.ys, self.ths, indexing="ij")
        self.X, self.Y = X.ravel(), Y.ravel()
        co, si = np.cos(T.ravel()), np.sin(T.ravel())
        self.co, self.si = co, si
        # Every vertex of both polygons below the line at the cell's centre pose.
        below = np.ones(N * N * M, dtype=bool)
        for P in self.V:
            Q = P - self.b
            top = np.full(N * N * M, -np.inf)
            for vx, vy in Q:
                np.maximum(top, self.Y + si * vx + co * vy, out=top)
            below &= top < 0
        self.below = below
        # Finger 1 (the origin) does not depend on the opening.
        self.free1 = ~self._finger_inside(0.0, 0)
        self._at: dict = {}
        idx = np.arange(N * N * M).reshape(N, N, M)
        self.idx = idx
        ix = np.repeat(np.arange(N), N * M)
        iy = np.tile(np.repeat(np.arange(N), M), N)
        self.boundary = (ix == 0) | (ix == N - 1) | (iy == 0) | (iy == N - 1)
        self.upper = iy >= N // 2
        # Face pairs: along x, along y (except across the finger line), along theta (wrapping).
        self.px = np.stack([idx[:-1].ravel(), idx[1:].ravel()])
        yl, yh = idx[:, :-1], idx[:, 1:]
        keep = np.ones(yl.shape[:2], dtype=bool)
        keep[:, N // 2 - 1] = False
        self.py = np.stack([yl[keep].ravel(), yh[keep].ravel()])
        self.cross = np.stack([idx[:, N // 2 - 1].ravel(), idx[:, N // 2].ravel()])
        self.cross_x = np.repeat(self.xs, M)
        self.pt = np.stack([idx.ravel(), np.roll(idx, -1, axis=2).ravel()])

    def _finger_inside(self, fx: float, f: int) -> np.ndarray:
        vx, vy = fx - self.X, -self.Y
        px = self.b[0] + self.co * vx + self.si * vy
        py = self.b[1] - self.si * vx + self.co * vy
        return _inside(px, py, self.V[f])

    def _seeds(self, q: Tuple[float, float, float], free: np.ndarray) -> np.ndarray:
        """The free cells nearest the pose ``q``: its cell's block of 3 x 3 x 3 cells, else of
        5 x 5 x 5 (the lift's end lies close to the grasp pose, where a finger touches the
        part, so its own cell's centre may be blocked)."""
        N, M = self.N, self.M
        h = self.size / N
        i = int((q[0] - self.x0) // h)
        j = int((q[1] + self.size / 2) // h)
        k = int(((q[2] + math.pi) % (2 * math.pi)) // (2 * math.pi / M)) % M
        for r in (1, 2):
            I = np.arange(i - r, i + r + 1)
            J = np.arange(j - r, j + r + 1)
            I, J = I[(I >= 0) & (I < N)], J[(J >= 0) & (J < N)]
            K = np.arange(k - r, k + r + 1) % M
            cells = self.idx[np.ix_(I, J, K)].ravel()
            cells = cells[free[cells]]
            if len(cells):
                return cells
        return np.zeros(0, dtype=np.int64)

    def _free(self, lam: float) -> Tuple[np.ndarray, np.ndarray]:
        """``(free, seeds)`` at opening ``lam``: the free cells and those next to the lift's end
        (kept per opening: the guess and the chains' ways ask at the same levels)."""
        lam = float(lam)
        if lam not in self._at:
            free = self.free1 & ~self._finger_inside(lam, 1)
            self._at[lam] = (free, self._seeds(self.start, free))
        return self._at[lam]

    def _pairs(self, lam: float, free: np.ndarray) -> list:
        """The face pairs of free cells at opening ``lam`` (across the line only in the gap)."""
        pairs = [p[:, free[p[0]] & free[p[1]]] for p in (self.px, self.py, self.pt)]
        gap = (self.cross_x > 0) & (self.cross_x < lam)
        c = self.cross[:, gap]
        pairs.append(c[:, free[c[0]] & free[c[1]]])
        return pairs

    def passes(self, lam: float) -> Optional[bool]:
        """Whether the free cells next to the lift's end reach a Passed cell at opening ``lam``
        (``None``: none of them is free at that opening)."""
        free, seeds = self._free(lam)
        if not len(seeds):
            return None
        n = len(free)
        pairs = self._pairs(lam, free)
        outer = np.flatnonzero(free & self.boundary & self.upper)
        pairs.append(np.stack([outer, np.full(len(outer), n)]))
        e = np.concatenate(pairs, axis=1)
        G = coo_matrix((np.ones(e.shape[1]), (e[0], e[1])), shape=(n + 1, n + 1))
        _, lab = connected_components(G, directed=False)
        target = free & (self.below | (self.boundary & ~self.upper))
        return bool(target[np.isin(lab[:n], lab[seeds])].any())

    def tube(self, lam: float, radius: int = 1) -> Optional[np.ndarray]:
        """A shortest way of free cells at opening ``lam`` from the lift's end to a cell whose
        pose has every vertex below the line (no outer region: the way a chain could take),
        widened by ``radius`` cells, as a boolean array of shape ``(N, N, M)``; ``None`` when
        there is none."""
        free, seeds = self._free(lam)
        if not len(seeds):
            return None
        n = len(free)
        e = np.concatenate(self._pairs(lam, free), axis=1)
        src = np.stack([np.full(len(seeds), n), seeds])
        rows = np.concatenate([e[0], e[1], src[0]])
        cols = np.concatenate([e[1], e[0], src[1]])
        G = coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(n + 1, n + 1)).tocsr()
        order, pred = breadth_first_order(G, n, directed=True, return_predecessors=True)
        target = free & self.below
        hit = order[target[np.minimum(order, n - 1)] & (order < n)]
        if not len(hit):
            return None
        way = [int(hit[0])]
        while pred[way[-1]] != n and pred[way[-1]] >= 0:
            way.append(int(pred[way[-1]]))
        N, M = self.N, self.M
        out = np.zeros((N, N, M), dtype=bool)
        i, rem = np.divmod(np.asarray(way), N * M)
        j, k = np.divmod(rem, M)
        for di in range(-radius, radius + 1):
            for dj in range(-radius, radius + 1):
                for dk in range(-radius, radius + 1):
                    out[np.clip(i + di, 0, N - 1), np.clip(j + dj, 0, N - 1), (k + dk) % M] = True
        return out

    def tube_sums(self, tube: np.ndarray) -> np.ndarray:
        """The 3-D prefix sums of ``tube`` (its angular range doubled, for rotations up to
        ``5 pi / 2``) that :meth:`meets` reads: built once per tube, not once per call."""
        N, M = self.N, self.M
        T = np.concatenate([tube, tube], axis=2).astype(np.int32)
        S = np.zeros((N + 1, N + 1, 2 * M + 1), dtype=np.int32)
        S[1:, 1:, 1:] = T.cumsum(0).cumsum(1).cumsum(2)
        return S

    def meets(self, tube: np.ndarray, xlo, xhi, ylo, yhi, tlo, thi, sums: Optional[np.ndarray] = None) -> np.ndarray:
        """For boxes of poses (arrays of ranges: centre ``x``, ``y`` and rotation ``theta`` in
        ``[-pi, 5 pi / 2)``), whether each meets a cell of ``tube`` (closed ranges: a box on a
        cell's side meets both; one 3-D prefix sum, eight look-ups a box).  ``sums``:
        :meth:`tube_sums` of ``tube``, when the caller keeps it."""
        N, M = self.N, self.M
        h = self.size / N
        dth = 2 * math.pi / M
        S = self.tube_sums(tube) if sums is None else sums

        def rng(lo, hi, origin, step, top):
            a = np.clip(np.floor((np.asarray(lo) - origin) / step).astype(np.int64), 0, top - 1)
            b = np.clip(np.floor((np.asarray(hi) - origin) / step).astype(np.int64), 0, top - 1)
            return a, b + 1

        i0, i1 = rng(xlo, xhi, self.x0, h, N)
        j0, j1 = rng(ylo, yhi, -self.size / 2, h, N)
        k0, k1 = rng(tlo, thi, -math.pi, dth, 2 * M)
        cnt = (S[i1, j1, k1] - S[i0, j1, k1] - S[i1, j0, k1] - S[i1, j1, k0] + S[i0, j0, k1] + S[i0, j1, k0] +
               S[i1, j0, k0] - S[i0, j0, k0])
        return cnt > 0

    def first_passing(self, levels: Sequence[float]) -> Optional[int]:
        """The least index ``i`` with :meth:`passes` true at ``levels[i]`` (increasing levels),
        by bisection (a guess: passing is taken to be monotone in the opening), or ``None``
        when even the last does not pass."""
        lo, hi = 0, len(levels) - 1
        top = self.passes(levels[hi]) if levels else None
        if not top:
            return None
        while lo < hi:
            mid = (lo + hi) // 2
            if self.passes(levels[mid]):
                hi = mid
            else:
                lo = mid + 1
        return lo
