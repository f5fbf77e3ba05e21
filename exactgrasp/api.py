"""The public engine entry points: the front door of the pipeline.

Each function takes a :class:`~exactgrasp.scene.Scene` (or an already reduced
:class:`~exactgrasp.geometry.problem.Problem`) and a number-field ``mode``, and

1. reduces the scene's fingers, once, to a point-finger problem
   (:func:`exactgrasp.fingers.reduce`: the only place that knows finger shapes);
2. runs the engine on it with the mode's number field active
   (:mod:`exactgrasp.numbers.field`; a value in a context variable, so calls in two
   threads with two modes do not interact);
3. returns the engine's result with its declared ``mode``, ``filter`` (how the
   predicates were decided) and ``reduction`` (what the front door did) filled in; in
   ``auto`` mode the headline numbers are converted to their exact values.

The keyword ``mode`` is ``"exact"`` (default), ``"auto"`` or ``"float"``; see
:mod:`exactgrasp.numbers.field`.  In ``float`` mode an undecidable sign raises
:class:`~exactgrasp.errors.UncertainPredicateError`.

Examples
--------
>>> from exactgrasp import load_scene
>>> s = load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
...                 "fingers": [["1/2", "-1/2"], ["7/2", "-1/2"]]})
>>> r = depth(s, mode="auto")
>>> r.mode, r.depth == depth(s).depth, r.filter["uncertain"]
('auto', True, 0)
"""
from __future__ import annotations

from typing import Any, Dict, Tuple

from . import fingers
from .basket import depth as _depth
from .basket import dropoff as _dropoff
from .errors import UncertainPredicateError
from .basket.proof_budget import DEFAULT_BUDGET_SECONDS, DEFAULT_MAX_BOXES, DEFAULT_PASSAGE_MAX_BOXES, check_budgets
from .numbers.ball import Ball
from .numbers.field import field_for, using
from .numbers.kernel import to_algebraic
from .statics import grasp as _grasp
from .statics import layout as _layout

__all__ = ["grasp_status", "layout", "depth", "drop_off", "problem_of"]


def problem_of(scene):
    """The point-finger problem of a scene (reduced once per scene; see :func:`exactgrasp.fingers.reduce`).

    Examples
    --------
    >>> from exactgrasp import load_scene
    >>> s = load_scene({"vertices": [["0", "0"], ["4", "0"], ["0", "3"]]})
    >>> problem_of(s).polygons[0] is s.polygon
    True
    """
    return fingers.reduce(scene)


def _run(fn, scene, mode: str, *args) -> Tuple[Any, Any, Any]:
    """``fn(problem, *args)`` in a fresh field of ``mode``: ``(result, problem, field)``."""
    field = field_for(mode)
    problem = fingers.reduce(scene)
    with using(field):
        res = fn(problem, *args)
    return res, problem, field


def _exact_headline(res, mode: str, names: Tuple[str, ...], algebraic: Tuple[str, ...] = ()) -> None:
    """In auto mode, replace the named ball-valued attributes by their exact values."""
    if mode != "auto":
        return
    for name in names:
        v = getattr(res, name)
        if isinstance(v, Ball):
            v = v.exact()
            setattr(res, name, to_algebraic(v) if name in algebraic else v)


#: Relative width (to ``max(1, |x|)``) above which a float-mode headline number is declined:
#: float mode's numbers are double-precision enclosures, and a wider one (an ill-conditioned
#: root's ball carried along a walk) says less than the user asked for.
FLOAT_REPORT_WIDTH = 2.0 ** -24


def _float_headline(res, mode: str, names: Tuple[str, ...]) -> None:
    """In float mode, decline (exit 3) when a named headline ball is too wide to report.

    Every sign on the way was certified, so the enclosure is right; it is declined, as an
    undecided sign is, because a value known only to ``0.43 +/- 0.37`` is not a float answer
    (``--mode auto`` gives it exactly).
    """
    if mode != "float":
        return
    for name in names:
        v = getattr(res, name)
        if not isinstance(v, Ball) or v.has_exact:
            continue
        b = v.finite_bounds()
        if b is None:
            continue
        lo, hi = b
        if hi - lo > FLOAT_REPORT_WIDTH * max(1, abs(lo), abs(hi)):
            raise UncertainPredicateError(
                f"float mode: {name} is enclosed only in [{float(lo):.9g}, {float(hi):.9g}], wider than "
                f"{FLOAT_REPORT_WIDTH:.3g} relative; --mode auto gives it exactly", value=name)


def _stamp(res, mode: str, field) -> Dict[str, int]:
    stats = field.stats.as_dict()
    res.mode = mode
    res.filter = stats
    return stats


def grasp_status(scene, *, mode: str = "exact"):
    """Classify the scene's two finger contacts (paper Definition 2, Lemma II.2).

    Disc fingers are decided exactly on the part (:mod:`exactgrasp.fingers.disc`); point
    fingers by :func:`exactgrasp.statics.grasp.grasp_status`.

    Examples
    --------
    >>> from exactgrasp import load_scene
    >>> s = load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
    ...                 "fingers": [["1", "-1"], ["3", "-1"]]})
    >>> g = grasp_status(s)
    >>> g.equilibrium, g.basket, str(g.kind)
    (True, True, 'edge-edge')
    """
    import dataclasses

    res, _, field = _run(_grasp.grasp_status, scene, mode)
    lemma = res.lemma_value
    if mode == "auto" and isinstance(lemma, Ball):
        lemma = lemma.exact()
    # The status may be a reduction's shared record: the call's own numbers go on a copy.
    return dataclasses.replace(res, lemma_value=lemma, mode=mode, filter=field.stats.as_dict())


def layout(scene, prune: bool = True, *, mode: str = "exact"):
    """All two-finger equilibrium stances of the part at its pose, classified (paper section II).

    See :func:`exactgrasp.statics.layout.layout`; ``prune`` toggles the certified pair filter
    (the result is the same either way).

    Examples
    --------
    >>> from exactgrasp import load_scene
    >>> L = layout(load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]]}), mode="float")
    >>> L.mode, L.filter["uncertain"], len(L.by_stability("basket"))
    ('float', 0, 2)
    """
    res, problem, field = _run(_layout.layout, scene, mode, prune)
    _stamp(res, mode, field)
    res.reduction = fingers.report_for(problem, res, None)
    return res


def depth(scene, *, mode: str = "exact", fast: bool = False,
          budget_seconds: float = DEFAULT_BUDGET_SECONDS, max_boxes: int = DEFAULT_MAX_BOXES,
          stop=None):
    """The depth of the basket grasp formed by the scene's fingers, proved (paper section III, extended).

    ``depth`` is the true escape height above the grasp (the least rise of the centre of mass
    along any collision-free path that frees the part), exact, with a two-sided certificate
    (:mod:`exactgrasp.basket.proved`); ``first_puncture`` is Theorem 1's value and
    ``fast_depth`` the contour search's (:mod:`exactgrasp.basket.depth`), both kept beside it.
    When a budget stops the proof, ``depth`` is ``None`` and ``escape`` holds the certified
    bracket; a caged part has ``caged = True``.  ``fast=True`` skips the proof: ``depth`` is
    then the contour search's value, not a certified bound (an upper bound when its
    ``escape_certified`` is true: Theorem 1 overlooks saddles on other components of the
    two-contact set, ``proofs/escape_critical_values.md`` §6).
    ``stop`` (a callable, polled between the proof's rounds) ends the proof early the same way
    as its budgets, with ``escape.budget == "stopped"``.

    Disc fingers also report (in ``reduction``) a rigorous lower bound from the point-finger
    problem at the same contacts (``proofs/disc_bound.md``, Lemma 3: its proved depth, or its
    proof's sealed level when a quarter of the budget stops it; none with ``fast``), and the
    first-order error term; the proof is of the certified polygonal problem.

    Examples
    --------
    >>> from exactgrasp import load_scene
    >>> s = load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
    ...                 "fingers": [["1", "-1"], ["3", "-1"]]})
    >>> r = depth(s)
    >>> r.basket, r.depth.to_decimal(10), r.escape.certified
    (True, '0.4142135624', True)
    """
    check_budgets(budget_seconds, max_boxes)
    res, problem, field = _run(_depth.depth, scene, mode)
    if not fast:
        with using(field):
            from .basket import proved as _proved  # numpy and scipy only when a proof runs

            _proved.attach(problem, res, budget_seconds, max_boxes, stop=stop)
    headline = ("depth", "first_puncture", "h0", "sigma0", "depth_upper_bound", "fast_depth")
    _float_headline(res, mode, headline)
    _exact_headline(res, mode, headline,
                    ("depth", "first_puncture", "sigma0", "depth_upper_bound", "fast_depth"))
    _stamp(res, mode, field)
    # Lemma 3's lower bound needs the point-finger escape height's certified lower side: the
    # proof's (a quarter of the budget; its sealed level when it stops), never the contour
    # search's value, which is not a lower bound.  None with ``fast``.
    res.reduction = fingers.report_for(
        problem, res, None if fast else
        (lambda plain: depth(plain, mode=mode, budget_seconds=budget_seconds / 4, max_boxes=max(1, max_boxes // 4),
                             stop=stop)))
    return res


def drop_off(scene, *, mode: str = "exact", fast: bool = False,
             budget_seconds: float = DEFAULT_BUDGET_SECONDS, max_boxes: int = DEFAULT_PASSAGE_MAX_BOXES,
             stop=None):
    """The drop-off opening ``sigma1`` and the safety margin ``sigma1 - sigma0`` (paper section V, extended).

    ``sigma1`` is the least finger opening at which the part passes between the fingers (fingers
    on their line, gravity ignored, the centre of mass crossing the finger line only between
    them), exact, with a two-sided proof (:mod:`exactgrasp.basket.proved_dropoff`,
    ``proofs/passage.md``); ``paper_sigma1`` is the paper's water filling
    (:mod:`exactgrasp.basket.dropoff`), always kept beside it.  When a budget stops the proof,
    ``sigma1`` and ``margin`` are ``None`` and ``passage`` holds the certified bracket (as the
    depth's convention).  ``fast=True`` skips the proof: ``sigma1`` is then the water filling's.
    ``stop`` (a callable, polled between the proof's rounds) ends the proof early the same way
    as its budgets, with ``passage.budget == "stopped"``.

    Examples
    --------
    >>> from exactgrasp import load_scene
    >>> s = load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
    ...                 "fingers": [["1", "-1"], ["3", "-1"]]})
    >>> r = drop_off(s, fast=True)
    >>> r.sigma1.to_decimal(8), str(r.saddles[0].kind), r.passage is None
    ('2.8284271', 'edge-edge', True)
    """
    check_budgets(budget_seconds, max_boxes)
    res, problem, field = _run(_dropoff.drop_off, scene, mode)
    res.paper_sigma1 = res.sigma1
    if not fast:
        with using(field):
            from .basket import proved_dropoff as _proved_dropoff  # numpy and scipy only when a proof runs

            _proved_dropoff.attach(problem, res, budget_seconds, max_boxes, stop=stop)
    headline = ("sigma0", "sigma1", "margin", "paper_sigma1")
    _float_headline(res, mode, headline)
    _exact_headline(res, mode, headline, headline)
    _stamp(res, mode, field)
    res.reduction = fingers.report_for(problem, res, None)
    return res
