"""The proved escape: the true depth of a basket grasp, exact, with a two-sided certificate.

Definitions (``proofs/escape_critical_values.md``).  The fingers are fixed points ``x1, x2``;
``F`` is the set of configurations of the part with no finger in the interior of its polygon
``P_i``; ``U`` is the height of the centre of mass; ``E`` is the set of configurations with
each ``P_i`` wholly below its finger.  The *depth* is

    inf over paths in F from the grasp q0 to E of (max U along the path) - U(q0),

``None`` with ``caged = True`` when no path reaches ``E`` at all.  The escape level
``c* = U(q0) + depth`` is a critical value of ``U`` on ``F``'s strata
(:mod:`exactgrasp.basket.critical` lists a finite superset of them exactly).

Method.  A box subdivision of configuration space (:mod:`exactgrasp.basket.boxes`) gives two
certified bounds at rational levels ``lo < hi``:

* **lower**: the boxes not proved blocked whose lowest point is at most ``lo``, grown from the
  boxes holding ``q0`` through boxes sharing a point, reach neither ``E`` nor the edge of the
  domain: every path from ``q0`` that stays at or below ``lo`` stays in them, so ``c* > lo``;
* **upper**: an exact free segment lifts the part off both fingers from ``q0`` into a box proved
  free, and a chain of proved-free boxes, each at most ``hi`` high and each sharing a point with
  the next, reaches a box from which a vertical descent is free and ends in ``E``: ``c* <= hi``.

The levels are chosen between consecutive candidates and the subdivision is refined only
along the paths that defeat a bound.  When ``(lo, hi]`` holds exactly one candidate value,
that value is ``c*``, exactly.  When a budget (seconds, boxes) stops the search first, the
result is the certified bracket with ``certified = False`` and the budget named.
"""
from __future__ import annotations

import itertools
import math
import time
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import breadth_first_order, dijkstra

from ..geometry.problem import Problem
from ..geometry.vector import Vec, cross, sub
from ..numbers import Rational
from ..errors import EngineLimitError, UncertainPredicateError
from ..numbers.ball import Ball
from ..numbers.field import ExactField, using
from ..numbers.kernel import OrderKey, bounds, compare, to_algebraic
from .boxes import BLOCKED, FREE, MIXED, MAX_LEVEL, Y, BoxTree, _ranges
from .critical import Critical, critical_values, merges

__all__ = ["EscapeProof", "prove_escape", "Lift", "clusters", "DEFAULT_BUDGET_SECONDS", "DEFAULT_MAX_BOXES"]

from .proof_budget import DEFAULT_BUDGET_SECONDS, DEFAULT_MAX_BOXES, allowed_splits, over_budget  # noqa: E402  (re-exported)
#: Candidate values closer than this fraction of the domain's size form one cluster (the
#: finest boxes are ``2^-MAX_LEVEL`` of it and the float filter's margin about ``2^-40`` of the
#: coordinates: no bound can be set between two such values).
TIE = 2.0 ** -32
#: Leaks taken from one search of the lower flood (its nearest way out and the search tree's
#: branches to the next nearest ones): the boxes all of them need refined are split in one round.
BRANCHES = 16
#: ... from this many boxes of the subdivision on (below it more leaks per round only add boxes).
BRANCH_FROM = 50_000
#: New boxes the first lower seal at a candidate may add before an upper chain exists there ...
LOWER_QUOTA = 8192
#: ... when the candidate is this close to the grasp level (a fraction of the domain's size).
NEAR_GRASP = 2.0 ** -10
#: Coarse-to-fine rounds on the way out before the lower flood is checked again.
TUBE_ROUNDS = 24
#: Extra halvings of the unresolved halves in one coarse-to-fine round.
DEEP = 1
#: Rings of neighbours around a seal round's new boxes searched first by the next round, from
#: ``BRANCH_FROM`` boxes on (:meth:`_Search._seal_tube`; 0: every round searches everything).
SEAL_TUBE = 1
#: Leaks a search of that tube takes per round (each avoiding the boxes the ones before need refined).
TUBE_PATHS = 32
#: A leak in the tube longer than this many times the last shortest leak of the whole
#: subdivision ends the tube's search (it is a detour, not the narrow place again).
TUBE_STRETCH = 1.25


@dataclass(frozen=True)
class Lift:
    """The exact free motion off the fingers: ``(c, t) = (b + tau dc, tau dt)`` in chart 0, ``0 <= tau <= length``.

    A straight segment in the coordinates ``(c, t)`` (centre of mass, half-angle tangent): a
    translation when ``dt = 0``, else a translation combined with a rotation.  Each finger's
    body position ``b + R(t)^T (x_i - c)`` is then a rational curve of ``tau``; it leaves its
    polygon's boundary at ``tau = 0`` and meets no edge for ``0 < tau <= length``
    (:func:`lift_is_free`, exact).  The height ``U = c_y`` is linear along it.
    """

    dc: Vec
    dt: Rational
    length: Rational

    def end(self, b: Vec) -> Tuple[Rational, Rational, Rational]:
        """``(cx, cy, t)`` at the end of the lift."""
        return (b[0] + self.length * self.dc[0], b[1] + self.length * self.dc[1], self.length * self.dt)

    def top(self, U0: Any) -> Any:
        """The highest centre-of-mass height along the lift."""
        return U0 + self.length * max(self.dc[1], 0)


@dataclass
class EscapeProof:
    """Outcome of :func:`prove_escape` (levels are absolute heights; depth is relative to ``U0``).

    Attributes
    ----------
    certified : bool
        ``depth`` is proved exactly (the bracket holds one candidate), or caging is proved.
    caged : bool
        No collision-free path frees the part (proved).
    depth : exact number or None
        ``c* - U0`` when certified and not caged.
    lower, upper : Rational or None
        The certified bracket of the escape level: ``lower < c* <= upper`` (``upper`` is
        ``None`` when no upper bound was found).
    critical : list of Critical
        The candidate(s) at ``c*`` (several exactly tied critical points share it).
    candidates : int
        How many distinct candidate values above ``U0`` were kept (a superset: only those the
        search came near are screened by :func:`~exactgrasp.basket.critical.merges`).
    boxes, seconds : int, float
        Leaves of the final subdivision and time spent.
    budget : str or None
        ``"budget_seconds"`` or ``"max_boxes"`` when that budget stopped the search,
        ``"stopped"`` when the caller's ``stop`` did.
    """

    certified: bool
    caged: bool = False
    depth: Any = None
    lower: Any = None
    upper: Any = None
    critical: List[Critical] = field(default_factory=list)
    candidates: int = 0
    boxes: int = 0
    seconds: float = 0.0
    budget: Optional[str] = None
    U0: Any = None
    lift: Optional[Lift] = None
    tree: Any = field(default=None, repr=False)
    region: List[int] = field(default_factory=list, repr=False)
    chain: List[int] = field(default_factory=list, repr=False)
    notes: List[str] = field(default_factory=list)

    @property
    def relative_bracket(self) -> Tuple[Any, Any]:
        """The certified bracket relative to the grasp: ``(lower - U0, upper - U0)``, each end
        ``None`` where the proof has none (``lower - U0 < depth <= upper - U0``).

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> EscapeProof(False, lower=F(5), upper=F(7), U0=F(4)).relative_bracket
        (Fraction(1, 1), Fraction(3, 1))
        >>> EscapeProof(False, lower=F(5), U0=F(4)).relative_bracket
        (Fraction(1, 1), None)
        """
        rel = [None if v is None else v - self.U0 for v in (self.lower, self.upper)]
        return rel[0], rel[1]

    def __repr__(self) -> str:
        if self.caged:
            return f"EscapeProof(caged, boxes={self.boxes})"
        what = f"depth={float(self.depth):.6g}" if self.depth is not None else \
            f"bracket=({_f(self.lower)}, {_f(self.upper)}]"
        return f"EscapeProof(certified={self.certified}, {what}, boxes={self.boxes}, seconds={self.seconds:.2f})"


def _f(x) -> str:
    return "None" if x is None else f"{float(x):.6g}"


# ----------------------------------------------------------------------------------- the lift
def _constraint_rows(problem: Problem) -> List[List[Tuple[Rational, Rational, Rational]]]:
    """Per finger, the alternatives of gradient rows that must be cleared to leave its polygon.

    A contact with inward normal ``n`` at the finger ``x_i`` gives the free-side constraint
    ``h = -(p_i - a) . n >= 0`` with gradient ``(n_x, n_y, 2 cross(x_i - b, n))`` in the
    coordinates ``(c_x, c_y, t)`` at the grasp.  An edge contact: one row; a concave vertex:
    both rows (the interior is a union there); a convex vertex: either row alone.
    """
    b = problem.center_of_mass
    out = []
    for i in (0, 1):
        P = problem.polygons[i]
        c = problem.contacts[i]
        v = sub(problem.finger_points[i], b)

        def row(n):
            return (n[0], n[1], 2 * cross(v, n))

        if not c.is_vertex:
            out.append([[row(P.inward_normal(c.edge))]])
        elif P.turn(c.edge) < 0:
            out.append([[row(P.inward_normal(c.edge - 1)), row(P.inward_normal(c.edge))]])
        else:
            out.append([[row(P.inward_normal(c.edge - 1))], [row(P.inward_normal(c.edge))]])
    return out


def _solve3(rows, rhs):
    """Cramer's rule for a 3x3 system (``None`` if singular)."""
    (a, b, c), (d, e, f), (g, h, i) = rows
    det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)
    if det == 0:
        return None
    r0, r1, r2 = rhs
    x = (r0 * (e * i - f * h) - b * (r1 * i - f * r2) + c * (r1 * h - e * r2)) / det
    y = (a * (r1 * i - f * r2) - r0 * (d * i - f * g) + c * (d * r2 - r1 * g)) / det
    z = (a * (e * r2 - r1 * h) - b * (d * r2 - r1 * g) + r0 * (d * h - e * g)) / det
    return (x, y, z)


def _directions(rows: List[Tuple[Rational, Rational, Rational]]) -> List[Tuple[Rational, Rational, Rational]]:
    """Directions ``x`` with ``row . x > 0`` for every row (candidates, checked by the caller)."""
    out = []
    n = len(rows)
    if n == 3:
        x = _solve3(rows, (1, 1, 1))
        if x is not None:
            out.append(x)
    elif n == 2:
        # The least-norm solution of row_k . x = 1: x = G^T (G G^T)^{-1} (1, 1).
        g11 = sum(p * q for p, q in zip(rows[0], rows[0]))
        g12 = sum(p * q for p, q in zip(rows[0], rows[1]))
        g22 = sum(p * q for p, q in zip(rows[1], rows[1]))
        det = g11 * g22 - g12 * g12
        if det != 0:
            y1, y2 = (g22 - g12) / det, (g11 - g12) / det
            out.append(tuple(y1 * p + y2 * q for p, q in zip(rows[0], rows[1])))
        out.append(tuple(p + q for p, q in zip(rows[0], rows[1])))
    elif n == 4:
        for drop in range(4):
            sub3 = [r for k, r in enumerate(rows) if k != drop]
            x = _solve3(sub3, (1, 1, 1))
            if x is not None:
                out.append(x)
    else:
        out.append(rows[0])
    # Translations first where they work (their check is linear and cheapest).
    return [(x[0], x[1], Rational(0)) for x in out] + out + [(r[0], r[1], Rational(0)) for r in rows]


def _curve_coeffs(problem: Problem, i: int, dc: Vec, dt: Rational):
    """``m(tau) (p_i(tau) - b)`` as two cubic coefficient lists, ``m = 1 + (tau dt)^2``."""
    b = problem.center_of_mass
    v = sub(problem.finger_points[i], b)
    # (1 - t^2) (v - tau dc) + 2 t J (v - tau dc) with t = tau dt and J (x, y) = (y, -x).
    wx = [v[0], -dc[0]]
    wy = [v[1], -dc[1]]
    one_m_t2 = [Rational(1), Rational(0), -dt * dt]
    two_t = [Rational(0), 2 * dt]

    def mul(p, q):
        out = [Rational(0)] * (len(p) + len(q) - 1)
        for a_, x in enumerate(p):
            for c_, y in enumerate(q):
                out[a_ + c_] += x * y
        return out

    def add(p, q):
        n = max(len(p), len(q))
        return [(p[k] if k < len(p) else 0) + (q[k] if k < len(q) else 0) for k in range(n)]

    X = add(mul(one_m_t2, wx), mul(two_t, wy))
    Y = add(mul(one_m_t2, wy), [-c for c in mul(two_t, wx)])
    return X, Y, [Rational(1), Rational(0), dt * dt]


def lift_crossings(problem: Problem, lift_dc: Vec, lift_dt: Rational, upto: Rational) -> Optional[Rational]:
    """The first ``tau`` in ``(0, upto]`` at which a finger's lift curve meets an edge of its polygon
    away from ``tau = 0`` (a rational lower bound of it), or ``None`` when the curve meets none."""
    from ..numbers.kernel import real_roots

    first = None
    for i in (0, 1):
        P = problem.polygons[i]
        b = problem.center_of_mass
        X, Y, m = _curve_coeffs(problem, i, lift_dc, lift_dt)
        for j in range(P.n):
            a, e_end = P.edge(j)
            e = sub(e_end, a)
            ab = sub(a, b)
            # cross(m (p - b) - m (a - b), e) = 0: a cubic in tau.
            poly = [(X[k] if k < len(X) else 0) * e[1] - (Y[k] if k < len(Y) else 0) * e[0]
                    - (m[k] if k < len(m) else 0) * (ab[0] * e[1] - ab[1] * e[0]) for k in range(4)]
            while poly and poly[-1] == 0:
                poly.pop()
            if not poly:
                # The curve runs along the edge's line: it touches the edge; treat as a meeting at once.
                return Rational(0)
            for r in real_roots(poly):
                if compare(r, 0) <= 0 or compare(r, upto) > 0:
                    continue
                # On the segment?  u = dot(p - a, e)/|e|^2 in [0, 1], exactly at the root.
                lo = bounds(r, 60)[0]
                if first is None or compare(r, first) < 0:
                    pos = _point_param(X, Y, m, ab, e, r)
                    if compare(pos, 0) >= 0 and compare(pos, 1) <= 0:
                        first = lo if lo > 0 else bounds(r, 200)[0]
    return first


def _point_param(X, Y, m, ab, e, r):
    from ..numbers.kernel import ratfun_at

    den = [c * (e[0] * e[0] + e[1] * e[1]) for c in m]
    num = [(X[k] if k < len(X) else 0) * e[0] + (Y[k] if k < len(Y) else 0) * e[1]
           - (m[k] if k < len(m) else 0) * (ab[0] * e[0] + ab[1] * e[1]) for k in range(4)]
    while num and num[-1] == 0:
        num.pop()
    return ratfun_at(num or [0], den, r)


def choose_lift(problem: Problem, rise: Any = None) -> Optional[Lift]:
    """An exact free lift off both fingers from the grasp (a translation if one works), or ``None``.

    ``rise`` caps the height gained along it.  The direction clears every contact constraint to
    first order (``proofs/escape_critical_values.md``); the length is then halved until the exact
    curve check :func:`lift_crossings` finds no edge met.
    """
    alts = _constraint_rows(problem)
    candidates = []
    for rows0 in alts[0]:
        for rows1 in alts[1]:
            rows = rows0 + rows1
            for x in _directions(rows):
                if all(sum(p * q for p, q in zip(r, x)) > 0 for r in rows):
                    candidates.append(x)
    scale = max(abs(v) for P in problem.polygons for p in P.vertices for v in p) + 1
    for x in candidates:
        dc, dt = (x[0], x[1]), x[2]
        norm = max(abs(dc[0]), abs(dc[1]), abs(dt) * scale, Rational(1, 10 ** 9))
        dc, dt = (dc[0] / norm, dc[1] / norm), dt / norm
        length = scale / 16
        if dt != 0:
            length = min(length, Rational(1, 4) / abs(dt))  # stay well inside chart 0
        if rise is not None and dc[1] > 0:
            length = min(length, rise / dc[1])
        for _ in range(60):
            hit = lift_crossings(problem, dc, dt, length)
            if hit is None:
                return Lift(dc, dt, length)
            length = min(length / 2, hit / 2) if hit > 0 else length / 2
    return None


# ------------------------------------------------------------------------------ the floods
def _level_between(a: Any, b: Any, frac: float) -> Rational:
    """A dyadic rational strictly between exact numbers ``a < b``, about ``frac`` of the way from ``a``.

    ``b`` may be ``None`` (no candidate above: ``a + 1``).  Dyadic levels with few bits compare
    exactly with the boxes' dyadic heights in double precision (the searches use that); the
    comparisons with ``a`` and ``b`` are exact.
    """
    if b is None:
        return Rational(math.floor(float(a)) + 1)
    fa, fb = float(a), float(b)
    target = fa + frac * (fb - fa)
    for k in range(max(0, -int(math.floor(math.log2(max(fb - fa, 1e-300)))) + 4), 400):
        m = Rational(math.floor(target * 2 ** k), 2 ** k)
        if compare(m, a) > 0 and compare(m, b) < 0:
            return m
        if k > 50:
            fa, fb = float(bounds(a, k + 8)[1]), float(bounds(b, k + 8)[0])
            target = fa + frac * (fb - fa)
    # Two distinct candidates closer than the doubles resolve: the search compares levels with
    # box heights in double precision, so it declines rather than risk a rounded level.
    raise EngineLimitError("two candidate heights of the escape are too close for the box search to "
                           "separate (closer than double precision resolves)", limit="candidate_separation")


class _Search:
    def __init__(self, problem: Problem, deadline: float, max_boxes: int,
                 stop: Optional[Callable[[], bool]] = None) -> None:
        self.problem = problem
        self.tree = BoxTree(problem)
        self.deadline = deadline
        self.max_boxes = max_boxes
        self.stop = stop
        self.b = problem.center_of_mass
        self.U0 = self.b[1]
        self.budget: Optional[str] = None
        self._starts: Optional[Tuple[int, List[int]]] = None
        self._tube: Optional[Tuple[Rational, np.ndarray]] = None
        self._ones = np.ones(0)
        b = self.b
        self.reach = max(math.hypot(float(v[0] - b[0]), float(v[1] - b[1])) for P in problem.polygons
                         for v in P.vertices)

    over_budget = over_budget  # proof_budget.over_budget: one rule for both proofs

    def uniform(self, level: int) -> None:
        self.tree.uniform(level)

    def starts(self) -> List[int]:
        if self._starts is None or self._starts[0] != self.tree.n:
            self._starts = (self.tree.n, self.tree.leaves_containing(self.b[0], self.b[1], 0, Rational(0)))
        return self._starts[1]

    def _search(self, eligible: np.ndarray, sources: Sequence[int], targets: Optional[np.ndarray]):
        """Breadth-first search over adjacent eligible boxes from ``sources`` (a virtual source).

        Returns ``(path, reached)``: a shortest path to the nearest target (``None`` if none is
        reached, or ``targets`` is ``None``) and the mask of reached boxes.
        """
        t = self.tree
        n = t.n
        src = np.unique(np.asarray([i for i in sources if eligible[i]], dtype=np.int64))
        G = self._graph(eligible, extra=src)
        order, pred = breadth_first_order(G, n, directed=True, return_predecessors=True)
        reached = np.zeros(n + 1, dtype=bool)
        reached[order] = True
        reached = reached[:n]
        if targets is None:
            return None, reached
        ways = self._ways(order, pred, n, targets, 1)
        return (ways[0] if ways else None), reached

    @staticmethod
    def _ways(order: np.ndarray, pred: np.ndarray, n: int, targets: np.ndarray, branches: int,
              joins: Optional[List[int]] = None) -> List[List[int]]:
        """From a breadth-first search out of the virtual source ``n``: the shortest way to the
        nearest target, then up to ``branches - 1`` branches of the search tree to the next
        nearest targets, each from where it leaves the ways before it (``[]`` if none is reached).

        ``joins`` (a list) receives, per way, the node of an earlier way it leaves from (its
        predecessor in the search tree; ``n`` for a way from the source)."""
        visited = order[1:]
        hits = np.compress(np.take(targets, visited), visited)
        if len(hits) == 0:
            return []
        # Scalar reads through ``item`` (a Python int each): the ways are traced node by node.
        up = pred.item
        path = [int(hits[0])]
        x = up(path[0])
        while x != n:
            path.append(x)
            x = up(x)
        out = [path[::-1]]
        if joins is not None:
            joins.append(n)
        seen = set(path)
        # The further hits a chunk at a time (most searches need few of them).
        rest = (h for k in range(1, len(hits), 64) for h in hits[k:k + 64].tolist()) if branches > 1 else ()
        for h in rest:
            if len(out) >= branches:
                break
            if h in seen:
                continue
            seg = [h]
            x = up(h)
            while x != n and x not in seen:
                seg.append(x)
                x = up(x)
            seen.update(seg)
            out.append(seg[::-1])
            if joins is not None:
                joins.append(x)
        return out

    def _graph(self, mask: np.ndarray, weight: Optional[np.ndarray] = None,
               extra: Optional[np.ndarray] = None) -> csr_matrix:
        """The adjacency graph restricted to ``mask`` as a CSR matrix, entering box ``j`` costing
        ``weight[j]`` (default 1); ``extra`` (ids) adds a virtual node ``n`` with arcs to them.

        Read off the tree's adjacency rows (already grouped by node: no sort, no duplicates;
        columns unsorted, which the graph searches do not need) -- the searches run every round."""
        n = self.tree.n
        indptr, c = self.tree.graph(mask[:n])
        if extra is not None:
            c = np.concatenate([c, np.asarray(extra, dtype=c.dtype)])
            indptr = np.append(indptr, len(c))
        if weight is None:
            data = self._unit(len(c))
        else:
            data = weight[c].astype(np.float64)
        m = len(indptr) - 1
        return csr_matrix((data, c.astype(np.int32, copy=False), indptr.astype(np.int32, copy=False)), shape=(m, m))

    def _unit(self, m: int) -> np.ndarray:
        """Unit arc costs for a graph of ``m`` arcs: a view of one shared array of ones (no
        search writes a graph's data)."""
        if len(self._ones) < m:
            self._ones = np.ones(max(m, 2 * len(self._ones)))
        return self._ones[:m]

    @staticmethod
    def _cut(G: csr_matrix, ids: Sequence[int], cut: np.ndarray, n: int) -> None:
        """Cut the boxes ``ids`` out of the graph ``G`` for the next searches: every arc *out of*
        one of them is sent to the virtual source ``n`` (visited first), so a search may reach
        them but never goes on through them; the caller leaves them out of its targets (``cut``).

        Only their own rows are rewritten (a search from ``n`` then visits every other node in
        the same order, with the same predecessors, as on the graph without them)."""
        new = np.asarray(ids, dtype=np.int64)
        new = new[~cut[new]]
        if not len(new):
            return
        cut[new] = True
        ptr = G.indptr
        G.indices[_ranges(ptr[new].astype(np.int64), (ptr[new + 1] - ptr[new]).astype(np.int64))] = n

    def _lower_eligible(self, level: Rational) -> np.ndarray:
        t = self.tree
        return t.alive[:t.n] & (t.cls[:t.n] != BLOCKED) & (t.cylo[:t.n] <= float(level))

    def lower_path(self, level: Rational) -> Optional[List[int]]:
        """A path of not-blocked boxes with lowest point ``<= level`` from the grasp to a lower target."""
        t = self.tree
        path, _ = self._search(self._lower_eligible(level), self.starts(), t.lower_target[:t.n])
        return path

    def seal(self, level: Rational, gap: float = math.inf, rounds: int = 32, paths: int = 4,
             max_new: Optional[int] = None) -> Optional[bool]:
        """Refine until the lower flood at ``level`` is sealed (``True``), a leak through
        resolved boxes shows the level is above the escape (``False``), or ``rounds`` rounds
        or the budget ran out (``None``).

        A round finds up to ``paths`` leaks, each avoiding the unresolved boxes of the ones
        before it (a leak that needs none of them refined is genuine: the flood really
        escapes), each with up to ``2^round - 1`` (at most ``BRANCHES - 1``) more ways out of the
        same search, and splits their unresolved boxes -- and the unresolved halves once more --
        in one batch.  Only which boxes are split depends on this; ``True`` means that no way
        out was found at all.

        On a large subdivision, after a round the next one searches the *tube* of its leaks first
        (:meth:`_seal_tube`: the boxes they split and their neighbours), with up to
        ``TUBE_PATHS`` leaks: successive leaks pass the same narrow place, and the tube costs a
        small part of a search of the whole subdivision (which a long seal would otherwise
        repeat hundreds of times).  When the tube holds no leak, or only leaks longer than
        ``TUBE_STRETCH`` times the shortest one the last search of everything found (a detour
        round the tube: refining it would split boxes no shortest leak needs), the next round
        searches everywhere: ``True`` only ever comes from a search of the whole subdivision,
        and a round that finds nothing in the tube does not count against ``rounds``.
        """
        t = self.tree
        n_start = t.n
        # The boxes the next round searches first (None: the whole subdivision).
        tube: Optional[np.ndarray] = None
        shortest = 0  # boxes of the shortest leak the last search of everything found
        round_ = 0
        while round_ < rounds:
            if self.over_budget() or (max_new is not None and t.n - n_start >= max_new):
                return None
            # The branches grow with the rounds, on a large subdivision only: there a round's
            # graph costs more than its searches, and a long seal (a large region, thin walls)
            # gets many leaks per search; a small one closes in a few rounds of single leaks.
            branches = min(BRANCHES, 1 << round_) if t.n >= BRANCH_FROM else 1
            eligible = self._lower_eligible(level)
            n = t.n
            todo: List[int] = []
            forced: List[int] = []
            found: List[List[int]] = []
            # One graph per round: the boxes a leak needs refined are cut out of it for the next
            # search by sending the arcs into them to the (visited) virtual source instead.
            if tube is None:
                ids = None
                src = np.unique(np.asarray([i for i in self.starts() if eligible[i]], dtype=np.int64))
                G = self._graph(eligible, extra=src)
                N, targets = n, t.lower_target[:n]
            else:
                # The tube's graph on its own nodes, numbered 0 .. N - 1 in the order of their ids
                # (the same searches as on the whole graph restricted to the tube, at its cost).
                ids = tube[eligible[tube]]
                G, local = self._local_graph(ids)
                N, targets = len(ids), t.lower_target[ids]
            cut = np.zeros(N + 1, dtype=bool)
            needs = self._needs_mask(level, True)
            # A search of the tube is cheap: it takes more leaks per round.
            for rep in range(paths if tube is None else max(paths, TUBE_PATHS)):
                order, pred = breadth_first_order(G, N, directed=True, return_predecessors=True)
                joins: List[int] = []
                # The boxes cut out are reached but lead nowhere (:meth:`_cut`): not targets either.
                ways = self._ways(order, pred, N, targets & ~cut[:N], branches, joins)
                if not ways:
                    break
                if ids is None:
                    if rep == 0:
                        shortest = len(ways[0])
                else:
                    if len(ways[0]) > TUBE_STRETCH * shortest:
                        # A way round through the tube, far longer than the shortest leak of the
                        # whole subdivision: splitting along it would refine a detour.
                        break
                    ways = [ids[np.asarray(w, dtype=np.int64)].tolist() for w in ways]
                joins = [-1 if j == N else (j if ids is None else int(ids[j])) for j in joins]
                found += ways
                path = ways[0]
                cuts = self._leak_cuts(ways, joins, level, needs)
                bad = cuts[0]
                if not bad:
                    # A grasp box is not refined below its cap (it always holds obstacle points),
                    # but one that is as wide as a wall of the part lets the flood step across
                    # it: before the leak is called genuine its grasp boxes are halved on, down
                    # to a thousandth of the cap.
                    bad = self._coarse_starts(path, level)
                    forced += bad
                if not bad:
                    if todo:
                        break
                    return False
                for c in cuts[1:]:
                    bad += c
                todo += bad
                self._cut(G, bad if ids is None else local[np.asarray(bad, dtype=np.int64)], cut, N)
            if not todo:
                if tube is None:
                    return True
                # The tube holds no leak any more: the next round searches everywhere (only a
                # search of the whole subdivision can prove the seal).
                tube = None
                continue
            round_ += 1
            before = t.n
            if forced:
                ids = self._within_budget(np.unique(np.asarray(forced, dtype=np.int64)))
                t.split(ids, self._dims(ids, float(level), gap))
            self.refine_path(todo, level, tube=False, leak=True, gap=gap)
            kids = np.arange(before, t.n, dtype=np.int64)
            kids = kids[t.alive[kids]]
            if DEEP and len(kids):
                self.refine_path(kids.tolist(), level, tube=False, leak=True, gap=gap)
            if SEAL_TUBE and t.n >= BRANCH_FROM:
                # On a large subdivision (where a search of everything is what a round costs).
                tube = self._seal_tube(found, before)
        return None

    def _local_graph(self, ids: np.ndarray) -> Tuple[csr_matrix, np.ndarray]:
        """The adjacency graph on the leaves ``ids`` (increasing) alone, node ``k`` for ``ids[k]``,
        with a virtual node ``len(ids)`` holding arcs to the grasp boxes among them; and the map
        from ids to nodes (``-1`` off the graph).  The rows keep the order of the tree's rows
        (the searches on it are those on the whole graph restricted to ``ids``)."""
        t = self.tree
        k = len(ids)
        local = np.full(t.n, -1, dtype=np.int64)
        local[ids] = np.arange(k, dtype=np.int64)
        src, dst = t.adj.arcs(ids, t.alive[:t.n])
        col = np.take(local, dst)
        keep = col >= 0
        counts = np.bincount(np.take(local, np.compress(keep, src)), minlength=k)
        starts = local[np.asarray(self.starts(), dtype=np.int64)]
        starts = np.unique(starts[starts >= 0])
        indptr = np.zeros(k + 2, dtype=np.int64)
        np.cumsum(counts, out=indptr[1:k + 1])
        indptr[k + 1] = indptr[k] + len(starts)
        c = np.concatenate([np.compress(keep, col), starts]).astype(np.int32)
        return csr_matrix((self._unit(len(c)), c, indptr.astype(np.int32)), shape=(k + 1, k + 1)), local

    def _seal_tube(self, ways: Sequence[Sequence[int]], before: int) -> np.ndarray:
        """Where the next leak is sought first after a seal round split the boxes of ``ways``:
        their boxes still whole, the boxes split since ``before`` (the new ones) and
        ``SEAL_TUBE`` rings of neighbours around the new ones, and the grasp boxes.

        Leaks through a narrow place return there round after round, a little beside the last
        ones; a search of this tube instead of the whole subdivision finds them at the cost of
        the tube.  Only the order of the work depends on it: a seal is proved only by a round
        that searched everywhere."""
        t = self.tree
        # Sets of ids as masks over the tree's rows (cheaper than sorting the repeats away).
        tube = np.zeros(t.n, dtype=bool)
        if ways:
            old = np.fromiter(itertools.chain.from_iterable(ways), dtype=np.int64)
            tube[old[t.alive[old]]] = True
        new = np.arange(before, t.n, dtype=np.int64)
        new = new[t.alive[new]]
        tube[new] = True
        tube[np.asarray(self.starts(), dtype=np.int64)] = True
        ring = new
        for _ in range(SEAL_TUBE):
            near = np.zeros(t.n, dtype=bool)
            near[t.neighbours(ring)] = True
            ring = np.flatnonzero(near)
            tube |= near
        return np.flatnonzero(tube)

    def region(self, level: Rational) -> List[int]:
        """The boxes the lower flood reaches at ``level`` (the closed set of the lower bound)."""
        _, reached = self._search(self._lower_eligible(level), self.starts(), None)
        return np.flatnonzero(reached).tolist()

    def near_boxes(self, goals: Sequence[Tuple[float, float, float]], radius: float = 0.0) -> np.ndarray:
        """The leaves near each goal pose ``(cx, cy, theta)``: the neighbours of the leaves holding
        it and every leaf whose centre is within ``radius`` of it (:meth:`_distance`).

        The leaves holding a goal are left out when others are near: a goal is a critical pose,
        with the fingers on the part's boundary, so a box holding it is mixed at every size -- a
        way forced through it (rather than past it, through the free boxes of the neck at the
        upper level) is refined to the resolution limit and never resolves.
        """
        t = self.tree
        ids: List[int] = []
        for cx, cy, th in goals:
            th = (th + math.pi) % (2 * math.pi) - math.pi
            chart = 0 if -math.pi / 2 <= th <= math.pi / 2 else 1
            if chart == 1:
                th = th - math.pi if th > 0 else th + math.pi
            tt = Rational(round(math.tan(th / 2) * (1 << 40)), 1 << 40)
            tt = min(max(tt, Rational(-1)), Rational(1))
            ids += t.leaves_containing(Rational(round(cx * (1 << 40)), 1 << 40), Rational(round(cy * (1 << 40)), 1 << 40),
                                       chart, tt)
        if not ids:
            return np.zeros(0, dtype=np.int64)
        mark = np.zeros(t.n, dtype=bool)
        mark[ids] = True
        mark[t.neighbours(np.flatnonzero(mark))] = True
        if radius > 0:
            leaves = t.leaves()
            for g in goals:
                mark[leaves[self._distance(leaves, g) <= radius]] = True
        holding = np.zeros(t.n, dtype=bool)
        holding[ids] = True
        near = mark & t.alive[:t.n]
        if np.any(near & ~holding):
            near &= ~holding
        return np.flatnonzero(near)

    def tube_path(self, start: int, level: Rational, within: float,
                  via: Optional[np.ndarray] = None) -> Optional[List[int]]:
        """The cheapest way from ``start`` to a target at ``level``, refined coarse to fine.

        Ways run through not-blocked boxes reaching below ``within`` (off the level set ``U =
        level``, where boxes straddle the level at every size).  Entering a resolved box (free,
        wholly below ``level``, not an unproved target) costs ``1 / (n + 1)``; an unresolved
        one its height in units of the resolution the level needs, so a way through a few huge
        mixed boxes is not cheap.  After a round has split the unresolved boxes of a way, the
        next way is first sought in the *tube* (the old way's boxes and children and one ring of
        neighbours): the way narrows level by level like a coarse-to-fine planner, and only
        when the tube holds none is the whole subdivision searched again.
        """
        t = self.tree
        n = t.n
        lv = float(level)
        good = (t.cls[:n] == FREE) & (t.cyhi[:n] <= lv)
        # A box that is neither resolved nor splittable (at the resolution limit, or a grasp box
        # at its cap: it holds the contacts at every size) can never join a chain: a way through
        # it -- a cheap shortcut past the grasp -- would be refined round after round in vain.
        eligible = t.alive[:n] & (t.cls[:n] != BLOCKED) & (t.cylo[:n] <= within) & (good | self._needs_mask(level, False))
        if not eligible[start]:
            return None
        unit = max((lv - within) / 2, 1e-300)
        cost = np.where(good, 1.0 / (n + 1), np.maximum(1.0, (t.cyhi[:n] - t.cylo[:n]) / unit))
        # Only an upper target ends a chain (a box touching the domain's top, say, is a lower
        # target no refinement makes escapable); they lie wherever the part is far below.
        targets = t.upper_target[:n] & eligible
        masks = []
        if self._tube is not None and self._tube[0] == level:
            tube = np.zeros(n, dtype=bool)
            ids = self._tube[1]
            tube[ids[ids < n]] = True
            tube &= t.alive[:n]
            tube[t.neighbours(np.flatnonzero(tube))] = True
            tube[start] = True
            masks.append(eligible & tube)
        masks.append(eligible)
        for mask in masks:
            G = self._graph(mask, weight=cost)
            dist, pred = dijkstra(G, directed=True, indices=start, return_predecessors=True)
            if via is not None and len(via):
                # Through a box near the critical point the escape crosses: start -> w -> target.
                tg = np.flatnonzero(targets & mask)
                if len(tg) == 0:
                    continue
                # The reversed graph: the adjacency is symmetric, so row j of the transpose has
                # row j's columns, each costing weight[j] (no transposition needed).
                rev = csr_matrix((np.repeat(cost, np.diff(G.indptr)), G.indices, G.indptr), shape=G.shape)
                back, bpred, _ = dijkstra(rev, directed=True, indices=tg, min_only=True,
                                          return_predecessors=True)
                w = via[(via < n)]
                w = w[mask[w] & np.isfinite(dist[w]) & np.isfinite(back[w])]
                if len(w) == 0:
                    continue
                mid = int(w[np.argmin(dist[w] + back[w])])
                head = [mid]
                while head[-1] != start:
                    head.append(int(pred[head[-1]]))
                tail = []
                x = mid
                while bpred[x] >= 0:
                    x = int(bpred[x])
                    tail.append(x)
                return head[::-1] + tail
            cand = np.flatnonzero(targets & mask & np.isfinite(dist))
            if len(cand):
                end = int(cand[np.argmin(dist[cand])])
                path = [end]
                while path[-1] != start:
                    path.append(int(pred[path[-1]]))
                return path[::-1]
        return None

    def resolved(self, path: Sequence[int], level: Rational) -> bool:
        """Whether every box of ``path`` is free and wholly below ``level`` and it ends in an upper target."""
        t = self.tree
        ids = np.asarray(path, dtype=np.int64)
        lv = float(level)
        return bool(np.all(t.alive[ids] & (t.cls[ids] == FREE) & (t.cyhi[ids] <= lv))
                    and t.upper_target[ids[-1]])

    def refine_tube(self, path: Sequence[int], level: Rational) -> int:
        """Split the unresolved boxes of ``path`` (see :meth:`refine_path`) and remember the tube."""
        t = self.tree
        before = t.n
        # The ring of unresolved neighbours is split with the way: otherwise the next way runs
        # through a parallel chain of equally coarse boxes beside it, round after round.
        count = self.refine_path(path, level, tube=True)
        # Halving one coordinate rarely resolves a box: halve the unresolved halves again (a
        # few times) in the same round, so a round does the work of several.
        start = before
        for _ in range(DEEP):
            kids = np.arange(start, t.n, dtype=np.int64)
            start = t.n
            if len(kids) == 0:
                break
            self.refine_path(kids[t.alive[kids]].tolist(), level, tube=False)
        kids = np.arange(before, t.n, dtype=np.int64)
        kids = kids[t.alive[kids]]
        alive_path = np.asarray([i for i in path if t.alive[i]], dtype=np.int64)
        self._tube = (level, np.concatenate([alive_path, kids]))
        return count

    def _distance(self, ids: np.ndarray, goal: Tuple[float, float, float]) -> np.ndarray:
        """A configuration-space distance from the boxes' centres to ``goal = (cx, cy, theta)``:
        ``|dcx| + |dcy| + R |dtheta|`` (``R`` the part's reach), for ordering only."""
        cx, cy, th = self.tree.centres(ids)
        dth = np.abs((th - goal[2] + np.pi) % (2 * np.pi) - np.pi)
        return np.abs(cx - goal[0]) + np.abs(cy - goal[1]) + self.reach * dth

    def frontier(self, start: int, level: Rational, within: float, finest: float,
                 goal: Optional[Tuple[float, float, float]] = None) -> List[int]:
        """The boxes that keep the free region at ``level`` from growing: what the upper chain needs.

        The *free region* is the set of boxes reached from ``start`` through free boxes wholly
        below ``level``.  Its frontier is the boxes touching it that are not free-and-below yet
        could be (not blocked, reaching below ``within``) and are taller than ``finest`` --
        mixed boxes, free boxes reaching above ``level``, targets not proved escapable.
        Splitting the frontier grows the free region like a wavefront until it holds an upper
        target.  Boxes on the obstacles' surface stay mixed at every size; ``finest`` (a
        fraction of ``level`` minus the candidate, the thinnest the free channel at the neck
        can be) stops their refinement where it can no longer widen the region.
        """
        t = self.tree
        n = t.n
        lv = float(level)
        good = t.alive[:n] & (t.cls[:n] == FREE) & (t.cyhi[:n] <= lv)
        if not good[start]:
            return []
        _, reached = self._search(good, [start], None)
        near = np.unique(t.neighbours(np.flatnonzero(reached)))
        near = near[~reached[near]]
        grow = (t.cls[near] != BLOCKED) & (t.cylo[near] <= within) & (t.cyhi[near] - t.cylo[near] > finest)
        stuck = good[near] & t.lower_target[near] & ~t.upper_target[near]
        pick = near[(grow & ~good[near]) | (stuck & (t.cyhi[near] - t.cylo[near] > finest))]
        # A reached box that is itself a target not proved escapable needs refining too.
        inner = np.flatnonzero(reached & t.lower_target[:n] & ~t.upper_target[:n])
        inner = inner[(t.cyhi[inner] - t.cylo[inner]) > finest]
        pick = np.unique(np.concatenate([pick, inner])).astype(np.int64)
        if len(pick) > 64:
            # Best first: toward the critical point the escape passes (until the region is near
            # it), then downhill.  Only the order of the work depends on this, not the proof.
            if goal is not None:
                r_ids = np.flatnonzero(reached)
                if self._distance(r_ids, goal).min() > 16 * finest:
                    key = self._distance(pick, goal)
                else:
                    key = t.cylo[pick]
            else:
                key = t.cylo[pick]
            pick = pick[np.argsort(key, kind="stable")[:max(64, len(pick) // 8)]]
        return pick.tolist()

    def lift_box(self, lift: Lift, level: Rational) -> Optional[int]:
        """The free box at the end of the lift (refined until free), or ``None``."""
        t = self.tree
        q1 = lift.end(self.b)
        for _ in range(MAX_LEVEL):
            ids = t.leaves_containing(q1[0], q1[1], 0, q1[2])
            good = [i for i in ids if t.cls[i] == FREE and t.cyhi[i] <= float(level)]
            if good:
                return good[0]
            splittable = [i for i in ids if not t.exhausted(i)]
            if not splittable:
                return None
            t.split(splittable)
        return None

    def upper_chain(self, start: int, level: Rational) -> Optional[List[int]]:
        """Free boxes at most ``level`` high, sharing points, from ``start`` to an upper target."""
        t = self.tree
        eligible = t.alive[:t.n] & (t.cls[:t.n] == FREE) & (t.cyhi[:t.n] <= float(level))
        path, _ = self._search(eligible, [start], t.upper_target[:t.n])
        return path

    def refine_path(self, path: Sequence[int], level: Rational, tube: bool = True, leak: bool = False,
                    gap: float = math.inf) -> int:
        """Split the boxes of a path that keep a bound from closing; returns how many were split.

        Mixed boxes, free boxes reaching above ``level`` and lower targets that are not proved
        escapable are split (a box of the grasp itself only while it is coarse: it always
        holds obstacle points).  ``0`` means the path is made of free boxes below the level
        (or boxes at the resolution limit).
        """
        t = self.tree
        lv = float(level)
        # The test on the path's boxes and their neighbours only (a round's splits read a few
        # hundred boxes of a subdivision of a hundred thousand).
        order = np.fromiter(dict.fromkeys(path), dtype=np.int64)
        todo = order[self._needs_at(order, level, leak)]
        if len(todo) and tube:
            # The tube around the path: a leak through one box is usually a leak through its
            # neighbours too; splitting them in the same round saves rounds.
            near = t.neighbours(np.unique(todo))
            near = near[(t.cls[near] == MIXED) & (t.cylo[near] <= lv)]
            if leak and np.any(t.cyhi[todo] > lv):
                near = near[t.cyhi[near] > lv]
            near = near[self._needs_at(near, level, leak)]
            todo = np.concatenate([todo, near])
        ids = np.unique(todo)
        if len(ids) > self.max_boxes - t.size():
            # Past the box budget: the path's own boxes first, then its tube.
            _, first = np.unique(todo, return_index=True)
            ids = self._within_budget(todo[np.sort(first)])
        if not len(ids):
            return 0
        t.split(ids, self._dims(ids, lv, gap))
        return len(ids)

    _within_budget = allowed_splits

    def _needs_mask(self, level: Rational, leak: bool = True) -> np.ndarray:
        """:meth:`_needs` for every box at once (a mask over the tree's ids)."""
        return self._needs_at(slice(0, self.tree.n), level, leak)

    def _needs_at(self, sel, level: Rational, leak: bool = True) -> np.ndarray:
        """:meth:`_needs_mask` at ``sel`` only (an array of ids, or a slice of them)."""
        t = self.tree
        lv = float(level)
        lim = MAX_LEVEL
        splittable = (t.Lx[sel] < lim) | (t.Ly[sel] < lim) | (t.Lt[sel] < lim)
        cls = t.cls[sel]
        want = (cls == MIXED) | ((cls == FREE) & (t.cyhi[sel] > lv))
        if leak:
            want |= t.lower_target[sel] & ~t.upper_target[sel]
        mask = t.alive[sel] & splittable & want
        starts = np.asarray(self.starts(), dtype=np.int64)
        if len(starts):
            start_cap = min(4 * (lv - float(self.U0)), self.reach / 32)
            capped = starts[self._extents(starts) <= start_cap]
            if isinstance(sel, slice):
                mask[capped - sel.start] = False
            elif len(capped):
                mask &= ~np.isin(sel, capped)
        return mask

    def _coarse_starts(self, path: Sequence[int], level: Rational) -> List[int]:
        """The grasp boxes of ``path`` above a thousandth of their refinement cap (splittable)."""
        t = self.tree
        starts = set(self.starts())
        floor = min(4 * (float(level) - float(self.U0)), self.reach / 32) / 1024
        ids = [i for i in dict.fromkeys(path) if i in starts]
        return [i for i in ids if not t.exhausted(i) and self._extents(np.asarray([i]))[0] > floor]

    def _extents(self, ids: np.ndarray) -> np.ndarray:
        """:meth:`extent` of many boxes."""
        t = self.tree
        size = float(t.domain.size)
        return np.maximum(np.maximum(size / np.exp2(t.Lx[ids]), size / np.exp2(t.Ly[ids])),
                          self.reach * 4.0 / np.exp2(t.Lt[ids]))

    def unresolved(self, path: Sequence[int], level: Rational, leak: bool = False,
                   mask: Optional[np.ndarray] = None) -> List[int]:
        """The boxes of ``path`` to split for a bound at ``level`` (see :meth:`refine_path`), in
        the path's order: every box :meth:`_needs_mask` marks (``leak``: for a leak of the lower
        flood, where the boxes straddling the level and the mixed boxes wholly below it -- a
        mixed box can bridge a thin obstacle between two free regions -- both matter).
        """
        if mask is None:
            mask = self._needs_mask(level, leak)
        return [i for i in dict.fromkeys(path) if mask[i]]

    def _leak_cuts(self, ways: Sequence[Sequence[int]], joins: Sequence[int], level: Rational,
                   needs: np.ndarray) -> List[List[int]]:
        """The boxes to split on each way out one search of the lower flood found (:meth:`_ways`;
        ``joins[k]`` the box where way ``k`` leaves the ways before it, ``-1`` for the grasp).

        A way from the grasp splits every box ``needs`` marks (:meth:`unresolved`).  A branch of
        the search tree splits them too, except the lower targets that are free and wholly below
        the level when an unresolved box lies before them -- on the branch, or on the way it
        leaves, before the point where it leaves: the branch shares that box, so the next nearest
        targets the branches reach are no question while it stands, and refining them only adds
        boxes beyond the wall the seal must close (on the convex-32 top grasp of ``select``, a
        tenth of all splits).  Only which boxes are split depends on this: a leak with nothing to
        split is still genuine (the first list is then empty).
        """
        if len(ways) == 1:
            # The way from the grasp alone (the common case): every box it needs.
            ids = np.asarray(ways[0], dtype=np.int64)
            return [ids[needs[ids]].tolist()]
        t = self.tree
        lv = float(level)
        # The masks for all ways at once (they share no box), the rule way by way in plain ints
        # (a search's ways hold a few hundred boxes: numpy calls per way would cost more).
        ids = np.fromiter(itertools.chain.from_iterable(ways), dtype=np.int64)
        need_a = needs[ids]
        need = need_a.tolist()
        hard = (need_a & ~((t.cls[ids] == FREE) & (t.cyhi[ids] <= lv))).tolist()
        # Per box of the ways so far: whether an unresolved box lies between it and the grasp.
        behind: Dict[int, bool] = {}
        out: List[List[int]] = []
        pos = 0
        for w, j in zip(ways, joins):
            e = pos + len(w)
            prior = j >= 0 and behind.get(j, False)
            h = hard[pos:e]
            use = h if j >= 0 and (prior or True in h) else need[pos:e]
            out.append([x for x, u in zip(w, use) if u])
            if prior:
                behind.update(dict.fromkeys(w, True))
            elif True in h:
                behind.update(dict.fromkeys(w[h.index(True):], True))
            pos = e
        return out

    def extent(self, i: int) -> float:
        """The box's largest side, the angular one as the distance the part's reach sweeps."""
        t = self.tree
        size = float(t.domain.size)
        return max(size / 2.0 ** t.Lx[i], size / 2.0 ** t.Ly[i], self.reach * 4.0 / 2.0 ** t.Lt[i])

    def _dims(self, ids: np.ndarray, lv: float, gap: float = math.inf) -> np.ndarray:
        """The coordinate to halve in each box for a bound at level ``lv``.

        A box of the grasp, or one sitting on the level (its bottom face at it, where a halving
        in height leaves a lower half that sits there still), halves its longest side in the
        configuration-space metric of :meth:`extent`.  A free box halves its height when it
        reaches above the level, else the target tests' coordinate.  A box whose upper half
        lies wholly above the level halves its height (that half is a wall at once); so does
        one reaching more than ``gap / 2`` above it (``gap``: how far above ``lv`` the next
        critical value lies; such a box can carry a leak over a neck there) unless its last
        halving was in height already.  Otherwise the classification's coordinate.
        """
        t = self.tree
        ids = np.asarray(ids, dtype=np.int64)
        size = float(t.domain.size)
        sides = np.stack([size / np.exp2(t.Lx[ids]), size / np.exp2(t.Ly[ids]),
                          self.reach * 4.0 / np.exp2(t.Lt[ids])], axis=1)
        largest = np.argmax(sides, axis=1)
        cls, lo, hi = t.cls[ids], t.cylo[ids], t.cyhi[ids]
        out = t.hint[ids].astype(np.int64)
        out = np.where((t.cyhi[ids] - lv > gap / 2) & (t.born[ids] != Y), Y, out)
        out = np.where((hi > lv) & ((lo + hi) / 2 > lv), Y, out)
        free = cls == FREE
        out = np.where(free, np.where(hi > lv, Y, t.thint[ids].astype(np.int64)), out)
        out = np.where(lo >= lv, largest, out)
        starts = np.isin(ids, np.asarray(self.starts(), dtype=np.int64))
        return np.where(starts, largest, out)


def _configuration(problem: Problem, crit: Optional[Critical]) -> Optional[Tuple[float, float, float]]:
    """``(cx, cy, theta)`` (floats, for ordering the search) of a critical point's pose."""
    if crit is None:
        return None
    c, s_ = float(crit.rotation[0]), float(crit.rotation[1])
    i = 0 if crit.contacts[0] is not None else 1
    e, u = crit.contacts[i]
    p = problem.polygons[i].point(e, u)
    b = problem.center_of_mass
    rx, ry = float(p[0] - b[0]), float(p[1] - b[1])
    x = problem.finger_points[i]
    return (float(x[0]) - (c * rx - s_ * ry), float(x[1]) - (s_ * rx + c * ry), math.atan2(s_, c))


#: The search runs on the problem as given when its size about the centre of mass is within
#: ``2^+-NORMAL_RANGE`` and its offset from the origin at most ``2^NORMAL_RANGE`` sizes;
#: otherwise on the exactly moved and scaled problem (:func:`_normalisation`).
NORMAL_RANGE = 16


def _normalisation(problem: Problem):
    """``None`` or ``(T, k)``: run the search on ``(z - T) 2^-k`` (``T`` near the centre of mass)."""
    from ..numbers.doubles import scale_exponent

    b = problem.center_of_mass
    pts = [v for P in problem.polygons for v in P.vertices] + list(problem.finger_points or ())
    k_size = scale_exponent(c for p in pts for c in (p[0] - b[0], p[1] - b[1]))
    k_off = scale_exponent(b)
    if abs(k_size) <= NORMAL_RANGE and k_off - k_size <= NORMAL_RANGE:
        return None
    # T is the centre of mass rounded to a dyadic grid finer than the part (2^(k - 20)): the
    # boxes mapped back then keep dyadic corners, which the checker's exact tests handle fast.
    g = Rational(2) ** (k_size - 20)
    T = tuple(Rational(math.floor(c / g)) * g for c in b)
    return (T, k_size)


def _moved(problem: Problem, T: Vec, k: int) -> Problem:
    """The problem under ``z -> (z - T) 2^-k`` (a similarity: same vertices, contacts, topology)."""
    from ..geometry.polygon import Polygon

    f = Rational(2) ** k

    def m(z):
        return ((z[0] - T[0]) / f, (z[1] - T[1]) / f)

    P1 = Polygon.from_vertices([m(v) for v in problem.polygons[0].vertices])
    P2 = P1 if problem.shared else Polygon.from_vertices([m(v) for v in problem.polygons[1].vertices])
    fingers = None if problem.finger_points is None else tuple(m(x) for x in problem.finger_points)
    return Problem((P1, P2), m(problem.center_of_mass), problem.contacts, fingers, problem.name)


def _moved_back(proof: "EscapeProof", T: Vec, k: int) -> "EscapeProof":
    """:func:`_moved`'s proof in the original coordinates: heights ``h 2^k + T_y``, lengths times
    ``2^k``; rotations, contacts, box keys and ids unchanged."""
    import dataclasses

    from .boxes import Domain

    f = Rational(2) ** k

    def h(x):
        return None if x is None else x * f + T[1]

    proof.depth = None if proof.depth is None else proof.depth * f
    proof.lower, proof.upper, proof.U0 = h(proof.lower), h(proof.upper), h(proof.U0)
    proof.critical = [dataclasses.replace(c, height=c.height * f + T[1]) for c in proof.critical]
    if proof.lift is not None:
        lf = proof.lift
        proof.lift = Lift((lf.dc[0] * f, lf.dc[1] * f), lf.dt, lf.length)
    if proof.tree is not None:
        d = proof.tree.domain
        proof.tree.domain = Domain(d.x0 * f + T[0], d.y0 * f + T[1], d.size * f)
    proof.notes.append(f"proved on the part moved near the origin and scaled by 2^{-k} (exact)")
    return proof


def clusters(crits: Sequence[Critical], U0: Any, tie: float) -> Tuple[List[Any], List[Any], List[List[Critical]]]:
    """The candidates above ``U0`` in increasing order, grouped: ``(lows, highs, members)``.

    A group holds equal values and values less than ``tie`` above the group's highest so far
    (a bound between two of them would need boxes below the float filter's margin, e.g. the
    nearly equal escapes over adjacent vertices of a disc finger's polygonal reduction).
    :func:`prove_escape` sets its levels between groups, so neither bound waits on a neck it
    cannot resolve, and certifies a group only when one value in it is genuine
    (``proofs/escape_critical_values.md`` §5: the bracket then holds one candidate).  Which
    values are grouped only steers the search; the claim rests on the exact comparisons.

    Examples
    --------
    >>> from exactgrasp.basket.critical import CriticalKind
    >>> def c(h):
    ...     return Critical(CriticalKind.SINGLE_EDGE, Rational(h), (None, None), (1, 0), (None, None))
    >>> lows, highs, groups = clusters([c(3), c(1), c(Rational(1) + Rational(1, 10**15)), c(1), c(0)], 0, 1e-9)
    >>> [float(x) for x in lows], [len(g) for g in groups]
    ([1.0, 3.0], [3, 1])
    """
    lows: List[Any] = []
    highs: List[Any] = []
    members: List[List[Critical]] = []
    for c in sorted(crits, key=lambda c: OrderKey(c.height)):
        if compare(c.height, U0) <= 0:
            continue
        if lows and (compare(c.height, highs[-1]) == 0 or float(c.height) - float(highs[-1]) < tie):
            members[-1].append(c)
            highs[-1] = c.height
        else:
            lows.append(c.height)
            highs.append(c.height)
            members.append([c])
    return lows, highs, members


def prove_escape(problem: Problem, hint: Any = None, budget_seconds: float = DEFAULT_BUDGET_SECONDS,
                 max_boxes: int = DEFAULT_MAX_BOXES, stop: Optional[Callable[[], bool]] = None) -> EscapeProof:
    """Bracket the escape level of ``problem``'s basket grasp and, when possible, prove it exactly.

    Parameters
    ----------
    problem : Problem
        A point-finger problem whose fingers form a basket grasp.
    hint : exact number, optional
        A likely escape level (the fast contour search's), where the search starts.
    budget_seconds, max_boxes : float, int
        Stop and report the certified bracket when either is exhausted.
    stop : callable, optional
        Polled with the time budget (between rounds of splits); when it returns true the proof
        stops the same way, with ``budget = "stopped"`` (a scheduler taking a worker back, a
        user's cancel).

    Returns
    -------
    EscapeProof

    Notes
    -----
    The method and the proofs of its two bounds are in this module's docstring and in
    ``proofs/escape_critical_values.md`` / ``proofs/box_filter.md``.

    Examples
    --------
    >>> from exactgrasp import load_scene, problem_of
    >>> p = problem_of(load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
    ...                             "fingers": [["1", "-1"], ["3", "-1"]]}))
    >>> r = prove_escape(p)
    >>> r.certified, r.depth.to_decimal(10)
    (True, '0.4142135624')
    """
    t0 = time.monotonic()
    moved = _normalisation(problem)
    if moved is not None:
        # Far from unit scale (or far from the origin) the box filter's doubles would lose the
        # part: the proof runs on the similar problem (z - T) 2^-k, exact, and its results are
        # mapped back exactly (a similarity maps boxes to boxes and levels to levels).
        T, k = moved
        f = Rational(2) ** k
        hint_m = None if hint is None else (hint - T[1]) / f
        inner = prove_escape(_moved(problem, T, k), hint=hint_m, budget_seconds=budget_seconds,
                             max_boxes=max_boxes, stop=stop)
        return _moved_back(inner, T, k)
    s = _Search(problem, t0 + budget_seconds, max_boxes, stop)
    U0 = s.U0
    # The candidates unscreened (a superset, cheap); the exact merge test runs only on the few
    # the search comes near (``screen_near``): a candidate that merges nothing is dropped
    # before a level is set next to it.
    crits = critical_values(problem, screen=False)
    # Candidates closer than the subdivision separates form one cluster (:func:`clusters`).
    heights, tops, members = clusters(crits, U0, float(s.tree.domain.size) * TIE)
    genuine: List[Optional[bool]] = [None] * len(heights)
    res = EscapeProof(False, U0=U0, candidates=len(heights), tree=s.tree)
    # The lift for an upper bound at level hi may rise half-way to it: the longer it is, the
    # farther from the contacts it ends and the coarser the free boxes the chain starts in.
    lifts: Dict[Any, Optional[Lift]] = {}

    def lift_for(hi: Rational) -> Optional[Lift]:
        if hi not in lifts:
            lifts[hi] = choose_lift(problem, (hi - U0) / 2)
        return lifts[hi]

    if heights and lift_for(_level_between(U0, heights[0], 15 / 16)) is None:
        res.notes.append("no exact lift off both fingers was found (a degenerate grasp): no upper bound")
    s.uniform(3)
    # The search starts at the hinted candidate (or the lowest) and moves by one candidate when
    # the bounds show the escape level lies beyond the current bracket.  Only the final bracket
    # is a claim: it is proved whatever route the search took.
    k = 0
    if hint is not None:
        below = [i for i, h in enumerate(heights) if compare(h, hint) <= 0]
        k = below[-1] if below else 0
    proved_below: Dict[int, bool] = {}  # lower bound proved at the level just below heights[k]
    quotas: Dict[int, int] = {}  # new boxes each side may add per attempt at heights[k]
    chain_at: Dict[int, bool] = {}  # an upper chain was found at the level just below heights[k + 1]
    lower_quota: Dict[int, int] = {}  # new boxes the next early lower seal at heights[k] may add
    top = s.tree.domain.y0 + 2 * s.tree.domain.size
    def screen_near(k: int) -> int:
        """Drop the candidates among ``heights[k - 1 .. k + 1]`` that merge nothing; the new ``k``."""
        nonlocal proved_below, quotas, chain_at, lower_quota
        while True:
            for i in range(max(0, k - 1), min(len(heights), k + 2)):
                if genuine[i] is None:
                    genuine[i] = any(merges(problem, c) for c in members[i])
                if not genuine[i]:
                    break
            else:
                return k
            for lst in (heights, tops, members, genuine):
                lst.pop(i)
            proved_below = {(j if j < i else j - 1): v for j, v in proved_below.items() if j != i}
            quotas = {(j if j < i else j - 1): v for j, v in quotas.items() if j != i}
            chain_at = {(j if j < i else j - 1): v for j, v in chain_at.items() if j != i}
            lower_quota = {(j if j < i else j - 1): v for j, v in lower_quota.items() if j != i}
            if k > i:
                k -= 1

    while not s.over_budget():
        k = screen_near(k)
        if k >= len(heights):
            # Above every candidate: the only possibility left is a cage (no escape at any level).
            sealed = s.seal(top)
            if sealed is True:
                res.certified = res.caged = True
                res.lower = top
                break
            if sealed is False:
                res.notes.append("the escape level is above every candidate value: the enumeration of "
                                 "critical points cannot be complete (reported as not certified)")
                break
            continue
        # The lower level just above the candidate below (the neck at heights[k] then has the
        # most room), the upper one just below the candidate above (likewise).
        lo = _level_between(tops[k - 1] if k > 0 else U0, heights[k], 1 / 16)
        hi = _level_between(tops[k], heights[k + 1] if k + 1 < len(heights) else None, 15 / 16)
        # The lower bound at a candidate not reached from below (the hinted one, or one below a
        # leak) gets a few rounds per attempt until an upper chain at hi exists, and all it
        # needs after that: a seal just above the grasp level can cost more than all the rest
        # (a disc finger's reduction puts candidates 1e-7 above the grasp), and it is wasted
        # when the escape is higher -- then the seal just above the candidate proves that at
        # a far larger scale.  Only the order of the work changes.
        if not proved_below.get(k):
            # Deferred only where it pays: a candidate so close to the grasp level that its seal
            # must resolve that scale over the whole neighbourhood of the grasp.  Elsewhere the
            # seal first is cheaper (it also shapes the boxes the chain then runs through).
            near_grasp = float(heights[k]) - float(U0) < NEAR_GRASP * float(s.tree.domain.size)
            if chain_at.get(k) or not near_grasp:
                sealed = s.seal(lo, float(heights[k]) - float(lo))
                if sealed is None:
                    continue
            else:
                # A share of new boxes, doubling with each attempt (a cheap seal still closes
                # first, so a stopped proof keeps its lower bound).
                quota = lower_quota.get(k, LOWER_QUOTA)
                lower_quota[k] = 2 * quota
                sealed = s.seal(lo, float(heights[k]) - float(lo), max_new=quota)
            if sealed is False:
                # The leak is made of free boxes below lo: the escape level is lower.
                if k == 0:
                    res.notes.append("a free path below the lowest candidate: the enumeration of "
                                     "critical points cannot be complete (reported as not certified)")
                    break
                k -= 1
                continue
            if sealed is True:
                proved_below[k] = True
                res.lower = lo
        lift = lift_for(hi)
        start = s.lift_box(lift, hi) if lift is not None and compare(lift.top(U0), hi) <= 0 else None
        chain = None
        if start is not None:
            # Coarse-to-fine rounds on the way out through the critical point(s) at heights[k]:
            # a way with no unresolved box is itself an upper chain.
            within = (float(tops[k]) + float(hi)) / 2
            goals = [_configuration(problem, c) for c in members[k]]
            for _ in range(TUBE_ROUNDS):
                if s.over_budget():
                    break
                way = s.tube_path(start, hi, within, s.near_boxes(goals, float(hi) - float(tops[k])))
                if way is None:
                    break
                if s.resolved(way, hi):
                    chain = way
                    break
                if s.refine_tube(way, hi) == 0:
                    break
            if chain is None:
                chain = s.upper_chain(start, hi)
        if chain is not None and not proved_below.get(k):
            # An upper bound in its own right (c* <= hi); the lower bound is proved next.
            chain_at[k] = True
            res.upper, res.chain, res.lift = hi, chain, lift
            continue
        if chain is not None:
            if s.lower_path(res.lower) is not None:
                # Refining for the chain re-opened the lower flood (a child box classified less
                # tightly than its parent): prove the lower bound again on this subdivision.
                proved_below[k] = False
                continue
            res.upper = hi
            res.chain = chain
            res.lift = lift
            crit_k = [c for c in members[k] if merges(problem, c)]
            values: List[Any] = []
            for c in sorted(crit_k, key=lambda c: OrderKey(c.height)):
                if not values or compare(c.height, values[-1]) != 0:
                    values.append(c.height)
            if len(values) == 1:
                res.certified = True
                res.critical = crit_k
                res.depth = to_algebraic(values[0]) - U0
            else:
                spread = float(values[-1]) - float(values[0])
                res.notes.append(
                    f"the certified bracket holds {len(values)} candidate values within {spread:.3g} of each other "
                    f"(from {float(values[0] - U0):.15g} to {float(values[-1] - U0):.15g} above the grasp), closer "
                    "than the box subdivision separates: the depth is one of them (not certified)")
            break
        if s.over_budget():
            break
        # No upper chain yet: either the escape level is above this candidate (then the lower
        # flood is sealed at hi too) or the subdivision is too coarse along the way out.
        # The two sides of "is the escape at heights[k]?" get equal shares of new boxes, the
        # share doubling each time neither side settles it.
        # "Above this candidate" is proved at the level just above it, the next candidate's own
        # lower level: there the neck at heights[k + 1] is widest (just below it, it is a hair).
        up = _level_between(tops[k], heights[k + 1] if k + 1 < len(heights) else None, 1 / 16)
        sealed = s.seal(up, float(heights[k + 1]) - float(up) if k + 1 < len(heights) else math.inf, rounds=4)
        if sealed is True:
            proved_below[k + 1] = True
            res.lower = up
            k += 1
            continue
        if sealed is False:
            if lift is None:
                res.notes.append("the grasp cannot be lifted off by a translation: no upper bound")
                break
            if s.lift_box(lift, hi) is None:
                res.notes.append("no free box at the end of the lift within the resolution limit")
                break
            # The lift box exists and a free path leaves below hi, yet they are not joined: the
            # boxes around the lift end are refined one more level.
            q1 = lift.end(s.b)
            near = set(s.tree.neighbours(s.tree.leaves_containing(q1[0], q1[1], 0, q1[2])).tolist())
            if len(s.tree.split([i for i in near if s.tree.cls[i] != BLOCKED and not s.tree.exhausted(i)])) == 0:
                res.notes.append("the lift does not join the free boxes within the resolution limit")
                break
    if res.lower is not None:
        res.region = s.region(res.lower)
    res.candidates = len(heights)
    res.boxes = s.tree.size()
    res.seconds = time.monotonic() - t0
    res.budget = s.budget
    if not res.certified and res.upper is None and res.budget is None and not res.notes:
        res.notes.append("stopped without an upper bound")
    return res


def attach(problem: Problem, res, budget_seconds: float = DEFAULT_BUDGET_SECONDS,
           max_boxes: int = DEFAULT_MAX_BOXES, stop: Optional[Callable[[], bool]] = None) -> None:
    """Prove the escape of a fast :func:`~exactgrasp.basket.depth.depth` result and make it the depth.

    ``res.depth`` becomes the proved depth (``None`` when a budget stopped the proof, with the
    certified bracket in ``res.escape``; ``None`` and ``res.caged`` for a cage); the contour
    search's value stays in ``res.fast_depth``.
    """
    if not res.basket:
        return
    hint = res.fast_depth + res.h0 if res.fast_depth is not None else None
    if isinstance(hint, Ball):
        # A ball-valued hint only chooses where the search starts: its upper end keeps the
        # contour search's own candidate at or below it (a midpoint may fall under it).
        hint = hint.bounds()[1]
    # A proof is exact whatever the caller's field: the critical values are decided in exact
    # arithmetic (the box classification has its own float filter with exact fallback), so a
    # float-mode call never declines here and every mode proves the same value.
    with using(ExactField()):
        try:
            proof = prove_escape(problem, hint=hint, budget_seconds=budget_seconds, max_boxes=max_boxes,
                                 stop=stop)
        except EngineLimitError as exc:
            # A limit of the proof (not of the contour search): the result says so, unproved.
            proof = EscapeProof(False, U0=problem.center_of_mass[1], budget=exc.limit, notes=[str(exc)])
    # The contour search's notes speak of its own value (fast_depth), not of the proved one.
    res.notes = [f"contour search (fast_depth): {n}" for n in res.notes]
    res.escape = proof
    res.caged = proof.caged
    res.depth = proof.depth if proof.certified and not proof.caged else None
    if proof.caged:
        res.notes.append("the part is caged: no collision-free path frees it (proved)")
    elif not proof.certified:
        what = {"budget_seconds": "the time budget", "max_boxes": "the box budget",
                "stopped": "the caller's stop request", "scale": "the part's scale"}.get(proof.budget, "the search")
        res.notes.append(f"{what} stopped the proof of the escape: the depth is reported as the certified "
                         "bracket (escape.lower, escape.upper]")
    elif res.fast_depth is not None and _differs(res.depth, res.fast_depth):
        res.notes.append("the contour search's escape (fast_depth) is not the part's: the part is caught "
                         "again past it; depth is the proved escape height")


def _differs(proved: Any, fast: Any) -> bool:
    """Whether the proved depth provably differs from the contour search's (a float-mode ball
    that encloses it does not)."""
    try:
        return compare(proved, fast) != 0
    except UncertainPredicateError:
        return False
