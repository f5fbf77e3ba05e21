"""``place``: every basket grasp of the part at its pose with finger distance exactly ``S``.

Each basket piece of the layout (paper section II) is a segment in contact space along
which the squared opening is a rational quadratic in the piece parameter
(:mod:`exactgrasp.planning._segments`); intersecting it with ``sigma = S`` gives at most two
exact stances per piece, rational or conjugates in one field ``Q(sqrt D)``.  Each is checked
by substitution (zero net wrench, Lemma II.2's sign or strictly positive corner multipliers,
``|p1 - p2|^2 = S^2``) and gets its depth (proved, paper section III extended,
``proofs/escape_critical_values.md``), its drop-off ``sigma1`` and margin (section V).
"""
from __future__ import annotations

import functools
import time
from dataclasses import dataclass, field
from typing import Any, Callable, List, Optional, Tuple

from .. import api
from ..basket import proved as _proved
from ..basket.proof_budget import check_budgets
from ..errors import PlanningError
from ..geometry.vector import norm2, sub
from ..numbers import Rational, parse_rational
from ._grasp import DepthStatus, PlannedGrasp, check_time_box, evaluate, part_problem, proof_share, short
from ._segments import Segment, _is_rational, _rat, basket_segments, rational_inside, substitution_check

__all__ = ["place", "PlaceResult", "OpeningPiece", "parse_opening", "between"]


def parse_opening(value: Any) -> Tuple[Any, Any]:
    """``"S"`` or ``"A:B"`` (or a number, or a pair) as exact ``(A, B)``; ``A == B`` for one opening.

    Examples
    --------
    >>> parse_opening("5/2"), parse_opening("1:3")
    ((mpq(5,2), mpq(5,2)), (mpq(1,1), mpq(3,1)))
    """
    if isinstance(value, (tuple, list)):
        a, b = value
    elif isinstance(value, str) and ":" in value:
        a, b = value.split(":", 1)
    else:
        a = b = value
    try:
        a, b = parse_rational(a), parse_rational(b)
    except Exception as exc:
        raise PlanningError(f"opening: not an exact number or A:B range ({exc})", option="opening") from None
    if a <= 0 or b < a:
        raise PlanningError(f"opening: need 0 < A <= B, got {a}:{b}", option="opening")
    return a, b


def between(a: Any, b: Any) -> Any:
    """A rational strictly between exact numbers ``a < b`` (of any fields; exact comparisons).

    Examples
    --------
    >>> from exactgrasp.numbers import Quadratic
    >>> q = between(Quadratic.sqrt(2), Quadratic.sqrt(3))
    >>> Quadratic.sqrt(2) < q < Quadratic.sqrt(3)
    True
    """
    a, b = _rat(a), _rat(b)
    if _is_rational(a) and _is_rational(b):
        return (a + b) / 2
    bits = 40
    while True:
        hi_a = a if _is_rational(a) else a.enclosure(bits)[1]
        lo_b = b if _is_rational(b) else b.enclosure(bits)[0]
        if hi_a < lo_b:
            q = (hi_a + lo_b) / 2
            if a < q < b:
                return q
        bits *= 2


@dataclass
class OpeningPiece:
    """The part of one basket piece whose opening lies in ``[A, B]``: ``t`` from ``t_from`` to ``t_to`` (exact)."""

    piece: int
    features: Tuple[Any, Any]
    t_from: Any
    t_to: Any
    sigma2_from: Any
    sigma2_to: Any
    contacts_from: Any
    contacts_to: Any

    def __repr__(self) -> str:
        f = " / ".join(f"{k[0]}{i}" for k, i in self.features)
        return (f"OpeningPiece(piece {self.piece} {f}, t {short(self.t_from)}..{short(self.t_to)}, "
                f"sigma^2 {short(self.sigma2_from)}..{short(self.sigma2_to)})")


@dataclass
class PlaceResult:
    """Result of :func:`place`.

    Attributes
    ----------
    opening : (A, B)
        The opening asked for (``A == B``: one opening ``S``).
    grasps : list of PlannedGrasp
        ``A == B``: every basket stance at ``sigma = S``, deepest first (by the proved depth,
        else a stopped proof's certified lower end, else the contour search's value).
    pieces : list of OpeningPiece
        ``A < B``: the parts of the basket pieces with ``A <= sigma <= B``, exact ends.
    basket_pieces : int
        How many basket pieces the layout has (one of each mirror pair).
    mode : str
    notes : list of str
    seconds : float
        Wall time of the call.
    time_box : float or None
        The call's time box (``seconds`` of :func:`place`), ``None`` when it had none.
    """

    opening: Tuple[Any, Any]
    grasps: List[PlannedGrasp] = field(default_factory=list)
    pieces: List[OpeningPiece] = field(default_factory=list)
    basket_pieces: int = 0
    mode: str = "auto"
    notes: List[str] = field(default_factory=list)
    seconds: float = 0.0
    time_box: Optional[float] = None

    def __repr__(self) -> str:
        a, b = self.opening
        if a == b:
            best = f", best {self.grasps[0]!r}" if self.grasps else ""
            return f"PlaceResult(opening={a}, {len(self.grasps)} grasps{best})"
        return f"PlaceResult(opening={a}:{b}, {len(self.pieces)} pieces)"


def _deeper_first(x: PlannedGrasp, y: PlannedGrasp) -> int:
    """The one ordering of grasps: by :attr:`PlannedGrasp.ranking_depth` (proved, else a stopped
    proof's certified lower end, else the contour search's value), deepest first; none last."""
    from ..numbers.kernel import compare

    dx, dy = x.ranking_depth, y.ranking_depth
    if dx is None or dy is None:
        return (dx is None) - (dy is None)
    return -compare(dx, dy)


def _ordered(gs: List[PlannedGrasp]) -> List[PlannedGrasp]:
    return sorted(gs, key=functools.cmp_to_key(_deeper_first))


def _contacts(problem, seg: Segment, t: Any):
    (e1, _), (e2, _) = seg.piece.start
    u1, u2 = seg.params(t)
    return ((e1, u1), (e2, u2))


def _prove_in_box(problem, stances, gs: List[PlannedGrasp], deadline: float, seconds: float,
                  budget_seconds: float, kw: dict, progress) -> int:
    """Prove the evaluated grasps ``gs`` (in place) deepest first until ``deadline``
    (``time.monotonic()``): each proof gets at most ``budget_seconds`` and :func:`proof_share` of
    what is left.
    Returns how many grasps the box left no time for."""
    unreached = 0
    order = sorted(range(len(gs)), key=functools.cmp_to_key(lambda i, j: _deeper_first(gs[i], gs[j])))
    for k, i in enumerate(order):
        seg, t, eval_t, chk = stances[i]
        left = deadline - time.monotonic()
        if left <= 0:
            unreached += 1
            gs[i].notes.append(f"not proved: the call's time box ({seconds:g} s) was spent on the grasps ranked "
                               f"above; {gs[i].proved_sides}")
        else:
            share = min(budget_seconds, proof_share(left, k, len(order)))
            known = (gs[i].sigma1, gs[i].margin) if kw["dropoff"] else None
            gs[i] = evaluate(problem, seg, t, prove=True, budget_seconds=share, eval_t=eval_t, check=chk,
                             known_dropoff=known, **kw)
        if progress is not None:
            progress(k + 1, len(order))
    return unreached


def opening_pieces(problem, segs: List[Segment], A: Any, B: Any) -> List[OpeningPiece]:
    """The sub-segments with ``A^2 <= sigma^2 <= B^2`` (exact ends; sigma^2 is convex along a piece)."""
    A2, B2 = A * A, B * B
    out = []
    for seg in segs:
        cuts = [Rational(0), Rational(1)] + seg.roots(A2) + seg.roots(B2)
        pts: List[Any] = []
        for c in sorted(cuts):
            if not any(c == p for p in pts):
                pts.append(c)
        run = None
        for lo, hi in zip(pts, pts[1:]):
            q = between(lo, hi)
            inside = A2 <= seg.sigma2(q) <= B2
            if inside:
                run = (run[0] if run is not None else lo, hi)
            elif run is not None:
                out.append(run + (seg,))
                run = None
        if run is not None:
            out.append(run + (seg,))
        if len(pts) == 1 and A2 <= seg.sigma2(pts[0]) <= B2:  # a point piece
            out.append((pts[0], pts[0], seg))
    return [OpeningPiece(seg.index, seg.piece.features, lo, hi, seg.sigma2(lo), seg.sigma2(hi),
                         _contacts(problem, seg, lo), _contacts(problem, seg, hi)) for lo, hi, seg in out]


def place(scene, opening, *, mode: str = "auto", prove: bool = True,
          budget_seconds: float = _proved.DEFAULT_BUDGET_SECONDS, max_boxes: int = _proved.DEFAULT_MAX_BOXES,
          dropoff: bool = True, seconds: Optional[float] = None,
          progress: Optional[Callable[[int, int], None]] = None) -> PlaceResult:
    """Every basket grasp of the part at its pose with finger distance exactly ``opening``.

    Parameters
    ----------
    scene : Scene, mapping or path
        The part at its pose (its fingers, if any, are ignored); point fingers.
    opening : number, text ``"S"`` or ``"A:B"``, or a pair
        One opening ``S`` (exact), or a range: then the parts of the basket pieces whose
        opening lies in ``[A, B]`` are returned (``pieces``), without depths.
    mode : str
        Number field of the engine calls (``auto`` default; every reported number is exact).
    prove : bool
        Prove each grasp's depth (``False``: the contour search's value only, not a certified
        bound, with its certified escape route as an upper bound when it has one).
    budget_seconds, max_boxes : float, int
        Per-grasp budget of the proof; a stopped proof reports its certified bracket.
    dropoff : bool
        Compute ``sigma1`` and the margin.
    seconds : float, optional
        Time box of the call (wall seconds, the layout included).  Every stance is first
        evaluated without a proof (the contour search, milliseconds each); the proofs then run
        deepest first by its value, each with at most ``budget_seconds`` and at most half of
        what is left of the box (the last all of it).  A grasp whose proof the box leaves no time
        for keeps its certified bounds and says so in its notes.  ``None`` (default): no time
        box, every grasp proved with ``budget_seconds``.
    progress : callable, optional
        Called as ``progress(done, total)`` after each grasp is evaluated (with the time box:
        after each proof), ``total`` the number of basket stances at the opening.

    Returns
    -------
    PlaceResult

    Notes
    -----
    The stances are the roots of ``sigma(t)^2 = S^2`` on each basket piece (paper section II,
    Lemma II.1; :mod:`exactgrasp.planning._segments`), exact in ``Q(sqrt D)``; ``|p1 - p2|^2 =
    S^2`` and the equilibrium are checked by substitution.  The engine's depth and drop-off
    take rational contacts: an irrational stance's numbers are those of the rational stance
    within ``2**-48`` of it on the same piece, named in the grasp (``evaluated_points``,
    ``evaluated_t``, its exact opening ``evaluated_sigma``) with the distance between the two
    (``evaluated_distance``), and said in its notes and repr.  They are not claimed for the
    irrational stance: the depth is only piecewise continuous in the fingers, so no bracket
    follows from nearby rational stances without knowing that no exit changes in between
    (see :class:`~exactgrasp.planning.PlannedGrasp`).

    Examples
    --------
    >>> from exactgrasp import load_scene
    >>> s = load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]]})
    >>> r = place(s, "2", prove=False)
    >>> r
    PlaceResult(opening=2, 1 grasps, best PlannedGrasp(e0 / e1, sigma=2.00000, depth<=0.414214 (contour search 0.414214, not proved), margin=0.828427))
    >>> g = r.grasps[0]
    >>> g.points, g.sigma_squared
    (((mpq(1,1), mpq(-1,1)), (mpq(3,1), mpq(-1,1))), mpq(4,1))
    """
    t0 = time.monotonic()
    check_time_box(seconds)
    check_budgets(budget_seconds, max_boxes)
    scene, problem = part_problem(scene)
    A, B = parse_opening(opening)
    L = api.layout(problem, mode=mode)
    segs = basket_segments(L, problem.shared)
    res = PlaceResult((A, B), basket_pieces=len(segs), mode=mode)
    if A != B:
        res.pieces = opening_pieces(problem, segs, A, B)
        res.notes.append("a range gives the exact pieces of the basket set; place one opening (or run select) "
                         "for certified depths")
        return res
    S2 = A * A
    mapping = scene.to_mapping() if hasattr(scene, "to_mapping") else None
    if mapping is not None:
        mapping.pop("fingers", None)
    stances = []
    for seg in segs:
        for t in seg.roots(S2):
            chk = substitution_check(problem, seg, t)
            p1, p2 = seg.points(problem.polygons, t)
            chk["opening_squared"] = _rat(norm2(sub(p2, p1)))
            chk["opening_exact"] = chk["opening_squared"] == S2
            if not chk["basket"]:
                # An end of a piece where the classification changes (a vertex contact, a zero
                # multiplier): not a strict basket, so not offered.
                continue
            eval_t = t if _is_rational(t) else rational_inside(t, Rational(0), Rational(1))
            stances.append((seg, t, eval_t, chk))
    boxed = prove and seconds is not None
    kw = dict(mode=mode, dropoff=dropoff, max_boxes=max_boxes, scene_mapping=mapping)
    gs: List[PlannedGrasp] = []
    for seg, t, eval_t, chk in stances:
        gs.append(evaluate(problem, seg, t, prove=prove and not boxed, budget_seconds=budget_seconds, eval_t=eval_t,
                           check=chk, **kw))
        if progress is not None and not boxed:
            progress(len(gs), len(stances))
    unreached = 0
    if boxed:
        unreached = _prove_in_box(problem, stances, gs, t0 + seconds, seconds, budget_seconds, kw, progress)
    for (seg, t, _, _), g in zip(stances, gs):
        if not _is_rational(t):
            g.notes.insert(0, f"the stance is irrational (in Q(sqrt {t.d}))")
    res.grasps = _ordered(gs)
    res.time_box = seconds if prove else None
    if boxed and res.grasps:
        proved = sum(g.depth_status in (DepthStatus.PROVED, DepthStatus.CAGED) for g in res.grasps)
        res.notes.append(f"time box {seconds:g} s: {proved} of {len(res.grasps)} grasps proved, deepest first by "
                         f"the contour search's value; {unreached} not reached; the others report their certified bounds")
    res.seconds = time.monotonic() - t0
    if not res.grasps:
        res.notes.append(f"no basket stance has opening {A}: the basket pieces' openings are "
                         + ", ".join(f"[{short(lo)}, {short(hi)}]^(1/2)" for lo, hi in
                                     (s.sigma_range() for s in segs)) if segs else "the part has no basket stance")
    return res
