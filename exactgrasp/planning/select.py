"""``select``: the deepest basket grasps subject to a drop-off margin, the search stated honestly.

The basket set of the part at a pose is a finite union of segments in contact space (paper
section II; :mod:`exactgrasp.planning._segments`).  Along each segment the depth (paper
section III) is not known in closed form, so the search evaluates **candidates at exact
rational points** of each piece and says how dense they are:

1. *ends*: both ends of each piece (clipped to the opening range, whose irrational ends are
   replaced by rationals within ``2**-48`` inside it), and its middle when neither end is a
   strict basket;
2. *a grid* on the ``refine_pieces`` pieces whose ends rank best: ``samples`` equal
   intervals of the piece parameter;
3. *breakpoints and refinement* on those pieces: where two neighbouring candidates are
   limited by different exits (the limiting stance of Theorem 1 changes) and one of them is
   at least the ``refine_pieces``-th best piece value found so far, and on both sides of the
   piece's best candidate, the interval is bisected down to ``tolerance`` (a fraction of the
   piece).

Candidates are ranked by the contour search's depth (``fast=True``: milliseconds; a ranking
value, not a certified bound of the escape height, ``proofs/escape_critical_values.md`` §6); the
drop-off margin ``sigma1 - sigma`` (section V) is computed in ranking order until ``top``
grasps on distinct pieces satisfy ``margin >= M``; those are then certified with the proof
of the escape (:mod:`exactgrasp.basket.proved`) in ranking order, on one time budget for the
call: a grasp whose proof does not finish keeps its certified bounds (the stopped proof's
sealed level below, its chain or the contour search's certified escape route above) and says
which side is proved.  The layout is computed once per pose and every engine number of a candidate (fast
depth, drop-off) is computed once and reused for the chosen grasps.  Nothing here claims optimality: the best
grasp is the best *candidate*, and between candidates spaced ``tolerance`` apart the depth
is not bounded.
"""
from __future__ import annotations

import functools
import time
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any, Dict, List, Optional, Tuple

from .. import api
from ..basket import proved as _proved
from ..basket.proof_budget import check_budgets
from ..errors import ExactGraspError, PlanningError
from ..numbers import Rational, parse_rational
from ..numbers.kernel import compare
from ._grasp import DepthStatus, PlannedGrasp, _fast_bounds, check_time_box, evaluate, part_problem, proof_share, short
from ._segments import (Segment, basket_segments, rational_inside, rational_rotations, rotated_mapping,
                        stance_problem)
from .place import opening_pieces, parse_opening

__all__ = ["select", "SelectResult", "Candidate", "Source"]

#: Default time box of one ``select`` call (seconds): the proofs get what the search leaves of it.
DEFAULT_SECONDS = 10.0


class Source(StrEnum):
    """Why a candidate was evaluated (the steps of the search in the module docstring)."""

    END = "end"
    GRID = "grid"
    BREAKPOINT = "breakpoint"
    REFINE = "refine"


@dataclass
class Candidate:
    """One evaluated candidate of the search (exact rational stance, fast depth).

    ``source`` is a :class:`Source`; ``limiting`` names the exit that
    limits the fast depth; ``margin`` is set when the drop-off was computed.
    """

    rotation: Any
    piece: int
    t: Any
    sigma_squared: Any
    fast_depth: Any
    source: Source
    limiting: Tuple[Any, ...] = ()
    basket: bool = True
    margin: Any = None
    #: The contour search's certified escape route height (an upper bound of the depth), if any.
    upper: Any = None
    sigma1: Any = None

    def __repr__(self) -> str:
        return (f"Candidate(piece {self.piece}, t={self.t}, sigma^2={short(self.sigma_squared)}, "
                f"fast_depth={short(self.fast_depth)}, {self.source})")


@dataclass
class SelectResult:
    """Result of :func:`select`.

    Attributes
    ----------
    grasps : list of PlannedGrasp
        The chosen grasps (at most ``top``, distinct pieces), certified, deepest first.
    candidates : list of Candidate
        Every candidate evaluated (for plots and audits).
    pieces : int
        Basket pieces searched (all rotations, one of each mirror pair).
    rotations : list
        The rational ``t = tan(theta/2)`` tried (``None``: half turn).
    dropoffs : int
        Drop-off computations made.
    samples, refined : int
        Grid intervals per refined piece, and how many pieces were refined.
    tolerance : Rational
        Spacing (in the piece parameter) down to which breakpoints and maxima were refined.
    search : str
        The honest statement of what was searched.
    proof_seconds : float
        The proofs' shared budget of the call (``0`` without proofs).
    seconds : float
    mode : str
    """

    grasps: List[PlannedGrasp] = field(default_factory=list)
    candidates: List[Candidate] = field(default_factory=list)
    pieces: int = 0
    rotations: List[Any] = field(default_factory=list)
    dropoffs: int = 0
    tolerance: Any = None
    samples: int = 0
    refined: int = 0
    margin: Any = None
    opening: Optional[Tuple[Any, Any]] = None
    search: str = ""
    proof_seconds: float = 0.0
    seconds: float = 0.0
    mode: str = "auto"
    notes: List[str] = field(default_factory=list)

    @property
    def certified(self) -> int:
        """How many chosen grasps have a proved depth (or a proved cage)."""
        return sum(g.depth_status in (DepthStatus.PROVED, DepthStatus.CAGED) for g in self.grasps)

    def __repr__(self) -> str:
        best = f", best {self.grasps[0]!r}" if self.grasps else ""
        return (f"SelectResult({len(self.grasps)} grasps, {len(self.candidates)} candidates on {self.pieces} "
                f"pieces, {self.certified} certified{best})")


def _key(r) -> Tuple[Any, ...]:
    return tuple((str(c.source), getattr(c.stance, "features", None)) for c in (r.limiting or ()))


def _fast(problem, seg: Segment, t, mode: str):
    """One candidate: exact grasp status, and the contour search's depth (and certified upper bound)."""
    sp = stance_problem(problem, seg, t)
    st = api.grasp_status(sp)
    if not st.basket:
        return False, None, (), None
    try:
        r = api.depth(sp, mode=mode, fast=True)
    except ExactGraspError as exc:
        # A stance the contour search does not resolve (a branch point of the contour at the
        # grasp, an undecided float sign): not a candidate, said so in its record.
        return True, None, (("error", type(exc).__name__),), None
    lower, upper = _fast_bounds(r)
    return True, lower, _key(r), upper


def _dropoff(problem, seg: Segment, t, mode):
    d = api.drop_off(stance_problem(problem, seg, t), mode=mode, fast=True)
    return d.sigma1, d.margin


class _Runner:
    """Runs independent engine calls, in this process or in a pool of ``workers`` processes (results pickle).

    With a pool, ``stops`` holds one shared byte per worker slot: a proof started in slot ``i``
    polls ``stops[i]`` (:func:`_prove_by`), so the caller can take a process back from a proof
    that has had its share while others wait (:func:`_prove_side_by_side`).
    """

    def __init__(self, workers: int):
        self.pool = None
        self.stops = None
        self.workers = max(1, workers)
        if workers > 1:
            import multiprocessing
            from concurrent.futures import ProcessPoolExecutor

            self.stops = multiprocessing.RawArray("b", self.workers)
            self.pool = ProcessPoolExecutor(max_workers=workers, initializer=_init_worker,
                                            initargs=(self.stops,))

    def map(self, fn, calls):
        if self.pool is None or len(calls) < 2:
            return [fn(*c) for c in calls]
        return list(self.pool.map(fn, *zip(*calls)))

    def close(self):
        if self.pool is not None:
            self.pool.shutdown()


#: In a pool process: the runner's shared stop bytes (set once, when the process starts).
_STOPS = None


def _init_worker(stops) -> None:
    global _STOPS
    _STOPS = stops


def _stop_requested(slot: int) -> bool:
    return _STOPS[slot] != 0


class _Pose:
    """One pose of the part: its problem, layout segments and the candidates evaluated on them."""

    def __init__(self, rotation, scene, problem, mode):
        self.rotation, self.scene, self.problem, self.mode = rotation, scene, problem, mode
        L = api.layout(problem, mode=mode)
        self.segs = basket_segments(L, problem.shared)
        self.mapping = scene.to_mapping()
        self.mapping.pop("fingers", None)
        self.cands: Dict[int, List[Candidate]] = {}


def _run_batch(runner: _Runner, batch, mode: str) -> None:
    """Evaluate ``[(pose, seg, t, source), ...]`` and record the candidates."""
    seen = set()
    todo = []
    for pose, seg, t, source in batch:
        key = (id(pose), seg.index, t)
        if key in seen or any(c.t == t for c in pose.cands.get(seg.index, [])):
            continue
        seen.add(key)
        todo.append((pose, seg, t, source))
    outs = runner.map(_fast, [(pose.problem, seg, t, mode) for pose, seg, t, _ in todo])
    for (pose, seg, t, source), (basket, d, key, upper) in zip(todo, outs):
        pose.cands.setdefault(seg.index, []).append(
            Candidate(pose.rotation, seg.index, t, seg.sigma2(t), d, source, key, basket, upper=upper))


def _gt(a, b) -> bool:
    if a is None:
        return False
    if b is None:
        return True
    return compare(a, b) > 0


def _best(cs: List[Candidate]) -> Optional[Candidate]:
    best = None
    for c in cs:
        if c.fast_depth is not None and (best is None or _gt(c.fast_depth, best.fast_depth)):
            best = c
    return best


def select(scene, *, opening=None, margin=None, rotations: int = 1, top: int = 5, samples: int = 4,
           tolerance=Rational(1, 16), refine_pieces: Optional[int] = None, mode: str = "auto", prove: bool = True,
           budget_seconds: Optional[float] = None, seconds: float = DEFAULT_SECONDS,
           max_boxes: int = _proved.DEFAULT_MAX_BOXES,
           workers: int = 1) -> SelectResult:
    """The deepest basket grasps found, subject to ``sigma1 - sigma >= margin``, each certified exactly.

    Parameters
    ----------
    scene : Scene, mapping or path
        The part (its fingers are ignored); point fingers.
    opening : "A:B", pair or None
        Only stances with ``A <= sigma <= B``.
    margin : number or None
        Required drop-off margin ``sigma1 - sigma`` (paper section V); ``None``: no constraint.
    rotations : int
        ``K``: the part is also tried at ``K`` exact rational rotations about its centre of
        mass, ``t = tan(theta/2)`` rational near ``theta = 2 pi i / K`` (``1``: the scene's pose).
    top : int
        How many grasps (on distinct pieces) to choose and certify.
    samples : int
        Grid intervals per piece.
    tolerance : number
        Spacing of the piece parameter down to which breakpoints and maxima are refined.
    refine_pieces : int or None
        How many of the best pieces get the grid and the refinement (default ``top``).
    mode, prove, max_boxes
        As for :func:`exactgrasp.depth` (``max_boxes`` per proof).
    budget_seconds : float or None
        The proofs' budget for the **whole call**, shared in ranking order: each grasp's proof
        may use half of what the grasps ranked above it left (the last one all of it); a grasp whose proof
        stops (or never starts) keeps its certified bounds (``depth_status`` ``bracket``,
        ``lower-bound``, ``upper-bound`` or ``not-proved``, ``PlannedGrasp.proved_sides``) and is never called proved.  ``None``
        (default): what the search left of ``seconds``.
    seconds : float
        Time box of the call when ``budget_seconds`` is ``None``: the proofs get
        ``seconds`` minus the time the search and the drop-offs took (nothing when they took
        it all; the search itself is not cut short).
    workers : int
        Processes for the independent engine calls of the search, the drop-offs and the proofs
        (``1``: this process, the proofs one after another in ranking order; more: the proofs
        run side by side, one per process in ranking order, each at most an equal share of the
        processes' remaining time among the proofs not started yet when it starts, and none past
        the call's deadline).

    Returns
    -------
    SelectResult

    Notes
    -----
    The search is the candidate search of the module docstring; ``SelectResult.search``
    states it for each call.  Every reported grasp is a rational basket stance (grasp status
    decided exactly, paper Lemma II.2) with an exact fast depth, drop-off and margin, and its
    depth proved (or its certified bracket when the budget stops the proof).

    Examples
    --------
    >>> from exactgrasp import load_scene
    >>> s = load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]]})
    >>> r = select(s, top=1, prove=False)
    >>> g = r.grasps[0]
    >>> g.features, g.t, g.points
    ((('edge', 0), ('edge', 1)), mpq(7,16), ((mpq(21,32), mpq(-21,32)), (mpq(107,32), mpq(-21,32))))
    >>> r
    SelectResult(1 grasps, 9 candidates on 1 pieces, 0 certified, best PlannedGrasp(e0 / e1, sigma=2.68750, depth<=0.757964 (contour search 0.757964, not proved), margin=0.140927))
    """
    t0 = time.perf_counter()
    scene, problem = part_problem(scene)
    tol = parse_rational(tolerance) if not isinstance(tolerance, type(Rational(0))) else tolerance
    if not 0 < tol < 1:
        raise PlanningError("tolerance: need 0 < tolerance < 1 (a fraction of each piece)", option="tolerance")
    if top < 1 or samples < 1 or rotations < 1:
        raise PlanningError("top, samples and rotations must be at least 1", option="top")
    check_time_box(seconds, optional=False)
    check_budgets(0.0 if budget_seconds is None else budget_seconds, max_boxes)
    M = None if margin is None else (margin if isinstance(margin, type(Rational(0))) else parse_rational(margin))
    A, B = parse_opening(opening) if opening is not None else (None, None)
    res = SelectResult(tolerance=tol, margin=M, opening=None if A is None else (A, B), mode=mode, samples=samples)
    ts = [Rational(0)] if rotations == 1 else rational_rotations(rotations)
    res.rotations = ts
    poses: List[_Pose] = []
    from ..scene import load_scene

    for rt in ts:
        if rt == 0:
            poses.append(_Pose(rt, scene, problem, mode))
        else:
            s2 = load_scene(rotated_mapping(scene, rt))
            poses.append(_Pose(rt, s2, api.problem_of(s2), mode))
    runner = _Runner(workers)
    try:
        _search(res, poses, runner, A, B, samples, tol, top, refine_pieces, mode)
        _choose(res, poses, runner, top, M, mode, prove, budget_seconds, max_boxes, (t0, seconds))
    finally:
        runner.close()
    res.seconds = time.perf_counter() - t0
    return res


def _search(res, poses, runner, A, B, samples, tol, top, refine_pieces, mode) -> None:
    # 1. each piece's ends
    spans: List[Tuple[_Pose, Segment, Any, Any]] = []
    for pose in poses:
        if A is None:
            spans += [(pose, seg, Rational(0), Rational(1)) for seg in pose.segs]
        else:
            by = {s.index: s for s in pose.segs}
            for op in opening_pieces(pose.problem, pose.segs, A, B):
                lo = rational_inside(op.t_from, op.t_from, op.t_to)
                hi = rational_inside(op.t_to, op.t_from, op.t_to)
                if lo is not None and hi is not None and lo <= hi:
                    spans.append((pose, by[op.piece], lo, hi))
    res.pieces = len({(id(p), s.index) for p, s, _, _ in spans})
    first = []
    for pose, seg, lo, hi in spans:
        first += [(pose, seg, t, Source.END) for t in ([lo] if seg.is_point or lo == hi else [lo, hi])]
    _run_batch(runner, first, mode)
    # A piece whose ends are not strict baskets (a vertex contact, a zero multiplier) gets its middle.
    _run_batch(runner, [(pose, seg, (lo + hi) / 2, Source.GRID) for pose, seg, lo, hi in spans
                        if lo != hi and _best(pose.cands.get(seg.index, [])) is None], mode)
    # 2. a grid on the most promising pieces (ranked by their best first candidate)
    ranked = []
    for pose, seg, lo, hi in spans:
        b = _best(pose.cands.get(seg.index, []))
        if b is not None:
            ranked.append((b, pose, seg, lo, hi))
    ranked.sort(key=functools.cmp_to_key(lambda x, y: -compare(x[0].fast_depth, y[0].fast_depth)))
    ngrid = top if refine_pieces is None else refine_pieces
    res.refined = min(ngrid, len(ranked))
    grid = []
    for _, pose, seg, lo, hi in ranked[:ngrid]:
        if not (seg.is_point or lo == hi):
            grid += [(pose, seg, lo + (hi - lo) * Rational(i, samples), Source.GRID) for i in range(1, samples)]
    _run_batch(runner, grid, mode)
    # 3. breakpoints of the limiting exit and the best candidate's neighbourhood, bisected to tol
    active = [(pose, seg, tol * (hi - lo)) for _, pose, seg, lo, hi in ranked[:ngrid] if not (seg.is_point or lo == hi)]
    while True:
        batch = []
        # A breakpoint interval is bisected while one of its ends could still enter the refined
        # set: at least the ngrid-th best piece value so far.  (A pruning of the search, not a
        # bound: the depth between candidates is not bounded either way.)
        bests = sorted((b.fast_depth for b in (_best(pose.cands.get(seg.index, [])) for _, pose, seg, _, _ in ranked)
                        if b is not None), key=functools.cmp_to_key(lambda x, y: -compare(x, y)))
        floor = bests[min(ngrid, len(bests)) - 1] if bests else None
        for pose, seg, step in active:
            work = sorted(pose.cands[seg.index], key=lambda c: c.t)
            for a, b in zip(work, work[1:]):
                if a.limiting != b.limiting and b.t - a.t > step and \
                        (floor is None or any(c.fast_depth is not None and compare(c.fast_depth, floor) >= 0
                                              for c in (a, b))):
                    batch.append((pose, seg, (a.t + b.t) / 2, Source.BREAKPOINT))
            best = _best(work)
            if best is None:
                continue
            i = work.index(best)
            for j in (i - 1, i + 1):
                if 0 <= j < len(work) and abs(work[j].t - best.t) > step:
                    batch.append((pose, seg, (work[j].t + best.t) / 2, Source.REFINE))
        if not batch:
            break
        _run_batch(runner, batch, mode)


def _prove_by(slot: int, wall_deadline: float, problem, seg, t, **kw):
    """One chosen grasp proved in a pool process until the call's deadline (``time.time()``,
    shared by the processes) or until the caller sets this slot's stop byte."""
    budget = max(0.0, wall_deadline - time.time())
    stop = functools.partial(_stop_requested, slot) if _STOPS is not None else None
    g = evaluate(problem, seg, t, prove=budget > 0, dropoff=True, budget_seconds=budget, stop=stop, **kw)
    if budget <= 0:
        g.notes.append(f"not proved: the proofs' budget was spent on the grasps ranked above; {g.proved_sides}")
    return g


def _prove_side_by_side(runner, calls, wall_deadline: float):
    """Prove every ``calls[k]`` on the runner's pool, at most one per process, in ranking order;
    returns the grasps (indexed like ``calls``).

    A proof runs until it ends or the call's deadline, with one exception: while proofs wait for
    a process and none is free, a proof that has used its *share* (when it started, an equal
    share of the processes' remaining time among the proofs not started yet, itself included)
    is stopped and its process goes to the next one.  So a hard proof keeps its process as long
    as the others are served without it (no time is lost to a fixed share ending early), and
    one hard proof does not take the time of every grasp ranked below it.  A stopped proof runs
    again, from the start, once no proof waits, a process is free and the time left is well
    above what it had; the second run replaces the first when it proves.
    """
    from concurrent.futures import FIRST_COMPLETED, wait

    queue = list(range(len(calls)))
    slots = list(range(runner.workers))
    running: Dict[Any, Tuple[int, int, float, float]] = {}  # future -> (k, slot, start, end of share)
    out: Dict[int, Any] = {}
    had: Dict[int, float] = {}
    stopped: List[int] = []
    again = set()
    while queue or running:
        while queue and len(running) < runner.workers:
            k = queue.pop(0)
            now = time.time()
            share = max(0.0, wall_deadline - now) * runner.workers / (len(queue) + 1)
            slot = slots.pop()
            runner.stops[slot] = 0
            problem, seg, t, kw = calls[k]
            running[runner.pool.submit(_prove_by, slot, wall_deadline, problem, seg, t, **kw)] = \
                (k, slot, now, now + share)
        timeout = None
        if queue and len(running) == runner.workers:
            # Wake when the next proof not yet asked to stop reaches the end of its share.
            ends = [end for _, slot, _, end in running.values() if not runner.stops[slot]]
            timeout = max(0.0, min(ends) - time.time()) + 0.01 if ends else None
        done, _ = wait(list(running), timeout=timeout, return_when=FIRST_COMPLETED)
        for f in done:
            k, slot, start, _ = running.pop(f)
            slots.append(slot)
            g = f.result()
            had[k] = time.time() - start
            if k not in out:
                out[k] = g
            elif g.depth_status in (DepthStatus.PROVED, DepthStatus.CAGED):
                g.notes.append("proved on a second run, with the time the other proofs left")
                out[k] = g
            if g.proof_budget == "stopped":
                g.notes.append("its process was taken back after its share of the proofs' time, for the "
                               "grasps waiting behind it")
                if k not in again:
                    stopped.append(k)
        now = time.time()
        if queue and len(running) == runner.workers:
            over = [(end, slot) for _, slot, _, end in running.values() if end <= now and not runner.stops[slot]]
            if over:
                runner.stops[min(over)[1]] = 1
        if not queue and len(running) < runner.workers:
            left = wall_deadline - now
            for k in [k for k in stopped if left > 1.25 * had[k]]:
                queue.append(k)
                again.add(k)
            stopped = []
    return [out.get(k) for k in range(len(calls))]


def _choose(res, poses, runner, top, M, mode, prove, budget_seconds, max_boxes, box) -> None:
    for pose in poses:
        for cs in pose.cands.values():
            res.candidates.extend(cs)
    # Ranked by the contour search's value; the margin is computed in that order, a few at a time.
    order = sorted([(c, pose) for pose in poses for cs in pose.cands.values() for c in cs if c.fast_depth is not None],
                   key=functools.cmp_to_key(lambda x, y: -compare(x[0].fast_depth, y[0].fast_depth)))
    chosen: List[Tuple[Candidate, _Pose, Segment]] = []
    taken = set()
    i = 0
    while len(chosen) < top and i < len(order):
        batch = []
        picked = set()
        while i < len(order) and len(batch) < max(1, top - len(chosen)):
            c, pose = order[i]
            i += 1
            key = (id(pose), c.piece)
            if key in taken or key in picked:
                continue
            picked.add(key)
            batch.append((c, pose, next(s for s in pose.segs if s.index == c.piece)))
        drops = runner.map(_dropoff, [(pose.problem, seg, c.t, mode) for c, pose, seg in batch])
        res.dropoffs += len(batch)
        for (c, pose, seg), (s1, m) in zip(batch, drops):
            c.sigma1, c.margin = s1, m
            if len(chosen) >= top or (M is not None and (m is None or compare(m, M) < 0)):
                continue
            taken.add((id(pose), c.piece))
            chosen.append((c, pose, seg))
    # The proofs run in ranking order on one shared budget: each may use half of what the grasps
    # ranked above it left (the last all of it); when it is spent the rest keep their certified
    # bounds (no proof started).
    if budget_seconds is None:
        budget_seconds = max(0.0, box[0] + box[1] - time.perf_counter())
        whose = f"what the search left of the call's {box[1]:g} s"
    else:
        whose = f"{budget_seconds:g} s for the call"
    deadline = time.monotonic() + budget_seconds
    gs = []
    if prove and runner.pool is not None and len(chosen) > 1 and budget_seconds > 0:
        wall_deadline = time.time() + budget_seconds
        calls = [(pose.problem, seg, c.t, dict(rotation=pose.rotation, mode=mode, max_boxes=max_boxes,
                                                scene_mapping=pose.mapping, known_fast=(c.fast_depth, c.upper),
                                                known_dropoff=(c.sigma1, c.margin)))
                 for c, pose, seg in chosen]
        gs = _prove_side_by_side(runner, calls, wall_deadline)
        chosen = []
    for i, (c, pose, seg) in enumerate(chosen):
        left = deadline - time.monotonic()
        run_proof = prove and left > 0
        share = proof_share(left, i, len(chosen))
        g = evaluate(pose.problem, seg, c.t, rotation=pose.rotation, mode=mode, prove=run_proof, dropoff=True,
                     budget_seconds=max(share, 0.0), max_boxes=max_boxes, scene_mapping=pose.mapping,
                     known_fast=(c.fast_depth, c.upper), known_dropoff=(c.sigma1, c.margin))
        if prove and not run_proof:
            g.notes.append(f"not proved: the proofs' budget ({whose}: {budget_seconds:.3g} s) was spent "
                           f"{'on the grasps ranked above' if gs else 'by the search'}; {g.proved_sides}")
        gs.append(g)
    res.proof_seconds = budget_seconds if prove else 0.0
    from .place import _ordered

    res.grasps = _ordered(gs)
    nrot = len(res.rotations)
    M_text = f" >= {M}" if M is not None else ""
    proved = sum(g.depth_status in (DepthStatus.PROVED, DepthStatus.CAGED) for g in res.grasps)
    how = (f"proved side by side on {runner.workers} processes ({res.proof_seconds:.3g} s each), none past "
           "the deadline; a proof past its equal share of the processes' remaining time gives its process "
           "up while others wait"
           if prove and runner.pool is not None and len(res.grasps) > 1 else
           f"proved in ranking order on a shared {res.proof_seconds:.3g} s budget")
    proofs = (f"{how} ({proved} of {len(res.grasps)} proved, the others reported by their certified "
              "bounds)") if prove else \
        "not proved (the contour search's value, its certified escape route as an upper bound)"
    res.search = (f"{len(res.candidates)} exact rational candidates on {res.pieces} basket pieces"
                  f"{f' at {nrot} rational rotations' if nrot > 1 else ''}: each piece's two ends; on the "
                  f"{res.refined} pieces best so far a grid of {res.samples} intervals, then breakpoints of the "
                  f"limiting exit (next to a value that could enter the refined set) and the best candidate's "
                  f"neighbours bisected to {res.tolerance} of the piece; ranked "
                  f"by the contour search's depth (a ranking value, not a certified bound); {res.dropoffs} drop-offs for the margin"
                  f"{M_text}; the chosen {len(res.grasps)} {proofs}. Pieces whose ends rank "
                  f"lower are not refined, and between candidates the depth is not bounded: the best grasp is the "
                  f"best candidate, not a proved optimum")
    if len(res.grasps) < top:
        res.notes.append(f"only {len(res.grasps)} basket pieces have a candidate meeting the constraints")
