"""The number-field modes of the API and the command line: ``exact``, ``auto``, ``float``.

A mode name chooses the :mod:`number field <exactgrasp.numbers.field>` an engine call
runs in (see that module for what each field constructs):

``exact``
    Rationals in, exact numbers throughout (gmpy2, quadratic fields, algebraic numbers
    with certified isolation).  No filtering.
``auto`` (the command line's default)
    Every irrational construction is a 53-bit interval that keeps an exact shadow; a sign
    the interval cannot decide is re-decided exactly, so the combinatorial answer is
    *always* the exact one; the headline numbers of a result are converted to their exact
    values, the others stay balls whose ``.exact()`` rebuilds the value.
``float``
    The same, but balls carry no exact shadow: anything the interval cannot decide raises
    :class:`~exactgrasp.errors.UncertainPredicateError` (never a guess); the numbers of a
    certain result are rigorous enclosures.

Every result records ``mode`` and ``filter`` (how many predicates the intervals decided,
how many fell back to exact, how many were uncertain).

Examples
--------
>>> from exactgrasp import load_scene, depth
>>> s = load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
...                 "fingers": [["1/2", "-1/2"], ["7/2", "-1/2"]]})
>>> r = depth(s, mode="auto")
>>> r.mode, r.depth == depth(s).depth
('auto', True)
"""
from __future__ import annotations

import dataclasses
from typing import Any, Dict

from .errors import InvalidModeError, UncertainPredicateError
from .numbers.ball import Ball
from .numbers.field import MODES, check_mode
from .numbers.kernel import exact_value

__all__ = ["MODES", "check_mode", "exact_value", "exactify", "uncertain_report", "InvalidModeError"]


def uncertain_report(mode: str, err: UncertainPredicateError) -> Dict[str, Any]:
    """The JSON the command line prints when the float path could not certify a result.

    Examples
    --------
    >>> uncertain_report("float", UncertainPredicateError("tie"))["certain"]
    False
    """
    return {"mode": mode, "certain": False, "uncertain": str(err),
            "hint": "rerun with --mode auto (exact fallback) or --mode exact"}


def exactify(obj: Any, _memo: Dict[int, Any] = None) -> Any:
    """A copy of an ``auto``-mode result with every ball replaced by its exact value.

    Object identity is preserved (a stance shared by a trace and the escape path stays
    one object), polygons get their exact vertices back, and a contour tracer is rebuilt
    on exact numbers (its arc polynomials are recomputed exactly on demand).  Used for
    certificates, which hold exact numbers only.

    Raises
    ------
    UncertainPredicateError
        For a ``float``-mode result (no exact shadow).

    Examples
    --------
    >>> from exactgrasp import depth, load_scene
    >>> s = load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
    ...                 "fingers": [["1", "-1"], ["3", "-1"]]})
    >>> r = exactify(depth(s, mode="auto"))
    >>> r.path[0].height == depth(s).path[0].height
    True
    """
    from .contact.contour import ContourTracer
    from .geometry.polygon import Polygon

    memo = {} if _memo is None else _memo
    key = id(obj)
    if key in memo:
        return memo[key]
    if isinstance(obj, Ball):
        out = obj.exact()
    elif isinstance(obj, (list, tuple)):
        items = [exactify(v, memo) for v in obj]
        out = items if isinstance(obj, list) else tuple(items)
    elif isinstance(obj, dict):
        out = {k: exactify(v, memo) for k, v in obj.items()}
    elif isinstance(obj, Polygon):
        out = Polygon(tuple(exactify(v, memo) for v in obj.vertices), obj.notes)
    elif isinstance(obj, ContourTracer):
        out = ContourTracer(exactify(obj.P, memo), exactify(obj.b, memo), exactify(obj.x1, memo),
                            exactify(obj.x2, memo), exactify(obj.P2, memo))
    elif dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        out = object.__new__(type(obj))
        memo[key] = out
        for f in dataclasses.fields(obj):
            object.__setattr__(out, f.name, exactify(getattr(obj, f.name), memo))
        return out
    else:
        out = obj
    memo[key] = out
    return out
