"""Contact space ``U = [0, L]^2``: boundary parameters and arclength.

A contact is exact as ``(edge, u)`` with ``u`` in ``[0, 1]``; its arclength
``s = sum_{i<edge} |e_i| + u |e_edge|`` involves square roots of the squared
edge lengths, so ``s`` is reported as a decimal (for display and plots), while
all decisions use ``(edge, u)``.
"""
from __future__ import annotations

from typing import Any, List

import mpmath

from ..geometry.polygon import Polygon


def _mp(x: Any, dps: int):
    from ..numbers import Algebraic, Quadratic
    from ..numbers.ball import Ball

    if isinstance(x, Ball):
        if not x.has_exact:
            return mpmath.mpf(float(x))  # float mode: display value only
        x = x.exact()
    if isinstance(x, (Algebraic, Quadratic)):
        return mpmath.mpf(x.to_decimal(dps + 5))
    return mpmath.mpf(int(x.numerator)) / int(x.denominator) if hasattr(x, "numerator") else mpmath.mpf(x)


def edge_lengths(polygon: Polygon, dps: int = 40) -> List[Any]:
    """Edge lengths as mpmath numbers at ``dps`` digits (display only)."""
    with mpmath.workdps(dps):
        return [mpmath.sqrt(_mp(polygon.edge_length2(j), dps)) for j in range(polygon.n)]


def perimeter_decimal(polygon: Polygon, digits: int = 30) -> str:
    """Perimeter ``L`` as a decimal string with ``digits`` significant digits.

    Examples
    --------
    >>> from exactgrasp.geometry.polygon import Polygon
    >>> perimeter_decimal(Polygon.from_vertices([(0, 0), (3, 0), (0, 4)]), 5)
    '12.000'
    """
    with mpmath.workdps(digits + 10):
        total = mpmath.fsum(edge_lengths(polygon, digits + 10))
        return mpmath.nstr(total, digits, strip_zeros=False)


def arclength_decimal(polygon: Polygon, edge: int, u: Any, digits: int = 30) -> str:
    """Arclength ``s`` of the contact ``(edge, u)`` from vertex 0, counter-clockwise.

    Examples
    --------
    >>> from exactgrasp.geometry.polygon import Polygon
    >>> from exactgrasp.numbers import Rational
    >>> arclength_decimal(Polygon.from_vertices([(0, 0), (3, 0), (0, 4)]), 1, Rational(1, 2), 5)
    '5.5000'
    """
    with mpmath.workdps(digits + 10):
        lengths = edge_lengths(polygon, digits + 10)
        s = mpmath.fsum(lengths[: edge % polygon.n]) + _mp(u, digits + 10) * lengths[edge % polygon.n]
        return mpmath.nstr(s, digits, strip_zeros=False)


def arclength_float(polygon: Polygon, edge: int, u: Any) -> float:
    return float(arclength_decimal(polygon, edge, u, 17))
