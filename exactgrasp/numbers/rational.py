"""Exact rational scalars: the :data:`Rational` type, parsing and printing.

Every exact rational in exactgrasp is a ``gmpy2.mpq``.  Input coming from
users (JSON, command line) is text, and :func:`parse_rational` reads it
exactly: ``"0.1"`` is one tenth, not the binary float closest to it, which
is why float *objects* are refused outright.

Examples
--------
>>> from exactgrasp.numbers.rational import parse_rational, to_decimal
>>> x = parse_rational("0.1") + parse_rational("1/5")
>>> x
mpq(3,10)
>>> to_decimal(parse_rational("2/3"), 5)
'0.66667'
"""
from __future__ import annotations

import decimal
import numbers
import re
from fractions import Fraction

import gmpy2

from exactgrasp.numbers import limits
from exactgrasp.numbers.errors import InvalidNumberError, InvalidNumberTypeError

__all__ = [
    "Rational",
    "parse_rational",
    "rational_to_text",
    "to_decimal",
    "is_rational",
    "as_rational",
    "exact_sum",
]

#: The rational scalar type of the library (``type(Rational(1))`` works).
Rational = gmpy2.mpq

_MPQ_TYPE = type(gmpy2.mpq(1))
_MPZ_TYPE = type(gmpy2.mpz(1))

# Decimal exponents beyond this would make the exact value astronomically
# long (10**100000 already has 100001 digits); refusing them keeps a hostile
# input such as "1e999999999" from exhausting memory.  The limits of the input
# live in :mod:`exactgrasp.numbers.limits` (this name is kept for old imports).
MAX_EXPONENT = limits.MAX_EXPONENT

_INTEGER_OR_FRACTION = re.compile(r"([+-]?)([0-9]+)(?:/([0-9]+))?")
_DECIMAL = re.compile(
    r"([+-]?)([0-9]*)(?:\.([0-9]*))?(?:[eE]([+-]?[0-9]+))?"
)
_NOT_FINITE = re.compile(r"[+-]?(nan|inf|infinity|snan)", re.IGNORECASE)


def _short(text: str, width: int = 60) -> str:
    """``repr`` of a text, abbreviated in the middle: an error message stays one readable line."""
    if len(text) <= width:
        return repr(text)
    return repr(text[: width // 2]) + f"...({len(text)} characters)..." + repr(text[-10:])


def _reject(message: str, text: str) -> InvalidNumberError:
    return InvalidNumberError(f"{_short(text)} is not an exact number: {message}", text=text[:200])


def _integer(digits: str, what: str, raw: str):
    # GMP parses (and later prints) integers of any length: Python's int() refuses
    # more than 4,300 digits, so it is never used on text here.
    limits.check_digits(digits, f"{_short(raw)}: {what}", raw)
    return gmpy2.mpz(digits)


def _parse_text(raw: str):
    text = raw.strip()
    if not text:
        raise _reject("the text is empty", raw)
    if _NOT_FINITE.fullmatch(text):
        raise _reject("only finite numbers are allowed (no nan or infinity)", raw)
    match = _INTEGER_OR_FRACTION.fullmatch(text)
    if match:
        sign, num, den = match.groups()
        p = _integer(num, "the numerator" if den is not None else "the integer", raw)
        q = _integer(den, "the denominator", raw) if den is not None else gmpy2.mpz(1)
        if q == 0:
            raise _reject("the denominator is zero", raw)
        value = gmpy2.mpq(p, q)
        return -value if sign == "-" else value
    match = _DECIMAL.fullmatch(text)
    if match and (match.group(2) or match.group(3)):
        sign, whole, frac, exp = match.groups()
        frac = frac or ""
        bound = limits.MAX_EXPONENT
        exponent = 0
        if exp is not None:
            magnitude = exp.lstrip("+-").lstrip("0") or "0"
            if len(magnitude) > len(str(bound)):
                raise _reject(f"the exponent is out of the supported range [-{bound}, {bound}] "
                              "(exactgrasp.numbers.limits.MAX_EXPONENT)", raw)
            exponent = -int(magnitude) if exp.startswith("-") else int(magnitude)
        if abs(exponent) > bound:
            raise _reject(
                f"the exponent {exponent} is out of the supported range "
                f"[-{bound}, {bound}] (exactgrasp.numbers.limits.MAX_EXPONENT)",
                raw,
            )
        mantissa = _integer((whole or "0") + frac, "the decimal mantissa", raw)
        exponent -= len(frac)
        if exponent >= 0:
            value = gmpy2.mpq(mantissa * gmpy2.mpz(10) ** exponent)
        else:
            value = gmpy2.mpq(mantissa, gmpy2.mpz(10) ** -exponent)
        return -value if sign == "-" else value
    if "/" in text:
        raise _reject(
            "a fraction must be written p/q with an optional sign and "
            "unsigned decimal integers p and q > 0",
            raw,
        )
    raise _reject(
        "expected an integer ('-12'), a fraction ('3/8'), a decimal "
        "('0.125') or a decimal in scientific notation ('1e-3')",
        raw,
    )


def parse_rational(value) -> Rational:
    """Read ``value`` as an exact :data:`Rational`.

    Parameters
    ----------
    value : int, Rational, fractions.Fraction, decimal.Decimal or str
        Text may hold an integer (``"-12"``), a fraction (``"3/8"``,
        ``"-3/8"``), a decimal (``"0.125"``, ``"-.5"``, ``"1."``) or a
        decimal in scientific notation (``"1e-3"``, ``"2.5E+2"``); it is
        read exactly from its decimal digits and surrounding white space
        is ignored.

    Returns
    -------
    Rational

    Raises
    ------
    InvalidNumberError
        For text that is empty, not finite (``"nan"``, ``"inf"``), has a
        zero denominator or is not a number; ``.text`` holds the text.
    InvalidNumberTypeError
        (also a ``TypeError``) for a binary ``float`` -- it is not exact --
        a ``bool`` or any other type.

    Examples
    --------
    >>> parse_rational(" -3/8 ")
    mpq(-3,8)
    >>> parse_rational("0.1")
    mpq(1,10)
    >>> parse_rational("2.5E+2")
    mpq(250,1)
    >>> parse_rational(0.1)
    Traceback (most recent call last):
    ...
    exactgrasp.errors.InvalidNumberTypeError: 0.1 is a binary float, which is not exact; pass the number as text such as '0.1' or as a fraction
    """
    if isinstance(value, bool):
        raise InvalidNumberTypeError(
            f"{value!r} is a boolean, not a number",
            text=repr(value), type_name="bool",
        )
    if isinstance(value, _MPQ_TYPE):
        return value
    if isinstance(value, (int, _MPZ_TYPE)):
        return gmpy2.mpq(int(value))
    if isinstance(value, str):
        return _parse_text(value)
    if isinstance(value, float):
        raise InvalidNumberTypeError(
            f"{value!r} is a binary float, which is not exact; pass the "
            "number as text such as '0.1' or as a fraction",
            text=repr(value), type_name="float",
        )
    if isinstance(value, decimal.Decimal):
        if not value.is_finite():
            raise _reject("only finite numbers are allowed (no nan or infinity)", str(value))
        num, den = value.as_integer_ratio()
        return gmpy2.mpq(num, den)
    if isinstance(value, (Fraction, numbers.Rational)):
        return gmpy2.mpq(int(value.numerator), int(value.denominator))
    raise InvalidNumberTypeError(
        f"a value of type {type(value).__name__} cannot be read as an exact "
        "number; use an int, a fraction or a decimal text",
        text=repr(value), type_name=type(value).__name__,
    )


def as_rational(value):
    """Return ``value`` as a :data:`Rational` when it is an exact rational
    scalar (int but not bool, Rational, Fraction), else ``None``.

    Unlike :func:`parse_rational` it never parses text and never raises:
    arithmetic operators use it to decide whether an operand is rational.

    Examples
    --------
    >>> as_rational(3), as_rational("3"), as_rational(True)
    (mpq(3,1), None, None)
    """
    if isinstance(value, _MPQ_TYPE):
        return value
    if isinstance(value, bool):
        return None
    if isinstance(value, (int, _MPZ_TYPE)):
        return gmpy2.mpq(int(value))
    if isinstance(value, Fraction):
        return gmpy2.mpq(value.numerator, value.denominator)
    return None


def exact_sum(terms, start=None):
    """The exact sum of many rationals, added pairwise (a balanced tree).

    Adding ``n`` rationals with unrelated denominators one by one costs about ``n``
    times the size of the final sum, whose denominator is the lcm of them all; pairwise
    addition keeps the operands balanced, which for the area or centroid of a polygon
    with thousands of rational vertices is ten times faster (same exact value).

    Examples
    --------
    >>> exact_sum([Rational(1, k) for k in range(1, 5)])
    mpq(25,12)
    >>> exact_sum([])
    mpq(0,1)
    """
    level = list(terms)
    if start is not None:
        level.append(start)
    if not level:
        return gmpy2.mpq(0)
    while len(level) > 1:
        nxt = [level[i] + level[i + 1] for i in range(0, len(level) - 1, 2)]
        if len(level) % 2:
            nxt.append(level[-1])
        level = nxt
    return gmpy2.mpq(level[0]) if isinstance(level[0], int) else level[0]


def is_rational(x) -> bool:
    """Whether ``x`` is an exact rational value.

    True for ints (not bools), :data:`Rational` and ``Fraction``, and for
    exact numbers of the library (``Quadratic``, ``Algebraic``) whose value
    is rational.

    Examples
    --------
    >>> is_rational(Rational(1, 3)), is_rational(2), is_rational(0.5)
    (True, True, False)
    """
    if as_rational(x) is not None:
        return True
    flag = getattr(x, "is_rational", None)
    return flag is True


def rational_to_text(q) -> str:
    """Exact text ``"p/q"`` of a rational, or ``"p"`` when it is an integer.

    The inverse of :func:`parse_rational` on its output.

    Examples
    --------
    >>> rational_to_text(Rational(-6, 4)), rational_to_text(Rational(5))
    ('-3/2', '5')
    """
    # gmpy2 writes "p/q" (or "p") itself, with GMP: no 4,300-digit limit of int -> str.
    return str(parse_rational(q))


def _check_digits(digits) -> int:
    if isinstance(digits, bool) or not isinstance(digits, int) or digits < 1:
        raise InvalidNumberError(
            f"digits must be a positive integer, not {digits!r}", text=repr(digits)
        )
    return digits


def decimal_exponent(q) -> int:
    """``floor(log10(q))`` for a rational ``q > 0``, computed exactly.

    Examples
    --------
    >>> decimal_exponent(Rational(999, 1000)), decimal_exponent(Rational(1000))
    (-1, 3)
    """
    num, den = int(q.numerator), int(q.denominator)
    # log10(2) ~ 30103/100000 gives a guess off by at most one or two.
    e = ((num.bit_length() - den.bit_length()) * 30103) // 100000
    while _ge_pow10(num, den, e + 1):
        e += 1
    while not _ge_pow10(num, den, e):
        e -= 1
    return e


def _ge_pow10(num: int, den: int, e: int) -> bool:
    if e >= 0:
        return num >= den * 10**e
    return num * 10**-e >= den


def _round_half_even(num: int, den: int) -> int:
    quo, rem = divmod(num, den)
    twice = 2 * rem
    if twice > den or (twice == den and quo % 2 == 1):
        quo += 1
    return quo


def decimal_digits(q, digits: int) -> tuple[int, str, int]:
    """Round ``q != 0`` to ``digits`` significant decimal digits.

    Returns ``(sign, digit_string, exponent)`` with
    ``|q| ~ d1.d2d3... * 10**exponent`` (the first digit has weight
    ``10**exponent``), rounded half to even.

    Examples
    --------
    >>> decimal_digits(Rational(-2, 3), 4)
    (-1, '6667', -1)
    >>> decimal_digits(Rational(9995, 10), 3)
    (1, '100', 3)
    """
    sign = -1 if q < 0 else 1
    a = abs(q)
    num, den = int(a.numerator), int(a.denominator)
    e = decimal_exponent(a)
    shift = digits - 1 - e
    if shift >= 0:
        n = _round_half_even(num * 10**shift, den)
    else:
        n = _round_half_even(num, den * 10**-shift)
    if n == 10**digits:
        # Rounding carried into a new leading digit (9.99... -> 10.0).
        n //= 10
        e += 1
    return sign, str(n), e


def format_decimal(sign: int, digit_string: str, exponent: int) -> str:
    """Lay out rounded digits as positional or scientific text.

    Positional notation is used for ``-12 <= exponent < len(digit_string)``
    (no digit would need to be invented), scientific ``d.ddde+XX``
    otherwise, as Python's ``'e'`` format writes exponents.

    Examples
    --------
    >>> format_decimal(1, "12500", 0), format_decimal(-1, "125", -3)
    ('1.2500', '-0.00125')
    >>> format_decimal(1, "125", 7)
    '1.25e+07'
    """
    digits = len(digit_string)
    prefix = "-" if sign < 0 else ""
    if 0 <= exponent < digits:
        whole, frac = digit_string[: exponent + 1], digit_string[exponent + 1:]
        return prefix + whole + ("." + frac if frac else "")
    if -12 <= exponent < 0:
        return prefix + "0." + "0" * (-exponent - 1) + digit_string
    mantissa = digit_string[0] + ("." + digit_string[1:] if digits > 1 else "")
    return f"{prefix}{mantissa}e{exponent:+03d}"


def to_decimal(q, digits: int = 30) -> str:
    """Decimal text of an exact number with ``digits`` significant digits.

    The value is rounded correctly (half to even) to exactly ``digits``
    significant digits (trailing zeros are kept, they are significant);
    zero is written ``"0"``.  Magnitudes from ``1e-12`` up to
    ``10**digits`` are written positionally, others in scientific notation
    (see :func:`format_decimal`).  ``Quadratic`` and ``Algebraic`` numbers
    are accepted too (their own ``to_decimal`` is used).

    Examples
    --------
    >>> to_decimal(Rational(1, 3), 5), to_decimal(Rational(5, 2), 1)
    ('0.33333', '2')
    >>> to_decimal(Rational(-1, 8), 3), to_decimal(0)
    ('-0.125', '0')
    >>> to_decimal(Rational(10**40, 3), 4)
    '3.333e+39'
    """
    digits = _check_digits(digits)
    r = as_rational(q)
    if r is None:
        method = getattr(q, "to_decimal", None)
        if method is None:
            r = parse_rational(q)
        else:
            return method(digits)
    if r == 0:
        return "0"
    return format_decimal(*decimal_digits(r, digits))
