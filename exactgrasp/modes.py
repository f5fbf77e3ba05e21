"""Choosing the number field an engine call runs in: ``exact``, ``auto`` or ``float``.

The engine's algorithms are written once over "the number field" (CGAL's
kernel idea).  This module only decides which field a call sees:

``exact``
    Rationals in, exact numbers throughout (gmpy2, quadratic fields,
    algebraic numbers with certified isolation).  No filtering.
``auto`` (the command line's default)
    Rational arithmetic on the input stays exact (gmpy2: as cheap as an
    interval), but every irrational construction -- a square root, a root of
    a contour quadratic or of the moment quartic -- is a
    :class:`~exactgrasp.numbers.ball.Ball`: a 53-bit interval that keeps an
    exact shadow.  Signs and comparisons on balls are decided by the interval
    when it excludes zero and re-decided exactly otherwise, so the
    combinatorial answer is *always* the exact one; the headline numbers of
    the result are converted to their exact values, the others stay balls
    whose ``.exact()`` rebuilds the value.
``float``
    The same, but balls carry no exact shadow: a root is compared with a
    rational exactly (by the signs of its polynomial), anything else the
    interval cannot decide raises
    :class:`~exactgrasp.errors.UncertainPredicateError` (never a guess);
    the numbers of a certain result are rigorous enclosures.

Every result records ``mode`` and ``filter`` (how many predicates the
intervals decided, how many fell back to exact, how many were uncertain).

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
import functools
import inspect
from typing import Any, Dict

from .errors import ExactGraspError, UncertainPredicateError
from .numbers.ball import Ball, filter_stats, set_field_mode

__all__ = ["MODES", "check_mode", "scene_in_mode", "in_mode", "exact_value", "InvalidModeError"]

MODES = ("exact", "auto", "float")


class InvalidModeError(ExactGraspError, ValueError):
    """An unknown mode name (``.mode`` holds it).

    Examples
    --------
    >>> try:
    ...     check_mode("fast")
    ... except ValueError as e:
    ...     e.mode
    'fast'
    """


def check_mode(mode: str) -> str:
    """``mode`` if it is one of :data:`MODES`, else :class:`InvalidModeError`.

    Examples
    --------
    >>> check_mode("auto")
    'auto'
    """
    if mode not in MODES:
        raise InvalidModeError(f"unknown mode {mode!r}; use one of {', '.join(MODES)}", mode=mode)
    return mode


def scene_in_mode(scene, mode: str):
    """The scene marked for ``mode`` (a copy; the scene itself for exact).

    The geometry stays exact rational: rational arithmetic on the input is
    exact and, with gmpy2, as cheap as an interval.  What changes with the
    mode is the kernel's *irrational constructions* (square roots, roots of
    the contour's quadratics and quartics), which become balls; see
    :mod:`exactgrasp.numbers.ball`.

    Examples
    --------
    >>> from exactgrasp import load_scene
    >>> s = load_scene({"vertices": [["0", "0"], ["1", "0"], ["0", "1"]]})
    >>> scene_in_mode(s, "float").number_mode, scene_in_mode(s, "exact") is s
    ('float', True)
    """
    check_mode(mode)
    if mode == "exact" or getattr(scene, "number_mode", "exact") == mode:
        return scene
    out = dataclasses.replace(scene)
    object.__setattr__(out, "number_mode", mode)
    return out


#: Headline numbers the exact path reports as :class:`Algebraic` (same type in auto mode).
_ALGEBRAIC_FIELDS = ("depth", "first_puncture", "sigma0", "sigma1", "margin", "depth_upper_bound")


def _like_exact_path(name: str, x: Any) -> Any:
    if name in _ALGEBRAIC_FIELDS:
        from .contact.exact import to_algebraic

        return to_algebraic(x)
    return x


def exact_value(x: Any) -> Any:
    """The exact value of an engine number (a ball's shadow, or ``x`` itself).

    Examples
    --------
    >>> from exactgrasp.numbers import Rational
    >>> exact_value(Ball.lazy(Rational(1, 3)) * 3), exact_value(Rational(2))
    (mpq(1,1), mpq(2,1))
    """
    return x.exact() if isinstance(x, Ball) else x


def in_mode(headline: tuple = ()):
    """Decorator: give an engine entry point a ``mode=`` keyword.

    ``headline`` names the result attributes converted to exact values in
    ``auto`` mode (they are what users compare and print).

    Examples
    --------
    >>> from exactgrasp import layout, load_scene
    >>> L = layout(load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]]}), mode="float")
    >>> L.mode, L.filter["uncertain"]
    ('float', 0)
    """

    def wrap(fn):
        @functools.wraps(fn)
        def run(scene, *args, mode: str = "exact", **kw):
            check_mode(mode)
            inherited = getattr(scene, "number_mode", "exact")
            if mode == "exact" and inherited != "exact":
                mode = inherited  # an engine-internal call on an already converted scene
            before = filter_stats()
            if mode == "exact":
                res = fn(scene, *args, **kw)
            else:
                old = set_field_mode(mode)
                try:
                    res = fn(scene_in_mode(scene, mode), *args, **kw)
                finally:
                    set_field_mode(old)
                if mode == "auto":
                    for name in headline:
                        v = getattr(res, name, None)
                        if isinstance(v, Ball):
                            object.__setattr__(res, name, _like_exact_path(name, v.exact()))
            after = filter_stats()
            stats = {k: after[k] - before[k] for k in after}
            object.__setattr__(res, "mode", mode)
            object.__setattr__(res, "filter", stats)
            return res

        run.__doc__ = (fn.__doc__ or "") + _MODE_DOC
        sig = inspect.signature(fn)
        run.__signature__ = sig.replace(parameters=list(sig.parameters.values()) + [
            inspect.Parameter("mode", inspect.Parameter.KEYWORD_ONLY, default="exact", annotation=str)])
        return run

    return wrap


_MODE_DOC = """
    The keyword ``mode`` (``"exact"``, ``"auto"`` or ``"float"``, see
    :mod:`exactgrasp.modes`) chooses the number field; the result records it in
    ``.mode`` and the filter counts in ``.filter``.  In ``float`` mode an
    undecidable sign raises :class:`~exactgrasp.errors.UncertainPredicateError`.
"""


def uncertain_report(mode: str, err: UncertainPredicateError) -> Dict[str, Any]:
    """The JSON the command line prints when the float path could not certify a result.

    Examples
    --------
    >>> uncertain_report("float", UncertainPredicateError("tie"))["certain"]
    False
    """
    return {"mode": mode, "certain": False, "uncertain": str(err),
            "hint": "rerun with --mode auto (exact fallback) or --mode exact"}


def exactify(obj: Any, scene=None, _memo: Dict[int, Any] = None) -> Any:
    """A copy of an ``auto``-mode result with every ball replaced by its exact value.

    Object identity is preserved (a stance shared by a trace and the escape
    path stays one object), polygons get their exact vertices back, and a
    contour tracer is rebuilt on the exact ``scene`` (its arc polynomials are
    recomputed exactly on demand).  Used for certificates, which hold exact
    numbers only.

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
        items = [exactify(v, scene, memo) for v in obj]
        out = items if isinstance(obj, list) else tuple(items)
    elif isinstance(obj, dict):
        out = {k: exactify(v, scene, memo) for k, v in obj.items()}
    elif isinstance(obj, Polygon):
        out = Polygon(tuple(exactify(v, scene, memo) for v in obj.vertices), obj.notes)
    elif isinstance(obj, ContourTracer):
        out = ContourTracer(exactify(obj.P, scene, memo), exactify(obj.b, scene, memo),
                            exactify(obj.x1, scene, memo), exactify(obj.x2, scene, memo),
                            exactify(obj.P2, scene, memo))
    elif dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        out = object.__new__(type(obj))
        memo[key] = out
        for f in dataclasses.fields(obj):
            object.__setattr__(out, f.name, exactify(getattr(obj, f.name), scene, memo))
        for extra in ("mode", "filter", "_free"):
            if extra in getattr(obj, "__dict__", {}):
                object.__setattr__(out, extra, obj.__dict__[extra])
        return out
    else:
        out = obj
    memo[key] = out
    return out
