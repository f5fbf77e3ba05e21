"""The proved drop-off opening: the least opening at which the part passes between the fingers.

Definition (``proofs/escape_critical_values.md`` sections 1 and 4, ``proofs/passage.md``).  The
fingers stay on their line and open (finger 1 fixed, finger 2 at ``x1 + lambda (x2 - x1)``,
opening ``sigma = lambda sigma0``, ``lambda >= 1``); gravity is ignored.  ``F`` is the set of
``(pose, lambda)`` with no finger in the interior of its polygon and the centre of mass off
the *wall* (the finger line outside the open gap between the fingers).  *Passed* poses have
every vertex of both polygons strictly beyond the finger line (the side away from the
basket).  The drop-off opening is

    sigma1 = sigma0 * inf { max lambda along a path in F from (q0, 1) to Passed },

a critical value of the opening on ``F``'s strata (:mod:`exactgrasp.basket.sigma_critical`
lists a finite superset exactly).

Method (as :mod:`exactgrasp.basket.proved` for the depth).  The problem is moved by an exact
similarity into the *normalised frame* (fixed finger at the origin, the other at
``(lambda, 0)``, basket side ``y > 0``), and a 4-D box subdivision
(:class:`~exactgrasp.basket.boxes.PassageTree`) of ``(c, t, lambda)`` gives, at rational
openings ``lo < hi``:

* **lower**: the leaves not proved blocked with ``lambda_lo <= lo``, grown from the leaves
  holding ``(q0, 1)`` through adjacent leaves (across ``y = 0`` only through the gap) and
  through the outer region on the basket side (one node joining the leaves on the domain's
  side there), reach no leaf that may hold a Passed pose or touches the domain's side beyond
  the line: ``sigma1 > lo sigma0``;
* **upper**: an exact free lift off both fingers at ``lambda = 1`` ends in a proved-free leaf,
  and a chain of proved-free leaves with ``lambda_hi <= hi``, consecutive ones adjacent, ends
  in a leaf all of whose poses are Passed: ``sigma1 <= hi sigma0``.

When ``(lo, hi]`` holds exactly one candidate, ``sigma1`` is that candidate, exactly; when a
budget stops the search first, the certified bracket is reported with ``certified = False``.

Search (``proofs/passage.md`` section 8; it decides which tests run, not what they prove).  A
seal at a level in the gap below a candidate and a chain at a level in the gap above it settle
``sigma1`` in two tests, whatever lies below or above.  The first candidate tried is the
part's minimum width for a convex part, else the first gap a voxel planner passes at
(:mod:`exactgrasp.basket.passage_guess`, doubles: a guess), else the one at the hint (the water
filling); the search then walks from there (down from a chain, up from a seal), and bisects the
candidate list when nothing is left around the guess.  A chain above a saddle candidate is sought through the saddle's pose: a
leg from the lift to that pose, then the part slid straight down through the gap.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import breadth_first_order, dijkstra

from ..errors import EngineLimitError, InvalidOptionError
from ..geometry.polygon import Polygon, point_in_polygon
from ..geometry.problem import Problem
from ..geometry.vector import Vec
from ..numbers import Algebraic, Rational
from ..numbers.kernel import bounds, compare, sqrt, to_algebraic
from .boxes import BLOCKED, FREE, MAX_LEVEL, MIXED, PL, PassageDomain, PassageTree, _ranges, sqrt_upper
from .proof_budget import DEFAULT_BUDGET_SECONDS, DEFAULT_PASSAGE_MAX_BOXES, allowed_splits, over_budget
from .proved import Lift, choose_lift
from .sigma_critical import PassageCritical, PassageKind, distinct_values, passage_candidates

__all__ = ["PassageProof", "PassageMethod", "FirstGuess", "prove_drop_off", "Frame", "frame_of", "sqrt_exact", "convex_lemma"]

#: Coarse-to-fine rounds for an upper chain at one level.
CHAIN_ROUNDS = 40
#: A test's share of the time budget at its ``a``-th attempt: ``a * SLICE * budget_seconds``.
#: A seal above the answer and a chain below it can never succeed; their rounds cost very
#: different times (a seal round floods the whole tree), so the shares are in seconds.
SLICE = 1 / 20
#: Rounds of a chain's ``a``-th attempt: ``a * CHAIN_SHARE`` (the time share usually binds first).
CHAIN_SHARE = 24
#: A chain attempt made progress when its cheapest way's cost fell below ``STALL`` times the
#: lowest cost of the chain's earlier attempts (``proofs/passage.md`` section 8, "Progress").
STALL = 0.9


class FirstGuess(StrEnum):
    """Which candidate the passage search tried first (it orders the tests, nothing else)."""

    #: A convex part: the candidate at ``max(sigma0, w)``, ``w`` the minimum width (section 9).
    MINIMUM_WIDTH = "minimum-width"
    #: The first gap whose chain level a voxel planner passes at (:mod:`.passage_guess`).
    VOXEL = "voxel"
    #: The caller's hint (the paper's water filling, section V).
    HINT = "hint"
    #: No guess: the candidate list bisected from the start.
    NONE = "none"


class PassageMethod(StrEnum):
    """How a :class:`PassageProof` settled the opening."""

    #: The box proof of ``proofs/passage.md`` sections 3 and 4 (a seal below, a chain above).
    BOXES = "boxes"
    #: Section 9: a convex part passes exactly at ``max(sigma0, w)``, ``w`` its minimum width
    #: (section 9.1: disc fingers of unequal radii, ``w`` the grown polygons' mixed width).
    CONVEX_LEMMA = "convex-lemma"


@dataclass(frozen=True)
class Frame:
    """The exact similarity into the normalised frame: ``z -> M (z - origin)``.

    ``M = [[dx, dy], [-dy, dx]] / |d|^2`` with ``d`` the vector from the fixed finger
    (``fixed``: 0 or 1, the one at ``origin``) to the other: it maps the fingers to ``(0, 0)``
    and ``(1, 0)`` and keeps orientation (rotations and the half-angle ``t`` are unchanged).
    ``fixed`` is chosen so that the centre of mass lands at ``y > 0``.
    """

    origin: Vec
    d: Vec
    fixed: int

    def point(self, z: Vec) -> Vec:
        dx, dy = self.d
        n = dx * dx + dy * dy
        x, y = z[0] - self.origin[0], z[1] - self.origin[1]
        return ((dx * x + dy * y) / n, (-dy * x + dx * y) / n)

    def vector(self, v: Vec) -> Vec:
        dx, dy = self.d
        n = dx * dx + dy * dy
        return ((dx * v[0] + dy * v[1]) / n, (-dy * v[0] + dx * v[1]) / n)


def frame_of(problem: Problem) -> Optional[Frame]:
    """The normalised frame of ``problem``: the basket side (the upper side of the finger line;
    for a vertical finger line the side of the centre of mass) maps to ``y > 0``.

    ``None`` for a vertical finger line through the centre of mass.

    Examples
    --------
    >>> from exactgrasp import load_scene, problem_of
    >>> p = problem_of(load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
    ...                             "fingers": [["1", "-1"], ["3", "-1"]]}))
    >>> f = frame_of(p); f.fixed, f.point(p.finger_points[1]), f.point(p.center_of_mass)
    (0, (mpq(1,1), mpq(0,1)), (mpq(1,2), mpq(1,2)))
    """
    x1, x2 = problem.finger_points
    d = (x2[0] - x1[0], x2[1] - x1[1])
    f1, f2 = Frame(x1, d, 0), Frame(x2, (-d[0], -d[1]), 1)
    if d[0] != 0:
        # rot90(d) = (-d_y, d_x) points up exactly when d_x > 0.
        return f1 if d[0] > 0 else f2
    y = f1.point(problem.center_of_mass)[1]
    if y > 0:
        return f1
    if y < 0:
        return f2
    return None


def sqrt_exact(q: Any) -> Any:
    """The non-negative square root of an exact non-negative number (rational or algebraic).

    Examples
    --------
    >>> sqrt_exact(Rational(9, 4)), sqrt_exact(Rational(2)).to_decimal(5)
    (Algebraic.from_text('3/2'), '1.4142')
    """
    a = to_algebraic(q)
    if a.is_rational:
        return sqrt(Rational(a.lo), Algebraic)
    coeffs: List[int] = []
    for c in a.poly:
        coeffs += [c, 0]
    coeffs = coeffs[:-1]
    bits = 64
    while True:
        lo, hi = bounds(a, bits)
        lo_s = Rational(math.isqrt(int(lo * (1 << (2 * bits))) if lo > 0 else 0), 1 << bits)
        try:
            return Algebraic(coeffs, lo_s, sqrt_upper(hi))
        except Exception:  # the interval holds another root of p(x^2): tighten and retry
            bits *= 2
            if bits > 4096:
                raise


@dataclass
class PassageProof:
    """Outcome of :func:`prove_drop_off`.

    Attributes
    ----------
    certified : bool
        ``sigma1`` is proved exactly (the bracket holds one candidate).
    sigma1 : exact number or None
        The drop-off opening when certified.
    lower, upper : exact numbers or None
        The certified bracket of the opening: ``lower < sigma1 <= upper`` (``upper`` ``None``
        when no upper bound was found); ``lam_lower``, ``lam_upper`` are the same as rational
        multiples of ``sigma0`` (for ``method == "convex-lemma"`` the exact point
        ``sqrt(mu)``, algebraic, and ``lower == sigma1 == upper``).
    critical : list of PassageCritical
        The candidate(s) at ``sigma1``.
    candidates : int
        How many distinct candidate values exist (the grasp opening itself included).
    boxes, seconds : int, float
    budget : str or None
        ``"budget_seconds"`` or ``"max_boxes"`` when that budget stopped the search,
        ``"stopped"`` when the caller's ``stop`` did.
    hint_index, first_guess : int or None, FirstGuess
        The gap tried first and where that guess came from.
    method : PassageMethod
        ``"boxes"`` (the box proof of ``proofs/passage.md`` sections 3 and 4) or
        ``"convex-lemma"`` (section 9: a convex part passes exactly at ``max(sigma0, w)``,
        ``w`` its minimum width; no boxes, the bracket is the point ``lower = upper = sigma1``).
    """

    certified: bool
    sigma1: Any = None
    lower: Any = None
    upper: Any = None
    lam_lower: Any = None
    lam_upper: Any = None
    mu: Any = None
    critical: List[PassageCritical] = field(default_factory=list)
    candidates: int = 0
    boxes: int = 0
    seconds: float = 0.0
    budget: Optional[str] = None
    sigma0: Any = None
    frame: Optional[Frame] = None
    lift: Optional[Lift] = None
    tree: Any = field(default=None, repr=False)
    region: List[int] = field(default_factory=list, repr=False)
    chain: List[int] = field(default_factory=list, repr=False)
    notes: List[str] = field(default_factory=list)
    hint_index: Optional[int] = None
    first_guess: FirstGuess = FirstGuess.NONE
    steps: List[Tuple[str, int, bool]] = field(default_factory=list, repr=False)
    method: PassageMethod = PassageMethod.BOXES

    def __repr__(self) -> str:
        what = f"sigma1={float(self.sigma1):.6g}" if self.sigma1 is not None else \
            f"bracket=({_f(self.lower)}, {_f(self.upper)}]"
        return f"PassageProof(certified={self.certified}, {what}, boxes={self.boxes}, seconds={self.seconds:.2f})"

    def __getstate__(self):
        # The box tree is rebuilt by whoever needs it (the certificate writer holds it while
        # writing); a pickled result keeps the claims.
        state = dict(self.__dict__)
        state["tree"] = None
        return state


def _f(x) -> str:
    return "None" if x is None else f"{float(x):.6g}"


def level_between(mu_a: Any, mu_b: Any, frac: float) -> Rational:
    """A dyadic ``lam`` with ``mu_a < lam^2 < mu_b``, about ``frac`` of the way (in ``lam``)."""
    fa, fb = math.sqrt(float(mu_a)), math.sqrt(float(mu_b))
    target = fa + frac * (fb - fa)
    # At most 48 bits after the point: the level is then exact in double precision, where the
    # searches compare it with the boxes' dyadic bounds (at most 40 halvings of a dyadic width).
    for k in range(max(0, -int(math.floor(math.log2(max(fb - fa, 1e-300)))) + 4), 49):
        m = Rational(math.floor(target * 2 ** k), 2 ** k)
        if compare(m * m, mu_a) > 0 and compare(m * m, mu_b) < 0:
            return m
    raise EngineLimitError("two candidate openings of the drop-off are too close for the box search to "
                           "separate (closer than double precision resolves)", limit="candidate_separation")


def _level_or_none(mu_a: Any, mu_b: Any, frac: float) -> Optional[Rational]:
    """:func:`level_between`, or ``None`` when no 48-bit level separates the two values."""
    try:
        return level_between(mu_a, mu_b, frac)
    except EngineLimitError:
        return None


def _width_index(mus: Sequence[Any], V: Sequence[Vec], s0: Any) -> int:
    """The candidate at (or just below) the squared minimum width of the convex polygon ``V``
    over ``s0`` (0 when the width is at most the grasp opening)."""
    w2 = None
    n = len(V)
    for i in range(n):
        a = V[i]
        e = (V[(i + 1) % n][0] - a[0], V[(i + 1) % n][1] - a[1])
        far = max(((v[0] - a[0]) * e[1] - (v[1] - a[1]) * e[0]) ** 2 for v in V) / (e[0] ** 2 + e[1] ** 2)
        w2 = far if w2 is None or far < w2 else w2
    mu = w2 / s0
    best = 0
    for i, m in enumerate(mus):
        if compare(m, mu) <= 0:
            best = i
    return best


def _hint_index(mus: Sequence[Any], hint: Any, s0: Any) -> Optional[int]:
    """The candidate at (or just below) the hinted opening ``hint`` (an opening, not a ratio).

    Only chooses where the search starts (a wrong hint costs time, never correctness), so a
    float comparison with a small tolerance is enough."""
    if hint is None:
        return None
    try:
        h = float(hint) ** 2 / float(s0)
    except (TypeError, ValueError, OverflowError, ZeroDivisionError):
        return None
    if not math.isfinite(h):
        return None
    best = 0
    for i, m in enumerate(mus):
        if float(m) <= h * (1 + 1e-9):
            best = i
    return best


def _waypoints(problem: Problem, fr: Frame, cands: Sequence[PassageCritical], mu: Any, hi: Rational) -> List[Tuple]:
    """Poses (normalised frame, with an opening) at the saddles of value ``mu``, the part centred
    in the gap at an opening between ``sqrt(mu)`` and ``hi``: where a chain below ``hi`` must
    squeeze through.

    Guidance only (floats, converted to rationals): the chain through them is proved like any
    other, and a wrong waypoint costs time, never correctness."""
    P1, P2 = problem.polygons
    b = fr.point(problem.center_of_mass)
    bx, by = float(b[0]), float(b[1])
    lam_s = math.sqrt(float(mu))
    lam_w = lam_s + 0.45 * (float(hi) - lam_s)
    out = []
    for c in cands:
        if c.kind is not PassageKind.SADDLE or c.contacts is None or compare(c.mu, mu) != 0:
            continue
        (e1, u1), (e2, u2) = c.contacts
        pts = [_float_point(fr, P1, e1, u1), _float_point(fr, P2, e2, u2)]
        A, B = (pts[0], pts[1]) if fr.fixed == 0 else (pts[1], pts[0])
        orders = [(A, B)] + ([(B, A)] if P1 is P2 else [])
        for A, B in orders:
            ax, ay, bx_, by_ = float(A[0]), float(A[1]), float(B[0]), float(B[1])
            th = -math.atan2(by_ - ay, bx_ - ax)
            co, si = math.cos(th), math.sin(th)
            # z = c + R (p - b): finger a (the origin) on A, then centred in the gap.
            cx = co * (bx - ax) - si * (by - ay) + (lam_w - lam_s) / 2
            cy = si * (bx - ax) + co * (by - ay)
            if abs(th) <= math.pi / 2:
                chart, tt = 0, math.tan(th / 2)
            else:
                chart, tt = 1, math.tan((th - math.copysign(math.pi, th)) / 2)
            if abs(tt) > 1:
                continue
            # Both fingers outside their polygons there (a saddle inside a concavity, where
            # centring pushes the part onto a finger, is no way through).
            inside = False
            for Q, fx in ((P1 if fr.fixed == 0 else P2, 0.0), (P2 if fr.fixed == 0 else P1, lam_w)):
                vx, vy = fx - cx, -cy
                z = _unframe(fr, (bx + co * vx + si * vy, by - si * vx + co * vy))
                inside |= point_in_polygon(Q.vertices, (Rational(z[0]), Rational(z[1])), strict=True)
            if inside:
                continue
            out.append((abs(th), (Rational(cx), Rational(cy), chart, Rational(tt), Rational(lam_w))))
    out.sort(key=lambda z: z[0])
    return [q for _, q in out]


def _voxel(tree: PassageTree, Qa: Polygon, Qb: Polygon, b: Vec, q1: Tuple):
    """The voxel planner of the problem (:mod:`.passage_guess`: doubles, guidance only), on the
    tree's domain, started at the lift's end ``q1``."""
    from .passage_guess import VoxelPassage

    d = tree.domain
    start = (float(q1[0]), float(q1[1]), 2 * math.atan(float(q1[3])) + (math.pi if q1[2] else 0.0))
    polys = tuple(np.array([[float(v[0]), float(v[1])] for v in Q.vertices]) for Q in (Qa, Qb))
    return VoxelPassage(polys, (float(b[0]), float(b[1])), float(d.x0), float(d.size), start)


class _Guide:
    """Which leaves meet the voxel planner's way at one opening, widened by a cell: the region
    a chain at that level is sought in first (guidance: the chain is proved like any other, and
    a wrong way costs time, never correctness).  Leaves are classified once each (their boxes
    never change)."""

    def __init__(self, tree: PassageTree, voxel, tube: np.ndarray) -> None:
        self.tree, self.voxel, self.tube = tree, voxel, tube
        self.sums = voxel.tube_sums(tube)
        self.mask = np.zeros(0, dtype=bool)

    def __call__(self, n: int) -> np.ndarray:
        done = len(self.mask)
        if n > done:
            new = self.voxel.meets(self.tube, *self.tree.float_pose_ranges(np.arange(done, n)), sums=self.sums)
            self.mask = np.concatenate([self.mask, new])
        return self.mask[:n]


def _float_point(fr: Frame, P: Polygon, e: int, u: Any) -> Tuple[float, float]:
    """The boundary point at parameter ``u`` of edge ``e``, in the normalised frame, in floats."""
    a, v = P.vertex(e), P.edge_vector(e)
    x, y = float(a[0]) + float(u) * float(v[0]), float(a[1]) + float(u) * float(v[1])
    o, d = fr.origin, fr.d
    dx, dy = float(d[0]), float(d[1])
    n = dx * dx + dy * dy
    x, y = x - float(o[0]), y - float(o[1])
    return ((dx * x + dy * y) / n, (-dy * x + dx * y) / n)


def _unframe(fr: Frame, z: Tuple[float, float]) -> Tuple[float, float]:
    """The inverse of ``fr.point`` in floats (guidance only)."""
    dx, dy = float(fr.d[0]), float(fr.d[1])
    x, y = z
    return (float(fr.origin[0]) + dx * x - dy * y, float(fr.origin[1]) + dy * x + dx * y)


def _checker_saddles(problem: Problem, cands: Sequence[PassageCritical]) -> List[PassageCritical]:
    """The certificate checker's two-finger saddle values (``verify/passage_values.py``, class 2)
    that the engine's own list lacks, as candidates.

    The checker keeps degenerate points that section V's conditions drop (a vertex-vertex pair
    at the reflex vertex a finger sits in, say); a bracket holding one of them besides the
    answer is rejected by the checker.  Gaps are cut at them too: a finer candidate list is
    sound (``proofs/passage.md`` section 5 needs only that it holds the answer), and a
    certified bracket then holds one value of both lists.  The checker's code is only called
    (it imports nothing from the search), not changed.
    """
    from ..verify.passage_values import saddle_values

    if not cands:
        return []
    top = max((c.mu for c in cands), key=float) * 4
    have = distinct_values(list(cands))
    out: List[PassageCritical] = []
    for v in saddle_values(problem.polygons, problem.sigma0_squared, Rational(1), top):
        if not any(compare(v.mu, m) == 0 for m in have):
            out.append(PassageCritical(PassageKind(v.kind), v.mu, v.features))
    return out


def _chain_holds(tree: PassageTree, found: Tuple[int, List[int]], level: Rational) -> bool:
    """Whether a chain found earlier still stands on the current tree: every leaf alive, proved
    free with ``lambda_hi <= level``, consecutive leaves adjacent, the last one Passed."""
    start, ch = found
    ids = np.asarray([start] + list(ch), dtype=np.int64)
    if not tree.alive[ids].all():
        return False
    if not ((tree.cls[ids] == FREE) & (tree.lam_hi[ids] <= float(level))).all():
        return False
    if not tree.upper_target[ids[-1]]:
        return False
    a, b = ids[:-1], ids[1:]
    same = a == b
    return bool((same | tree._touch(a, b)).all())


class _Search:
    def __init__(self, tree: PassageTree, start: Tuple, deadline: float, max_boxes: int,
                 stop: Optional[Callable[[], bool]] = None) -> None:
        self.tree = tree
        self.start = start
        self.deadline = deadline
        self.max_boxes = max_boxes
        self.stop = stop
        self.budget: Optional[str] = None
        self._starts: Optional[Tuple[int, List[int]]] = None

    #: The end of the current test's share of time (``None``: the whole budget).
    slice_end: Optional[float] = None

    #: The least cost of a cheapest way to a Passed leaf met by :meth:`chain` since it was reset.
    way_cost: float = math.inf

    def out_of_slice(self) -> bool:
        """The budget is spent, or the current test's share of it."""
        return self.over_budget() or (self.slice_end is not None and time.monotonic() > self.slice_end)

    over_budget = over_budget  # proof_budget.over_budget: one rule for both proofs

    def starts(self) -> List[int]:
        if self._starts is None or self._starts[0] != self.tree.n:
            self._starts = (self.tree.n, self.tree.leaves_containing(*self.start))
        return self._starts[1]

    # -- the lower flood ---------------------------------------------------------------------
    def _graph(self, eligible: np.ndarray, outer: bool, sources: Sequence[int]):
        """Adjacency of the eligible leaves, plus node ``n`` (virtual source) and, when
        ``outer``, node ``n + 1`` (the outer region on the basket side).

        Read off the tree's adjacency rows (grouped by leaf already); the arcs into the outer
        node are slotted in at the end of their rows (no sort).  The searches use :meth:`_bfs`,
        which floods the same graph without building it; this explicit graph is its reference
        (scipy's search on it must give the same order, ``tests/test_proved_dropoff.py``)."""
        t = self.tree
        n = t.n
        indptr, cols = t.graph(eligible[:n])
        src = np.unique(np.asarray([i for i in sources if eligible[i]], dtype=np.int64))
        ob = np.flatnonzero(eligible & t.boundary[:n] & t.upper_side[:n]) if outer else np.zeros(0, dtype=np.int64)
        deg = np.diff(indptr)
        extra = np.zeros(n, dtype=np.int64)
        extra[ob] = 1
        counts = np.concatenate([deg + extra, [len(src), len(ob)]])
        ptr = np.zeros(n + 3, dtype=np.int64)
        np.cumsum(counts, out=ptr[1:])
        out = np.empty(int(ptr[-1]), dtype=np.int32)
        # An old entry moves by the number of outer arcs slotted into the rows before its own.
        shift = np.cumsum(extra) - extra
        out[np.arange(len(cols), dtype=np.int64) + np.repeat(shift, deg)] = cols
        out[ptr[ob + 1] - 1] = n + 1
        out[ptr[n]:ptr[n + 1]] = src
        out[ptr[n + 1]:ptr[n + 2]] = ob
        # Doubles: the graph searches convert any other weights to float64 and then sort and
        # deduplicate the rows, a copy of the whole graph every round.
        return csr_matrix((np.ones(len(out)), out, ptr.astype(np.int32)), shape=(n + 2, n + 2))

    def _bfs(self, eligible: np.ndarray, outer: bool, sources: Sequence[int]) -> Tuple[np.ndarray, np.ndarray]:
        """``breadth_first_order(self._graph(eligible, outer, sources), n)`` without the graph:
        ``(order, pred)`` over nodes ``0 .. n + 1`` (``n`` the virtual source, ``n + 1`` the outer
        region), ``pred`` ``-9999`` off the search tree, read level by level off the tree's
        adjacency rows.

        The same order and predecessors as scipy's search on that graph with its rows sorted:
        a node joins the queue behind the first queued node adjacent to it, the neighbours of
        one node in increasing id, the outer node last.  A seal round floods the whole tree and
        most of its time went into building that graph and scipy's conversion of it."""
        t = self.tree
        n = t.n
        out_id = n + 1
        seen = np.ones(n + 2, dtype=bool)
        seen[:n] = ~eligible[:n]
        ob = np.zeros(n + 2, dtype=bool)
        if outer:
            ob[:n] = eligible[:n] & t.boundary[:n] & t.upper_side[:n]
            seen[out_id] = False
        obs = np.flatnonzero(ob)
        a = t.adj
        a._nodes(n)
        pred = np.full(n + 2, -9999, dtype=np.int32)
        best = np.empty(n + 2, dtype=np.int64)
        F = np.unique(np.asarray([i for i in sources if eligible[i]], dtype=np.int64))
        pred[F] = n
        seen[F] = True
        levels = [np.array([n], dtype=np.int64), F]
        pos = np.empty(n + 2, dtype=np.int64)
        while len(F):
            pos[F] = np.arange(len(F), dtype=np.int64)
            leaves = F[F < n]
            # The raw rows: their stale arcs (to split boxes) and arcs to ineligible leaves are
            # all ``seen`` already (``eligible`` holds live leaves only).
            deg = a.deg[leaves]
            v = a.pool[_ranges(a.start[leaves], deg)]
            # Most arcs lead back into the flood: filter first, then find each kept arc's row.
            kept = np.flatnonzero(~seen[v])
            v = v[kept].astype(np.int64)
            p = pos[leaves][np.searchsorted(np.cumsum(deg), kept, side="right")]
            if outer:
                o = leaves[ob[leaves]]
                p = np.concatenate([p, pos[o]])
                v = np.concatenate([v, np.full(len(o), out_id, dtype=np.int64)])
                q = np.flatnonzero(F == out_id)
                if len(q):
                    p = np.concatenate([p, np.full(len(obs), int(q[0]), dtype=np.int64)])
                    v = np.concatenate([v, obs])
            new = ~seen[v]
            p, v = p[new], v[new]
            if not len(v):
                break
            # Every unseen neighbour joins at this level, behind the first frontier node
            # adjacent to it, in increasing id behind the same one.
            best[v] = len(F)
            np.minimum.at(best, v, p)
            first = best[v] == p
            key = np.sort(p[first] * (n + 2) + v[first])
            if len(key) > 1:
                key = key[np.concatenate([[True], key[1:] != key[:-1]])]  # a repeated arc
            u = key % (n + 2)
            pred[u] = F[key // (n + 2)]
            seen[u] = True
            levels.append(u)
            F = u
        return np.concatenate(levels), pred

    def eligible_lower(self, level: Rational) -> np.ndarray:
        t = self.tree
        return t.alive[:t.n] & (t.cls[:t.n] != BLOCKED) & (t.lam_lo[:t.n] <= float(level))

    def flood(self, level: Rational):
        """``(path, reached)``: a shortest way from the start to a lower target (or ``None``),
        and the mask of leaves reached (the region of the lower bound)."""
        t = self.tree
        n = t.n
        el = self.eligible_lower(level)
        order, pred = self._bfs(el, True, self.starts())
        reached = np.zeros(n + 2, dtype=bool)
        reached[order] = True
        tg = np.zeros(n + 2, dtype=bool)
        tg[:n] = t.lower_target[:n] & el
        hits = order[tg[order]]
        path = None
        if len(hits):
            path = [int(hits[0])]
            while pred[path[-1]] != n:
                path.append(int(pred[path[-1]]))
            path = [i for i in path[::-1] if i < n]
        return path, reached[:n], bool(reached[n + 1])

    def _genuine_target(self, i: int) -> bool:
        t = self.tree
        return bool(t.upper_target[i] or (t.cls[i] == FREE and t.boundary[i] and not t.upper_side[i]))

    def _needs(self, i: int, level: float, leak: bool) -> bool:
        t = self.tree
        if not t.alive[i] or t.exhausted(i):
            return False
        if i in self._start_set() and self._extent(i) <= self.start_factor * (level - 1.0):
            return False
        straddles = t.lam_lo[i] < level < t.lam_hi[i]
        return bool(t.cls[i] == MIXED or (t.cls[i] == FREE and straddles) or
                    (leak and t.lower_target[i] and not self._genuine_target(i)))

    def _frozen(self, n: int) -> np.ndarray:
        """The leaves :meth:`_needs` never asks to split whatever their class: those holding
        the grasp pose (a finger touches the part there: never proved free) and those at the
        resolution limit in every coordinate."""
        out = self._at_limit(n).copy()
        st = np.asarray([i for i in self.starts() if i < n], dtype=np.int64)
        out[st] = True
        return out

    def _at_limit(self, n: int) -> np.ndarray:
        """Per row ``0 .. n - 1``: the box is at the resolution limit in every coordinate (a
        row's levels never change, so each is decided once)."""
        done = len(self._limit)
        if n > done:
            t = self.tree
            r = slice(done, n)
            self._limit = np.concatenate([self._limit, (t.Lx[r] >= MAX_LEVEL) & (t.Ly[r] >= MAX_LEVEL) &
                                          (t.Lt[r] >= MAX_LEVEL) & (t.Ll[r] >= MAX_LEVEL)])
        return self._limit[:n]

    def _start_set(self) -> set:
        if getattr(self, "_sset", None) is None or self._sset[0] != self.tree.n:
            self._sset = (self.tree.n, set(self.starts()))
        return self._sset[1]

    def _extent(self, i: int) -> float:
        t = self.tree
        d = t.domain
        return max(float(d.size) / 2.0 ** t.Lx[i], float(d.size) / 2.0 ** t.Ly[i], self.reach * 4.0 / 2.0 ** t.Lt[i],
                   float(d.width) / 2.0 ** t.Ll[i])

    def _extents(self, n: int) -> np.ndarray:
        """Every leaf's largest side (the angular one as the distance the part's reach sweeps).

        A row's box never changes (a split adds rows), so the sides are computed once per row
        and kept: a chain round asks for all of them."""
        done = len(self._ext)
        if n > done:
            self._ext = np.concatenate([self._ext, self._extents_of(np.arange(done, n, dtype=np.int64))])
        return self._ext[:n]

    def _dim(self, i: int, level: float) -> int:
        """The coordinate to halve in leaf ``i`` for a bound at opening ``level``."""
        t = self.tree
        d = t.domain
        if t.lam_lo[i] < level < t.lam_hi[i] and (t.cls[i] == FREE or (t.lam_lo[i] + t.lam_hi[i]) / 2 >= level):
            return PL  # the upper half lies wholly above the level: a wall at once
        sides = [float(d.size) / 2.0 ** t.Lx[i], float(d.size) / 2.0 ** t.Ly[i], self.reach * 4.0 / 2.0 ** t.Lt[i],
                 float(d.width) / 2.0 ** t.Ll[i]]
        if t.lam_lo[i] >= level:
            sides[PL] = 0.0  # a leaf starting at the level: halving the opening changes nothing
        if i in self._start_set():
            return int(np.argmax(sides))
        if t.cls[i] == FREE:
            # A target test: decided by the height and the angle.
            return 1 if sides[1] >= sides[2] else 2
        h = int(t.hint[i])
        if h == PL and t.lam_lo[i] >= level:
            return int(np.argmax(sides))
        return h

    reach = 1.0
    _ext = np.zeros(0)
    _limit = np.zeros(0, dtype=bool)
    #: The grasp's leaves are split on a leak until their largest side is this times
    #: ``level - 1`` (proofs/passage.md section 8, "The grasp's leaves in a seal").
    start_factor = 0.05
    #: A seal round's split depth and whether its leaks are split as tubes (proofs/passage.md
    #: section 8, "A seal round": measured against the tube-less depth 2).
    deep = 0
    #: A chain round's split depth (proofs/passage.md section 8, "A chain round": halving the
    #: children twice more spent the box budget on chains below the answer; not again at all
    #: slowed the chains through long squeezes).
    chain_deep = 1
    tube = True
    seal_tube = True

    def _needs_v(self, ids: np.ndarray, level: float, leak: bool) -> np.ndarray:
        """:meth:`_needs` for an array of leaves (the same rule, vectorised)."""
        t = self.tree
        ids = np.asarray(ids, dtype=np.int64)
        ok = t.alive[ids] & ~self._at_limit(t.n)[ids]
        st = np.isin(ids, np.asarray(list(self._start_set()), dtype=np.int64))
        if st.any():
            ok &= ~(st & (self._extents_of(ids) <= self.start_factor * (level - 1.0)))
        cls = t.cls[ids]
        straddles = (t.lam_lo[ids] < level) & (level < t.lam_hi[ids])
        want = (cls == MIXED) | ((cls == FREE) & straddles)
        if leak:
            genuine = t.upper_target[ids] | ((cls == FREE) & t.boundary[ids] & ~t.upper_side[ids])
            want |= t.lower_target[ids] & ~genuine
        return ok & want

    def _extents_of(self, ids: np.ndarray) -> np.ndarray:
        t = self.tree
        d = t.domain
        return np.maximum.reduce([float(d.size) / np.exp2(t.Lx[ids]), float(d.size) / np.exp2(t.Ly[ids]),
                                  self.reach * 4.0 / np.exp2(t.Lt[ids]), float(d.width) / np.exp2(t.Ll[ids])])

    def _dim_v(self, ids: np.ndarray, level: float) -> np.ndarray:
        """:meth:`_dim` for an array of leaves (the same rule, vectorised)."""
        t = self.tree
        d = t.domain
        ids = np.asarray(ids, dtype=np.int64)
        lo, hi, cls = t.lam_lo[ids], t.lam_hi[ids], t.cls[ids]
        sides = np.stack([float(d.size) / np.exp2(t.Lx[ids]), float(d.size) / np.exp2(t.Ly[ids]),
                          self.reach * 4.0 / np.exp2(t.Lt[ids]), float(d.width) / np.exp2(t.Ll[ids])], axis=1)
        sides[lo >= level, PL] = 0.0
        big = np.argmax(sides, axis=1)
        h = t.hint[ids].astype(np.int64)
        out = np.where((h == PL) & (lo >= level), big, h)
        out = np.where(cls == FREE, np.where(sides[:, 1] >= sides[:, 2], 1, 2), out)
        st = np.isin(ids, np.asarray(list(self._start_set()), dtype=np.int64))
        out = np.where(st, big, out)
        lam_first = (lo < level) & (level < hi) & ((cls == FREE) | ((lo + hi) / 2 >= level))
        return np.where(lam_first, PL, out)

    def refine(self, ids: Sequence[int], level: float, deep: int = 1, tube: bool = False, leak: bool = True) -> int:
        """Split the leaves ``ids`` (and, with ``tube``, their unresolved neighbours), then the
        children that still need it, ``deep`` more times, in one batch each."""
        t = self.tree
        ids = [i for i in dict.fromkeys(ids)]
        if not ids:
            return 0
        if tube:
            on = np.zeros(t.n, dtype=bool)
            on[ids] = True
            near = np.unique(t.neighbours(np.asarray(ids, dtype=np.int64)))
            near = near[(t.cls[near] == MIXED) & (t.lam_lo[near] <= level) & ~on[near]]
            near = near[self._needs_v(near, level, leak)]
            ids += near.tolist()
        before = t.n
        # A batch never outgrows the box budget: each split adds one leaf, and one unbounded
        # batch of a chain's tube (it doubles as the boxes shrink) once took a proof to 3 million
        # boxes and 12 GiB past a 400 k budget.  The leaves left unsplit stay undecided; the
        # budget is then reported (``over_budget``).
        arr = self._within_budget(np.asarray(ids, dtype=np.int64))
        if not len(arr):
            return 0
        t.split(arr, self._dim_v(arr, level))
        for _ in range(deep):
            kids = np.arange(before, t.n, dtype=np.int64)
            before = t.n
            kids = self._within_budget(kids[self._needs_v(kids, level, leak)])
            if not len(kids):
                break
            t.split(kids, self._dim_v(kids, level))
        return len(arr)

    _within_budget = allowed_splits

    def seal(self, level: Rational, rounds: int = 200, paths: int = 16) -> Optional[bool]:
        """Refine until the lower flood at ``level`` is sealed (``True``), a leak through
        resolved leaves shows the level is above ``sigma1`` (``False``), or the rounds or the
        budget ran out (``None``).

        A round grows the flood once (:meth:`_bfs`) and traces up to ``paths`` leaks (to
        different targets) back along the search tree; their unresolved leaves are halved, with
        their unresolved neighbours (a tube; ``proofs/passage.md`` section 8, "A seal round").
        """
        t = self.tree
        lv = float(level)
        for _ in range(rounds):
            if self.out_of_slice():
                return None
            n = t.n
            el = self.eligible_lower(level)
            order, pred = self._bfs(el, True, self.starts())
            tg = np.zeros(n + 2, dtype=bool)
            tg[:n] = t.lower_target[:n] & el
            hits = order[tg[order]]
            if not len(hits):
                return True
            pick = hits[np.unique(np.linspace(0, len(hits) - 1, min(paths, len(hits))).astype(np.int64))]
            path = [int(pick[0])]
            while pred[path[-1]] != n and pred[path[-1]] >= 0:
                path.append(int(pred[path[-1]]))
            todo = [i for i in path if i < n and self._needs(i, lv, True)]
            if not todo:
                return False
            if len(pick) > 1:
                # The other leaks, traced together back along the search tree (one step of
                # every path at a time); their leaves listed path by path, each from its target
                # back, as one path at a time would.
                cur = pick[1:]
                rep = np.arange(len(cur), dtype=np.int64)
                seen, reps = [], []
                while len(cur):
                    seen.append(cur)
                    reps.append(rep)
                    p = pred[cur]
                    go = (p != n) & (p >= 0)
                    cur, rep = p[go], rep[go]
                on, rp = np.concatenate(seen), np.concatenate(reps)
                on = on[np.argsort(rp, kind="stable")]
                on = on[on < n]
                _, first = np.unique(on, return_index=True)
                on = on[np.sort(first)]
                todo += on[self._needs_v(on, lv, True)].tolist()
            # The leaks' leaves with their unresolved neighbours (a tube: the leaks of successive
            # rounds cross the same narrow place side by side, and split one path wide the seal
            # walked it a box's width a round), each leaf halved once (three times over spent
            # boxes on the leaks' far ends).
            if self.refine(todo, lv, deep=self.deep, tube=self.seal_tube, leak=True) == 0:
                return None
        return None

    # -- the upper chain ---------------------------------------------------------------------
    def column(self, q: Tuple, depth: Rational, level: Rational, rounds: int = 60) -> Optional[List[int]]:
        """A chain straight down from the configuration ``q`` (a vertical motion of the part at
        a fixed rotation and opening, ``depth`` long): the leaves meeting that segment, split
        until every one is proved free with ``lambda_hi <= level`` and the lowest is Passed.

        ``None`` when a leaf on the way is blocked, cannot be split further, or the rounds or
        the budget ran out.  The leaves meet the segment one after the other, so consecutive
        ones share a point of it (the caller checks adjacency, the gap rule included).
        """
        t = self.tree
        lv = float(level)
        x, y, chart, tt, lam = q
        y_lo = y - depth
        for _ in range(rounds):
            if self.out_of_slice():
                return None
            ids = np.asarray(t.leaves_on_column(x, y_lo, y, chart, tt, lam), dtype=np.int64)
            if not len(ids) or (t.cls[ids] == BLOCKED).any():
                return None
            good = (t.cls[ids] == FREE) & (t.lam_hi[ids] <= lv)
            todo = ids[~good]
            if good.all():
                if t.upper_target[ids[-1]]:
                    return ids.tolist()
                todo = ids[-1:]
            todo = todo[[not t.exhausted(int(i)) for i in todo]]
            if not len(todo):
                return None
            t.split(todo, self._dim_v(todo, lv))
        return None

    def resolved_chain(self, q1: Tuple, level: Rational) -> Optional[Tuple[int, List[int]]]:
        """A chain through leaves already proved free with ``lambda_hi <= level`` (no splitting:
        one graph search), from a leaf holding the lift's end to a Passed leaf, or ``None``."""
        t = self.tree
        n = t.n
        lv = float(level)
        good = t.alive[:n] & (t.cls[:n] == FREE) & (t.lam_hi[:n] <= lv)
        starts = [i for i in t.leaves_containing(*q1) if good[i]]
        if not starts:
            return None
        indptr, cols = t.graph(good)
        G = csr_matrix((np.ones(len(cols)), cols, indptr), shape=(n, n))
        dist, pred = dijkstra(G, directed=True, indices=starts[0], return_predecessors=True, unweighted=True)
        cand = np.flatnonzero(t.upper_target[:n] & good & np.isfinite(dist))
        if not len(cand):
            return None
        end = int(cand[np.argmin(dist[cand])])
        path = [end]
        while path[-1] != starts[0]:
            path.append(int(pred[path[-1]]))
        return starts[0], path[::-1]

    def lift_box(self, q1: Tuple, level: Rational) -> Optional[int]:
        t = self.tree
        for _ in range(4 * 40):
            ids = t.leaves_containing(*q1)
            good = [i for i in ids if t.cls[i] == FREE and t.lam_hi[i] <= float(level)]
            if good:
                return good[0]
            splittable = [i for i in ids if not t.exhausted(i)]
            if not splittable:
                return None
            t.split(splittable, [PL if t.lam_hi[i] > float(level) else int(t.hint[i]) for i in splittable])
        return None

    def _chain_mask(self, level: float, within: float) -> Tuple[np.ndarray, np.ndarray]:
        """``(mask, good)``: the leaves a chain at ``level`` may pass through (not blocked,
        reaching below ``within``, and either proved free below the level or still splittable)
        and those proved free below the level."""
        t = self.tree
        n = t.n
        el = t.alive[:n] & (t.cls[:n] != BLOCKED) & (t.lam_lo[:n] <= within)
        good = (t.cls[:n] == FREE) & (t.lam_hi[:n] <= level)
        # A leaf that can be neither in a chain (not proved free below the level) nor split (a
        # leaf holding the grasp pose, where a finger touches the part, is never free and is not
        # refined; one at the resolution limit) is no way through.
        return el & (good | ~self._frozen(n)), good

    def chain_open(self, start: int, level: Rational, within: float) -> bool:
        """Whether a Passed leaf is reachable from ``start`` through :meth:`_chain_mask`'s leaves
        (one graph search).

        Reachable means: a leaf that may hold a Passed pose (``lower_target``; a leaf all of
        whose poses are Passed is one, and so is the parent of one).  When none is, no chain at
        ``level`` will ever be found from there: a child lies in its parent and touches only
        what its parent touches, a child of a blocked leaf is blocked, a child reaches no lower
        opening than its parent and frozen leaves are never split, so refinement only shrinks
        the region such a search can reach, and a Passed leaf found later would lie in a leaf
        that may hold one now.  The search then stops trying that chain (it decides which tests run,
        not what they prove).
        """
        t = self.tree
        n = t.n
        if not t.alive[start]:
            return False
        mask, _ = self._chain_mask(float(level), within)
        if not mask[start]:
            return False
        indptr, cols = t.graph(mask)
        G = csr_matrix((np.ones(len(cols)), cols, indptr), shape=(n, n))  # doubles: see _graph
        order = breadth_first_order(G, start, directed=True, return_predecessors=False)
        return bool(t.lower_target[order].any())

    def chain(self, start: int, level: Rational, within: float, rounds: int = CHAIN_ROUNDS,
              goal: Optional[Tuple] = None, guide=None) -> Optional[List[int]]:
        """Coarse-to-fine: the cheapest way from ``start`` to a Passed leaf through not-blocked
        leaves reaching below ``within``; split its unresolved leaves; until a way is resolved
        (every leaf free with ``lambda_hi <= level``) or nothing more can be split.

        After a round the next way is first sought in the *tube* (the old way's leaves, their
        children and one ring of neighbours), and only when the tube holds none in the whole
        subdivision: the way narrows level by level like a coarse-to-fine planner.

        With ``goal`` (a configuration), the way ends in a leaf holding it instead of a Passed
        leaf (one leg of a chain through a waypoint).  With ``guide`` (leaf count -> mask of
        the leaves near a planner's way), the way is sought there before the whole subdivision.
        """
        t = self.tree
        lv = float(level)
        tube_ids: Optional[np.ndarray] = None
        for _ in range(rounds):
            if self.out_of_slice():
                return None
            n = t.n
            if not t.alive[start]:
                return None
            el, good = self._chain_mask(lv, within)
            unit = max((lv - within) / 2, 1e-300)
            cost = np.where(good, 1.0 / (n + 1), np.maximum(1.0, self._extents(n) / unit))
            masks = []
            if tube_ids is not None:
                tube = np.zeros(n, dtype=bool)
                tube[tube_ids[tube_ids < n]] = True
                tube &= t.alive[:n]
                for _ring in range(2):
                    tube[t.neighbours(np.flatnonzero(tube))] = True
                tube[start] = True
                masks.append(el & tube)
            if guide is not None:
                masks.append(el & guide(n))
            masks.append(el)
            path = None
            for mask in masks:
                indptr, cols = t.graph(mask)
                G = csr_matrix((cost[cols], cols, indptr), shape=(n, n))
                dist, pred = dijkstra(G, directed=True, indices=start, return_predecessors=True)
                if goal is None:
                    target = t.upper_target[:n]
                else:
                    target = np.zeros(n, dtype=bool)
                    target[t.leaves_containing(*goal)] = True
                cand = np.flatnonzero(target & mask & np.isfinite(dist))
                if len(cand):
                    end = int(cand[np.argmin(dist[cand])])
                    path = [end]
                    while path[-1] != start:
                        path.append(int(pred[path[-1]]))
                    path = path[::-1]
                    break
            if path is None:
                return None
            if goal is None:
                self.way_cost = min(self.way_cost, float(dist[path[-1]]))
            bad = [i for i in path if self._needs(i, lv, False)]
            if not bad:
                if all(good[i] for i in path):
                    return path
                return None
            before = t.n
            if self.refine(bad, lv, deep=self.chain_deep, tube=self.tube, leak=False) == 0:
                return None
            kids = np.arange(before, t.n, dtype=np.int64)
            tube_ids = np.concatenate([np.asarray([i for i in path if t.alive[i]], dtype=np.int64),
                                       kids[t.alive[kids]]])
        return None


def convex_lemma(problem: Problem, fr: Frame) -> Optional[Rational]:
    """The squared mixed width ``m^2`` of the fingers' polygons over ``sigma0^2`` when the convex
    lemma applies (``proofs/passage.md`` sections 9 and 9.1), else ``None``.

    In the normalised frame, ``P_a`` the polygon of the finger at the origin and ``P_b`` that of
    the finger at ``(1, 0)``: ``m = min over unit u of h_{P_a}(-u) + h_{P_b}(u)`` (``h`` the
    support function), the least opening between two parallel lines, ``P_a`` to the right of the
    first and ``P_b`` to the left of the second.  With one polygon for both fingers ``m`` is its
    minimum width ``w`` (the same rational ``w^2``).

    Hypotheses, each decided exactly in the normalised frame: each polygon convex; the two
    nested (every vertex of one in the other, closed); the centre of mass strictly inside the
    inner one; each finger on its own polygon's boundary; and either the inner polygon on the
    basket side (no vertex with ``y < 0``), or the finger line through its interior with the
    support lines at the two contacts (an edge's outward normal at each, of that finger's own
    polygon, pointing away from the other finger) meeting strictly below the finger line.
    Then ``sigma1 = sigma0 max(1, sqrt(m2))``.

    Examples
    --------
    >>> from exactgrasp import load_scene, problem_of
    >>> p = problem_of(load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
    ...                             "fingers": [["1", "-1"], ["3", "-1"]]}))
    >>> convex_lemma(p, frame_of(p))      # the square's width 2 sqrt(2) over sigma0 = 2
    mpq(2,1)
    """
    P1, P2 = problem.polygons
    same = P1 is P2 or P1.vertices == P2.vertices
    Pa, Pb = (P1, P2) if fr.fixed == 0 else (P2, P1)
    if not Pa.is_convex or not (same or Pb.is_convex):
        return None
    A = [fr.point(v) for v in Pa.vertices]
    B = A if same else [fr.point(v) for v in Pb.vertices]
    if same or all(point_in_polygon(B, v, strict=False) for v in A):
        inner = A
    elif all(point_in_polygon(A, v, strict=False) for v in B):
        inner = B
    else:
        return None
    b = fr.point(problem.center_of_mass)
    if not point_in_polygon(inner, b, strict=True):
        return None

    def normal_at(V: List[Vec], f: Vec) -> Optional[Vec]:
        n = len(V)
        for j in range(n):
            a, c = V[j], V[(j + 1) % n]
            e = (c[0] - a[0], c[1] - a[1])
            d = (f[0] - a[0], f[1] - a[1])
            if e[0] * d[1] - e[1] * d[0] == 0 and 0 <= e[0] * d[0] + e[1] * d[1] <= e[0] * e[0] + e[1] * e[1]:
                return (e[1], -e[0])  # outward (the polygon is counter-clockwise)
        return None

    na, nb = normal_at(A, (Rational(0), Rational(0))), normal_at(B, (Rational(1), Rational(0)))
    if na is None or nb is None:
        return None
    if not all(v[1] >= 0 for v in inner):
        # The finger line crosses the inner polygon's interior (hence the outer one's), each
        # contact is its own chord's outer end (n_a points left, n_b right), and the support
        # lines n_a . p = 0 and n_b . p = n_b . (1, 0) meet at X with y_X = a1 b1 / det < 0.
        if not any(v[1] > 0 for v in inner) or not na[0] < 0 < nb[0]:
            return None
        det = na[0] * nb[1] - na[1] * nb[0]
        if det == 0 or na[0] * nb[0] / det >= 0:
            return None
    # The minimum over unit u of h_{P_a}(-u) + h_{P_b}(u) (the support function of P_b + (-P_a),
    # positive: the centre of mass is inside both) is attained at an edge normal of that sum:
    # an outward edge normal of P_b or the reverse of one of P_a (section 9.1).  The edge's own
    # polygon has its support line there; the other's support value is a maximum over vertices.
    # With one polygon a normal and its reverse give the same width: the first family is all of
    # them, and m^2 is section 9's w^2.
    m2 = None
    for V, O, s in ((B, A, 1), (A, B, -1))[:1 if same else 2]:
        n = len(V)
        for j in range(n):
            a, c = V[j], V[(j + 1) % n]
            u = (s * (c[1] - a[1]), s * (a[0] - c[0]))
            h = s * (u[0] * a[0] + u[1] * a[1]) + max(-s * (u[0] * v[0] + u[1] * v[1]) for v in O)
            q = h * h / (u[0] * u[0] + u[1] * u[1])
            m2 = q if m2 is None or q < m2 else m2
    return m2


def prove_drop_off(problem: Problem, hint: Any = None, budget_seconds: float = DEFAULT_BUDGET_SECONDS,
                   max_boxes: int = DEFAULT_PASSAGE_MAX_BOXES, guess: str = "auto", lemma: bool = True,
                   stop: Optional[Callable[[], bool]] = None) -> PassageProof:
    """Bracket the drop-off opening of ``problem``'s basket grasp and, when possible, prove it exactly.

    Parameters
    ----------
    problem : Problem
        A point-finger problem whose fingers form a basket grasp (one polygon per finger).
    hint : exact number, optional
        A likely drop-off opening (the paper's water filling): the candidate at or just below
        it is tried first when the part is not convex (for a convex part the candidate at
        ``max(sigma0, minimum width)`` is).  It only orders the tests; a wrong hint costs time.
    budget_seconds, max_boxes : float, int
        Stop and report the certified bracket when either is exhausted.
    guess : {"auto", "hint", "none"}
        Where the search starts: ``"auto"`` (the minimum width for a convex part, else the
        first gap a voxel planner passes at, else ``hint``), ``"hint"`` (always ``hint``),
        ``"none"`` (bisect the candidate list from the start).  ``res.first_guess`` says which.
        The evidence and the answer do not depend on it.
    lemma : bool
        Settle a convex part by the convex lemma (``proofs/passage.md`` section 9, hypotheses
        decided by :func:`convex_lemma`) instead of boxes; ``False`` runs the box proof on every
        part.
    stop : callable, optional
        Polled with the time budget; when it returns true the proof stops the same way, with
        ``budget = "stopped"``.

    Returns
    -------
    PassageProof

    Notes
    -----
    The definition, the method and the proofs of both bounds: this module's docstring,
    ``proofs/passage.md`` and ``proofs/escape_critical_values.md`` section 4.

    Examples
    --------
    The bundled hexagon's convex hull is narrower (about 5.80) than its grasp opening (about
    7.14): it passes without any opening, ``sigma1 = sigma0`` exactly (the water filling, the
    part carried on the fingers, says 7.77).

    >>> from exactgrasp import load_scene, problem_of
    >>> p = problem_of(load_scene({"vertices": [["-4", "0"], ["-2", "-3"], ["3", "-3"], ["5", "-1"], ["4", "2"],
    ...                                         ["-3", "3"]],
    ...                            "fingers": [["-3487/1079", "-2487/2158"], ["3817/996", "-2159/996"]]}))
    >>> r = prove_drop_off(p, budget_seconds=300)
    >>> str(r.method), r.certified, r.sigma1 == r.sigma0, r.boxes
    ('convex-lemma', True, True, 0)

    The same by boxes (the lemma switched off): the closed lower bound and a chain.

    >>> r = prove_drop_off(p, budget_seconds=300, lemma=False)
    >>> str(r.method), r.certified, r.sigma1 == r.sigma0, r.lam_lower
    ('boxes', True, True, mpq(1,1))
    """
    t0 = time.monotonic()
    s0 = problem.sigma0_squared
    res = PassageProof(False, sigma0=sqrt(s0, Algebraic))
    fr = frame_of(problem)
    if fr is None:
        res.notes.append("a vertical finger line through the centre of mass: no basket side")
        res.seconds = time.monotonic() - t0
        return res
    res.frame = fr
    P1, P2 = problem.polygons
    w2 = convex_lemma(problem, fr) if lemma else None
    if w2 is not None:
        # A convex part passes exactly at max(sigma0, m), m the fingers' polygons' mixed width
        # (the minimum width with one polygon; sections 9 and 9.1): no boxes.
        res.method = PassageMethod.CONVEX_LEMMA
        res.certified = True
        res.mu = w2 if w2 > 1 else Rational(1)
        res.sigma1 = sqrt_exact(res.mu * s0)
        res.lam_lower = res.lam_upper = sqrt_exact(res.mu)
        res.lower = res.upper = res.sigma1
        if res.mu != 1:
            res.critical = [c for c in passage_candidates(problem) if compare(c.mu, res.mu) == 0]
        res.candidates = 1
        res.seconds = time.monotonic() - t0
        return res
    Pa, Pb = (P1, P2) if fr.fixed == 0 else (P2, P1)
    Qa = Polygon.from_vertices([fr.point(v) for v in Pa.vertices])
    Qb = Qa if Pb is Pa else Polygon.from_vertices([fr.point(v) for v in Pb.vertices])
    b = fr.point(problem.center_of_mass)
    R2 = max((v[0] - b[0]) ** 2 + (v[1] - b[1]) ** 2 for Q in (Qa, Qb) for v in Q.vertices)
    reach = sqrt_upper(R2)
    cands = passage_candidates(problem)
    cands += _checker_saddles(problem, cands)
    mus = distinct_values(cands)
    res.candidates = len(mus) + 1
    # Every candidate is a distance between two points of the part (at most 2 reach): the box
    # domain's openings reach a little above the largest.
    lam_top = min(2 * reach + 2, Rational(math.floor(math.sqrt(float(mus[-1])) * 1.25 * 64) + 9, 64)) if mus else 2 * reach + 2
    tree = PassageTree((Qa, Qb), b, PassageDomain.of(reach, lam_top))
    res.tree = tree
    # With no candidate above sigma0 the least opening, sigma0 itself, is the only value sigma1
    # can take (proofs/passage.md section 5): an upper chain alone settles it.
    top_mu = (1 + tree.domain.width) ** 2
    # The grasp opening itself (lambda = 1) is the least value the opening can take: the part
    # may pass without any opening (sigma1 = sigma0), proved by an upper chain alone.
    mus = [Rational(1)] + [m for m in mus if compare(m, top_mu) < 0]
    s = _Search(tree, (b[0], b[1], 0, Rational(0), Rational(1)), t0 + budget_seconds, max_boxes, stop)
    s.reach = float(reach)
    tree.uniform(2)
    lift = choose_lift(problem)
    q1 = None
    if lift is None:
        res.notes.append("no exact lift off both fingers was found (a degenerate grasp): no upper bound")
    else:
        e = lift.end(problem.center_of_mass)
        c1 = fr.point((e[0], e[1]))
        if b[1] != 0 and (c1[1] == 0 or (c1[1] > 0) != (b[1] > 0)):
            # The centre of mass may not cross the finger line off the gap (the wall): keep
            # the part of the lift before it reaches the line (the frame is affine, so the
            # centre's height over the line is linear along the lift; any initial part of a
            # free lift is free).
            lift = Lift(lift.dc, lift.dt, lift.length * b[1] / (b[1] - c1[1]) / 2)
            e = lift.end(problem.center_of_mass)
            c1 = fr.point((e[0], e[1]))
        if (c1[1] > 0 and b[1] > 0) or (c1[1] < 0 and b[1] < 0) or (b[1] == 0 and 0 < b[0] < 1 and c1[1] != 0):
            q1 = (c1[0], c1[1], 0, e[2], Rational(1))
        else:
            res.notes.append("the lift crosses the finger line: no upper bound from it")
    # Which candidate is it?  Gap ``i`` is the open interval between candidates ``i`` and
    # ``i + 1`` (the last one reaches the box domain's top opening).  A sealed flood at a level
    # in gap ``i`` proves that the answer is above candidate ``i`` by itself, whatever lies
    # below; a chain at a level in gap ``i`` proves it is at most candidate ``i``.  So the
    # answer is pinned by ONE seal in the gap below it and ONE chain in the gap above it
    # (section 5 of proofs/passage.md): the search starts at a guess and walks from there, or
    # bisects over the candidate list (section 8).  Seals sit low in their gap and chains high
    # (the most room for either).
    K = len(mus) - 1
    uppers = [mus[i + 1] if i < K else top_mu for i in range(K + 1)]
    # Two candidates closer than a 48-bit level separates leave no room for a test between
    # them (``level_between``): that gap is left untested, and an answer pinned to one of its
    # two ends is reported as that bracket; every other gap is tested as usual.
    seal_at = [_level_or_none(mus[i], uppers[i], 1 / 16) for i in range(K + 1)]
    chain_at = [_level_or_none(mus[i], uppers[i], 15 / 16) for i in range(K + 1)]
    tight = [i for i in range(K + 1) if seal_at[i] is None or chain_at[i] is None]
    for i in tight:
        seal_at[i] = chain_at[i] = None
    if tight:
        res.notes.append(f"{len(tight)} gap(s) between candidate openings too narrow for a test (closer than "
                         "double precision resolves): left untested")
    within = [None if chain_at[i] is None else (math.sqrt(float(mus[i])) + float(chain_at[i])) / 2
              for i in range(K + 1)]
    lo_idx = 0          # proved: the answer is candidate lo_idx or above (lambda >= 1: closed)
    hi_idx: Optional[int] = None  # proved: the answer is at most candidate hi_idx
    found: Optional[Tuple[int, List[int]]] = None  # (lift leaf, chain) at chain_at[hi_idx]
    leaked: Dict[int, bool] = {}
    shut: Dict[int, bool] = {}  # gaps whose chain can no longer be found (``_Search.chain_open``)
    best_cost: Dict[int, float] = {}  # per gap: the cheapest way any failed chain attempt met
    idle: Dict[int, int] = {}  # per gap: the chain's failed attempts without progress
    walk = 1  # how many gaps below the best chain the next chain is sought
    chain_dead = q1 is None
    # Where to look first.  A convex part passes at max(sigma0, its minimum width) under the
    # lemma's hypotheses (proofs/passage.md section 9; one that meets them all never gets here):
    # that candidate is the guess, and its seal gets a larger first share of rounds.  Otherwise
    # the voxel planner's first passing gap, else the hint (the water filling).  Either only
    # orders the tests: the answer is whatever the seal and the chain prove.
    if guess not in ("auto", "hint", "none"):
        raise InvalidOptionError(f"guess must be 'auto', 'hint' or 'none', not {guess!r}", field="guess")
    trusted = guess == "auto" and P1 is P2 and P1.is_convex
    voxel = None
    guides: Dict[int, Optional[_Guide]] = {}

    def guide(i: int) -> Optional[_Guide]:
        """The voxel planner's way at chain level ``i`` (``None`` when it finds none)."""
        if voxel is None:
            return None
        if i not in guides:
            tube = voxel.tube(float(chain_at[i]))
            guides[i] = None if tube is None else _Guide(tree, voxel, tube)
        return guides[i]

    if guess == "none":
        first = None
    elif trusted:
        first = _width_index(mus, P1.vertices, s0)
    else:
        first = None
        if guess == "auto" and q1 is not None:
            voxel = _voxel(tree, Qa, Qb, b, q1)
            first = voxel.first_passing([math.sqrt(float(mus[i])) if x is None else float(x)
                                         for i, x in enumerate(chain_at)])
            if first is not None and chain_at[first] is None:
                first = next((j for j in range(first, K + 1) if chain_at[j] is not None), None)
            res.first_guess = FirstGuess.VOXEL
        if first is None:
            first = _hint_index(mus, hint, s0)
            res.first_guess = FirstGuess.NONE if first is None else FirstGuess.HINT
    if trusted and first is not None:
        res.first_guess = FirstGuess.MINIMUM_WIDTH
    res.hint_index = first
    tries: Dict[Tuple[str, int], int] = {}

    def build_chain(i: int, start: int, rounds: int, attempt: int) -> Optional[List[int]]:
        """A chain at ``chain_at[i]`` from the lift's leaf ``start``: through a saddle's pose of
        candidate ``i`` when there is one, or by the plain search.

        The ways are tried in turn, each with its share of the test's time (what one leaves
        unused passes to the next), first the ``attempt``-th: a way that cannot be completed
        (a saddle's pose with no way down from it) then never takes the whole test's time at
        every attempt.
        """
        ways: List[Optional[Tuple]] = []
        if i > 0:
            # Through the saddle's pose: the narrow part of the way is resolved by a leg that
            # ends in one known place and a straight slide down from there (at the saddle's
            # rotation the part's extent along the finger line is the saddle's opening, below
            # this one), instead of a search for the squeeze.
            ways = list(_waypoints(problem, fr, cands, mus[i], chain_at[i])[:2])
        ways.append(None)
        k = (attempt - 1) % len(ways)
        ways = ways[k:] + ways[:k]
        end = s.slice_end
        now = time.monotonic()
        for j, w in enumerate(ways):
            if end is not None:
                s.slice_end = now + (end - now) * (j + 1) / len(ways)
            if w is None:
                ch = s.chain(start, chain_at[i], within[i], rounds=rounds, guide=guide(i))
                if ch is not None:
                    return ch
                continue
            leg = s.chain(start, chain_at[i], within[i], rounds=rounds, goal=w)
            if leg is None:
                continue
            rest = s.column(w, w[1] + tree.domain.size / 2 - tree.domain.size / 1024, chain_at[i])
            if rest is None:
                rest = s.chain(leg[-1], chain_at[i], within[i], rounds=rounds)
            if rest is not None and t_alive(leg):
                ch = leg + [j_ for j_ in rest if j_ != leg[-1]]
                if _chain_holds(tree, (start, ch), chain_at[i]):
                    return ch
        return None

    def try_chain(i: int) -> bool:
        nonlocal found, hi_idx, chain_dead
        start = s.lift_box(q1, chain_at[i])
        if start is None:
            res.notes.append("no free box at the end of the lift within the resolution limit")
            chain_dead = True
            return False
        if not s.chain_open(start, chain_at[i], within[i]):
            # No way to a Passed leaf at this level is left, nor will be: the answer is very
            # likely above candidate i; this chain is never tried again.
            shut[i] = True
            res.steps.append(("chain", i, False))
            return False
        a = tries[("chain", i)] = tries.get(("chain", i), 0) + 1
        s.slice_end = time.monotonic() + SLICE * budget_seconds * a
        s.way_cost = math.inf
        try:
            ch = build_chain(i, start, (40 if leaked.get(i) else CHAIN_SHARE) * a, a)
        finally:
            s.slice_end = None
        res.steps.append(("chain", i, ch is not None))
        if ch is None:
            # Progress: the attempt's cheapest way cheaper than any earlier attempt's (an
            # attempt spent on a waypoint's leg, with no way to a Passed leaf, says nothing).
            b = best_cost.get(i, math.inf)
            if s.way_cost < math.inf:
                idle[i] = idle.get(i, 0) + (s.way_cost >= STALL * b)
                best_cost[i] = min(b, s.way_cost)
            if not s.over_budget() and not s.chain_open(start, chain_at[i], within[i]):
                shut[i] = True
            return False
        found = (start, ch)
        hi_idx = i
        return True

    def t_alive(ids: List[int]) -> bool:
        return bool(tree.alive[np.asarray(ids, dtype=np.int64)].all())

    def try_seal(i: int) -> bool:
        nonlocal lo_idx
        a = tries[("seal", i)] = tries.get(("seal", i), 0) + 1
        s.slice_end = time.monotonic() + SLICE * budget_seconds * a
        try:
            r = s.seal(seal_at[i], rounds=(48 if trusted and first is not None and i == first - 1 else 24) * a)
        finally:
            s.slice_end = None
        res.steps.append(("seal", i, r is True))
        if r is True:
            lo_idx = i + 1
            return True
        if r is False:
            leaked[i] = True  # a leak through resolved leaves: the answer is very likely lower
        return False

    while not s.over_budget():
        if hi_idx is not None and lo_idx >= hi_idx:
            break
        if lo_idx > K:
            res.notes.append("the drop-off opening is above every candidate value below the box domain's "
                             "top opening: not certified")
            break
        top = K if hi_idx is None else hi_idx
        # A seal that leaked through resolved leaves in gap i: the answer is very likely at
        # most candidate i (a way through free leaves exists there), so look there first.
        leaks = [i for i, v in leaked.items() if v and i >= lo_idx]
        if leaks:
            top = min(top, min(leaks))
        if first is None:
            # Bisection: one gap in the middle, settled by its chain or by its seal (the testable
            # gap nearest the middle).
            mid = (lo_idx + top) // 2
            span = range(lo_idx, top + 1 if hi_idx is None else top)
            near = sorted((j for j in span if seal_at[j] is not None),
                          key=lambda j: (abs(j - mid), j))
            cg = sg = near[0] if near else mid
        elif hi_idx is not None and top == hi_idx:
            # Proved at most candidate hi: the seal just below it settles the answer at hi; a
            # chain lowers the bound.  From a good guess the answer is near: the chains walk
            # down one gap at a time, the step doubling while they hold (dense candidates), back
            # to one gap when one fails.
            sg = hi_idx - 1
            cg = max(lo_idx, hi_idx - walk)
        else:
            # No upper bound yet (or a leak): a chain in the guess's gap, a seal in the gap below
            # it; once that seal holds, the seal in the guess's own gap (the answer may be above).
            g = top if hi_idx is None and leaks else max(first, lo_idx)
            g = min(g, top)
            # (A convex part's guess, the minimum width, is the answer by section 9: no seal in
            # its own gap, which could only fail.)
            cg, sg = g, (g - 1 if lo_idx < g or trusted else g)
        can_chain = (not chain_dead and not shut.get(cg) and (hi_idx is None or hi_idx > cg) and
                     chain_at[cg] is not None)
        can_seal = sg >= lo_idx and not leaked.get(sg) and seal_at[sg] is not None
        if not can_chain and not can_seal:
            if first is not None:
                first = None  # nothing left around the guess: bisect
                continue
            if hi_idx is not None and all(seal_at[j] is None for j in range(lo_idx, hi_idx)):
                res.notes.append("the drop-off opening is one of two candidates closer than the box search "
                                 "separates: reported as their bracket")
            else:
                res.notes.append("no test is left at the middle gap: its seal leaks through resolved leaves and "
                                 "its chain cannot be found")
            break
        # The test tried fewer times goes first, the chain on a tie (above the answer it usually
        # holds quickly, while a seal above the answer never can), except the seal below a
        # guess whose chain just held: the guess is then most likely the answer.
        # A seal in the chain's own gap (is the answer above the guess?) waits for a second
        # failed chain: from the voxel guess the chain held at its second try far more often.
        # A chain attempt that made no progress counts twice: the chain yields a turn to the
        # seal beside it, for good (a later attempt that makes progress wins no turn back).
        nc, ns = tries.get(("chain", cg), 0) + idle.get(cg, 0), tries.get(("seal", sg), 0)
        lag = 1 if sg == cg and first is not None and hi_idx is None else 0
        seal_first = can_seal and (not can_chain or ns < nc - lag or
                                   (ns == nc == 0 and first is not None and hi_idx == first and sg == first - 1))
        if seal_first:
            try_seal(sg)
        else:
            walking = hi_idx is not None
            held = try_chain(cg)
            if walking:
                walk = 2 * walk if held else 1
    # Refining for one bound can split the leaves the other relies on: re-establish both on the
    # final tree (each is a graph search; it refines again only if a leaf changed class).
    for _ in range(8):
        if s.over_budget():
            break
        stable = True
        if lo_idx > 0 and s.flood(seal_at[lo_idx - 1])[0] is not None:
            stable = False
            s.seal(seal_at[lo_idx - 1], rounds=200)
        if found is not None and not _chain_holds(tree, found, chain_at[hi_idx]):
            stable = False
            start = s.lift_box(q1, chain_at[hi_idx])
            ch = build_chain(hi_idx, start, 200, 1) if start is not None else None
            found = None if ch is None else (start, ch)
            if found is None:
                hi_idx = None
        if stable:
            break
    if found is not None and hi_idx is not None and not _chain_holds(tree, found, chain_at[hi_idx]):
        # Out of budget with the chain's leaves split since: the same way through their
        # children, found by one graph search over resolved leaves.
        found = s.resolved_chain(q1, chain_at[hi_idx])
    if lo_idx > 0 and s.flood(seal_at[lo_idx - 1])[0] is not None:
        lo_idx = 0  # the seal could not be re-proved on the final tree: only lambda >= 1 stands
    res.lam_lower = seal_at[lo_idx - 1] if lo_idx > 0 else Rational(1)
    if found is not None and hi_idx is not None and _chain_holds(tree, found, chain_at[hi_idx]):
        start, ch = found
        res.lam_upper = chain_at[hi_idx]
        res.chain = [start] + [i for i in ch if i != start] if ch[0] != start else ch
        res.lift = lift
        if lo_idx > hi_idx:
            # Both bounds proved with no candidate between them: the candidate list would be
            # incomplete.  Never a guess: report the bracket and say so.
            res.notes.append("internal inconsistency: a sealed flood above a proved chain (no candidate between); "
                             "not certified")
        elif lo_idx == hi_idx:
            res.certified = True
            res.mu = mus[hi_idx]
            res.critical = [c for c in cands if compare(c.mu, mus[hi_idx]) == 0]
            res.sigma1 = sqrt_exact(to_algebraic(mus[hi_idx]) * s0)
    if res.lam_lower is not None:
        _, reached, _ = s.flood(res.lam_lower)
        res.region = np.flatnonzero(reached).tolist()
    res.lower = None if res.lam_lower is None else res.lam_lower * res.sigma0
    res.upper = None if res.lam_upper is None else res.lam_upper * res.sigma0
    res.boxes = tree.size()
    res.seconds = time.monotonic() - t0
    res.budget = s.budget
    if not res.certified and res.budget is None and not res.notes:
        res.notes.append("stopped without an upper bound")
    return res


def attach(problem: Problem, res, budget_seconds: float = DEFAULT_BUDGET_SECONDS,
           max_boxes: int = DEFAULT_PASSAGE_MAX_BOXES, stop: Optional[Callable[[], bool]] = None) -> None:
    """Prove the drop-off opening of a water-filling result and make it the headline ``sigma1``.

    ``res.paper_sigma1`` keeps the water filling's value; ``res.passage`` is the proof;
    ``res.sigma1`` (and ``res.margin``) become the proved values, ``None`` when a budget stopped
    the proof (the certified bracket is then in ``res.passage``), as the depth's convention.
    """
    from ..numbers.ball import Ball
    from ..numbers.field import ExactField, using

    if not res.basket:
        return
    hint = res.paper_sigma1
    if isinstance(hint, Ball):
        hint = hint.bounds()[1]
    with using(ExactField()):
        try:
            proof = prove_drop_off(problem, hint=hint, budget_seconds=budget_seconds, max_boxes=max_boxes,
                                   stop=stop)
        except EngineLimitError as exc:
            proof = PassageProof(False, sigma0=sqrt(problem.sigma0_squared, Algebraic), budget=exc.limit,
                                 notes=[str(exc)])
    res.notes = [f"water filling (paper_sigma1): {n}" for n in res.notes]
    res.passage = proof
    if proof.certified:
        res.sigma1 = proof.sigma1
        res.margin = proof.sigma1 - to_algebraic(res.sigma0) if res.sigma0 is not None else None
        if res.paper_sigma1 is not None and _differs(proof.sigma1, res.paper_sigma1):
            res.notes.append("the water filling's opening (paper_sigma1) is not the part's: sigma1 is the proved "
                             "least opening at which the part passes between the fingers")
    else:
        res.sigma1 = None
        res.margin = None
        what = {"budget_seconds": "the time budget", "max_boxes": "the box budget",
                "stopped": "the caller's stop request"}.get(proof.budget, "the search")
        res.notes.append(f"{what} stopped the proof of the drop-off opening: sigma1 is reported as the certified "
                         "bracket (passage.lower, passage.upper]")


def _differs(a: Any, b: Any) -> bool:
    from ..errors import UncertainPredicateError

    try:
        return compare(a, b) != 0
    except UncertainPredicateError:
        return False
