"""The planned grasp: one exact basket stance with its certified numbers (shared by place and select)."""
from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any, List, Optional, Tuple

from .. import api
from ..basket import proved as _proved
from ..errors import PlanningError
from ..numbers.kernel import compare, sqrt
from ..numbers import Algebraic, Rational
from ._segments import Segment, _is_rational, _rat, contact_of, stance_problem

__all__ = ["PlannedGrasp", "DepthStatus", "evaluate", "part_problem", "short"]


def short(x: Any, digits: int = 6) -> str:
    """A few significant digits of an exact number, for reprs and tables (display only)."""
    if x is None:
        return "None"
    try:
        return x.to_decimal(digits) if hasattr(x, "to_decimal") else f"{float(x):.{digits}g}"
    except Exception:  # pragma: no cover - display only
        return str(x)


class DepthStatus(StrEnum):
    """How far a grasp's depth is certified."""

    #: ``depth`` is the proved escape height (:mod:`exactgrasp.basket.proved`).
    PROVED = "proved"
    #: Not proved, but certified on both sides: ``depth_bracket`` (a proof stopped by its budget:
    #: its sealed level below, its own chain or the contour search's certified escape route above).
    BRACKET = "bracket"
    #: The part is caged (proved): no escape.
    CAGED = "caged"
    #: Not proved: a stopped proof's sealed level (``certified_depth``) is a certified lower
    #: bound; no upper bound.
    LOWER_BOUND = "lower-bound"
    #: Not proved (no proof ran, or it proved nothing above the grasp): only an upper bound is
    #: certified, the contour search's escape route (``depth_bracket = (0, upper)``).
    UPPER_BOUND = "upper-bound"
    #: No proof ran and no bound is certified: ``fast_depth`` is the contour search's value only.
    #: It is *not* a lower bound of the escape height in general (Theorem 1 overlooks saddles on
    #: other components of the two-contact set; ``proofs/escape_critical_values.md`` §6).
    NOT_PROVED = "not-proved"
    #: The contour search did not determine a value and no proof was run.
    UNKNOWN = "unknown"



@dataclass
class PlannedGrasp:
    """An exact basket grasp found by :func:`exactgrasp.place` or :func:`exactgrasp.select`.

    Attributes
    ----------
    rotation : Rational or None
        ``t = tan(theta / 2)`` of the part's rotation about its centre of mass (``0``: the
        scene's pose; ``None``: a half turn).
    piece : int
        Index of the basket piece in the layout of the part at that pose.
    features : tuple
        ``(("edge"|"vertex", i), ...)`` of finger 1 and finger 2.
    t : exact number
        Position on the piece, ``0`` at its ``start`` and ``1`` at its ``end`` (contact
        parameters are affine in ``t``).
    contacts : ((edge, u), (edge, u))
        Exact contacts (``u`` rational or in one quadratic field ``Q(sqrt D)``).
    points : ((x, y), (x, y))
        The finger points, exact.
    sigma_squared, sigma : exact numbers
        The opening ``|p1 - p2|`` (``sigma_squared`` exact, ``sigma`` its square root).
    check : dict
        The exact substitution check (equilibrium, Lemma II.2 value or multipliers).
    evaluated_t, evaluated_contacts, evaluated_points, evaluated_sigma : exact
        The rational stance on the same piece the engine's depth and drop-off ran on; equal
        to ``t`` / ``contacts`` / ``points`` / ``sigma`` when those are rational, else the
        rational ``t`` within ``2**-48`` of ``t``.  **Every depth, bound, ``sigma1`` and margin
        of the grasp is that of this rational stance**: the engine's problems take rational
        fingers (its contour polynomials, critical values and proof boxes have rational
        coefficients), and the depth is only piecewise continuous in the fingers (it jumps where
        the limiting exit or the basin changes), so nearby rational values bracket nothing
        about the irrational stance by themselves; the stance and the evaluated one are
        reported side by side instead.
    evaluated_distance : exact number
        ``max_i |p_i - p'_i|`` between the exact stance and the evaluated one (``0`` when the
        stance is rational; for a stance in ``Q(sqrt D)`` an exact upper bound of it, the root
        of a rational within ``2**-80`` above its square).
    fast_depth : exact number or None
        The contour search's depth (:func:`exactgrasp.depth` with ``fast=True``), used to rank
        grasps.  Not a certified bound: the escape can pass a saddle the contour search does not
        see, below it (``proofs/escape_critical_values.md`` §6).
    depth : exact number or None
        The proved escape height when ``depth_status`` is ``proved``.
    depth_bracket : (lo, hi) or None
        Certified bounds ``lo <= depth <= hi`` (``hi`` ``None``: no upper bound): the proof's
        bracket when a budget stopped it, with the contour search's certified escape route as
        the upper end when that is lower; without a proof, ``(0, route)`` when the contour search
        certified a route.  ``proved_sides`` says which sides are certified.
    depth_status : DepthStatus
    proof_budget : str or None
        ``"budget_seconds"`` or ``"max_boxes"`` when that budget stopped the escape proof.
    sigma1, margin : exact numbers or None
        Drop-off opening and ``sigma1 - sigma`` (paper section V), when computed.
    scene : dict or None
        The part at its pose with the fingers at the evaluated stance (public scene format).
    """

    rotation: Any
    piece: int
    features: Tuple[Any, Any]
    t: Any
    contacts: Tuple[Tuple[int, Any], Tuple[int, Any]]
    points: Tuple[Any, Any]
    sigma_squared: Any
    sigma: Any
    check: dict
    evaluated_t: Any = None
    evaluated_contacts: Any = None
    evaluated_sigma: Any = None
    evaluated_points: Any = None
    evaluated_distance: Any = None
    fast_depth: Any = None
    depth: Any = None
    depth_bracket: Optional[Tuple[Any, Any]] = None
    depth_status: DepthStatus = DepthStatus.UNKNOWN
    proof_budget: Optional[str] = None
    sigma1: Any = None
    margin: Any = None
    scene: Optional[dict] = field(default=None, repr=False)
    notes: List[str] = field(default_factory=list)

    @property
    def exact_rational(self) -> bool:
        """Whether the stance is rational (then it is exactly the one the engine evaluated)."""
        return _is_rational(self.t)

    @property
    def proved_sides(self) -> str:
        """Which bounds of the depth are certified, in words (for reports)."""
        if self.depth_status == DepthStatus.PROVED:
            return "depth proved (both sides)"
        if self.depth_status == DepthStatus.CAGED:
            return "caged (proved)"
        if self.depth_status == DepthStatus.BRACKET:
            return "lower and upper bounds certified (a stopped proof), depth not proved"
        if self.depth_status == DepthStatus.LOWER_BOUND:
            return "lower bound certified only (a stopped proof's sealed level), depth not proved"
        if self.depth_status == DepthStatus.UPPER_BOUND:
            return ("upper bound certified only (the contour search's escape route), depth not proved; the "
                    "contour search's value is not a certified lower bound")
        return "no certified bound (the contour search's value only), depth not proved"

    @property
    def certified_depth(self) -> Any:
        """The proved depth, else a stopped proof's certified lower end, else ``None``."""
        if self.depth is not None:
            return self.depth
        if self.depth_status in (DepthStatus.BRACKET, DepthStatus.LOWER_BOUND):
            return self.depth_bracket[0]
        return None

    @property
    def ranking_depth(self) -> Any:
        """What grasps are ranked by: :attr:`certified_depth`, else the contour search's value."""
        d = self.certified_depth
        return self.fast_depth if d is None else d

    def _bracket_text(self) -> str:
        if not self.depth_bracket:
            return "depth=?"
        lo, hi = self.depth_bracket
        if hi is not None and compare(lo, hi) == 0:
            return f"depth={short(lo)} (certified bounds meet)"
        return f"depth in [{short(lo)}, {short(hi)}]"

    def __repr__(self) -> str:
        f = " / ".join(f"{k[0]}{i}" for k, i in self.features)
        d = {DepthStatus.PROVED: f"depth={short(self.depth)}",
             DepthStatus.BRACKET: self._bracket_text(),
             DepthStatus.CAGED: "caged",
             DepthStatus.LOWER_BOUND: f"depth>={short(self.certified_depth)}",
             DepthStatus.UPPER_BOUND: f"depth<={short(self.depth_bracket[1]) if self.depth_bracket else '?'} "
                                      f"(contour search {short(self.fast_depth)}, not proved)",
             DepthStatus.NOT_PROVED: f"depth not proved (contour search {short(self.fast_depth)})",
             DepthStatus.UNKNOWN: "depth=?"}[self.depth_status]
        m = f", margin={short(self.margin)}" if self.margin is not None else ""
        rot = "" if self.rotation == 0 else f", rotation t={self.rotation}"
        at = "" if self.exact_rational or self.evaluated_distance is None else \
            f", numbers at a rational stance {short(self.evaluated_distance, 2)} away"
        return f"PlannedGrasp({f}, sigma={short(self.sigma)}, {d}{m}{rot}{at})"


def part_problem(scene):
    """The point-finger problem of the part (planning supports point fingers)."""
    if isinstance(scene, dict) or isinstance(scene, str):
        from ..scene import load_scene

        scene = load_scene(scene)
    r = getattr(scene, "finger_radius", (0, 0))
    if any(x != 0 for x in r):
        raise PlanningError("planning supports point fingers only (finger_radius 0); disc fingers are not "
                            "planned yet", option="finger_radius")
    return scene, api.problem_of(scene)


def _scene_mapping(scene_mapping: Optional[dict], stance) -> Optional[dict]:
    if scene_mapping is None:
        return None
    from ..numbers import rational_to_text

    m = dict(scene_mapping)
    m["fingers"] = [{"edge": c.edge, "u": rational_to_text(c.u)} for c in stance.contacts]
    return m


def check_time_box(seconds, optional: bool = True) -> None:
    """Refuse a call's time box (``seconds`` of ``place`` and ``select``) that is not positive;
    ``None`` is no box where the call may have none (``optional``).

    Examples
    --------
    >>> check_time_box(None); check_time_box(2.5)
    >>> check_time_box(0)
    Traceback (most recent call last):
    ...
    exactgrasp.errors.PlanningError: seconds: the time box must be positive, got 0
    """
    if seconds is None and optional:
        return
    if seconds is None or not seconds > 0:
        raise PlanningError(f"seconds: the time box must be positive, got {seconds}", option="seconds")


def proof_share(left: float, k: int, n: int) -> float:
    """The time the ``k``-th of ``n`` proofs run one after another may take of the ``left`` seconds:
    half of it, the last all of it -- proofs of neighbouring grasps differ by tens of times, so
    one hard proof does not take the time of every grasp ranked below it."""
    return left if k == n - 1 else left / 2


def _fast_bounds(r) -> Tuple[Any, Any]:
    """``(value, upper)`` of a fast depth result: the contour search's value (not a certified bound)
    and, when it found a certified escape route, that route's height (an upper bound), else ``None``."""
    return r.depth, getattr(r, "depth_upper_bound", None)


def evaluate(problem, seg: Segment, t: Any, *, rotation: Any = 0, mode: str = "auto", prove: bool = False,
             dropoff: bool = True, budget_seconds: float = _proved.DEFAULT_BUDGET_SECONDS,
             max_boxes: int = _proved.DEFAULT_MAX_BOXES, eval_t: Any = None,
             scene_mapping: Optional[dict] = None, check: Optional[dict] = None,
             known_fast: Optional[Tuple[Any, Any]] = None,
             known_dropoff: Optional[Tuple[Any, Any]] = None, stop=None) -> PlannedGrasp:
    """The grasp at ``t`` on ``seg`` with its certified numbers (the engine runs at ``eval_t``, rational).

    ``known_fast`` (``(lower, upper)`` of :func:`_fast_bounds`) and ``known_dropoff`` (``(sigma1,
    margin)``) are results already computed at ``eval_t`` (select's candidates): not recomputed.
    ``stop`` is passed to the depth proof (:func:`exactgrasp.depth`).
    Without a proof, ``depth_status`` is ``upper-bound`` when the contour search certified an
    escape route (``depth_bracket = (0, upper)``: only the upper side is certified), else
    ``not-proved``.
    """
    from ._segments import substitution_check

    P1, P2 = problem.polygons
    (e1, _), (e2, _) = seg.piece.start
    u1, u2 = seg.params(t)
    c1, c2 = contact_of(P1, e1, u1), contact_of(P2, e2, u2)
    pts = (P1.point(c1.edge, c1.u), P2.point(c2.edge, c2.u))
    s2 = seg.sigma2(t)
    sigma = sqrt(s2, Algebraic) if _is_rational(s2) else None
    g = PlannedGrasp(rotation, seg.index, seg.piece.features, _rat(t), ((c1.edge, c1.u), (c2.edge, c2.u)), pts,
                     s2, sigma, check if check is not None else substitution_check(problem, seg, t))
    if eval_t is None:
        eval_t = t
    sp = stance_problem(problem, seg, eval_t)
    g.evaluated_t = _rat(eval_t)
    g.evaluated_contacts = tuple((c.edge, c.u) for c in sp.contacts)
    g.evaluated_points = tuple(sp.finger_points)
    g.evaluated_sigma = sqrt(sp.sigma0_squared, Algebraic)
    g.evaluated_distance = _evaluation_distance(pts, g.evaluated_points)
    g.scene = _scene_mapping(scene_mapping, sp)
    status = api.grasp_status(sp)
    if not status.basket:
        g.notes.append(f"the evaluated stance is not a basket: {status.reason}")
        return g
    upper = None
    if prove or known_fast is None:
        r = api.depth(sp, mode=mode, fast=not prove, budget_seconds=budget_seconds, max_boxes=max_boxes,
                      stop=stop)
        g.fast_depth = r.fast_depth if prove else r.depth
        # The contour search's lowest certified escape route (an upper bound), when it found one.
        upper = r.depth_upper_bound
    else:
        g.fast_depth, upper = known_fast
    if prove:
        esc = r.escape
        if r.caged:
            g.depth_status = DepthStatus.CAGED
        elif r.depth is not None:
            g.depth, g.depth_status = r.depth, DepthStatus.PROVED
        elif esc is not None and esc.lower is not None:
            lo, hi = esc.relative_bracket
            # The contour search's value is not a lower bound (it can miss a lower saddle), so the
            # lower end is the proof's own sealed level; its certified route can lower the upper end.
            if upper is not None and (hi is None or compare(upper, hi) < 0):
                g.notes.append("the bracket's upper end is the contour search's certified escape route")
                hi = upper
            g.depth_bracket, g.depth_status = (lo, hi), DepthStatus.BRACKET if hi is not None \
                else DepthStatus.LOWER_BOUND
        else:
            _unproved(g, upper)
        if esc is not None and not esc.certified and not r.caged:
            g.proof_budget = esc.budget
            g.notes.append(f"the proof stopped at its budget ({esc.budget}, {esc.boxes} boxes); "
                           f"{g.proved_sides}")
    else:
        _unproved(g, upper)
    if dropoff:
        if known_dropoff is not None:
            g.sigma1, g.margin = known_dropoff
        else:
            # The water filling ranks stances (milliseconds); the proved opening is drop_off's default.
            d = api.drop_off(sp, mode=mode, fast=True)
            g.sigma1 = d.sigma1
            g.margin = d.margin
    if not g.exact_rational:
        g.notes.append(f"depth and drop-off are those of the rational stance evaluated_points (t = {g.evaluated_t} "
                       f"on the same piece), each finger within {short(g.evaluated_distance, 3)} of the exact "
                       "stance; the depth is not continuous in the fingers in general, so they are not "
                       "claimed for the exact stance itself")
    return g


def _unproved(g: PlannedGrasp, upper: Any) -> None:
    if upper is not None:
        # The escape height is at least 0 (every path starts at the grasp): the only lower bound
        # certified without a proof.
        g.depth_bracket, g.depth_status = (Rational(0), upper), DepthStatus.UPPER_BOUND
    elif g.fast_depth is None:
        g.depth_status = DepthStatus.UNKNOWN
    else:
        g.depth_status = DepthStatus.NOT_PROVED


def _evaluation_distance(points, evaluated) -> Any:
    """The larger of the two finger moves from the exact stance to the evaluated one.

    Exact when the move's square is rational; for a stance in ``Q(sqrt D)`` the square root of
    a rational upper bound of the square (from an exact enclosure): never an under-statement.
    """
    from ..geometry.vector import norm2, sub

    best = Rational(0)
    for p, q in zip(points, evaluated):
        d2 = _rat(norm2(sub(p, q)))
        if not _is_rational(d2):
            d2 = d2.enclosure(80)[1]
        best = max(best, Rational(d2))
    return Rational(0) if best == 0 else sqrt(best, Algebraic)
