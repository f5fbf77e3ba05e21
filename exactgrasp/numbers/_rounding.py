"""Correct rounding of irrational numbers known through enclosures.

An irrational number is never exactly halfway between two decimals or two
doubles, so tightening a rational enclosure ``[lo, hi]`` until both ends
round to the same result always terminates, and the common result is the
correctly rounded value: rounding is monotone, so everything between ``lo``
and ``hi`` rounds the same way.

Examples
--------
>>> import gmpy2
>>> def sqrt2(bits):
...     scale = 2 ** bits
...     root = int(gmpy2.isqrt(2 * scale * scale))
...     return gmpy2.mpq(root, scale), gmpy2.mpq(root + 1, scale)
>>> decimal_from_enclosure(sqrt2, 20)
'1.4142135623730950488'
>>> float_from_enclosure(sqrt2)
1.4142135623730951
"""
from __future__ import annotations

from typing import Callable, Tuple

from exactgrasp.numbers.rational import decimal_digits, format_decimal

__all__ = ["decimal_from_enclosure", "float_from_enclosure"]

Enclosure = Callable[[int], Tuple[object, object]]

# A bug elsewhere (a rational value passed here, an enclosure that never
# shrinks) would otherwise loop forever; a million bits is far beyond any
# legitimate need.
_MAX_BITS = 1 << 20

# Halfway between the largest double and 2**1024: from here on, rounding to
# nearest gives infinity, which float() reports as OverflowError.
_OVERFLOW = 2**1024 - 2**970


def decimal_from_enclosure(enclose: Enclosure, digits: int) -> str:
    """Correctly rounded decimal text of an irrational number.

    Parameters
    ----------
    enclose : callable
        ``enclose(bits)`` returns rationals ``lo <= x <= hi`` with relative
        width at most about ``2**-bits``.
    digits : int
        Significant digits wanted.

    Returns
    -------
    str
        As :func:`exactgrasp.numbers.rational.to_decimal` writes it.

    Examples
    --------
    >>> import gmpy2
    >>> third = lambda bits: (gmpy2.mpq(1, 3), gmpy2.mpq(1, 3))
    >>> decimal_from_enclosure(third, 3)
    '0.333'
    """
    bits = digits * 4 + 16
    while bits <= _MAX_BITS:
        lo, hi = enclose(bits)
        if (lo > 0 and hi > 0) or (lo < 0 and hi < 0):
            low = decimal_digits(lo, digits)
            if low == decimal_digits(hi, digits):
                return format_decimal(*low)
        bits *= 2
    raise ArithmeticError("decimal rounding did not converge; is the number rational?")


def float_from_enclosure(enclose: Enclosure) -> float:
    """The double nearest to an irrational number.

    Raises
    ------
    OverflowError
        When the number is beyond the range of doubles (as ``float`` of a
        huge ``int`` does).

    Examples
    --------
    >>> import gmpy2
    >>> float_from_enclosure(lambda bits: (gmpy2.mpq(1, 3), gmpy2.mpq(1, 3)))
    0.3333333333333333
    """
    bits = 64
    while bits <= _MAX_BITS:
        lo, hi = enclose(bits)
        try:
            low, high = float(lo), float(hi)
        except OverflowError:
            if lo >= _OVERFLOW or hi <= -_OVERFLOW:
                raise OverflowError("the number is too large to convert to float") from None
            bits *= 2  # only an end overflows: tighten and retry
            continue
        if low == high:
            return low
        bits *= 2
    raise ArithmeticError("float rounding did not converge; is the number rational?")
