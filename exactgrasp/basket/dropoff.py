"""Drop-off: the critical finger opening ``sigma1`` and the safety margin (paper section V).

The fingers open along their fixed line.  In contact space the drop-off is
the lowest saddle of ``sigma(s1, s2)`` met by *water filling* from the basket:
the region ``W_c`` = component of ``{sigma0 <= sigma <= c}`` that contains the
basket's sigma0-contour grows with ``c`` until it first contains a saddle.

Exact method (an exact version of Allen's contact-space search):

* In every rectangle ``sigma^2`` is a convex quadratic, so ``{sigma <= c}`` is
  convex there and every component of ``{sigma0 <= sigma <= c}`` inside a
  rectangle reaches the rectangle's boundary.  Going around the boundary loop
  of a rectangle, the parts where ``sigma >= sigma0`` form *pieces*; within a
  rectangle all points of one piece with ``sigma <= c`` are connected (the
  ``c``-level chords bridge the parts above ``c``), and pieces are never
  connected inside the rectangle (a low arc ``sigma < sigma0`` separates
  them).  Hence the connectivity of ``W_c`` is that of a union-find over
  pieces, merged along shared bounding-line intervals at the exact value
  ``min sigma^2`` over the shared set (the pieces meeting at a high rectangle corner
  share the high intervals through it, so corners need no merge of their own).
* Saddles of ``sigma`` (frictionless antipodal equilibrium grasps) are:
  vertex-edge points at the foot of the perpendicular where moving the
  vertex finger onto either adjacent edge decreases ``sigma`` (at most one per
  bounding-line segment); corner points where both moves of one finger
  decrease and both moves of the other increase ``sigma`` (convex vertex
  against concave vertex); and, for parallel edge pairs, the degenerate
  segment of antipodal grasps across the two edges whose both ends descend
  (a part with parallel sides slipping through at its width).
* The part can also *roll over* the fingers at the grasp opening: a non-convex
  part's (or, in some orientations, a convex part's) own sigma0-contour can reach
  pairs on one hull edge with the part on the gravity side, touching the bar along
  that edge.  That is not slipping *between* the fingers (no saddle of sigma is
  crossed; the issue's convex law sigma1 = minimum width rules it out), so it is not
  a drop-off event here; the depth, not the opening, governs it.
* A saddle lying in another component of ``{sigma0 <= sigma <= c}`` is met only
  when that component merges with the basket's, at the merge level ``L`` above the
  saddle's own value; then ``sigma1 = sqrt(L)`` and the saddle records
  ``reached_at = L`` (the certificate states both values).
* Every event value is a rational ``sigma^2``; events are processed in exact
  order, merges before saddles on ties.  ``sigma1`` is the first saddle that
  touches the basket's class; saddles tied at that value are all reported.

``proofs/proof_sigma_critical.py`` derives the critical points.  Zero-slope
(degenerate) vertex configurations other than the parallel-edge segments are
treated as regular points.
"""
from __future__ import annotations

import heapq
from dataclasses import dataclass, field
from itertools import count
from typing import Any, Dict, List, Optional, Tuple

from ..contact.contour import ContourPoint, ContourTracer, _t_from_rotation
from ..geometry.polygon import Polygon
from ..geometry.problem import Problem
from ..geometry.vector import Vec, cross, dot, norm2, sub
from ..mechanics.kinds import StanceKind
from ..numbers import Algebraic, Rational
from ..numbers.kernel import compare, equal, sign, sqrt
from ..statics.grasp import GraspStatus, grasp_status
from ._gc import collector_paused
from .sigma_space import _PATTERNS, ContactSpaceSigma

PieceId = Tuple[int, int, int]  # (j, k, index of the piece in rectangle (j, k))
_MPQ = type(Rational(0))


@dataclass
class Saddle:
    """A saddle of sigma: the frictionless antipodal grasp where the part drops through."""

    kind: StanceKind
    features: Tuple[Tuple[str, int], Tuple[str, int]]
    sigma2: Rational
    contacts: Tuple[Tuple[int, Any], Tuple[int, Any]]  # (edge, u) of finger 1 and finger 2
    pieces: List[PieceId] = field(default_factory=list)
    segment: Optional[Tuple[Tuple[Any, Any], Tuple[Any, Any]]] = None  # parallel case: (u1, u2) ends
    #: sigma^2 at which the flooded region first contains the saddle, when that is above
    #: the saddle's own value (it lay in another component until a merge); else None.
    reached_at: Any = None

    @property
    def sigma(self):
        return sqrt(self.sigma2, Algebraic)


@dataclass
class DropOffResult:
    """Result of :func:`drop_off`.

    Attributes
    ----------
    basket : bool
    reason : str
    sigma0, sigma1 : Algebraic
        Opening at the grasp and at drop-off.
    margin : Algebraic
        ``sigma1 - sigma0``.
    saddles : list of Saddle
        The saddle(s) reached first (several on exact ties).
    pose : dict
        The part's orientation ``(c, s)`` relative to the grasp pose at the
        first saddle, with the finger line kept (fingers at ``sigma1``).
    paper_sigma1 : Algebraic or None
        The water filling's value (paper section V), always kept; ``sigma1`` is the proved
        opening when :func:`exactgrasp.drop_off` ran the proof (``passage``).
    passage : PassageProof or None
        The proved drop-off opening (:mod:`exactgrasp.basket.proved_dropoff`); ``None`` with
        ``fast=True``.
    """

    basket: bool
    reason: str
    grasp: GraspStatus
    sigma0: Any = None
    sigma1: Any = None
    margin: Any = None
    saddles: List[Saddle] = field(default_factory=list)
    pose: Optional[Dict[str, Any]] = None
    notes: List[str] = field(default_factory=list)
    events: int = 0
    polygon: Optional[Polygon] = None
    #: Finger 2's polygon when it differs from ``polygon``.
    polygon2: Optional[Polygon] = None
    mode: str = "exact"
    filter: Dict[str, int] = field(default_factory=dict)
    paper_sigma1: Any = None
    passage: Any = None
    reduction: Any = None


class _UF:
    def __init__(self) -> None:
        self.parent: Dict[Any, Any] = {}

    def find(self, x):
        p = self.parent.setdefault(x, x)
        while p != self.parent.setdefault(p, p):
            self.parent[p] = self.parent[self.parent[p]]
            p = self.parent[p]
        self.parent[x] = p
        return p

    def union(self, a, b) -> None:
        ra, rb = self.find(a), self.find(b)
        if ra != rb:
            self.parent[ra] = rb


class _Flood:
    """The merges of water filling, generated per rectangle on demand (cached).

    A merge joins two pieces along a shared bounding-line interval (at the
    interval's minimum of ``sigma^2``, or ``sigma0^2`` where it ends at a crossing).
    Pieces meeting at a rectangle corner need no merge of their own: the sides at a high
    corner carry high intervals through it, which merge the same pieces no later.
    """

    def __init__(self, P: Polygon, cs: ContactSpaceSigma, s0: Any) -> None:
        self.P, self.cs, self.s0, self.n = P, cs, s0, P.n
        self.P2, self.n2 = cs.P2, cs.P2.n  # finger 2's boundary: index k runs mod n2
        # own(j, k)'s merges grouped by the piece they touch, in their order.
        self._touching: Dict[Tuple[int, int], Dict[PieceId, List[Tuple[Any, PieceId]]]] = {}
        P2 = cs.P2
        self._V1, self._V2 = P.vertices, P2.vertices
        self._E1 = [P.edge_vector(j) for j in range(P.n)]
        self._E2 = self._E1 if P2 is P else [P2.edge_vector(k) for k in range(P2.n)]
        self._L1 = [P.edge_length2(j) for j in range(P.n)]
        self._L2 = self._L1 if P2 is P else [P2.edge_length2(k) for k in range(P2.n)]

    def own(self, j: int, k: int) -> Dict[PieceId, List[Tuple[Any, PieceId]]]:
        """Merges across rectangle ``(j, k)``'s bottom and left sides, grouped by the piece they
        touch: ``piece -> [(value, other piece), ...]`` in the order of the sides (bottom, then
        left) and of their intervals.  ``(j, k)`` reduced modulo ``n, n2``."""
        got = self._touching.get((j, k))
        if got is not None:
            return got
        cs = self.cs
        touching: Dict[PieceId, List[Tuple[Any, PieceId]]] = {}
        t, pats = cs.rect(j, k)
        if t.arcs:
            s0 = self.s0
            n, n2 = self.n, self.n2
            for side, oj, ok_ in ((0, j, (k - 1) % n2), (3, (j - 1) % n, k)):
                if not _PATTERNS[pats[side]]:
                    continue
                # The side is the other rectangle's opposite side: one line, the same intervals;
                # which pieces its intervals join is a function of the two templates alone.
                other = cs.rect(oj, ok_)[0]
                links = _links(t, other, side, pats[side])
                for here, there, crossing in links:
                    # At a crossing the merge is at sigma0; else the whole side is high, valued
                    # at its minimum (computed when first pushed).
                    val = s0 if crossing else _SideMin(j, k, side == 0)
                    a, b = (j, k, here), (oj, ok_, there)
                    got = touching.get(a)
                    if got is None:
                        touching[a] = [(val, b)]
                    else:
                        got.append((val, b))
                    if b != a:
                        got = touching.get(b)
                        if got is None:
                            touching[b] = [(val, a)]
                        else:
                            got.append((val, a))
            # No merge around the corner: when the corner is high (sigma^2 >= sigma0^2) each of
            # the four sides at it has a high interval ending there, so the pieces that meet at
            # the corner are already merged along those sides, at the sides' minima -- never
            # above the corner's own value (a merge there would only add heap events).
        self._touching[(j, k)] = touching
        return touching

    def merges_of(self, pid: PieceId) -> List[Tuple[Any, PieceId]]:
        """``(value, other piece)`` for every merge touching piece ``pid``.

        Rectangle by rectangle, each in its own merges' order: own sides 0 and 3 and corner
        (0, 0); sides 1 and 2 and the other corners belong to the neighbours' bookkeeping.
        """
        j, k, _ = pid
        n, n2 = self.n, self.n2
        j1, k1 = (j + 1) % n, (k + 1) % n2
        out: List[Tuple[Any, PieceId]] = []
        tbl = self._touching
        for rect in ((j, k), (j1, k), (j, k1), (j1, k1)):
            touching = tbl.get(rect)
            if touching is None:
                touching = self.own(*rect)
            got = touching.get(pid)
            if got:
                out.extend(got)
        return out


#: ``(id(template here), id(template there), side, pattern) -> ((here, there, crossing), ...)``.
#: Templates are interned for the life of the process (:func:`sigma_space._template`), so their
#: ids are stable keys.
_LINKS: Dict[Tuple[int, int, int, int], Tuple[Tuple[int, int, bool], ...]] = {}


def _links(t, other, side: int, pattern: int) -> Tuple[Tuple[int, int, bool], ...]:
    """The pieces joined across side ``side`` of a rectangle with template ``t`` and the
    neighbour (template ``other``) that shares it as its opposite side, whose line has
    interval pattern ``pattern``: ``(piece here, piece there, the interval ends at a crossing)``
    per high interval in the pattern's order."""
    key = (id(t), id(other), side, pattern)
    got = _LINKS.get(key)
    if got is None:
        oside = 2 if side == 0 else 1
        out = []
        for idx, (_, _, ca, cb) in enumerate(_PATTERNS[pattern]):
            here = t.where.get((side, idx))
            there = other.where.get((oside, idx))
            if here is None or there is None:
                continue
            out.append((here, there, bool(ca or cb)))
        got = _LINKS[key] = tuple(out)
    return got


def _loop_coord(side: int, u: Any) -> Any:
    return side + (u if side in (0, 1) else 1 - u)


def _rect_coord(P: Polygon, j: int, k: int, u1: Any, u2: Any) -> Any:
    """Loop coordinate of a boundary point ``(u1, u2)`` of rectangle ``(j, k)``."""
    if equal(u2, 0):
        return _loop_coord(0, u1)
    if equal(u1, 1):
        return _loop_coord(1, u2)
    if equal(u2, 1):
        return _loop_coord(2, u1)
    if equal(u1, 0):
        return _loop_coord(3, u2)
    raise ValueError("not on the rectangle boundary")


#: Above this many vertex pairs the saddle candidates are screened in doubles first.
_SCREEN_PAIRS = 4096


def _saddles(P: Polygon, s0: Rational, P2: Optional[Polygon] = None) -> List[Saddle]:
    """Every saddle of sigma with ``sigma^2 >= s0``; finger 1 on ``P``, finger 2 on ``P2`` (default ``P``).

    On large parts the pairs a certified double-precision screen rules out are skipped and
    the pairs it proves to be saddles are not tested again (:mod:`exactgrasp.basket.saddle_filter`):
    the saddles, their exact values and their order are those of testing every pair.
    """
    P1 = P
    P2 = P if P2 is None else P2
    same = P2 is P1
    n1, n2 = P1.n, P2.n
    scr = None
    if n1 * n2 > _SCREEN_PAIRS:
        from .dropoff_filter import screen

        scr = screen(P1, P2, s0)
    out: List[Saddle] = []
    # Vertex-edge and edge-vertex foot saddles: the vertex finger on Pv, the edge finger on Pe.
    for v_finger, Pv, Pe in ((0, P1, P2), (1, P2, P1)):
        if same and v_finger == 1:
            break  # one polygon: each foot saddle was recorded in both finger orders below
        nv, ne = Pv.n, Pe.n
        for v, k, certain in _pairs(nv, ne, None if scr is None else scr.foot[v_finger]):
            if same and (k == v or (k + 1) % ne == v):
                continue
            V = Pv.vertex(v)
            Pk, Vk = Pe.vertex(k), Pe.edge_vector(k)
            u = dot(sub(V, Pk), Vk) / norm2(Vk)
            if not certain and not 0 < u < 1:
                continue
            r = sub(V, Pe.point(k, u))
            a, bdir = Pv.edge_vector(v), Pv.edge_vector(v - 1)
            bdir = (-bdir[0], -bdir[1])
            # A saddle of sigma (both moves off a convex vertex shorten the chord) that is also
            # a frictionless squeezing equilibrium: the vertex lies on the inner side of edge k.
            if not certain and not (Pv.turn(v) > 0 and dot(r, a) < 0 and dot(r, bdir) < 0
                                    and dot(r, Pe.inward_normal(k)) > 0):
                continue
            s2 = norm2(r)
            if not certain and s2 < s0:
                continue
            if v_finger == 0:
                out.append(Saddle(StanceKind.VERTEX_EDGE, (("vertex", v), ("edge", k)), s2,
                                  ((v, Rational(0)), (k, u)),
                                  [(v, k, _loop_coord(3, u)), (v - 1, k, _loop_coord(1, u))]))
            if v_finger == 1 or same:
                out.append(Saddle(StanceKind.EDGE_VERTEX, (("edge", k), ("vertex", v)), s2,
                                  ((k, u), (v, Rational(0))),
                                  [(k, v, _loop_coord(0, u)), (k, v - 1, _loop_coord(2, u))]))
    # Corner saddles.
    for v1, v2, certain in _pairs(n1, n2, None if scr is None else scr.corner):
        if same and v1 == v2:
            continue
        r = sub(P1.vertex(v1), P2.vertex(v2))
        s2 = norm2(r)
        if not certain:
            if s2 < s0:
                continue
            s1a = sign(dot(r, P1.edge_vector(v1)))
            s1b = sign(-dot(r, P1.edge_vector(v1 - 1)))
            s2a = sign(-dot(r, P2.edge_vector(v2)))
            s2b = sign(dot(r, P2.edge_vector(v2 - 1)))
            if not (s1a != 0 and s1a == s1b == -s2a == -s2b and _squeezes(P1, v1, v2, P2)):
                continue
        out.append(Saddle(StanceKind.VERTEX_VERTEX, (("vertex", v1), ("vertex", v2)), s2,
                          ((v1, Rational(0)), (v2, Rational(0))),
                          [(v1, v2, Rational(0)), (v1 - 1, v2, Rational(1)), (v1 - 1, v2 - 1, Rational(2)),
                           (v1, v2 - 1, Rational(3))]))
    # Parallel-edge antipodal segments.
    for j, k, _ in _pairs(n1, n2, None if scr is None else (scr.parallel, None)):
        if same and j == k:
            continue
        Vj, Vk = P1.edge_vector(j), P2.edge_vector(k)
        if cross(Vj, Vk) != 0:
            continue
        # Antipodal squeeze: each edge lies on the inner side of the other, so the inward
        # normals are opposite.  Parallel edges facing the same way (a rim's underside and
        # a cavity's ceiling) make sigma critical too, but hold no frictionless squeeze and
        # are no passage saddle.
        if (dot(P1.inward_normal(j), sub(P2.vertex(k), P1.vertex(j))) <= 0
                or dot(P2.inward_normal(k), sub(P1.vertex(j), P2.vertex(k))) <= 0):
            continue
        seg = _valley(P1, j, k, P2)
        if seg is None:
            continue
        e0, e1 = seg
        if not (_beyond_descends(P1, j, k, e0, P2) and _beyond_descends(P1, j, k, e1, P2)):
            continue
        s2 = cross(Vj, sub(P2.vertex(k), P1.vertex(j))) ** 2 / norm2(Vj)
        if s2 < s0:
            continue
        sd = Saddle(StanceKind.EDGE_EDGE, (("edge", j), ("edge", k)), s2, ((j, e0[0]), (k, e0[1])),
                    [(j, k, _rect_coord(P1, j, k, *e0)), (j, k, _rect_coord(P1, j, k, *e1))],
                    segment=(e0, e1))
        out.append(sd)
    return out


def _pairs(n1: int, n2: int, verdict):
    """``(i, k, certain)`` in row-major order: every pair, or the screen's open ones (``certain``:
    the screen proved the pair a saddle)."""
    if verdict is None:
        return ((i, k, False) for i in range(n1) for k in range(n2))
    import numpy as np

    open_, sure = verdict
    rows, cols = np.nonzero(open_)
    flags = sure[rows, cols] if sure is not None else np.zeros(len(rows), dtype=bool)
    return zip(rows.tolist(), cols.tolist(), flags.tolist())


def _in_inward_cone(P: Polygon, v: int, d: Vec) -> bool:
    """Whether a finger at vertex ``v`` can push along ``d``: ``d`` in the cone of the adjacent inward normals."""
    a, c = P.inward_normal(v - 1), P.inward_normal(v)
    if cross(a, c) < 0:
        a, c = c, a
    return cross(a, d) >= 0 and cross(d, c) >= 0


def _squeezes(P: Polygon, v1: int, v2: int, P2: Optional[Polygon] = None) -> bool:
    """Frictionless squeezing equilibrium of two vertex contacts: each pushes along the chord."""
    P2 = P if P2 is None else P2
    r = sub(P2.vertex(v2), P.vertex(v1))
    return _in_inward_cone(P, v1, r) and _in_inward_cone(P2, v2, (-r[0], -r[1]))


def _valley(P: Polygon, j: int, k: int, P2: Optional[Polygon] = None):
    """The segment of (u1, u2) in [0,1]^2 where p1 - p2 is perpendicular to the parallel edges."""
    P2 = P if P2 is None else P2
    Vj, Vk = P.edge_vector(j), P2.edge_vector(k)
    A = sub(P.vertex(j), P2.vertex(k))
    # (A + u1 Vj - u2 Vk) . Vj = 0  ->  a u1 + b u2 = c
    a, b, c = norm2(Vj), -dot(Vk, Vj), -dot(A, Vj)
    lo = max(Rational(0), (c - b) / a if b > 0 else c / a)
    hi = min(Rational(1), c / a if b > 0 else (c - b) / a)
    if lo >= hi:
        return None
    return ((lo, (c - a * lo) / b), (hi, (c - a * hi) / b))


def _beyond_descends(P: Polygon, j: int, k: int, e, P2: Optional[Polygon] = None) -> bool:
    """Whether sigma decreases when the parallel-edge grasp at ``e`` slides past its rectangle."""
    P2 = P if P2 is None else P2
    u1, u2 = e
    p1, p2 = P.point(j, u1), P2.point(k, u2)
    moves = []
    if u1 == 0:
        moves.append(dot(sub(P.vertex(j), p2), (-P.edge_vector(j - 1)[0], -P.edge_vector(j - 1)[1])))
    if u1 == 1:
        moves.append(dot(sub(P.vertex(j + 1), p2), P.edge_vector(j + 1)))
    if u2 == 0:
        moves.append(dot(sub(P2.vertex(k), p1), (-P2.edge_vector(k - 1)[0], -P2.edge_vector(k - 1)[1])))
    if u2 == 1:
        moves.append(dot(sub(P2.vertex(k + 1), p1), P2.edge_vector(k + 1)))
    return bool(moves) and all(m < 0 for m in moves)


def drop_off(problem: Problem) -> DropOffResult:
    """Exact drop-off opening ``sigma1`` and safety margin ``sigma1 - sigma0``.

    Parameters
    ----------
    problem : Problem
        With two fingers forming a basket grasp; the public entry point
        :func:`exactgrasp.drop_off` builds it.

    Returns
    -------
    DropOffResult

    Notes
    -----
    Paper section V; the method is described in this module's docstring and
    the critical points are derived in ``proofs/proof_sigma_critical.py``.

    Examples
    --------
    >>> from exactgrasp import load_scene
    >>> from exactgrasp.geometry.problem import Problem
    >>> s = load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
    ...                 "fingers": [["1", "-1"], ["3", "-1"]]})
    >>> r = drop_off(Problem.of_points(s))
    >>> r.sigma1.to_decimal(8), str(r.saddles[0].kind)
    ('2.8284271', 'edge-edge')
    """
    # Millions of small tuples that all stay alive until the flood ends (piece ids, merge
    # lists, heap entries): a third of the time at 256 edges went to the cyclic collector.
    with collector_paused():
        return _drop_off(problem)


def _drop_off(problem: Problem) -> DropOffResult:
    """:func:`drop_off` with the cyclic collector paused."""
    status = grasp_status(problem)
    if not status.basket:
        return DropOffResult(False, status.reason, status)
    P, P2 = problem.polygons  # finger 1 on P, finger 2 on P2 (one polygon unless the reduction made two)
    s0 = problem.sigma0_squared
    x1, x2 = problem.finger_points
    cs = ContactSpaceSigma(P, s0, P2)
    tracer = ContourTracer(P, problem.center_of_mass, x1, x2, P2)
    res = DropOffResult(True, status.reason, status, sigma0=sqrt(s0, Algebraic), polygon=P,
                        polygon2=None if P2 is P else P2)
    seeds = _seed_pieces(P, cs, tracer, problem)
    if not seeds:
        res.notes.append("the basket's contour has no rising side: no region to flood")
        return res
    n, n2 = P.n, P2.n
    all_saddles = _saddles(P, s0) if P2 is P else _saddles(P, s0, P2)
    # A saddle lies on up to four pieces (loop positions in the rectangles around it).  They
    # are resolved only for the rectangles the flood reaches: most saddles of a large part
    # are never reached, and locating a position among a rectangle's pieces builds them.
    by_rect: Dict[Tuple[int, int], List[Tuple[Saddle, Any]]] = {}
    for sd in all_saddles:
        for rj, rk, pos in sd.pieces:
            by_rect.setdefault((rj % n, rk % n2), []).append((sd, pos))
    by_piece: Dict[PieceId, List[Saddle]] = {}
    resolved = set()

    def saddles_on(pid: PieceId) -> List[Saddle]:
        # In the order of all_saddles, a saddle once per position on the piece (as a table
        # built over every saddle would list them).
        rect = pid[:2]
        if rect not in resolved:
            resolved.add(rect)
            for sd, pos in by_rect.get(rect, ()):
                pi = cs.piece_at(rect[0], rect[1], pos)
                if pi is not None:
                    by_piece.setdefault(rect + (pi,), []).append(sd)
        return by_piece.get(pid, ())

    flood = _Flood(P, cs, s0)
    # Water filling as a lazy minimax search (Prim's order): only the rectangles the
    # flooded region reaches before sigma1 are ever examined.  The region at level c
    # is the basket's class under all merges <= c, exactly as in a sweep over every
    # event; a saddle counts only if its piece is in the region at its own level.
    # Heap entries (value, kind, tick, payload): every value is a rational sigma^2 (a merge's
    # minimum of a rational quadratic, a corner's squared distance, a saddle's), so the tuple
    # order is the exact order -- value, then kind, then insertion order on exact ties.
    heap: List[Tuple[Any, int, int, Any]] = []
    tick = count()
    region = set()
    level = s0
    push = heapq.heappush

    def absorb(pid: PieceId, lvl: Any) -> None:
        region.add(pid)
        for val, other in flood.merges_of(pid):
            if other not in region:
                push(heap, (val.value(flood) if type(val) is _SideMin else _rational(val), 0, next(tick), other))
        for sd in saddles_on(pid):
            if compare(sd.sigma2, lvl) >= 0:
                push(heap, (_rational(sd.sigma2), 1, next(tick), sd))
            else:
                # Below the water already: the region meets this saddle only now, when it
                # merges with the saddle's component, so the part passes at this level.
                # Ranked after the saddles met at their own value (those are the drop-off
                # proper when both happen at one level).
                push(heap, (_rational(lvl), 2, next(tick), sd))

    for sd_pid in seeds:
        if sd_pid not in region:
            absorb(sd_pid, s0)
    found: List[Saddle] = []
    top = None
    events = 0
    while heap:
        val, kind, _, payload = heapq.heappop(heap)
        events += 1
        if top is not None and val > top:
            break
        if val > level:
            level = val
        if kind == 0:
            if payload not in region:
                absorb(payload, level)
            continue
        if kind == 2 and found:
            continue
        if all(payload is not f for f in found):
            found.append(payload)
            payload.reached_at = val if kind == 2 else None
            top = val
    res.events = events
    rank = {id(sd): i for i, sd in enumerate(all_saddles)}
    found.sort(key=lambda sd: rank[id(sd)])  # tied saddles in a fixed, documented order
    if not found:
        res.notes.append("no saddle of sigma is reachable from the basket: the flooded region "
                         "ends at local maxima of sigma (the fingers can open without dropping the part)")
        return res
    for sd in found:  # the saddle's pieces, as ids
        ids = []
        for rj, rk, pos in sd.pieces:
            pi = cs.piece_at(rj % n, rk % n2, pos)
            if pi is not None:
                ids.append((rj % n, rk % n2, pi))
        sd.pieces = ids
    res.saddles = found
    res.sigma1 = sqrt(top, Algebraic) if found[0].reached_at is not None else found[0].sigma
    if found[0].reached_at is not None:
        res.notes.append("the flooded region meets the drop-off saddle only when it merges with the "
                         "saddle's own component, above the saddle's value: sigma1 is that merge level")
    res.margin = res.sigma1 - res.sigma0
    res.pose = _pose(P, problem, found[0], P2)
    return res


def _rational(v: Any) -> Any:
    """A flood value as a ``Rational`` (they are all rational; anything else is a bug)."""
    if type(v) is _MPQ:
        return v
    return Rational(v)


class _SideMin:
    """A merge's value -- the minimum of sigma^2 over a whole side -- computed when first needed.

    Most merges found around an absorbed piece lead into the flooded region already and are
    never pushed; their exact minimum is never needed.  The side is the bottom ``H(j, k)``
    (finger 2 at vertex ``k``, finger 1 along ``e1_j``) or the left ``V(j, k)`` (finger 1 at
    vertex ``j``, finger 2 along ``-e2_k``): ``sigma^2 = c0 + c1 u + c2 u^2`` with ``c0`` the
    corner's ``|A|^2``, ``A = P1[j] - P2[k]``.
    """

    __slots__ = ("v", "j", "k", "bottom")

    def __init__(self, j: int, k: int, bottom: bool) -> None:
        self.v = None
        self.j, self.k, self.bottom = j, k, bottom

    def value(self, flood: "_Flood") -> Rational:
        if self.v is None:
            j, k = self.j, self.k
            (px, py), (qx, qy) = flood._V1[j], flood._V2[k]
            ax, ay = px - qx, py - qy
            if self.bottom:  # H(j, k): along e1_j
                (bx, by), c2 = flood._E1[j], flood._L1[j]
            else:  # V(j, k): along -e2_k
                (bx, by), c2 = flood._E2[k], flood._L2[k]
                bx, by = -bx, -by
            self.v = _min01(ax * ax + ay * ay, 2 * (ax * bx + ay * by), c2)
        return self.v


def _min01(c0: Rational, c1: Rational, c2: Rational) -> Rational:
    """``min`` over ``[0, 1]`` of ``c0 + c1 u + c2 u^2`` (``c2 > 0``), exactly: :func:`_min_on` on
    ``[0, 1]`` (at the vertex ``u = -c1 / 2 c2`` the value is ``c0 - c1^2 / 4 c2``)."""
    if 0 < -c1 < 2 * c2:
        # The vertex lies inside: a convex parabola's least value, below both ends' (c2 > 0).
        return c0 - c1 * c1 / (4 * c2)
    # Outside, the parabola is monotone on [0, 1]: the lower end; c0 + c1 + c2 < c0 iff c1 + c2 < 0.
    return c0 + c1 + c2 if c1 + c2 < 0 else c0


def _min_on(poly: List[Rational], a: Any, b: Any) -> Rational:
    c0, c1, c2 = poly
    cands = [a, b]
    if c2 != 0:
        u = -c1 / (2 * c2)
        if compare(a, u) < 0 and compare(u, b) < 0:
            cands.append(u)
    return min(c0 + c1 * u + c2 * u * u for u in cands)


def _seed_pieces(P: Polygon, cs: ContactSpaceSigma, tracer: ContourTracer, problem: Problem) -> List[PieceId]:
    """Pieces on the rising side of the basket's sigma0-contour arcs."""
    c1, c2 = problem.fingers
    start = ContourPoint((c1.edge, c1.u), (c2.edge, c2.u), Rational(1), Rational(0))
    n, n2 = P.n, cs.P2.n
    out: List[PieceId] = []
    if not c1.is_vertex and not c2.is_vertex and not tracer.is_linear(c1.edge, c2.edge):
        a = tracer.arc(c1.edge, c2.edge)
        t0 = _t_from_rotation(a.chart, Rational(1), Rational(0))
        starts = [(c1.edge, c2.edge, d, t0) for d in (1, -1)]
    else:
        starts = [(j, k, d, t) for j, k, d, t, _ in tracer.entries(start) if t is not None]
    for j, k, d, t in starts:
        arc, t_exit, leaving, _, _ = tracer.step_arc(j, k, d, t, start)
        pt = tracer.point_on_arc(arc, t_exit)
        u = [pt.f1[1], pt.f2[1]]
        for i, val in leaving:
            u[i] = Rational(val)
        pos = _rect_coord(P, j, k, u[0], u[1])
        pi = cs.piece_at(j % n, k % n2, pos, at_end=True)
        if pi is not None:
            out.append((j % n, k % n2, pi))
    return out


def _pose(P: Polygon, problem: Problem, sd: Saddle, P2: Optional[Polygon] = None) -> Dict[str, Any]:
    (e1, u1), (e2, u2) = sd.contacts
    p1, p2 = P.point(e1, u1), (P if P2 is None else P2).point(e2, u2)
    x1, x2 = problem.finger_points
    w = sub(x1, x2)
    d = sub(p1, p2)
    # Rotation taking the body chord p1 - p2 onto the finger direction w.
    scale = sqrt(norm2(d) * norm2(w))
    c = dot(d, w) / scale
    s = cross(d, w) / scale
    return {"rotation": (c, s), "contacts": sd.contacts, "points_body": (p1, p2)}
