"""The exact side of a conformance run: what exactgrasp proves about one scene, as plain JSON.

:func:`exact_answers` runs the front door (:mod:`exactgrasp.api`) on a scene and keeps, for
each quantity of the answer schema (:mod:`exactgrasp.conform.schema`), the exact value as
text in the tool-wide number convention (``p/q`` or ``root([c0, ..., cn], [lo, hi])``) with
a decimal for display.  The record is what the bundled suites cache
(``exactgrasp/conform/suites/*.json``), so a run compares without re-proving anything.

Quantities (all heights relative to the grasp, paper section III):

* ``basket`` -- whether the scene's fingers form a basket grasp (Definition 2, Lemma II.2),
  with the exact ``stability`` (``basket``, ``unstable``, ``degenerate``, ``not-equilibrium``);
* ``depth`` -- the **proved** escape height (:mod:`exactgrasp.basket.proved`): ``status``
  ``proved`` (an exact value), ``bracket`` (a budget stopped the proof: only
  ``lower < depth <= upper`` is certified), ``caged`` (no escape: infinite) or
  ``undetermined``;
* ``depth_theorem1`` -- Theorem 1's first puncture ``min{h-, h+, h1, h2} - h0`` (what an
  implementation of the paper computes, and the paper's lab code);
* ``fast_depth`` -- the contour search's escape level (not a bound of ``depth`` in general:
  ``proofs/escape_critical_values.md`` §6);
* ``sigma1`` / ``margin`` -- the drop-off opening of section V and ``sigma1 - sigma0``;
* ``limiting_kind`` -- the kind(s) of the critical point(s) at the proved depth
  (:class:`~exactgrasp.basket.critical.CriticalKind`), ``limiting_kind_theorem1`` -- the
  kind(s) of the stance(s) at Theorem 1's first puncture (``edge-edge``, ``vertex-edge``,
  ``edge-vertex``, ``vertex-vertex``, ``single-finger-edge``, ``single-finger-vertex``).
"""
from __future__ import annotations

from typing import Any, Dict, List, Optional

from ..numbers import number_from_json

__all__ = ["exact_answers", "exact_value", "ANSWERS_FORMAT"]

#: Version of the exact-answer record; bump when a quantity's meaning changes.
ANSWERS_FORMAT = "exactgrasp-conform-answers/1"


def _num(x: Any) -> Optional[Dict[str, str]]:
    if x is None:
        return None
    from ..io.report import num

    j = num(x)
    return {"exact": j["exact"], "decimal": j["decimal"]}


def exact_value(rec: Optional[Dict[str, str]]) -> Any:
    """The exact number of a record entry ``{"exact": text, ...}`` (``None`` passes through).

    Examples
    --------
    >>> exact_value({"exact": "root([-2, 0, 1], [1, 2])"}).to_decimal(6)
    '1.41421'
    >>> exact_value(None) is None
    True
    """
    if rec is None:
        return None
    return number_from_json(rec["exact"])


def _stance_kind(c) -> str:
    k = str(getattr(c.stance, "kind", ""))
    return k if c.source.is_contour else f"single-finger-{k}"


def exact_answers(scene, *, budget_seconds: Optional[float] = None, max_boxes: Optional[int] = None) -> Dict[str, Any]:
    """Every quantity of the conformance schema for one scene, exact (``auto`` mode: same values as exact).

    Parameters
    ----------
    scene : Scene or mapping or path
        Anything :func:`exactgrasp.load_scene` reads (a loaded scene is used as is).
    budget_seconds, max_boxes : optional
        Budgets of the escape proof (:func:`exactgrasp.depth`); when they stop it, ``depth``
        has ``status`` ``"bracket"``.

    Returns
    -------
    dict
        JSON-ready: ``basket``, ``stability``, ``reason``, ``depth`` (``status``, ``value``,
        ``lower``, ``upper``), ``depth_theorem1``, ``fast_depth``, ``sigma0``, ``sigma1``,
        ``margin``, ``limiting_kind``, ``limiting_kind_theorem1``, ``seconds``.

    Examples
    --------
    >>> a = exact_answers({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
    ...                    "fingers": [["1", "-1"], ["3", "-1"]]})
    >>> a["basket"], a["depth"]["status"], a["depth"]["value"]["decimal"][:8]
    (True, 'proved', '0.414213')
    >>> a["sigma1"]["decimal"][:6], a["limiting_kind"]
    ('2.8284', ['contour-plateau', 'single-finger-edge', 'two-contact-vertex'])
    """
    import time

    from .. import api
    from ..numbers.kernel import compare, to_algebraic
    from ..scene import Scene, load_scene

    t0 = time.perf_counter()
    sc = scene if isinstance(scene, Scene) else load_scene(scene)
    problem = api.problem_of(sc)
    kw: Dict[str, Any] = {}
    if budget_seconds is not None:
        kw["budget_seconds"] = budget_seconds
    if max_boxes is not None:
        kw["max_boxes"] = max_boxes
    res = api.depth(problem, mode="auto", **kw)
    g = res.grasp
    out: Dict[str, Any] = {"format": ANSWERS_FORMAT, "basket": bool(res.basket), "stability": str(g.stability),
                           "reason": res.reason or g.reason}
    if not res.basket:
        out.update(depth=None, depth_theorem1=None, fast_depth=None, sigma0=None, sigma1=None, margin=None,
                   limiting_kind=None, limiting_kind_theorem1=None)
        out["seconds"] = round(time.perf_counter() - t0, 3)
        return out
    esc = res.escape
    if res.caged:
        dep: Dict[str, Any] = {"status": "caged", "value": None, "lower": None, "upper": None}
    elif res.depth is not None:
        dep = {"status": "proved", "value": _num(res.depth), "lower": None, "upper": None}
    elif esc is not None and esc.lower is not None:
        dep = {"status": "bracket", "value": None, "lower": _num(esc.lower - res.h0),
               "upper": _num(esc.upper - res.h0) if esc.upper is not None else None}
    else:
        dep = {"status": "undetermined", "value": None, "lower": None, "upper": None}
    if esc is not None and esc.budget:
        dep["budget"] = esc.budget
    out["depth"] = dep
    fp = res.first_puncture
    out["depth_theorem1"] = _num(fp)
    out["fast_depth"] = _num(res.fast_depth)
    out["sigma0"] = _num(res.sigma0)
    crit = sorted({str(c.kind) for c in esc.critical}) if (esc is not None and dep["status"] == "proved") else None
    out["limiting_kind"] = crit
    th1: List[str] = []
    if fp is not None:
        fpa = to_algebraic(fp)
        for c in res.candidates:
            if compare(to_algebraic(c.height) - to_algebraic(res.h0), fpa) == 0:
                th1.append(_stance_kind(c))
    out["limiting_kind_theorem1"] = sorted(set(th1)) or None
    # Conformance is to the paper's section V value (the water filling).
    dres = api.drop_off(problem, mode="auto", fast=True)
    out["sigma1"] = _num(dres.sigma1)
    out["margin"] = _num(dres.margin)
    out["seconds"] = round(time.perf_counter() - t0, 3)
    return out
