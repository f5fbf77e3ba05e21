"""Numbers ``a + b sqrt(d)`` of a real quadratic field.

Many quantities of planar grasp geometry (lengths, normalised directions)
are square roots of rationals; arithmetic in Q(sqrt d) is closed and much
cheaper than general :class:`~exactgrasp.numbers.algebraic.Algebraic`
arithmetic.  Sums and products of numbers from two *different* fields are
not quadratic: they raise
:class:`~exactgrasp.errors.IncompatibleFieldsError` and the caller
converts with :meth:`Quadratic.to_algebraic`.  Comparisons work across
fields.

Examples
--------
>>> from exactgrasp.numbers.quadratic import Quadratic
>>> x = Quadratic(1, 1, 2)                  # 1 + sqrt 2
>>> x * x
Quadratic('3', '2', 2)
>>> Quadratic.sqrt(12), Quadratic.sqrt("3/4")
(Quadratic('0', '2', 3), Quadratic('0', '1/2', 3))
>>> Quadratic.sqrt(2) < Quadratic.sqrt(3) < 2
True
"""
from __future__ import annotations

from functools import lru_cache

import gmpy2

from exactgrasp.numbers.algebraic import Algebraic, _irrational, _simplest_between
from exactgrasp.numbers._text import format_root
from exactgrasp.numbers._flint import fmpz_poly
from exactgrasp.numbers._poly import irrational_hash, sign_at
from exactgrasp.numbers._rounding import decimal_from_enclosure, float_from_enclosure
from exactgrasp.numbers.errors import (
    IncompatibleFieldsError,
    InvalidNumberError,
    NumberZeroDivisionError,
)
from exactgrasp.numbers.rational import (
    Rational,
    _check_digits,
    as_rational,
    parse_rational,
    rational_to_text,
)
from exactgrasp.numbers.rational import to_decimal as _rational_to_decimal

__all__ = ["Quadratic", "sqrt_of_rational", "squarefree_split"]

_mpq = gmpy2.mpq
_SIXTEENTH = _mpq(1, 16)
_CLOSE_CONJUGATE = _mpq(1, 1024)  # (1/32)^2
_ZERO = _mpq(0)


_SMALL_PRIMES = [p for p in range(2, 1000) if all(p % q for q in range(2, int(p ** 0.5) + 1))]


@lru_cache(maxsize=4096)
def _squarefree_int(n: int) -> tuple:
    """``n = square**2 * free``.

    Radicands here are discriminants with dozens of digits, which a full
    factorisation can take seconds on; so square factors are removed by trial
    division by the primes below 1000 and a final perfect-square test.  A
    leftover square of a large prime is harmless: ``free`` is then not
    square-free, ``is_rational`` is still exact (a perfect square is always
    detected), and values of the same field with different radicands are
    compared through :class:`~exactgrasp.numbers.Algebraic`.
    """
    square, free = 1, 1
    m = gmpy2.mpz(n)
    for prime in _SMALL_PRIMES:
        if prime * prime > m:
            break
        if m % prime:
            continue
        # All factors at once (GMP): a radicand of a part scaled by 1e-2200 holds 2**7000.
        m, exp = gmpy2.remove(m, prime)
        exp = int(exp)
        square *= prime ** (exp // 2)
        if exp % 2:
            free *= prime
    if m > 1:
        root, exact = gmpy2.iroot(m, 2)
        if exact:
            square *= int(root)
        else:
            free *= int(m)
    return square, free


def squarefree_split(q) -> tuple:
    """Write ``sqrt(q)`` as ``s * sqrt(f)``: rational ``s``, squarefree int ``f``.

    Parameters
    ----------
    q : Rational
        ``q > 0``.

    Examples
    --------
    >>> squarefree_split(Rational(12)), squarefree_split(Rational(3, 4))
    ((mpq(2,1), 3), (mpq(1,2), 3))
    """
    num, den = int(q.numerator), int(q.denominator)
    # sqrt(n/m) = sqrt(n*m) / m
    square, free = _squarefree_int(num * den)
    return _mpq(square, den), free


def _sign(q) -> int:
    return (q > 0) - (q < 0)


def _make(a, b, d) -> "Quadratic":
    out = object.__new__(Quadratic)
    if b == 0:
        b, d = _ZERO, 1
    out._a, out._b, out._d = a, b, d
    out._alg = None
    out._hash = None
    return out


class Quadratic:
    """The exact real number ``a + b * sqrt(d)``.

    Parameters
    ----------
    a, b : int, Rational or exact text
    d : int or Rational, ``d >= 0``
        Normalised to a squarefree integer (``sqrt 12 = 2 sqrt 3``,
        ``sqrt(3/4) = (1/2) sqrt 3``); ``d == 1`` folds ``b`` into ``a``.

    Raises
    ------
    InvalidNumberError
        If ``d < 0`` (the number would not be real) or an argument is not
        exact.

    Examples
    --------
    >>> Quadratic(1, 2, 12)
    Quadratic('1', '4', 3)
    >>> Quadratic(1, 2, 9).is_rational, Quadratic(1, 2, 9)
    (True, Quadratic('7'))
    """

    __slots__ = ("_a", "_b", "_d", "_alg", "_hash")

    def __init__(self, a=0, b=0, d=1) -> None:
        a, b, dq = parse_rational(a), parse_rational(b), parse_rational(d)
        if dq < 0:
            raise InvalidNumberError(
                f"sqrt({rational_to_text(dq)}) is not real: the radicand d must be >= 0",
                text=rational_to_text(dq),
            )
        if b == 0 or dq == 0:
            b, free = _ZERO, 1
        else:
            factor, free = squarefree_split(dq)
            b = b * factor
            if free == 1:
                a, b = a + b, _ZERO
        self._a, self._b, self._d = a, b, free
        self._alg = None
        self._hash = None

    @classmethod
    def sqrt(cls, q) -> "Quadratic":
        """The non negative square root of a rational ``q >= 0``.

        Examples
        --------
        >>> Quadratic.sqrt(8), Quadratic.sqrt("9/4")
        (Quadratic('0', '2', 2), Quadratic('3/2'))
        """
        return cls(0, 1, q)

    # -- attributes --------------------------------------------------------

    @property
    def a(self) -> Rational:
        """Rational part."""
        return self._a

    @property
    def b(self) -> Rational:
        """Coefficient of ``sqrt(d)`` (0 for a rational)."""
        return self._b

    @property
    def d(self) -> int:
        """Squarefree radicand (1 for a rational)."""
        return self._d

    @property
    def is_rational(self) -> bool:
        """Whether ``b == 0``."""
        return self._b == 0

    def conjugate(self) -> "Quadratic":
        """``a - b sqrt(d)``.

        Examples
        --------
        >>> Quadratic(1, 1, 2).conjugate()
        Quadratic('1', '-1', 2)
        """
        return _make(self._a, -self._b, self._d)

    def norm(self) -> Rational:
        """``(a + b sqrt d)(a - b sqrt d) = a^2 - d b^2``.

        Examples
        --------
        >>> Quadratic(1, 1, 2).norm()
        mpq(-1,1)
        """
        return self._a * self._a - self._d * self._b * self._b

    def minimal_polynomial(self) -> tuple:
        """Primitive integer minimal polynomial, low -> high, positive leading term.

        Examples
        --------
        >>> Quadratic(Rational(1, 2), 1, 2).minimal_polynomial()
        (-7, -4, 4)
        >>> Quadratic(3).minimal_polynomial()
        (-3, 1)
        """
        if self._b == 0:
            return (-int(self._a.numerator), int(self._a.denominator))
        coeffs = [self.norm(), -2 * self._a, _mpq(1)]
        den = 1
        for c in coeffs:
            den = gmpy2.lcm(den, c.denominator)
        ints = [int(c * den) for c in coeffs]
        g = int(gmpy2.gcd(gmpy2.gcd(ints[0], ints[1]), ints[2]))
        return tuple(c // g for c in ints)

    # -- sign and comparisons ----------------------------------------------

    def sign(self) -> int:
        """Exact sign (-1, 0, 1): compare ``a^2`` with ``d b^2`` when the terms
        have opposite signs.

        Examples
        --------
        >>> Quadratic(-3, 2, 2).sign(), Quadratic(3, -2, 2).sign()
        (-1, 1)
        """
        sa, sb = _sign(self._a), _sign(self._b)
        if sb == 0 or sa == sb:
            return sa
        if sa == 0:
            return sb
        return sa if self._a * self._a > self._d * self._b * self._b else sb

    def __bool__(self) -> bool:
        return self._a != 0 or self._b != 0

    def _compare(self, other) -> int:
        """Sign of ``self - other`` for a Quadratic ``other`` of any field."""
        if other._b == 0 or self._b == 0 or other._d == self._d:
            return (self - other).sign()
        # self - other = u + v with u in Q(sqrt d1), v = -b2 sqrt d2.
        u = _make(self._a - other._a, self._b, self._d)
        su, sv = u.sign(), -_sign(other._b)
        if su == 0 or su == sv:
            return sv if su == 0 else su
        square_v = other._b * other._b * other._d
        return su if (u * u - square_v).sign() > 0 else sv

    def __eq__(self, other):
        other = _coerce(other)
        if other is NotImplemented:
            return NotImplemented
        if (self._a, self._b, self._d) == (other._a, other._b, other._d):
            return True
        if self._d == other._d or self._b == 0 or other._b == 0:
            return False
        # Radicands are square-free only up to trial division (see _squarefree_int):
        # the same number may carry two radicands, so decide exactly.
        return self._compare(other) == 0

    def __ne__(self, other):
        equal = self.__eq__(other)
        return equal if equal is NotImplemented else not equal

    def __lt__(self, other):
        other = _coerce(other)
        return NotImplemented if other is NotImplemented else self._compare(other) < 0

    def __le__(self, other):
        other = _coerce(other)
        return NotImplemented if other is NotImplemented else self._compare(other) <= 0

    def __gt__(self, other):
        other = _coerce(other)
        return NotImplemented if other is NotImplemented else self._compare(other) > 0

    def __ge__(self, other):
        other = _coerce(other)
        return NotImplemented if other is NotImplemented else self._compare(other) >= 0

    def __hash__(self) -> int:
        if self._hash is None:
            if self._b == 0:
                self._hash = hash(self._a)
            else:
                self._hash = irrational_hash(self.minimal_polynomial())
        return self._hash

    # -- arithmetic --------------------------------------------------------

    def _field(self, other) -> int:
        if other._b == 0:
            return self._d
        if self._b == 0 or self._d == other._d:
            return other._d
        raise IncompatibleFieldsError(
            f"sqrt({self._d}) and sqrt({other._d}) are in different quadratic "
            "fields; convert with to_algebraic() to combine them",
            left=self._d, right=other._d,
        )

    def __neg__(self) -> "Quadratic":
        return _make(-self._a, -self._b, self._d)

    def __pos__(self) -> "Quadratic":
        return self

    def __abs__(self) -> "Quadratic":
        return -self if self.sign() < 0 else self

    def __add__(self, other):
        other = _coerce(other)
        if other is NotImplemented:
            return NotImplemented
        d = self._field(other)
        return _make(self._a + other._a, self._b + other._b, d)

    __radd__ = __add__

    def __sub__(self, other):
        other = _coerce(other)
        if other is NotImplemented:
            return NotImplemented
        d = self._field(other)
        return _make(self._a - other._a, self._b - other._b, d)

    def __rsub__(self, other):
        other = _coerce(other)
        return NotImplemented if other is NotImplemented else other - self

    def __mul__(self, other):
        other = _coerce(other)
        if other is NotImplemented:
            return NotImplemented
        d = self._field(other)
        a1, b1, a2, b2 = self._a, self._b, other._a, other._b
        return _make(a1 * a2 + d * b1 * b2, a1 * b2 + a2 * b1, d)

    __rmul__ = __mul__

    def __truediv__(self, other):
        other = _coerce(other)
        if other is NotImplemented:
            return NotImplemented
        self._field(other)
        norm = other.norm()
        if norm == 0:
            raise NumberZeroDivisionError(f"division of {self} by zero", value=str(self))
        quotient = self * other.conjugate()
        return _make(quotient._a / norm, quotient._b / norm, quotient._d)

    def __rtruediv__(self, other):
        other = _coerce(other)
        return NotImplemented if other is NotImplemented else other / self

    def __pow__(self, exponent):
        if isinstance(exponent, bool) or not isinstance(exponent, int):
            return NotImplemented
        base = self
        if exponent < 0:
            base, exponent = _make(_mpq(1), _ZERO, 1) / self, -exponent
        result = _make(_mpq(1), _ZERO, 1)
        while exponent:
            if exponent & 1:
                result = result * base
            base = base * base
            exponent >>= 1
        return result

    # -- conversions -------------------------------------------------------

    def enclosure(self, bits: int = 53) -> tuple:
        """Rationals ``lo <= x <= hi`` of relative width about ``2**-bits``.

        Computed with integer square roots; when ``a`` and ``b sqrt d``
        nearly cancel, ``x = norm / (a - b sqrt d)`` is used instead, which
        has no cancellation.

        Examples
        --------
        >>> lo, hi = Quadratic(1, 1, 2).enclosure(80)
        >>> lo < hi and (lo - 1) ** 2 < 2 < (hi - 1) ** 2
        True
        """
        a, b = self._a, self._b
        if b == 0:
            return a, a
        square = b * b * self._d
        num, den = int(square.numerator), int(square.denominator)
        product = num * den
        k = max(0, bits + 4 - product.bit_length() // 2)
        t = int(gmpy2.isqrt(product << (2 * k)))
        scale = den << k
        root_lo, root_hi = _mpq(t, scale), _mpq(t + 1, scale)  # bounds of |b| sqrt d
        s = _sign(b)
        if a == 0 or _sign(a) == s:
            ends = (a + s * root_lo, a + s * root_hi)
        else:
            norm = a * a - square
            ends = (norm / (a - s * root_lo), norm / (a - s * root_hi))
        return min(ends), max(ends)

    def __float__(self) -> float:
        """Nearest double (``OverflowError`` beyond the double range)."""
        if self._b == 0:
            return float(self._a)
        return float_from_enclosure(self.enclosure)

    def to_decimal(self, digits: int = 30) -> str:
        """Correctly rounded decimal text with ``digits`` significant digits.

        Examples
        --------
        >>> Quadratic(0, 1, 2).to_decimal(20)
        '1.4142135623730950488'
        """
        digits = _check_digits(digits)
        if self._b == 0:
            return _rational_to_decimal(self._a, digits)
        return decimal_from_enclosure(self.enclosure, digits)

    def to_algebraic(self):
        """The same number as an :class:`~exactgrasp.numbers.algebraic.Algebraic`.

        Examples
        --------
        >>> Quadratic(1, 1, 2).to_algebraic().poly
        (-1, -2, 1)
        """
        if self._alg is None:
            if self._b == 0:
                self._alg = Algebraic.from_rational(self._a)
            else:
                f = fmpz_poly(list(self.minimal_polynomial()))
                bits = 8
                while True:
                    lo, hi = self.enclosure(bits)
                    # The conjugate is 2|b| sqrt(d) > 2|b| away: an interval
                    # narrower than |b| cannot contain it.
                    if hi - lo < abs(self._b):
                        break
                    bits *= 2
                self._alg = _irrational(f, lo, hi, sign_at(f, lo))
        return self._alg

    def to_text(self) -> str:
        """Exact text, in the form of ``Algebraic.to_text``.

        Examples
        --------
        >>> Quadratic(1, 1, 2).to_text(), Quadratic("1/2").to_text()
        ('root([-1, -2, 1], [12/5, 17/7])', '1/2')
        """
        if self._b == 0:
            return rational_to_text(self._a)
        # Algebraic.to_text's canonical interval, in quadratic arithmetic: the conjugates are
        # a - |b| sqrt d < a + |b| sqrt d, so each end is the simplest rational between the
        # number and the nearer of its conjugate and the number -+ 1/16, all quadratics here
        # (no conversion to an Algebraic, no resultants).  The conjugate is the nearer one
        # exactly when 2 |b| sqrt d < 1/16.
        a, b, d = self._a, self._b, self._d
        near = b * b * d < _CLOSE_CONJUGATE
        conjugate = _make(a, -b, d)
        left = conjugate if near and b > 0 else _make(a - _SIXTEENTH, b, d)
        right = conjugate if near and b < 0 else _make(a + _SIXTEENTH, b, d)
        return format_root(self.minimal_polynomial(), _simplest_between(left, self), _simplest_between(self, right))

    def __repr__(self) -> str:
        if self._b == 0:
            return f"Quadratic({rational_to_text(self._a)!r})"
        return (
            f"Quadratic({rational_to_text(self._a)!r}, "
            f"{rational_to_text(self._b)!r}, {self._d})"
        )

    def __str__(self) -> str:
        if self._b == 0:
            return rational_to_text(self._a)
        radical = f"sqrt({self._d})"
        coeff = "" if self._b == 1 else ("-" if self._b == -1 else f"{rational_to_text(self._b)}*")
        if self._a == 0:
            return coeff + radical
        if self._b > 0:
            return f"{rational_to_text(self._a)} + {coeff}{radical}"
        coeff = "" if self._b == -1 else f"{rational_to_text(-self._b)}*"
        return f"{rational_to_text(self._a)} - {coeff}{radical}"

    def __reduce__(self):
        return (Quadratic, (self._a, self._b, self._d))


def _coerce(value):
    if isinstance(value, Quadratic):
        return value
    q = as_rational(value)
    if q is None:
        return NotImplemented
    return _make(q, _ZERO, 1)


def sqrt_of_rational(q) -> Quadratic:
    """``sqrt(q)`` for a rational ``q >= 0`` as a (possibly rational) Quadratic.

    Examples
    --------
    >>> sqrt_of_rational("25/4"), sqrt_of_rational(18)
    (Quadratic('5/2'), Quadratic('0', '3', 2))
    """
    return Quadratic.sqrt(q)
