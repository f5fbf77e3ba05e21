"""The planned grasp: one exact basket stance with its certified numbers (shared by place and select)."""
from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any, List, Optional, Tuple

from .. import api
from ..basket import proved as _proved
from ..errors import PlanningError
from ..numbers.kernel import compare, sqrt
from ..numbers import Algebraic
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
    #: A budget stopped the proof: ``depth_bracket`` holds the certified bracket.
    BRACKET = "bracket"
    #: The part is caged (proved): no escape.
    CAGED = "caged"
    #: Not proved (ranking only): ``fast_depth`` is a certified lower bound.
    LOWER_BOUND = "lower-bound"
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
    evaluated_t, evaluated_contacts, evaluated_sigma : exact
        The rational stance on the same piece the engine's depth and drop-off ran on; equal
        to ``t`` / ``contacts`` / ``sigma`` when those are rational (the engine takes rational
        contacts), else the rational ``t`` within ``2**-48`` of ``t``.
    fast_depth : exact number or None
        The contour search's depth (:func:`exactgrasp.depth` with ``fast=True``): a certified
        *lower bound* of the escape height (``proofs/escape_critical_values.md``).
    depth : exact number or None
        The proved escape height when ``depth_status`` is ``proved``.
    depth_bracket : (lo, hi) or None
        The certified bracket ``lo < depth <= hi`` when a budget stopped the proof.
    depth_status : DepthStatus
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
    fast_depth: Any = None
    depth: Any = None
    depth_bracket: Optional[Tuple[Any, Any]] = None
    depth_status: DepthStatus = DepthStatus.UNKNOWN
    sigma1: Any = None
    margin: Any = None
    scene: Optional[dict] = field(default=None, repr=False)
    notes: List[str] = field(default_factory=list)

    @property
    def exact_rational(self) -> bool:
        """Whether the stance is rational (then it is exactly the one the engine evaluated)."""
        return _is_rational(self.t)

    @property
    def certified_depth(self) -> Any:
        """The proved depth, else the bracket's lower end, else the fast lower bound (all lower bounds)."""
        if self.depth is not None:
            return self.depth
        if self.depth_bracket is not None:
            return self.depth_bracket[0]
        return self.fast_depth

    def __repr__(self) -> str:
        f = " / ".join(f"{k[0]}{i}" for k, i in self.features)
        d = {DepthStatus.PROVED: f"depth={short(self.depth)}",
             DepthStatus.BRACKET: f"depth in ({short(self.depth_bracket[0])}, {short(self.depth_bracket[1])}]"
             if self.depth_bracket else "depth=?",
             DepthStatus.CAGED: "caged",
             DepthStatus.LOWER_BOUND: f"depth>={short(self.fast_depth)}",
             DepthStatus.UNKNOWN: "depth=?"}[self.depth_status]
        m = f", margin={short(self.margin)}" if self.margin is not None else ""
        rot = "" if self.rotation == 0 else f", rotation t={self.rotation}"
        return f"PlannedGrasp({f}, sigma={short(self.sigma)}, {d}{m}{rot})"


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


def evaluate(problem, seg: Segment, t: Any, *, rotation: Any = 0, mode: str = "auto", prove: bool = False,
             dropoff: bool = True, budget_seconds: float = _proved.DEFAULT_BUDGET_SECONDS,
             max_boxes: int = _proved.DEFAULT_MAX_BOXES, eval_t: Any = None,
             scene_mapping: Optional[dict] = None, check: Optional[dict] = None) -> PlannedGrasp:
    """The grasp at ``t`` on ``seg`` with its certified numbers (the engine runs at ``eval_t``, rational)."""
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
    g.evaluated_sigma = sqrt(sp.sigma0_squared, Algebraic)
    g.scene = _scene_mapping(scene_mapping, sp)
    status = api.grasp_status(sp)
    if not status.basket:
        g.notes.append(f"the evaluated stance is not a basket: {status.reason}")
        return g
    r = api.depth(sp, mode=mode, fast=not prove, budget_seconds=budget_seconds, max_boxes=max_boxes)
    g.fast_depth = r.fast_depth if prove else r.depth
    if prove:
        esc = r.escape
        if r.caged:
            g.depth_status = DepthStatus.CAGED
        elif r.depth is not None:
            g.depth, g.depth_status = r.depth, DepthStatus.PROVED
        elif esc is not None and esc.lower is not None:
            lo = esc.lower - esc.U0
            hi = esc.upper - esc.U0 if esc.upper is not None else None
            if g.fast_depth is not None and compare(g.fast_depth, lo) > 0:
                # Both are certified lower bounds: the bracket keeps the better one.
                g.notes.append("the bracket's lower end is the fast depth (a certified lower bound above the "
                               "proof's own)")
                lo = g.fast_depth
            g.depth_bracket, g.depth_status = (lo, hi), DepthStatus.BRACKET
        else:
            g.depth_status = DepthStatus.LOWER_BOUND if g.fast_depth is not None else DepthStatus.UNKNOWN
        if esc is not None and not esc.certified and not r.caged:
            g.notes.append(f"the proof stopped at its budget ({esc.budget}, {esc.boxes} boxes); fast_depth is a "
                           "certified lower bound")
    elif g.fast_depth is not None:
        g.depth_status = DepthStatus.LOWER_BOUND
    if dropoff:
        # The water filling ranks stances (milliseconds); the proved opening is drop_off's default.
        d = api.drop_off(sp, mode=mode, fast=True)
        g.sigma1 = d.sigma1
        g.margin = d.margin
    return g
