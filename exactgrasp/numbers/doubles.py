"""Exact rationals as doubles: nearest, directed (outward) and power-of-two scaled.

Doubles appear in exactgrasp only in certified filters (which bound their own error and
fall back to exact arithmetic) and in display.  Three things go wrong when a rational is
simply passed to ``float()``: beyond about 1.8e308 it raises ``OverflowError``; below
about 2.2e-308 it loses relative precision (subnormals) and then becomes 0, which breaks
the *relative* error bounds the filters rely on; and it rounds to nearest (or truncates),
so ``[float(lo), float(hi)]`` need not contain ``[lo, hi]``.  This module gives each use
its conversion:

* :func:`to_double` -- nearest double, ``+-inf`` instead of an exception (display);
* :func:`double_below` / :func:`double_above` -- the largest double ``<= q`` and the
  smallest ``>= q``, so an interval written with them encloses the exact one;
* :func:`scale_exponent` / :func:`scaled` -- an exact power-of-two rescaling that brings a
  whole set of numbers into ``[-1, 1]`` before conversion: the signs of the homogeneous
  predicates the filters evaluate (cross products, determinants) do not change under a
  positive scaling, and after it no double overflows and only numbers negligible against
  the largest one underflow (the filters' absolute error terms cover them).

Examples
--------
>>> import gmpy2
>>> q = gmpy2.mpq(1, 10)
>>> double_below(q) < q < double_above(q), double_above(q) == to_double(q)
(True, True)
>>> to_double(gmpy2.mpq(10) ** 400)
inf
>>> k = scale_exponent([gmpy2.mpq(10) ** 400, gmpy2.mpq(3)])
>>> scaled([gmpy2.mpq(10) ** 400], k)[0] <= 1.0
True
"""
from __future__ import annotations

import math
from typing import Iterable, List

import gmpy2

__all__ = ["to_double", "double_below", "double_above", "scale_exponent", "scaled", "exact_of_double"]

_mpq = gmpy2.mpq
_MPQ = type(_mpq(0))
_INF = float("inf")


def _as_mpq(x):
    if type(x) is _MPQ:
        return x
    if isinstance(x, int):
        return _mpq(x)
    return _mpq(x)


def exact_of_double(f: float):
    """The exact rational value of a finite double.

    Examples
    --------
    >>> exact_of_double(0.5)
    mpq(1,2)
    """
    return _mpq(*f.as_integer_ratio())


def to_double(x) -> float:
    """The double nearest an exact rational (or the float of any number), ``+-inf`` beyond range.

    Examples
    --------
    >>> import gmpy2
    >>> to_double(gmpy2.mpq(1, 3)), to_double(-gmpy2.mpq(10) ** 309)
    (0.3333333333333333, -inf)
    """
    try:
        return float(x)
    except OverflowError:  # exact numbers beyond the doubles (gmpy2, Algebraic and Quadratic raise)
        return _INF if x > 0 else -_INF


def _directed(q, up: bool) -> float:
    q = _as_mpq(q)
    f = to_double(q)
    if math.isinf(f):
        if (f > 0) == up:
            return f
        return math.nextafter(f, 0.0)  # the largest finite double, on the right side of q
    e = exact_of_double(f)
    if up and e < q:
        return math.nextafter(f, _INF)
    if not up and e > q:
        return math.nextafter(f, -_INF)
    return f


def double_below(q) -> float:
    """The largest double ``<= q`` (``-inf`` if ``q`` is below every double).

    Examples
    --------
    >>> import gmpy2
    >>> double_below(gmpy2.mpq(1, 3)) < gmpy2.mpq(1, 3), double_below(gmpy2.mpq(1, 2))
    (True, 0.5)
    """
    return _directed(q, False)


def double_above(q) -> float:
    """The smallest double ``>= q`` (``+inf`` if ``q`` is above every double).

    Examples
    --------
    >>> import gmpy2
    >>> double_above(gmpy2.mpq(1, 3)) > gmpy2.mpq(1, 3), double_above(gmpy2.mpq(10) ** 400)
    (True, inf)
    """
    return _directed(q, True)


def _log2_floor(q) -> int:
    """``floor(log2 |q|)`` up to one (from bit lengths), for ``q != 0``."""
    return int(gmpy2.mpz(abs(q.numerator)).bit_length()) - int(gmpy2.mpz(q.denominator).bit_length())


def scale_exponent(values: Iterable) -> int:
    """An integer ``k`` with ``max |v| * 2**-k`` in ``[1/4, 1]`` (``0`` if all are zero).

    Examples
    --------
    >>> import gmpy2
    >>> scale_exponent([gmpy2.mpq(3), gmpy2.mpq(-5)]), scale_exponent([0])
    (3, 0)
    """
    best = None
    for v in values:
        v = _as_mpq(v)
        if v != 0:
            e = _log2_floor(v)
            if best is None or e > best:
                best = e
    return 0 if best is None else best + 1


def scaled(values: Iterable, k: int) -> List[float]:
    """``[to_double(v * 2**-k) for v in values]``, the scaling done exactly.

    Examples
    --------
    >>> import gmpy2
    >>> scaled([gmpy2.mpq(3), gmpy2.mpq(1, 2)], 2)
    [0.75, 0.125]
    """
    f = _mpq(1, 1 << k) if k >= 0 else _mpq(1 << -k)
    return [to_double(_as_mpq(v) * f) for v in values]
