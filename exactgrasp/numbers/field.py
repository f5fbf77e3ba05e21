"""The number fields an engine call can run in: a value passed down, never a global flag.

The engine's algorithms are written once over "the number field" (CGAL's kernel idea);
they never ask which field they run in.  A field decides only what the *irrational
constructions* of the kernel return -- a square root, the roots of a contour quadratic or
of the moment quartic -- and owns the statistics of how its predicates were decided:

:class:`ExactField` (``"exact"``)
    Rationals, quadratic fields and real algebraic numbers with certified isolation.
:class:`LazyField` (``"auto"``)
    Irrational constructions are :class:`~exactgrasp.numbers.ball.Ball` intervals that keep
    an exact shadow: a sign the interval cannot decide is re-decided exactly, so every
    answer is the exact one (CGAL's lazy exact numbers).
:class:`FloatField` (``"float"``)
    The same intervals without shadows: an undecidable sign raises
    :class:`~exactgrasp.errors.UncertainPredicateError`, never a guess.

Rational arithmetic on the input stays exact in every field (gmpy2 is as cheap as an
interval).  A field is made active for a block with :func:`using`; the context variable
behind it (:mod:`exactgrasp.numbers.context`) is per thread and per task.

Examples
--------
>>> from exactgrasp.numbers import Rational
>>> from exactgrasp.numbers.kernel import sqrt
>>> with using(LazyField()) as f:
...     r = sqrt(Rational(2))
...     (r * r - 2).sign(), f.stats.fallback
(0, 1)
>>> with using(ExactField()):
...     sqrt(Rational(2))
Quadratic('0', '1', 2)
"""
from __future__ import annotations

from contextlib import contextmanager
from typing import Any, Callable, Iterator, List, Optional, Tuple

from exactgrasp.errors import InvalidModeError
from exactgrasp.numbers import context
from exactgrasp.numbers.algebraic import real_roots as _algebraic_real_roots
from exactgrasp.numbers.ball import Ball, ball_real_roots, ball_sqrt, rational_quadratic_roots
from exactgrasp.numbers.exactops import quadratic_roots_exact
from exactgrasp.numbers.quadratic import Quadratic
from exactgrasp.numbers.rational import Rational
from exactgrasp.numbers.stats import FilterStats

__all__ = ["MODES", "NumberField", "ExactField", "LazyField", "FloatField", "field_for", "using", "current",
           "check_mode"]

#: The mode names of the command line and the API, one per field class.
MODES = ("exact", "auto", "float")


class NumberField:
    """Base class: what a field constructs for irrational quantities, and its statistics.

    Attributes
    ----------
    name : str
        The mode name (``"exact"``, ``"auto"`` or ``"float"``).
    stats : FilterStats
        How this field's predicates were decided (counted while it is active).
    keeps_algebraic_shadow : bool
        Whether balls built in this field keep an exact recipe through irrational
        constructions (read by the ball kernel).
    """

    name = "exact"
    keeps_algebraic_shadow = True
    #: Whether irrational constructions are balls (the engine's filtered fast paths, which
    #: build those balls directly from certified doubles, apply only then).
    builds_balls = False

    def __init__(self) -> None:
        self.stats = FilterStats()

    def __repr__(self) -> str:
        return f"{type(self).__name__}()"

    # -- irrational constructions on rational input --------------------------------------
    def irrational_quadratic_roots(self, c: Any, b: Any, a: Any, disc: Any) -> List[Tuple[Any, int]]:
        """The two simple roots of ``a x^2 + b x + c`` (rational, ``disc > 0`` not a square), lower first."""
        return quadratic_roots_exact([c, b, a])

    def rational_real_roots(self, p) -> List[Any]:
        """Distinct real roots, ascending, of a polynomial with rational coefficients."""
        return _algebraic_real_roots(p)

    def irrational_sqrt(self, q: Any, exact_type: Any) -> Any:
        """``sqrt(q)`` for a rational ``q > 0`` that is not a square."""
        return exact_type.sqrt(q)

    def irrational_times_sqrt(self, a: Any, d: Any) -> Any:
        """``a * sqrt(d)`` for rationals ``a`` and ``d > 0``, ``d`` not a square."""
        return Quadratic(0, a, d)

    # -- checks that need exact values ------------------------------------------------------
    def lazy_checks(self) -> Optional["NumberField"]:
        """The field in which an add-on test that decides ties exactly runs (``None``: it cannot).

        Such tests (the escape slide-off test) use lazy balls for speed: in the exact field
        they run in a private lazy field, so the call's own counts stay those of exact
        arithmetic; in the lazy field they run in it; the float field has no exact values.
        """
        return LazyField()


class ExactField(NumberField):
    """Exact numbers throughout (see the module docstring)."""

    name = "exact"


class LazyField(NumberField):
    """Filtered intervals with exact shadows (``auto`` mode; see the module docstring)."""

    name = "auto"
    keeps_algebraic_shadow = True
    builds_balls = True

    def irrational_quadratic_roots(self, c, b, a, disc):
        return rational_quadratic_roots(c, b, a, disc)

    def rational_real_roots(self, p):
        return ball_real_roots([Ball.lazy(Rational(c)) for c in p])

    def irrational_sqrt(self, q, exact_type):
        return ball_sqrt(Rational(q))

    def irrational_times_sqrt(self, a, d):
        return a * ball_sqrt(d)

    def lazy_checks(self):
        return self


class FloatField(LazyField):
    """Intervals without shadows (``float`` mode; see the module docstring)."""

    name = "float"
    keeps_algebraic_shadow = False

    def lazy_checks(self):
        return None


_CLASSES = {"exact": ExactField, "auto": LazyField, "float": FloatField}


def check_mode(mode: str) -> str:
    """``mode`` if it is one of :data:`MODES`, else :class:`~exactgrasp.errors.InvalidModeError`.

    Examples
    --------
    >>> check_mode("auto")
    'auto'
    >>> try:
    ...     check_mode("fast")
    ... except ValueError as e:
    ...     e.mode
    'fast'
    """
    if mode not in _CLASSES:
        raise InvalidModeError(f"unknown mode {mode!r}; use one of {', '.join(MODES)}", mode=mode)
    return mode


def field_for(mode: str) -> NumberField:
    """A new field (with fresh statistics) for a mode name.

    Examples
    --------
    >>> field_for("float").name, type(field_for("auto")).__name__
    ('float', 'LazyField')
    """
    return _CLASSES[check_mode(mode)]()


def current() -> NumberField:
    """The active field of this context (the default exact field outside :func:`using`)."""
    return context.active()


@contextmanager
def using(field: NumberField) -> Iterator[NumberField]:
    """Make ``field`` the active number field for the block (per thread / task).

    Examples
    --------
    >>> f = FloatField()
    >>> with using(f):
    ...     current() is f
    True
    >>> current() is f
    False
    """
    token = context.FIELD.set(field)
    try:
        yield field
    finally:
        context.FIELD.reset(token)


def run_in(field: NumberField, fn: Callable, *args: Any, **kw: Any) -> Any:
    """``fn(*args, **kw)`` with ``field`` active."""
    with using(field):
        return fn(*args, **kw)


context.set_default(ExactField())
