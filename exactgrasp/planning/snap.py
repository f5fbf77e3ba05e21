"""``snap``: approximate fingers moved to an exact basket stance of the layout (or onto the boundary).

Fingers from CAD, shapely or a float computation are close to, but not exactly at, an
equilibrium: the exact engine rejects them.  ``snap`` reads them exactly (a binary float is
its exact binary value, a decimal its decimal value), and

* ``to="basket"``: along every basket piece of the layout (paper section II; both contact
  parameters affine in the piece parameter ``t``, :mod:`exactgrasp.planning._segments`) the
  stances whose two finger moves are both at most ``tolerance`` form an interval of ``t``
  (each move's square is a quadratic in ``t``, computed exactly); the piece with the smallest
  least total move wins, and on it the snapped stance is the **simplest** stance of that
  interval, chosen jointly for both fingers (one ``t`` moves both): the stance at which one of
  its coordinates -- the piece parameter, an edge parameter, a finger coordinate -- is the
  rational of smallest denominator that any coordinate reaches in the interval.  Fingers
  already exactly at a stance of the piece are kept as given.
* ``to="boundary"``: each finger alone to the simplest boundary point within ``tolerance``
  on the nearest edge (no equilibrium asked), chosen the same way.

Beyond ``tolerance`` it raises :class:`~exactgrasp.errors.SnapError` naming the nearest
stance and its distance.
"""
from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any, List, Optional, Sequence, Tuple

from .. import api
from ..errors import InvalidSceneError, PlanningError, SnapError
from ..geometry.vector import dot, norm2, sub
from ..numbers import Algebraic, Rational, parse_rational, rational_to_text
from ..numbers.kernel import sqrt
from ._grasp import short
from ._segments import Segment, _rat, basket_segments, contact_of, rational_inside

__all__ = ["snap", "SnapResult", "FingerMove", "simplest_between", "exact_number"]


def exact_number(value: Any, where: str) -> Any:
    """An approximate coordinate read exactly: ``float`` by its binary value, text by its decimal value."""
    if isinstance(value, bool) or value is None:
        raise InvalidSceneError("expected a number", field=where, value=value)
    if isinstance(value, float):
        if value != value or value in (float("inf"), float("-inf")):
            raise InvalidSceneError("not a finite number", field=where, value=value)
        f = Fraction(value)
        return Rational(f.numerator, f.denominator)
    try:
        return parse_rational(value)
    except Exception as exc:
        raise InvalidSceneError(f"not a number: {exc}", field=where, value=value) from None


def simplest_between(lo: Any, hi: Any) -> Any:
    """The rational of smallest denominator in ``[lo, hi]`` (rationals; the smallest such numerator in size).

    Examples
    --------
    >>> from exactgrasp.numbers import Rational
    >>> simplest_between(Rational(829, 1079) - Rational(1, 10**9), Rational(829, 1079) + Rational(1, 10**9))
    mpq(829,1079)
    >>> simplest_between(Rational(-1, 3), Rational(1, 2))
    mpq(0,1)
    """
    lo, hi = Rational(lo), Rational(hi)
    if lo > hi:
        raise ValueError("empty interval")
    if lo <= 0 <= hi:
        return Rational(0)
    if hi < 0:
        return -simplest_between(-hi, -lo)
    # The floor in integers: gmpy2.floor of a rational rounds through a 53-bit float.
    fl = Rational(int(lo.numerator) // int(lo.denominator))
    if fl == lo:
        return lo
    if fl + 1 <= hi:
        return fl + 1
    # lo and hi share the integer part: recurse on the reciprocals of the fractional parts.
    return fl + 1 / simplest_between(1 / (hi - fl), 1 / (lo - fl))


@dataclass(frozen=True)
class FingerMove:
    """Where one finger moved: from the given point to the exact contact, and how far (exact square)."""

    finger: int
    given: Tuple[Any, Any]
    point: Tuple[Any, Any]
    contact: Tuple[int, Any]
    distance_squared: Any

    @property
    def distance(self):
        return sqrt(self.distance_squared, Algebraic)

    def __repr__(self) -> str:
        return f"FingerMove(finger {self.finger} -> e{self.contact[0]}@{self.contact[1]}, by {short(self.distance, 3)})"


@dataclass
class SnapResult:
    """Result of :func:`snap`.

    Attributes
    ----------
    scene : Scene
        The part with the fingers at the snapped exact contacts.
    mapping : dict
        The same scene in the public format (exact strings).
    moves : (FingerMove, FingerMove)
    target : str
        ``"basket"`` or ``"boundary"``.
    tolerance : Rational
    piece, features : int, tuple or None
        The basket piece of the layout snapped to (``to="basket"``).
    nearest_distance_squared : Rational or None
        ``to="basket"``: the least total squared move to the piece (the snapped stance is the
        simplest one within ``tolerance``, at most that far from the given fingers).
    """

    scene: Any
    mapping: dict
    moves: Tuple[FingerMove, FingerMove]
    target: str
    tolerance: Any
    piece: Optional[int] = None
    features: Any = None
    nearest_distance_squared: Any = None
    notes: List[str] = field(default_factory=list)

    def __repr__(self) -> str:
        where = f" piece {self.piece}" if self.piece is not None else ""
        return f"SnapResult({self.target}{where}, moves {', '.join(short(m.distance, 3) for m in self.moves)})"


def _read_raw(scene) -> Tuple[dict, Any]:
    """The scene's mapping with its fingers taken out, and the fingers as given."""
    if hasattr(scene, "to_mapping"):
        m = scene.to_mapping()
        return m, m.pop("fingers", None)
    try:
        if isinstance(scene, (str, os.PathLike)) and not str(scene).lstrip().startswith("{"):
            with open(scene, encoding="utf-8") as fh:
                m = json.load(fh, parse_float=str)
        elif isinstance(scene, str):
            m = json.loads(scene, parse_float=str)
        else:
            m = dict(scene)
    except OSError as exc:
        raise InvalidSceneError(f"cannot read the scene: {exc.strerror or exc}", field="") from None
    except (ValueError, TypeError) as exc:
        raise InvalidSceneError(f"not a JSON scene: {exc}", field="") from None
    if not isinstance(m, dict):
        raise InvalidSceneError("a scene is a JSON object", field="")
    return m, m.pop("fingers", None)


def _given_points(part, fingers) -> List[Tuple[Any, Any]]:
    if fingers is None:
        raise InvalidSceneError("snapping needs two fingers", field="fingers")
    if not isinstance(fingers, (list, tuple)) or len(fingers) != 2:
        raise InvalidSceneError("expected two fingers", field="fingers")
    P = part.polygon
    out = []
    for i, f in enumerate(fingers):
        where = f"fingers[{i}]"
        if isinstance(f, dict):
            if "center" in f:
                raise PlanningError("snapping supports point fingers (a disc centre was given)", option="snap")
            try:
                e = int(f["edge"])
            except Exception:
                raise InvalidSceneError("expected {\"edge\": i, \"u\": u} or [x, y]", field=where) from None
            if not 0 <= e < P.n:
                raise InvalidSceneError(f"edge {e} out of range", field=where)
            out.append(P.point(e, exact_number(f.get("u", 0), where + ".u")))
        elif isinstance(f, (list, tuple)) and len(f) == 2:
            out.append((exact_number(f[0], where + "[0]"), exact_number(f[1], where + "[1]")))
        else:
            raise InvalidSceneError("expected a point [x, y] or {\"edge\": i, \"u\": u}", field=where)
    return out


def _window(a: Any, d: Any, f: Any, tol2: Any) -> Optional[Tuple[Any, Any]]:
    """The ``t`` in ``[0, 1]`` with ``|a + t d - f|^2 <= tol2`` (exact ends), or ``None``."""
    w = sub(a, f)
    A, B, C = norm2(d), dot(w, d), norm2(w)
    if A == 0:
        return (Rational(0), Rational(1)) if C <= tol2 else None
    disc = B * B - A * (C - tol2)
    if disc < 0:
        return None
    from ..numbers.quadratic import sqrt_of_rational

    r = sqrt_of_rational(disc)
    lo, hi = _rat((-B - r) / A), _rat((-B + r) / A)
    if hi < 0 or lo > 1:
        return None
    return (max(lo, Rational(0)) if lo < 0 else lo, min(hi, Rational(1)) if hi > 1 else hi)


def _simplest_t(funcs: Sequence[Tuple[Any, Any]], lo: Any, hi: Any) -> Any:
    """The ``t`` in ``[lo, hi]`` at which one of the affine ``f(t) = f0 + t f1`` is the simplest rational.

    ``funcs`` are the stance's coordinates as functions of ``t`` (the piece parameter itself,
    the edge parameters, the finger coordinates).  Each proposes the ``t`` at which its value is
    the simplest rational of its range over the window (:func:`simplest_between`); the choice
    is joint: the proposal whose value has the smallest denominator wins -- the stance at which
    *some* coordinate is the simplest number any coordinate reaches in the window -- then the
    one whose coordinates together are shortest, then the first in ``funcs`` order.  (At any
    ``t`` of the window a coordinate's denominator is at least its own simplest one, so no other
    stance of the window has a simpler coordinate.)
    """
    tl = rational_inside(lo, lo, hi)
    th = rational_inside(hi, lo, hi)
    if tl is None or th is None or tl > th:
        return None
    best = None
    for k, (f0, f1) in enumerate(funcs):
        if f1 == 0:
            continue
        a, b = sorted((f0 + tl * f1, f0 + th * f1))
        v = simplest_between(a, b)
        t = (v - f0) / f1
        total = sum(int(Rational(g0 + t * g1).denominator).bit_length() for g0, g1 in funcs)
        key = (int(v.denominator), total, k)
        if best is None or key < best[0]:
            best = (key, t)
    return None if best is None else best[1]


def snap(scene, fingers: Optional[Sequence] = None, *, tolerance="1/1000000", to: str = "basket",
         simplest: bool = True, mode: str = "auto") -> SnapResult:
    """Move approximate fingers to an exact basket stance of the layout, or onto the boundary.

    Parameters
    ----------
    scene : Scene, mapping, JSON text or path
        The part; its ``fingers`` (points ``[x, y]`` or ``{"edge", "u"}``, off the boundary
        allowed) are used unless ``fingers`` is given.
    fingers : two points, optional
        Python numbers (floats are read as their exact binary values), decimal strings,
        fractions.
    tolerance : number
        Largest move allowed for each finger (world units).
    to : ``"basket"`` or ``"boundary"``
    simplest : bool
        Take the simplest rational stance within ``tolerance`` (default) rather than the
        nearest one (a rational too: the least-squares point of a segment).
    mode : str
        Number field of the layout (every decision exact in any mode).

    Returns
    -------
    SnapResult

    Raises
    ------
    SnapError
        No stance (point) within ``tolerance``; names the nearest and its distance.

    Notes
    -----
    The basket pieces are the layout's (paper section II, Lemmas II.1 and II.2); the snapped
    stance's grasp status is re-decided exactly on the snapped scene.

    What is promised: ``snap`` returns the simplest exact stance within ``tolerance`` of the
    input (each finger moves at most ``tolerance``); "simplest" is one rule for both fingers
    together (the stance at which some coordinate -- piece parameter ``t``, edge parameter
    ``u``, finger ``x`` or ``y`` -- is the rational of smallest denominator in its window, then
    the stance whose coordinates are shortest in total).  Hence a stance whose parameters are
    the simplest rationals in a 1e-9 window is returned exactly: perturb a stance with a
    coordinate of denominator ``q`` by less than ``tolerance``, and when no *other* stance
    within ``tolerance`` has a coordinate of denominator ``<= q``, that stance comes back
    (``tests/test_planning_snap.py`` checks this premise independently).  A stance none of whose
    coordinates is simple (huge denominators from a tiny part) cannot be told from its
    neighbours by its numbers: a simpler stance within ``tolerance`` is returned instead, an
    equally exact basket within the stated move.  Fingers already exactly at a stance of the
    piece are returned unchanged.

    Examples
    --------
    >>> part = {"vertices": [["-4", "0"], ["-2", "-3"], ["3", "-3"], ["5", "-1"], ["4", "2"], ["-3", "3"]]}
    >>> fingers = [(-3.231696014828545, -1.1524559777571826), (3.8323293172690764, -2.1676706827309236)]
    >>> r = snap(part, fingers, tolerance="1e-9")     # floats from a CAD export
    >>> [m.point for m in r.moves]
    [(mpq(-3487,1079), mpq(-2487,2158)), (mpq(3817,996), mpq(-2159,996))]
    >>> r
    SnapResult(basket piece 2, moves 2.08e-17, 1.92e-16)
    """
    from ..scene import load_scene

    if to not in ("basket", "boundary"):
        raise PlanningError(f"snap target must be 'basket' or 'boundary', got {to!r}", option="snap")
    tol = exact_number(tolerance, "tolerance") if not isinstance(tolerance, type(Rational(0))) else tolerance
    if tol < 0:
        raise PlanningError("snap tolerance must be >= 0", option="snap")
    tol2 = tol * tol
    raw, given = _read_raw(scene)
    part = load_scene(raw)
    if any(r != 0 for r in part.finger_radius):
        raise PlanningError("snapping supports point fingers only", option="finger_radius")
    f = _given_points(part, fingers if fingers is not None else given)
    P = part.polygon
    if to == "boundary":
        return _snap_boundary(part, raw, f, tol, tol2)
    L = api.layout(part, mode=mode)
    best = None  # (total squared move at the nearest point, seg, nearest t)
    for seg in basket_segments(L, shared=False):
        (e1, a1), (e2, a2) = seg.piece.start
        (_, c1), (_, c2) = seg.piece.end
        A1, A2 = P.point(e1, a1), P.point(e2, a2)
        d1, d2 = sub(P.point(e1, c1), A1), sub(P.point(e2, c2), A2)
        w1, w2 = sub(A1, f[0]), sub(A2, f[1])
        den = norm2(d1) + norm2(d2)
        t = Rational(0) if den == 0 else -(dot(w1, d1) + dot(w2, d2)) / den
        t = min(max(t, Rational(0)), Rational(1))
        p1, p2 = P.point(e1, a1 + t * (c1 - a1)), P.point(e2, a2 + t * (c2 - a2))
        D = norm2(sub(p1, f[0])) + norm2(sub(p2, f[1]))
        window = None
        W1, W2 = _window(A1, d1, f[0], tol2), _window(A2, d2, f[1], tol2)
        if W1 is not None and W2 is not None and max(W1[0], W2[0]) <= min(W1[1], W2[1]):
            window = (max(W1[0], W2[0]), min(W1[1], W2[1]))
        key = (window is None, D)
        if best is None or key < best[0]:
            best = (key, seg, t, window, (p1, p2))
    if best is None:
        raise SnapError("the part has no basket stance to snap to", field="fingers", tolerance=tol, distance=None,
                        nearest=None)
    (no_window, D), seg, t_near, window, near_pts = best
    if no_window:
        far = max(norm2(sub(near_pts[0], f[0])), norm2(sub(near_pts[1], f[1])))
        dist = sqrt(far, Algebraic).to_decimal(6)
        feats = " / ".join(f"{k} {i}" for k, i in seg.piece.features)
        raise SnapError(f"no basket stance within {rational_to_text(tol)} of the fingers: the nearest is on piece "
                        f"{seg.index} ({feats}) at finger 1 {_pt(near_pts[0])}, finger 2 {_pt(near_pts[1])}, "
                        f"a move of {dist}", field="fingers", tolerance=tol, distance=dist,
                        nearest={"piece": seg.index, "features": seg.piece.features,
                                 "points": near_pts})
    t = t_near
    if simplest and D != 0:
        (e1, a1), (e2, a2) = seg.piece.start
        (_, c1), (_, c2) = seg.piece.end
        funcs = [(Rational(0), Rational(1)), (a1, c1 - a1), (a2, c2 - a2)]
        # The finger coordinates of *this* piece (the loop above left another piece's behind).
        for e, a, c in ((e1, a1, c1), (e2, a2, c2)):
            A0 = P.point(e, a)
            d0 = sub(P.point(e, c), A0)
            funcs += [(A0[0], d0[0]), (A0[1], d0[1])]
        ts = _simplest_t(funcs, window[0], window[1])
        if ts is not None:
            t = ts
    return _finish(part, raw, f, seg, t, tol, "basket", D)


def _pt(p) -> str:
    return f"({short(p[0], 8)}, {short(p[1], 8)})"


def _finish(part, raw, f, seg: Optional[Segment], t, tol, target, D, contacts=None) -> SnapResult:
    from ..scene import load_scene

    P = part.polygon
    if contacts is None:
        (e1, a1), (e2, a2) = seg.piece.start
        (_, c1), (_, c2) = seg.piece.end
        contacts = (contact_of(P, e1, a1 + t * (c1 - a1)), contact_of(P, e2, a2 + t * (c2 - a2)))
    m = dict(raw)
    m["fingers"] = [{"edge": c.edge, "u": rational_to_text(c.u)} for c in contacts]
    s = load_scene(m)
    moves = tuple(FingerMove(i + 1, f[i], s.finger_points[i], (c.edge, c.u), norm2(sub(s.finger_points[i], f[i])))
                  for i, c in enumerate(contacts))
    out = SnapResult(s, s.to_mapping(), moves, target, tol, seg.index if seg is not None else None,
                     seg.piece.features if seg is not None else None, D)
    if seg is not None and not api.grasp_status(s).basket:
        # The end of a piece can be a vertex contact whose corner test is not strict.
        out.notes.append("the snapped stance is at the end of a basket piece and is not itself a strict basket")
    return out


def _snap_boundary(part, raw, f, tol, tol2) -> SnapResult:
    P = part.polygon
    contacts = []
    for i, q in enumerate(f):
        best = None
        for e in range(P.n):
            a, b = P.edge(e)
            d = sub(b, a)
            u = min(max(dot(sub(q, a), d) / norm2(d), Rational(0)), Rational(1))
            D = norm2(sub(P.point(e, u), q))
            if best is None or D < best[0]:
                best = (D, e, u, a, d)
        D, e, u, a, d = best
        if D > tol2:
            dist = sqrt(D, Algebraic).to_decimal(6)
            raise SnapError(f"finger {i + 1} is {dist} from the boundary (nearest: edge {e} at u = "
                            f"{rational_to_text(u)}), beyond the snap tolerance {rational_to_text(tol)}",
                            field=f"fingers[{i}]", tolerance=tol, distance=dist,
                            nearest={"edge": e, "u": u})
        win = _window(a, d, q, tol2)
        if win is not None:
            ts = _simplest_t([(Rational(0), Rational(1)), (a[0], d[0]), (a[1], d[1])], win[0], win[1])
            if ts is not None:
                u = ts
        contacts.append(contact_of(P, e, u))
    return _finish(part, raw, f, None, None, tol, "boundary", None, contacts=tuple(contacts))
