"""Exact evaluations and roots on exact numbers only (rationals, quadratic, algebraic).

The exact half of the kernel: what the exact number field computes, and what a lazy
ball replays when its interval cannot decide (:meth:`exactgrasp.numbers.ball.Ball.exact`).
Nothing here builds a ball, so the replay of a recipe is the exact path's own arithmetic
whatever field is active.

Examples
--------
>>> from exactgrasp.numbers import Rational, Quadratic
>>> quadratic_roots_exact([Rational(-2), 0, 1])[1][0] == Quadratic.sqrt(2)
True
>>> ratfun_at_exact([1, 0, 1], [0, 1], Rational(1, 3))
mpq(10,3)
"""
from __future__ import annotations

from typing import Any, List, Sequence, Tuple

from exactgrasp.numbers.algebraic import Algebraic
from exactgrasp.numbers.quadratic import Quadratic
from exactgrasp.numbers.rational import Rational
from exactgrasp.numbers.upoly import peval, trim

__all__ = ["quadratic_roots_exact", "ratfun_at_exact", "poly_at_exact"]


def poly_at_exact(p: Sequence, x: Any) -> Any:
    """Value of a rational polynomial at an exact ``x``."""
    if isinstance(x, Algebraic):
        if x.is_rational:
            return peval(p, x.as_rational())
        return x.apply_rational_function(list(p) or [0], [1])
    return peval(p, x)


def ratfun_at_exact(num: Sequence, den: Sequence, x: Any) -> Any:
    """``num(x) / den(x)`` at an exact ``x`` (an irrational algebraic ``x``: one resultant)."""
    if isinstance(x, Algebraic):
        if x.is_rational:
            return peval(num, x.as_rational()) / peval(den, x.as_rational())
        return x.apply_rational_function(list(num) or [0], list(den))
    return peval(num, x) / peval(den, x)


def quadratic_roots_exact(p: Sequence) -> List[Tuple[Any, int]]:
    """Real roots, with multiplicities and ascending, of a rational polynomial of degree <= 2.

    Roots are rationals or :class:`Quadratic` numbers of one field.
    """
    q = trim(p)
    if len(q) > 3:
        raise ValueError("degree > 2")
    if len(q) <= 1:
        return []
    if len(q) == 2:
        return [(Rational(-q[0]) / q[1], 1)]
    c, b, a = (Rational(v) for v in q)
    disc = b * b - 4 * a * c
    if disc < 0:
        return []
    if disc == 0:
        return [(-b / (2 * a), 2)]
    r1 = Quadratic(-b / (2 * a), -1 / (2 * a), disc)
    r2 = Quadratic(-b / (2 * a), 1 / (2 * a), disc)
    if r1.is_rational:
        r1, r2 = Rational(r1.a), Rational(r2.a)
    # r1 = m - k sqrt(disc), r2 = m + k sqrt(disc) with k = 1/(2a): ordered by the sign of a.
    lo, hi = (r1, r2) if a > 0 else (r2, r1)
    return [(lo, 1), (hi, 1)]
