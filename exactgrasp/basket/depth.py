"""Basket depth, exactly (paper section III, Theorem 1, extended to escape).

The depth of a basket grasp is the least rise of the centre of mass that lets
the part *escape* the fingers.  Theorem 1 gives the first *puncture* of the
basket's cavity: ``min{h-, h+, h_1, h_2} - h_0``, where ``h-, h+`` are the
heights of the first two-finger equilibria met along both directions of the
basket's sigma0-contour (local maxima of the height there) and ``h_i`` the
lowest single-finger saddle of finger ``i`` on the boundary it sweeps along
that contour piece.  When that puncture opens into *another basket* (the part
rolls over a maximum of the contour into a neighbouring local minimum), the
part has not escaped; so exactgrasp continues as a minimax (Dijkstra) search
over the baskets strung along the same sigma0-contour: from each basket the
exits are its two contour barriers and its single-finger saddles; going over
a contour barrier leads down the contour to the next basket, or to escape when
the contour's next minimum is not held by compressive forces.  The escape
height is the smallest possible maximum along such a chain.  Both numbers are
reported: ``depth`` (escape) and ``first_puncture`` (Theorem 1); they agree
whenever the first puncture lets the part fall.

Choices the paper leaves open, all made so a depth is never over-stated:

* Strict local minima passed while climbing to a barrier belong to the same
  basin; stationary points without compressive multipliers are not
  equilibria; a minimum of that kind (the part leaves the two-finger stratum)
  and a degenerate (neutral) barrier count as escape.
* Single-finger saddles are exits to escape, also *hanging* ones (centre of
  mass below the contact, the finger under an overhang as inside an upturned
  cup), although going over those the part may swing on the finger into a
  concave corner and hang there, still caught: the depth is then a lower
  bound (the search does not follow the single-finger stratum).  The swept boundary of finger
  ``i`` is the set of contacts it actually visits along the contour piece (a
  superset of ``[s_i-, s_i+]`` when the contact moves back and forth).
* A single-finger stance counts only if the other finger is outside the part
  at that pose (a configuration of the free space) and it lies above the basket.
"""
from __future__ import annotations

import heapq
from dataclasses import dataclass, field
from enum import StrEnum
from itertools import count
from typing import Any, Dict, Iterator, List, Optional, Tuple

import gmpy2

from ..contact.arc import M_POLY
from ..contact.contour import ContourPoint, ContourStance, ContourTracer, Segment, Trace, _t_from_rotation
from ..errors import NotAGraspError
from ..geometry.problem import Problem
from ..numbers import Algebraic, Rational
from ..numbers._dball import dcmp
from ..numbers.ball import Ball, double_ball, quadratic_root_dballs
from ..numbers.doubles import to_double
from ..numbers.field import current
from ..numbers.kernel import OrderKey, compare, quadratic_roots, sqrt, to_algebraic
from ..numbers.upoly import pscale, psub
from ..statics.grasp import GraspStatus, grasp_status
from ._gc import collector_paused
from .escape import certify_exit
from .single import SingleStance, single_finger_stances, stance_geometry


class CandidateSource(StrEnum):
    """Where an exit of a basket comes from: a contour direction, or one finger alone."""

    CONTOUR_MINUS = "contour-"
    CONTOUR_PLUS = "contour+"
    FINGER1 = "finger1"
    FINGER2 = "finger2"

    @property
    def is_contour(self) -> bool:
        return self in (CandidateSource.CONTOUR_MINUS, CandidateSource.CONTOUR_PLUS)

    @property
    def direction(self) -> str:
        """``"-"`` or ``"+"`` for a contour exit."""
        return self.value[-1]

    @property
    def finger(self) -> int:
        """1 or 2 for a single-finger exit."""
        return int(self.value[-1])

    @staticmethod
    def contour(label: str) -> "CandidateSource":
        return CandidateSource("contour" + label)

    @staticmethod
    def single(finger_index: int) -> "CandidateSource":
        return CandidateSource(f"finger{finger_index + 1}")


@dataclass
class Candidate:
    """An exit of a basket: a contour barrier or a single-finger saddle."""

    source: CandidateSource
    height: Any
    stance: Any


@dataclass
class DepthResult:
    """Result of :func:`depth`.

    Attributes
    ----------
    basket : bool
        False when the fingers do not form a basket grasp (then ``reason`` says why).
    depth : exact number or None
        ``min(candidates) - h0``.
    sigma0 : Algebraic
        Inter-finger distance.
    h0 : Rational
        Centre-of-mass height at the grasp.
    traces : list of Trace
        The contour followed in the two directions (``-`` and ``+``).
    single : list of SingleStance
        Every single-finger saddle considered, with ``free`` and ``swept`` flags.
    candidates : list of Candidate
        Heights that entered the minimum.
    limiting : list of Candidate
        The exit(s) whose height is the escape level (the highest point of
        the best escape route; several on exact ties).
    first_puncture : exact number
        Theorem 1's value ``min{h-, h+, h_1, h_2} - h_0`` (relative height).
    path : list
        The best escape route in order: the barriers crossed (contour stances or a
        single-finger saddle), the baskets between them, and the final exit (the
        last barrier, or the contour minimum where the part leaves the
        two-finger stratum).
    baskets : list
        Every basket visited by the search besides the grasp's own.
    escape_certified : bool or None
        Whether the escape route at the reported level is certified (:mod:`exactgrasp.basket.escape`):
        ``True`` -- the part slides off level and falls there, so the contour search's value is
        an upper bound of the escape height; ``False`` -- no limiting exit passes the test (the
        part may be caught again past it); ``None`` -- not decided (float mode, or no exit).
        Neither makes the contour search's value a lower bound: the escape can pass a saddle
        on another component of the two-contact set, below it (``proofs/escape_critical_values.md``
        §6); only the proof (``escape``) certifies the lower side.
    depth_upper_bound : exact number or None
        Height above ``h0`` of the lowest route that ends in a certified escape (an upper
        bound of the escape height; equal to ``depth`` when ``escape_certified``).
    fast_depth : exact number or None
        The escape level of the contour search above (what ``depth`` is with ``fast=True``;
        not a certified bound by itself, see ``escape_certified``).
    escape : EscapeProof or None
        The proved escape (:mod:`exactgrasp.basket.proved`): the true depth exactly with a
        two-sided certificate, or the certified bracket when a budget stopped it; ``None``
        for the fast search alone.
    caged : bool
        No collision-free path frees the part (proved by ``escape``).
    mode, filter : str, dict
        The number field and how its predicates were decided.
    reduction : object or None
        How the problem was made from the user's fingers (set by the front door).
    """

    basket: bool
    reason: str
    grasp: GraspStatus
    depth: Any = None
    sigma0: Any = None
    h0: Any = None
    traces: List[Trace] = field(default_factory=list)
    single: List[Tuple[SingleStance, bool]] = field(default_factory=list)
    candidates: List[Candidate] = field(default_factory=list)
    limiting: List[Candidate] = field(default_factory=list)
    first_puncture: Any = None
    first_puncture_stance: Optional[Candidate] = None
    path: List[Any] = field(default_factory=list)
    baskets: List[Any] = field(default_factory=list)
    escape_certified: Optional[bool] = None
    depth_upper_bound: Any = None
    explored: List[Segment] = field(default_factory=list)
    notes: List[str] = field(default_factory=list)
    tracer: Any = None
    fast_depth: Any = None
    escape: Any = None
    caged: bool = False
    mode: str = "exact"
    filter: Dict[str, int] = field(default_factory=dict)
    reduction: Any = None

    def __repr__(self) -> str:
        # The full record (traces, tracer, proof tree) runs to tens of kilobytes: the headline only.
        def d(x):
            return "None" if x is None else x.to_decimal(6) if hasattr(x, "to_decimal") else str(x)

        if not self.basket:
            return f"DepthResult(basket=False, reason={self.reason!r})"
        esc = self.escape
        if esc is None:
            proof = ""
        elif self.caged or esc.certified:
            proof = ", caged" if self.caged else ", proved"
        else:
            lo, hi = ("?" if v is None else d(v) for v in esc.relative_bracket)
            proof = f", bracket=({lo}, {hi}]"
        return (f"DepthResult(depth={d(self.depth)}, fast_depth={d(self.fast_depth)}, sigma0={d(self.sigma0)}"
                f"{proof}, mode={self.mode!r})")


def swept(tracer: ContourTracer, segments: List[Segment], finger: int, edge: int, u: Any,
          by_edge: Optional[Dict[int, List[Segment]]] = None) -> bool:
    """Whether finger ``finger`` visits contact ``(edge, u)`` along the given contour segments.

    ``by_edge``: the same segments grouped by finger ``finger``'s edge (:func:`segments_by_edge`),
    so that only the segments on the contact's edge are examined.
    """
    n = tracer.polygon_of(finger).n
    targets = [(edge % n, u)]
    if u == 0:
        targets.append(((edge - 1) % n, Rational(1)))
    if by_edge is not None:
        return any(_segment_visits(tracer, seg, finger, tu) for te, tu in targets for seg in by_edge.get(te, ()))
    for seg in segments:
        e = seg.j if finger == 0 else seg.k
        for te, tu in targets:
            if e % n == te and _segment_visits(tracer, seg, finger, tu):
                return True
    return False


def segments_by_edge(tracer: ContourTracer, segments: List[Segment], finger: int) -> Dict[int, List[Segment]]:
    """The segments grouped by the edge finger ``finger`` is on (in their order)."""
    n = tracer.polygon_of(finger).n
    out: Dict[int, List[Segment]] = {}
    for seg in segments:
        out.setdefault((seg.j if finger == 0 else seg.k) % n, []).append(seg)
    return out


def _segment_visits(tracer: ContourTracer, seg: Segment, finger: int, u: Any) -> bool:
    ua = seg.start.contact(finger)[1]
    ub = seg.end.contact(finger)[1]
    if compare(ua, u) == 0 or compare(ub, u) == 0:
        return True
    if seg.kind == "line":
        return (compare(ua, u) < 0) != (compare(ub, u) < 0)
    a = tracer.arc(seg.j, seg.k)
    f = psub(a.N1 if finger == 0 else a.N2, pscale(u * a.D, M_POLY))
    lo, hi = (seg.t_start, seg.t_end) if seg.direction > 0 else (seg.t_end, seg.t_start)
    got = _visits_doubles(f, lo, hi)
    if got is not None:
        return got
    for r, _ in quadratic_roots(f):
        if compare(r, lo) >= 0 and compare(r, hi) <= 0:
            return True
    return False



def _visits_doubles(f, lo: Any, hi: Any) -> Optional[bool]:
    """Whether the rational quadratic ``f`` has a root in ``[lo, hi]``, decided on double balls
    (the roots' and the ends'), or ``None``: two irrational roots (a rational discriminant
    that is not a square) each certainly inside or outside.  Anything else -- a rational or
    double root, a degree below 2, ends without double balls -- is left to the exact test."""
    if not current().builds_balls or len(f) != 3 or not all(type(c) is _MPQ for c in f):
        return None
    c, b, a = f
    if a == 0 or c == 0:
        return None
    disc = b * b - 4 * a * c
    if disc < 0:
        return False
    if disc == 0 or (gmpy2.is_square(disc.numerator) and gmpy2.is_square(disc.denominator)):
        return None
    rs = quadratic_root_dballs(c, b, a, disc)
    dl, dh = double_ball(lo), double_ball(hi)
    if rs is None or dl is None or dh is None:
        return None
    for rb in rs:
        above, below = dcmp(rb, dl), dcmp(rb, dh)
        if above is None or below is None:
            return None
        if above > 0 and below < 0:
            return True
    return False


_MPQ = type(Rational(0))


@dataclass
class _Exit:
    """An exit of a basin waiting in the search's heap.

    ``kind`` is ``"saddle"`` (over a contour maximum: the walk ``walk`` continues down the
    other side) or ``"escape"``; ``argmax`` the candidate whose height is the route's level so
    far; ``route`` the stances passed from the grasp.
    """

    kind: str
    argmax: Optional[Candidate]
    stance: Any
    walk: Optional[Iterator]
    label: str
    depth_index: int
    route: Tuple[Any, ...]


class _Queued:
    """A heap entry: an exit at its route level.

    Ordered by the level alone (exact comparison): exactly tied levels pop in the heap's
    own order, which is deterministic for a given sequence of pushes.
    """

    __slots__ = ("level", "tick", "exit")

    def __init__(self, level: Any, tick: int, exit_: _Exit) -> None:
        self.level, self.tick, self.exit = level, tick, exit_

    def __lt__(self, other: "_Queued") -> bool:
        return compare(self.level, other.level) < 0


def _climb(gen, segs: List[Segment], passed: Optional[List[ContourStance]] = None):
    """Consume a walk up to its next exit: a barrier, a minimum that leaves the stratum, or the end.

    Returns ``(kind, stance, path_max_stance)`` with kind ``"saddle"``,
    ``"escape"`` or ``"end"``; feasible minima and infeasible maxima passed are
    part of the same basin (and are appended to ``passed``).
    """
    top = None
    for what, item in gen:
        if what == "segment":
            segs.append(item)
            continue
        st: ContourStance = item
        if st.is_saddle:
            return "saddle", st, top
        if not st.feasible and st.role == "min":
            return "escape", st, top
        if passed is not None:
            passed.append(st)
        if not st.feasible and st.role == "max" and (top is None or compare(st.height, top.height) > 0):
            top = st
    return "end", None, top


def _descend(gen, segs: List[Segment]):
    """Consume a walk down from a barrier to the basin it opens into."""
    for what, item in gen:
        if what == "segment":
            segs.append(item)
            continue
        st: ContourStance = item
        if st.is_basket:
            return "basket", st
        if st.role == "min" or st.is_saddle:
            return "escape", st
    return "end", None


def start_walks(tracer: ContourTracer, scene):
    """Two walks of the sigma0-contour away from the scene's grasp point."""
    c1, c2 = scene.fingers
    start = ContourPoint((c1.edge, c1.u), (c2.edge, c2.u), Rational(1), Rational(0))
    if not c1.is_vertex and not c2.is_vertex:
        j, k = c1.edge, c2.edge
        if tracer.is_linear(j, k):
            raise NotAGraspError("the grasp point lies on a linear contour segment (parallel edges)",
                                 edges=(j, k))
        a = tracer.arc(j, k)
        t0 = _t_from_rotation(a.chart, Rational(1), Rational(0))
        return [(label, tracer.walk(j, k, d, t0, start, start, (j, k, t0))) for label, d in (("-", -1), ("+", 1))]
    entries = tracer.entries(start)
    if not entries and c1.is_vertex and c2.is_vertex:
        # Both fingers in vertex corners where sigma has a strict local extremum: the
        # sigma0-contour is this single point and the part cannot move keeping both contacts.
        return []
    if len(entries) != 2:
        raise NotAGraspError(f"the sigma0-contour does not pass regularly through the grasp point "
                             f"({len(entries)} branches leave it)", branches=len(entries))
    out = []
    for label, (j, k, d, t, (u1, u2)) in zip(("-", "+"), entries):
        pt = ContourPoint((j, u1), (k, u2), start.c, start.s)
        out.append((label, tracer.walk(j, k, d, t, pt, start)))
    return out




class _EscapeSearch:
    """The minimax search of the module docstring, in named steps.

    :meth:`expand` lists the exits of one basin (its contour barriers and swept
    single-finger saddles), :meth:`run` pops exits in order of their route level and either
    certifies an escape (:meth:`_escape`) or goes over a barrier to the next basin
    (:meth:`_over_barrier`), and :meth:`finish` turns the outcome into the result's numbers.
    """

    def __init__(self, problem: Problem, res: DepthResult) -> None:
        self.problem, self.res = problem, res
        self.tracer: ContourTracer = res.tracer
        self.h0 = res.h0
        P1, P2 = problem.polygons
        b = problem.center_of_mass
        x1, x2 = problem.finger_points
        # Finger i alone on its own polygon; the other finger must be clear of the other one.
        # Both fingers on one polygon: the stances' geometry (which features, where, how far the
        # centre of mass rises) does not depend on the finger, only their heights and poses do.
        shared = stance_geometry(P1, b) if P1 is P2 else None
        self.singles = [(i, st) for i, (Pi, Po, xi, xo) in enumerate(((P1, P2, x1, x2), (P2, P1, x2, x1)))
                        for st in single_finger_stances(Pi, b, xi, xo, i, Po, shared)]
        self.heap: List[_Queued] = []
        self.tick = count()
        self.visited: List[Optional[ContourPoint]] = [None]
        c1, c2 = problem.fingers
        self.start_vertices = {0: c1.edge if c1.is_vertex else None, 1: c2.edge if c2.is_vertex else None}
        self.escape_level: Any = None  # the lowest exit: the reported depth (never over-stated)
        self.upper: Any = None  # the lowest exit whose escape route is certified: an upper bound

    # -- basins -------------------------------------------------------------------------
    def push(self, level: Any, exit_: _Exit) -> None:
        heapq.heappush(self.heap, _Queued(level, next(self.tick), exit_))

    def at_start(self, i: int, st: SingleStance) -> bool:
        """A single-finger stance whose contact is the grasp contact of its finger (isolated contour)."""
        v = self.start_vertices[i]
        if v is None:
            return False
        if st.kind == "vertex":
            return st.feature == v
        n = self.problem.polygons[i].n
        return (st.feature == v and st.u == 0) or ((st.feature + 1) % n == v and st.u == 1)

    def expand(self, level: Any, argmax: Optional[Candidate], basin_pt: Optional[ContourStance], walks,
               back_segs: List[Segment], depth_index: int, route: Tuple[Any, ...] = ()) -> None:
        """Exits of one basin: its contour barriers (one per walk) and single-finger saddles."""
        res, tracer = self.res, self.tracer
        isolated = depth_index == 0 and not walks
        segs = list(back_segs)
        exits = []
        for label, gen in walks:
            part: List[Segment] = []
            passed: List[ContourStance] = []
            kind, st, top = _climb(gen, part, passed)
            segs.extend(part)
            if depth_index == 0:
                res.traces.append(Trace(label, part, passed, st if kind == "saddle" else None, kind == "end"))
            if kind == "end":
                continue
            bar = st if top is None or compare(st.height, top.height) >= 0 else top
            passed_route = (bar, st) if bar is not st else (st,)
            exits.append((Candidate(CandidateSource.contour(label), bar.height, bar), kind, st, gen, label,
                          passed_route))
        basin_h = self.h0 if depth_index == 0 else basin_pt.height
        closed = depth_index == 0 and any(t.closed for t in res.traces)
        by_edge = {i: segments_by_edge(tracer, segs, i) for i in (0, 1)}
        for i, st in self.singles:
            sw = closed or (self.at_start(i, st) if isolated else swept(tracer, segs, i, st.feature, st.u, by_edge[i]))
            if depth_index == 0:
                res.single.append((st, sw))
            if sw and compare(st.height, basin_h) > 0 and st.free:
                exits.append((Candidate(CandidateSource.single(i), st.height, st), "escape", st, None, "", (st,)))
        res.explored.extend(segs)
        for cand, kind, st, gen, label, passed_route in exits:
            if depth_index == 0:
                res.candidates.append(cand)
            new_arg, new_level = argmax, level
            if compare(cand.height, level) > 0:
                new_level, new_arg = cand.height, cand
            if kind == "saddle" and st.role == "max":
                self.push(new_level, _Exit("saddle", new_arg, st, gen, label, depth_index, route + passed_route))
            else:
                self.push(new_level, _Exit("escape", new_arg, st, None, label, depth_index, route + passed_route))

    def first_puncture(self) -> None:
        """Theorem 1's value: the lowest exit of the grasp's own basin."""
        res = self.res
        if res.candidates:
            best = min(res.candidates, key=lambda c: OrderKey(c.height))
            res.first_puncture = to_algebraic(best.height) - self.h0
            res.first_puncture_stance = best
        for tr in res.traces:
            if tr.closed:
                res.notes.append(f"the sigma0-contour closes on itself in direction {tr.label} "
                                 "without a barrier")

    # -- the search ---------------------------------------------------------------------
    def run(self) -> None:
        res = self.res
        while self.heap:
            q = heapq.heappop(self.heap)
            level, ex = q.level, q.exit
            if self.escape_level is not None and compare(level, self.escape_level) > 0:
                # Past the escape level only to bound an uncertified escape from above.
                if res.escape_certified is not False or (self.upper is not None and compare(level, self.upper) > 0):
                    break
            if ex.kind == "escape":
                self._escape(level, ex)
                continue
            if self.escape_level is not None and res.escape_certified is not False:
                continue  # a barrier at the escape level leads no lower
            self._over_barrier(level, ex)

    def _escape(self, level: Any, ex: _Exit) -> None:
        res = self.res
        # Certified only while it can still matter: before the first exit, and at ties or
        # above until a certified route has been found.
        decided = self.escape_level is not None and (res.escape_certified is True or self.upper is not None)
        ok = None if decided else certify_exit(self.tracer, ex.stance)
        if self.escape_level is None:
            self.escape_level = level
            res.limiting = [ex.argmax] if ex.argmax is not None else []
            res.path = list(ex.route)
            res.escape_certified = ok
        elif compare(level, self.escape_level) == 0:
            if ex.argmax is not None and all(ex.argmax is not c for c in res.limiting):
                res.limiting.append(ex.argmax)
            if ok or (ok is None and res.escape_certified is False):
                res.escape_certified = ok
        if ok and self.upper is None:
            self.upper = level

    def _over_barrier(self, level: Any, ex: _Exit) -> None:
        """Over a contour barrier: down the contour to the next basin."""
        res, tracer = self.res, self.tracer
        segs: List[Segment] = []
        what, nxt = _descend(ex.walk, segs)
        res.explored.extend(segs)
        if what == "escape":
            self.push(level, _Exit("escape", ex.argmax, nxt, None, ex.label, ex.depth_index, ex.route + (nxt,)))
            return
        if what == "end" or any(v is not None and tracer._same_point(v, nxt.point) for v in self.visited):
            return
        self.visited.append(nxt.point)
        res.baskets.append(nxt)
        self.expand(level, ex.argmax, nxt, [(ex.label, ex.walk)], segs, ex.depth_index + 1, ex.route + (nxt,))

    # -- the result ---------------------------------------------------------------------
    def finish(self) -> None:
        res, h0 = self.res, self.h0
        escape_level = self.escape_level
        if escape_level is None:
            if res.first_puncture_stance is None:
                res.notes.append("no stance bounds the basket's cavity: the depth is not determined")
                return
            # Every barrier on the contour leads back into visited baskets and no single-finger
            # exit is swept: the search cannot see where the part leaves.  Theorem 1's first
            # puncture is reported (the paper's value); it is not a certified bound either way.
            res.notes.append("the escape search found no route out along the sigma0-contour; the depth "
                             "reported is Theorem 1's first puncture (the paper's value, not a certified bound)")
            escape_level = res.first_puncture_stance.height
            res.limiting = [res.first_puncture_stance]
            res.path = [res.first_puncture_stance.stance]
        res.depth = to_algebraic(escape_level) - h0
        upper = self.upper
        if upper is not None:
            res.depth_upper_bound = res.depth if upper is escape_level or compare(upper, escape_level) == 0 \
                else to_algebraic(upper) - h0
        if res.escape_certified is False:
            res.notes.append("the limiting exit leaves the two-finger stratum where the part cannot be shown to "
                             "slide off level and fall free: it may be caught again (hanging on one finger, or "
                             "landing on the other), so the escape height may be higher; it may also be lower (a "
                             "saddle the contour search does not see): no side is certified"
                             + ("" if res.depth_upper_bound is None else
                                f"; a certified escape route exists {to_double(_shown(res.depth_upper_bound)):.6g} above the grasp"))
        if res.first_puncture_stance is not None and escape_level is res.first_puncture_stance.height:
            res.depth = res.first_puncture  # the same stance: the same number, no comparison needed
        elif compare(res.depth, res.first_puncture) != 0:
            res.notes.append("the first puncture (Theorem 1) opens into another basket; the depth is the "
                             "height at which the part can escape from there")


def _shown(x: Any) -> Any:
    """What a note prints of a number: a ball's exact value when it has one (its enclosure can be
    wide, and its midpoint then far from the number: the same note in both modes), else ``x``."""
    return x.exact() if type(x) is Ball and x.has_exact else x


def depth(problem: Problem) -> DepthResult:
    """Exact depth of the basket grasp formed by the problem's fingers (the fast escape search).

    Parameters
    ----------
    problem : Problem
        With two fingers; the public entry point :func:`exactgrasp.depth` builds it.

    Returns
    -------
    DepthResult
        ``basket=False`` with the layout's reason when the fingers do not form
        a basket grasp; otherwise the escape depth of the contour search (see the module
        docstring), Theorem 1's first puncture, and the stances behind them.

    Notes
    -----
    Paper section III, Theorem 1 and Eq. (1), extended to escape as described
    in this module's docstring; the contour polynomials are checked in
    ``proofs/proof_contour_equilibrium.py`` and the single-finger saddles in
    ``proofs/proof_single_finger.py``.

    Examples
    --------
    >>> from exactgrasp import load_scene
    >>> from exactgrasp.geometry.problem import Problem
    >>> s = load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
    ...                 "fingers": [["1", "-1"], ["3", "-1"]]})
    >>> r = depth(Problem.of_points(s))
    >>> r.basket, r.depth.to_decimal(10)
    (True, '0.4142135624')
    """
    # Tens of thousands of small objects per call (balls, contour points, segments, the
    # rectangles' coefficient lists), nearly all alive until it returns: 5-8 % of a 128-edge
    # convex walk went to the cyclic collector.
    with collector_paused():
        return _depth(problem)


def _depth(problem: Problem) -> DepthResult:
    """:func:`depth` with the cyclic collector paused."""
    status = grasp_status(problem)
    if not status.basket:
        return DepthResult(False, status.reason, status)
    P1, P2 = problem.polygons
    b = problem.center_of_mass
    x1, x2 = problem.finger_points
    tracer = ContourTracer(P1, b, x1, x2, P2)
    res = DepthResult(True, status.reason, status, sigma0=sqrt(problem.sigma0_squared, Algebraic), h0=b[1],
                      tracer=tracer)
    search = _EscapeSearch(problem, res)
    walks = start_walks(tracer, problem)
    if not walks:
        res.notes.append("the sigma0-contour through the grasp is a single point (both fingers in vertex "
                         "corners at a strict extremum of sigma): only single-finger exits at the grasp "
                         "contacts bound the cavity")
    search.expand(res.h0, None, None, walks, [], 0)
    search.first_puncture()
    search.run()
    search.finish()
    res.fast_depth = res.depth
    return res
