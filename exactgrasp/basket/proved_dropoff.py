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
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import breadth_first_order, dijkstra

from ..errors import EngineLimitError
from ..geometry.polygon import Polygon
from ..geometry.problem import Problem
from ..geometry.vector import Vec
from ..numbers import Algebraic, Rational
from ..numbers.kernel import bounds, compare, sqrt, to_algebraic
from .boxes import BLOCKED, FREE, MIXED, PL, PassageDomain, PassageTree, sqrt_upper
from .proof_budget import DEFAULT_BUDGET_SECONDS, DEFAULT_MAX_BOXES
from .proved import Lift, choose_lift
from .sigma_critical import PassageCritical, distinct_values, passage_candidates

__all__ = ["PassageProof", "prove_drop_off", "Frame", "frame_of", "sqrt_exact"]

#: Coarse-to-fine rounds for an upper chain at one level.
CHAIN_ROUNDS = 40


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
        multiples of ``sigma0``.
    critical : list of PassageCritical
        The candidate(s) at ``sigma1``.
    candidates : int
        How many distinct candidate values exist (the grasp opening itself included).
    boxes, seconds : int, float
    budget : str or None
        ``"budget_seconds"`` or ``"max_boxes"`` when that budget stopped the search.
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


class _Search:
    def __init__(self, tree: PassageTree, start: Tuple, deadline: float, max_boxes: int) -> None:
        self.tree = tree
        self.start = start
        self.deadline = deadline
        self.max_boxes = max_boxes
        self.budget: Optional[str] = None
        self._starts: Optional[Tuple[int, List[int]]] = None

    def over_budget(self) -> bool:
        if time.monotonic() > self.deadline:
            self.budget = "budget_seconds"
        elif self.tree.size() > self.max_boxes:
            self.budget = "max_boxes"
        return self.budget is not None

    def starts(self) -> List[int]:
        if self._starts is None or self._starts[0] != self.tree.n:
            self._starts = (self.tree.n, self.tree.leaves_containing(*self.start))
        return self._starts[1]

    # -- the lower flood ---------------------------------------------------------------------
    def _graph(self, eligible: np.ndarray, outer: bool, sources: Sequence[int]):
        """Adjacency of the eligible leaves, plus node ``n`` (virtual source) and, when
        ``outer``, node ``n + 1`` (the outer region on the basket side)."""
        t = self.tree
        n = t.n
        u, v = t.edges()
        keep = eligible[u] & eligible[v]
        us, vs = [u[keep], v[keep]], [v[keep], u[keep]]
        src = np.asarray([i for i in sources if eligible[i]], dtype=np.int64)
        us.append(np.full(len(src), n))
        vs.append(src)
        if outer:
            ob = np.flatnonzero(eligible & t.boundary[:n] & t.upper_side[:n])
            us += [np.full(len(ob), n + 1), ob]
            vs += [ob, np.full(len(ob), n + 1)]
        uu, vv = np.concatenate(us), np.concatenate(vs)
        return csr_matrix((np.ones(len(uu), dtype=np.int8), (uu, vv)), shape=(n + 2, n + 2))

    def eligible_lower(self, level: Rational) -> np.ndarray:
        t = self.tree
        return t.alive[:t.n] & (t.cls[:t.n] != BLOCKED) & (t.lam_lo[:t.n] <= float(level))

    def flood(self, level: Rational):
        """``(path, reached)``: a shortest way from the start to a lower target (or ``None``),
        and the mask of leaves reached (the region of the lower bound)."""
        t = self.tree
        n = t.n
        el = self.eligible_lower(level)
        G = self._graph(el, True, self.starts())
        order, pred = breadth_first_order(G, n, directed=True, return_predecessors=True)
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
        if i in self._start_set() and self._extent(i) <= 4 * (level - 1.0):
            return False
        straddles = t.lam_lo[i] < level < t.lam_hi[i]
        return bool(t.cls[i] == MIXED or (t.cls[i] == FREE and straddles) or
                    (leak and t.lower_target[i] and not self._genuine_target(i)))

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
        """Every leaf's largest side (the angular one as the distance the part's reach sweeps)."""
        t = self.tree
        d = t.domain
        return np.maximum.reduce([float(d.size) / np.exp2(t.Lx[:n]), float(d.size) / np.exp2(t.Ly[:n]),
                                  self.reach * 4.0 / np.exp2(t.Lt[:n]), float(d.width) / np.exp2(t.Ll[:n])])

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
    deep = 2
    tube = True
    seal_tube = False

    def refine(self, ids: Sequence[int], level: float, deep: int = 1, tube: bool = False, leak: bool = True) -> int:
        """Split the leaves ``ids`` (and, with ``tube``, their unresolved neighbours), then the
        children that still need it, ``deep`` more times, in one batch each."""
        t = self.tree
        ids = [i for i in dict.fromkeys(ids)]
        if not ids:
            return 0
        if tube:
            u, v = t.edges()
            on = np.zeros(t.n, dtype=bool)
            on[ids] = True
            near = np.unique(np.concatenate([v[on[u]], u[on[v]]]))
            near = near[(t.cls[near] == MIXED) & (t.lam_lo[near] <= level)]
            ids += [int(i) for i in near if not on[i] and self._needs(int(i), level, leak)]
        before = t.n
        t.split(ids, [self._dim(i, level) for i in ids])
        for _ in range(deep):
            kids = np.arange(before, t.n, dtype=np.int64)
            before = t.n
            kids = [int(i) for i in kids if t.alive[i] and self._needs(int(i), level, leak)]
            if not kids:
                break
            t.split(kids, [self._dim(i, level) for i in kids])
        return len(ids)

    def seal(self, level: Rational, rounds: int = 200, paths: int = 16) -> Optional[bool]:
        """Refine until the lower flood at ``level`` is sealed (``True``), a leak through
        resolved leaves shows the level is above ``sigma1`` (``False``), or the rounds or the
        budget ran out (``None``).

        A round grows the flood once and traces up to ``paths`` leaks (to different targets)
        back along the search tree; their unresolved leaves are split in one batch.
        """
        t = self.tree
        lv = float(level)
        for _ in range(rounds):
            if self.over_budget():
                return None
            n = t.n
            el = self.eligible_lower(level)
            G = self._graph(el, True, self.starts())
            order, pred = breadth_first_order(G, n, directed=True, return_predecessors=True)
            tg = np.zeros(n + 2, dtype=bool)
            tg[:n] = t.lower_target[:n] & el
            hits = order[tg[order]]
            if not len(hits):
                return True
            pick = hits[np.unique(np.linspace(0, len(hits) - 1, min(paths, len(hits))).astype(np.int64))]
            todo: List[int] = []
            for rep, h in enumerate(pick.tolist()):
                path = [h]
                while pred[path[-1]] != n and pred[path[-1]] >= 0:
                    path.append(int(pred[path[-1]]))
                bad = [i for i in path if i < n and self._needs(i, lv, True)]
                if rep == 0 and not bad:
                    return False
                todo += bad
            if self.refine(todo, lv, deep=self.deep, tube=self.seal_tube, leak=True) == 0:
                return None
        return None

    # -- the upper chain ---------------------------------------------------------------------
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

    def chain(self, start: int, level: Rational, within: float, rounds: int = CHAIN_ROUNDS) -> Optional[List[int]]:
        """Coarse-to-fine: the cheapest way from ``start`` to a Passed leaf through not-blocked
        leaves reaching below ``within``; split its unresolved leaves; until a way is resolved
        (every leaf free with ``lambda_hi <= level``) or nothing more can be split.

        After a round the next way is first sought in the *tube* (the old way's leaves, their
        children and one ring of neighbours), and only when the tube holds none in the whole
        subdivision: the way narrows level by level like a coarse-to-fine planner.
        """
        t = self.tree
        lv = float(level)
        tube_ids: Optional[np.ndarray] = None
        for _ in range(rounds):
            if self.over_budget():
                return None
            n = t.n
            if not t.alive[start]:
                return None
            el = t.alive[:n] & (t.cls[:n] != BLOCKED) & (t.lam_lo[:n] <= within)
            good = (t.cls[:n] == FREE) & (t.lam_hi[:n] <= lv)
            unit = max((lv - within) / 2, 1e-300)
            cost = np.where(good, 1.0 / (n + 1), np.maximum(1.0, self._extents(n) / unit))
            u, v = t.edges()
            masks = []
            if tube_ids is not None:
                tube = np.zeros(n, dtype=bool)
                tube[tube_ids[tube_ids < n]] = True
                tube &= t.alive[:n]
                for _ring in range(2):
                    tube[np.concatenate([v[tube[u]], u[tube[v]]])] = True
                tube[start] = True
                masks.append(el & tube)
            masks.append(el)
            path = None
            for mask in masks:
                keep = mask[u] & mask[v]
                uu = np.concatenate([u[keep], v[keep]])
                vv = np.concatenate([v[keep], u[keep]])
                G = csr_matrix((cost[vv], (uu, vv)), shape=(n, n))
                dist, pred = dijkstra(G, directed=True, indices=start, return_predecessors=True)
                cand = np.flatnonzero(t.upper_target[:n] & mask & np.isfinite(dist))
                if len(cand):
                    end = int(cand[np.argmin(dist[cand])])
                    path = [end]
                    while path[-1] != start:
                        path.append(int(pred[path[-1]]))
                    path = path[::-1]
                    break
            if path is None:
                return None
            bad = [i for i in path if self._needs(i, lv, False)]
            if not bad:
                if all(good[i] for i in path):
                    return path
                return None
            before = t.n
            if self.refine(bad, lv, deep=self.deep, tube=self.tube, leak=False) == 0:
                return None
            kids = np.arange(before, t.n, dtype=np.int64)
            tube_ids = np.concatenate([np.asarray([i for i in path if t.alive[i]], dtype=np.int64),
                                       kids[t.alive[kids]]])
        return None


def prove_drop_off(problem: Problem, hint: Any = None, budget_seconds: float = DEFAULT_BUDGET_SECONDS,
                   max_boxes: int = DEFAULT_MAX_BOXES) -> PassageProof:
    """Bracket the drop-off opening of ``problem``'s basket grasp and, when possible, prove it exactly.

    Parameters
    ----------
    problem : Problem
        A point-finger problem whose fingers form a basket grasp (one polygon per finger).
    hint : exact number, optional
        A likely drop-off opening (the paper's water filling); accepted, not used yet (the
        search starts at the grasp opening and moves up one candidate at a time).
    budget_seconds, max_boxes : float, int
        Stop and report the certified bracket when either is exhausted.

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
    >>> r.certified, r.sigma1 == r.sigma0, r.lam_lower
    (True, True, mpq(1,1))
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
    Pa, Pb = (P1, P2) if fr.fixed == 0 else (P2, P1)
    Qa = Polygon.from_vertices([fr.point(v) for v in Pa.vertices])
    Qb = Qa if Pb is Pa else Polygon.from_vertices([fr.point(v) for v in Pb.vertices])
    b = fr.point(problem.center_of_mass)
    R2 = max((v[0] - b[0]) ** 2 + (v[1] - b[1]) ** 2 for Q in (Qa, Qb) for v in Q.vertices)
    reach = sqrt_upper(R2)
    cands = passage_candidates(problem)
    mus = distinct_values(cands)
    res.candidates = len(mus) + 1
    # Every candidate is a distance between two points of the part (at most 2 reach): the box
    # domain's openings reach a little above the largest.
    lam_top = min(2 * reach + 2, Rational(math.floor(math.sqrt(float(mus[-1])) * 1.25 * 64) + 9, 64)) if mus else 2 * reach + 2
    tree = PassageTree((Qa, Qb), b, PassageDomain.of(reach, lam_top))
    res.tree = tree
    if not mus:
        res.notes.append("no candidate opening above sigma0: the enumeration is empty")
        res.seconds = time.monotonic() - t0
        return res
    top_mu = (1 + tree.domain.width) ** 2
    # The grasp opening itself (lambda = 1) is the least value the opening can take: the part
    # may pass without any opening (sigma1 = sigma0), proved by an upper chain alone.
    mus = [Rational(1)] + [m for m in mus if compare(m, top_mu) < 0]
    s = _Search(tree, (b[0], b[1], 0, Rational(0), Rational(1)), t0 + budget_seconds, max_boxes)
    s.reach = float(reach)
    tree.uniform(2)
    lift = choose_lift(problem)
    q1 = None
    if lift is None:
        res.notes.append("no exact lift off both fingers was found (a degenerate grasp): no upper bound")
    else:
        e = lift.end(problem.center_of_mass)
        c1 = fr.point((e[0], e[1]))
        if (c1[1] > 0 and b[1] > 0) or (c1[1] < 0 and b[1] < 0) or (b[1] == 0 and 0 < b[0] < 1 and c1[1] != 0):
            q1 = (c1[0], c1[1], 0, e[2], Rational(1))
        else:
            res.notes.append("the lift crosses the finger line: no upper bound from it")
    # The search starts at the grasp opening: the proved opening is often below the water
    # filling's (the part need not stay carried on the fingers), and a level is settled by one
    # failed chain and one sealed flood.  ``hint`` is accepted for the API and not used yet.
    k = 0
    res.lam_lower = Rational(1)  # sigma1 >= sigma0 by definition (a closed bound)
    proved_below: Dict[int, Rational] = {}
    tried: Dict[int, int] = {}
    leaked: Dict[int, bool] = {}
    while not s.over_budget():
        if k >= len(mus):
            res.notes.append("the drop-off opening is above every candidate value below the box domain's "
                             "top opening: not certified")
            break
        mu_next = mus[k + 1] if k + 1 < len(mus) else top_mu
        lo = level_between(mus[k - 1], mus[k], 1 / 16) if k > 0 else Rational(1)
        hi = level_between(mus[k], mu_next, 15 / 16)
        if k == 0:
            proved_below[0] = Rational(1)  # lambda >= 1 by definition (a closed bound)
            res.lam_lower = Rational(1)
        if k not in proved_below:
            sealed = s.seal(lo)
            if sealed is None:
                continue
            if sealed is False:
                k -= 1
                continue
            proved_below[k] = lo
            if res.lam_lower is None or lo > res.lam_lower:
                res.lam_lower = lo
        # First "is sigma1 above this candidate?" (the flood sealed just above it: usually quick
        # where the part is held), then "is it this candidate?" (a chain below the next one).
        # Both sides get equal, growing shares of rounds while neither settles it.
        up = level_between(mus[k], mu_next, 1 / 16)
        tried[k] = tried.get(k, 0) + 1
        if leaked.get(k) is None:
            sealed = s.seal(up, rounds=24 * tried[k])
            if sealed is True:
                proved_below[k + 1] = up
                res.lam_lower = up
                k += 1
                continue
            if sealed is False:
                leaked[k] = True  # a leak through resolved leaves: the chain is worth all the effort
        if s.over_budget():
            break
        chain = None
        start = s.lift_box(q1, hi) if q1 is not None else None
        if start is not None:
            within = (math.sqrt(float(mus[k])) + float(hi)) / 2
            chain = s.chain(start, hi, within, rounds=(40 if leaked.get(k) else 12) * tried[k])
        if chain is not None:
            if k > 0 and s.flood(proved_below[k])[0] is not None:
                del proved_below[k]  # refining reopened the flood: prove the lower bound again
                continue
            res.certified = True
            res.lam_upper = hi
            res.lam_lower = proved_below[k]
            res.chain = [start] + [i for i in chain if i != start] if chain[0] != start else chain
            res.lift = lift
            res.mu = mus[k]
            res.critical = [c for c in cands if compare(c.mu, mus[k]) == 0]
            res.sigma1 = sqrt_exact(to_algebraic(mus[k]) * s0)
            break
        if start is None and q1 is not None:
            res.notes.append("no free box at the end of the lift within the resolution limit")
            break
        if q1 is None:
            break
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
           max_boxes: int = DEFAULT_MAX_BOXES) -> None:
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
            proof = prove_drop_off(problem, hint=hint, budget_seconds=budget_seconds, max_boxes=max_boxes)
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
        what = {"budget_seconds": "the time budget", "max_boxes": "the box budget"}.get(proof.budget, "the search")
        res.notes.append(f"{what} stopped the proof of the drop-off opening: sigma1 is reported as the certified "
                         "bracket (passage.lower, passage.upper]")


def _differs(a: Any, b: Any) -> bool:
    from ..errors import UncertainPredicateError

    try:
        return compare(a, b) != 0
    except UncertainPredicateError:
        return False
