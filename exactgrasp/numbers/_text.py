"""The exact text form of algebraic numbers.

A rational is written ``"p/q"`` (or ``"p"``).  An irrational real algebraic
number is written::

    root([c0, c1, ..., cn], [lo, hi])

with the integer coefficients of its minimal polynomial, low -> high
degree, and an isolating interval with rational ends (``"p/q"`` or any
text :func:`~exactgrasp.numbers.rational.parse_rational` reads).  For
instance ``root([-2, 0, 1], [4/3, 3/2])`` is the square root of 2.

This module only reads and writes the syntax; validation of the meaning
(one root in the interval...) is done by ``Algebraic.from_text``.

Examples
--------
>>> format_root([-2, 0, 1], Rational(4, 3), Rational(3, 2))
'root([-2, 0, 1], [4/3, 3/2])'
>>> parse_root(" root( [-2,0,1] , [1.4, 3/2] ) ")
([-2, 0, 1], mpq(7,5), mpq(3,2))
"""
from __future__ import annotations

import math
import re

import gmpy2

from exactgrasp.numbers import limits
from exactgrasp.numbers.errors import InvalidNumberError
from exactgrasp.numbers.rational import Rational, _short, parse_rational, rational_to_text

__all__ = ["format_root", "parse_root", "looks_like_root", "simplest_between"]

_ROOT = re.compile(
    r"root\s*\(\s*\[(?P<coeffs>[^\[\]]*)\]\s*,\s*\[(?P<interval>[^\[\]]*)\]\s*\)"
)
_INTEGER = re.compile(r"[+-]?[0-9]+")


def looks_like_root(text: str) -> bool:
    """Whether ``text`` is meant as the ``root(...)`` form.

    Examples
    --------
    >>> looks_like_root("root([1, 1], [0, 1])"), looks_like_root("1/2")
    (True, False)
    """
    return text.strip().startswith("root")


def format_root(coeffs, lo, hi) -> str:
    """Write the ``root([...], [lo, hi])`` text.

    Examples
    --------
    >>> format_root((1, 0, -3), Rational(-2), Rational(-1))
    'root([1, 0, -3], [-2, -1])'
    """
    # GMP prints integers of any length (Python's int -> str stops at 4,300 digits).
    body = ", ".join(str(gmpy2.mpz(c)) for c in coeffs)
    return f"root([{body}], [{rational_to_text(lo)}, {rational_to_text(hi)}])"


def parse_root(text: str):
    """Read the ``root(...)`` text into ``(coeffs, lo, hi)``.

    Raises
    ------
    InvalidNumberError
        If the syntax is wrong, a coefficient is not an integer, an end is
        not a rational or ``lo > hi``; ``.text`` holds the text.  Also beyond the
        limits of :mod:`exactgrasp.numbers.limits` (degree, coefficient bits,
        degree x bits), checked before any root is isolated (``.limit`` names it).

    Examples
    --------
    >>> parse_root("root([1, 2], [-1, 0])")
    ([1, 2], mpq(-1,1), mpq(0,1))
    """
    match = _ROOT.fullmatch(text.strip())
    if not match:
        raise InvalidNumberError(
            f"{_short(text)} is not of the form 'root([c0, c1, ..., cn], [lo, hi])'",
            text=text[:200],
        )
    items = match.group("coeffs").split(",")
    # The degree is refused before a single coefficient is converted.
    limits.check_root(len(items) - 1, 0, text)
    coeffs = []
    for item in items:
        item = item.strip()
        if not _INTEGER.fullmatch(item):
            raise InvalidNumberError(
                f"in {_short(text)}: the coefficient {_short(item, 30)} is not an integer",
                text=text[:200],
            )
        limits.check_digits(item.lstrip("+-"), f"in {_short(text)}: a coefficient", text)
        coeffs.append(int(gmpy2.mpz(item)))
    limits.check_root(len(coeffs) - 1, max(abs(c).bit_length() for c in coeffs), text)
    ends = [item.strip() for item in match.group("interval").split(",")]
    if len(ends) != 2:
        raise InvalidNumberError(
            f"in {_short(text)}: the interval must have exactly two ends [lo, hi]",
            text=text[:200],
        )
    try:
        lo, hi = (parse_rational(end) for end in ends)
    except InvalidNumberError as err:
        raise InvalidNumberError(f"in {_short(text)}: {err.message}", text=text[:200]) from None
    if lo > hi:
        raise InvalidNumberError(
            f"in {_short(text)}: the interval is empty (lo > hi)", text=text[:200]
        )
    return coeffs, lo, hi


def simplest_between(a, b):
    """The simplest rational strictly between two exact numbers ``a < b``.

    Simplest means smallest denominator, then smallest absolute numerator;
    it is found by the continued fraction (Stern-Brocot) descent, so only
    comparisons with integers, ``floor``, subtraction of an integer and
    reciprocals of the endpoints are needed.  ``b`` may be ``None`` for
    +infinity.

    Examples
    --------
    >>> simplest_between(Rational(13, 10), Rational(7, 5))
    mpq(4,3)
    >>> simplest_between(Rational(-1, 2), Rational(1, 3))
    mpq(0,1)
    >>> simplest_between(Rational(5, 2), None)
    mpq(3,1)
    """
    # Each step maps the interval by t -> 1/(t - floor(t)); the answer is
    # rebuilt from the recorded integer parts (a finite continued fraction).
    sign = 1
    if b is not None and b <= 0:
        a, b, sign = -b, -a, -1
    elif a < 0:
        return Rational(0)
    parts = []
    while True:
        whole = math.floor(a)
        candidate = whole + 1
        if b is None or candidate < b:
            value = Rational(candidate)
            break
        parts.append(whole)
        if a == whole:
            a, b = 1 / (b - whole), None
        else:
            a, b = 1 / (b - whole), 1 / (a - whole)
    for whole in reversed(parts):
        value = whole + 1 / value
    return sign * Rational(value)
