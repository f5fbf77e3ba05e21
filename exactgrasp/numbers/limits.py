"""The limits of the input, in one place.

Scenes and certificates are untrusted input: a file, a number or a polynomial can be
made large enough to exhaust memory or time long before any geometry is computed.
Every reader of exactgrasp enforces the limits below and refuses what exceeds them
with a one-line error naming the field (exit status 2); values inside the limits are
read exactly (integers of any length up to :data:`MAX_DIGITS`, without Python's
4,300-digit conversion limit, which exactgrasp never relies on: integers are parsed
and printed by GMP).

========================  ==================  ==================================================
limit                     value               what it bounds
========================  ==================  ==================================================
``MAX_FILE_BYTES``        64 MiB              size of a scene or certificate file (or text)
``MAX_NESTING``           64                  depth of nested JSON arrays and objects
``MAX_DIGITS``            100,000             decimal digits of one integer: a numerator, a
                                              denominator, a decimal mantissa, a ``root``
                                              coefficient, a JSON integer
``MAX_EXPONENT``          100,000             ``|e|`` of a decimal exponent (``1e-3``)
``MAX_INDEX_DIGITS``      1,000               digits of a JSON integer read as a Python ``int``
                                              (indices and counts in a certificate; exact
                                              numbers there are strings)
``MAX_ROOT_DEGREE``       64                  degree of a ``root([c0, ..., cn], ...)`` polynomial
``MAX_ROOT_BITS``         65,536              bits of one ``root`` coefficient (about 19,700
                                              decimal digits)
``MAX_ROOT_SIZE``         1,048,576           degree x largest coefficient bits of one ``root``
                                              (the cost of isolating its roots grows with both)
``MAX_ROOT_NUMBERS``      200,000             ``root(...)`` numbers in one certificate
``MAX_ISOLATION_WORK``    2**28               word operations (64-bit additions) of one exact
                                              real root isolation of degree 3 or more (a
                                              second or two); beyond it the engine stops
                                              with exit status 4 (``EngineLimitError``)
``MAX_RESULTANT_DEGREE``  512                 degree of the polynomial of ``x + y``, ``x * y``...
                                              of two algebraic numbers (``deg x * deg y``; a
                                              few seconds at the limit), exit status 4 beyond
``MAX_RESULTANT_SIZE``    8,388,608           its degree x coefficient bits, estimated before
                                              it is computed; exit status 4 beyond
========================  ==================  ==================================================

The last three bound work rather than input: a polynomial inside the other limits, or one
computed from such numbers, can have roots so close for its size (``2^-6000`` apart at
degree 64) that isolating them exactly takes longer than any certificate should (the
engine's own polynomials need at most a few hundred thousand word operations, most a few
hundred); and ``cos^2 + sin^2`` of two ``root`` numbers of degree 64 is a number of degree up
to 4,096, whose resultant and factorisation take hours (the engine's own arithmetic stays
at degree 64 or less, the test suite's at 256 and size 2.1 million).

The engine writes ``root`` numbers of degree at most 4 in practice (roots of the moment
quartic and their rational shifts), with coefficients of a few hundred bits for inputs of
a few digits, so a genuine certificate is far inside these limits; a ``root`` of degree
10**5, which would take minutes to isolate, is refused at once.

The limits are module constants (read at call time), so an embedding application may
change them, e.g. ``exactgrasp.numbers.limits.MAX_DIGITS = 10**6``.  The command line
adds run-time budgets (``--budget-seconds``, ``--max-memory``; see ``exactgrasp.cli``).

Examples
--------
>>> from exactgrasp.numbers import limits
>>> limits.MAX_DIGITS, limits.MAX_ROOT_DEGREE
(100000, 64)
>>> limits.check_digits("12345", "the numerator")
>>> limits.check_digits("9" * 100001, "the numerator")
Traceback (most recent call last):
...
exactgrasp.errors.InvalidNumberError: the numerator has 100001 digits, more than the limit of 100000 (exactgrasp.numbers.limits.MAX_DIGITS)
"""
from __future__ import annotations

from exactgrasp.numbers.errors import InvalidNumberError

__all__ = [
    "MAX_FILE_BYTES",
    "MAX_NESTING",
    "MAX_DIGITS",
    "MAX_EXPONENT",
    "MAX_INDEX_DIGITS",
    "MAX_ROOT_DEGREE",
    "MAX_ROOT_BITS",
    "MAX_ROOT_SIZE",
    "MAX_ROOT_NUMBERS",
    "MAX_ISOLATION_WORK",
    "MAX_RESULTANT_DEGREE",
    "MAX_RESULTANT_SIZE",
    "check_digits",
    "check_root",
    "table",
]

#: Bytes of one scene or certificate (file or text).
MAX_FILE_BYTES = 64 * 1024 * 1024
#: Depth of nested JSON arrays and objects (a scene needs 4, a certificate about 8).
MAX_NESTING = 64
#: Decimal digits of one integer in a number's text.
MAX_DIGITS = 100_000
#: Largest ``|exponent|`` of a decimal in scientific notation (``10**100000`` has 100,001 digits).
MAX_EXPONENT = 100_000
#: Digits of a JSON integer read as a Python ``int`` (a certificate's indices and counts).
MAX_INDEX_DIGITS = 1_000
#: Degree of the polynomial of one ``root(...)`` number.
MAX_ROOT_DEGREE = 64
#: Bits of one coefficient of a ``root(...)`` polynomial.
MAX_ROOT_BITS = 65_536
#: Degree times largest coefficient bits of one ``root(...)`` polynomial.
MAX_ROOT_SIZE = 1 << 20
#: ``root(...)`` numbers in one certificate.
MAX_ROOT_NUMBERS = 200_000
#: Degree of the polynomial of a sum, difference, product or quotient of two algebraic numbers
#: (the product of their degrees; about 5 seconds at 512 for short coefficients).
MAX_RESULTANT_DEGREE = 512
#: Degree times coefficient bits (estimated before it is computed) of that polynomial (about
#: 4 seconds at the limit).
MAX_RESULTANT_SIZE = 1 << 23
#: Word operations (additions of 64-bit words) of one exact real root isolation.
MAX_ISOLATION_WORK = 1 << 28


def check_digits(digits: str, what: str, text: str = "") -> None:
    """Refuse a digit string longer than :data:`MAX_DIGITS` (``what`` names it in the message).

    Raises
    ------
    InvalidNumberError
        With ``limit="max_digits"``, ``digits`` (the count) and ``text``.
    """
    if len(digits) > MAX_DIGITS:
        raise InvalidNumberError(
            f"{what} has {len(digits)} digits, more than the limit of {MAX_DIGITS} "
            "(exactgrasp.numbers.limits.MAX_DIGITS)",
            text=text[:80], limit="max_digits", digits=len(digits))


def check_root(degree: int, bits: int, text: str = "") -> None:
    """Refuse a ``root(...)`` polynomial beyond :data:`MAX_ROOT_DEGREE`, :data:`MAX_ROOT_BITS`
    or :data:`MAX_ROOT_SIZE` (``bits``: the largest coefficient's bit length).

    Raises
    ------
    InvalidNumberError
        With ``limit`` naming the limit exceeded.

    Examples
    --------
    >>> check_root(4, 600)
    >>> check_root(100000, 1)
    Traceback (most recent call last):
    ...
    exactgrasp.errors.InvalidNumberError: a root(...) polynomial of degree 100000 is beyond the limit of 64 (exactgrasp.numbers.limits.MAX_ROOT_DEGREE)
    """
    short = text[:80]
    if degree > MAX_ROOT_DEGREE:
        raise InvalidNumberError(
            f"a root(...) polynomial of degree {degree} is beyond the limit of {MAX_ROOT_DEGREE} "
            "(exactgrasp.numbers.limits.MAX_ROOT_DEGREE)", text=short, limit="max_root_degree", degree=degree)
    if bits > MAX_ROOT_BITS:
        raise InvalidNumberError(
            f"a root(...) coefficient of {bits} bits is beyond the limit of {MAX_ROOT_BITS} bits "
            "(exactgrasp.numbers.limits.MAX_ROOT_BITS)", text=short, limit="max_root_bits", bits=bits)
    if degree * bits > MAX_ROOT_SIZE:
        raise InvalidNumberError(
            f"a root(...) polynomial of degree {degree} with {bits}-bit coefficients is beyond the limit "
            f"degree x bits <= {MAX_ROOT_SIZE} (exactgrasp.numbers.limits.MAX_ROOT_SIZE)",
            text=short, limit="max_root_size", degree=degree, bits=bits)


def table() -> dict:
    """The current limits by name (for reports and the README).

    Examples
    --------
    >>> table()["MAX_NESTING"]
    64
    """
    return {name: globals()[name] for name in __all__ if name.startswith("MAX_")}
