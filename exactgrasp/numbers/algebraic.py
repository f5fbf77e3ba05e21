"""Exact real algebraic numbers.

An :class:`Algebraic` is a real root of an integer polynomial, stored as
its minimal polynomial (irreducible, primitive, positive leading
coefficient) and a rational isolating interval.  Rationals are the degree
one case and keep their exact value.

Arithmetic with a rational operand only transforms the polynomial
(``x + r``, ``r * x``, ``r / x``), with another irrational it takes a
resultant and identifies the right factor and root with arb enclosures.
Comparisons are *filtered*: arb balls at 53 bits, then at 128 bits, and
only when both overlap an exact decision; :data:`COMPARISON_STATS` counts
which stage decided.

Examples
--------
>>> from exactgrasp.numbers.algebraic import Algebraic, real_roots
>>> r2 = Algebraic.sqrt(2)
>>> (r2 + 1) ** 2 == 3 + 2 * r2
True
>>> [root.to_decimal(10) for root in real_roots([-1, 0, 0, 1])]
['1.000000000']
>>> Algebraic.sqrt(2).to_text()
'root([-2, 0, 1], [7/5, 10/7])'
"""
from __future__ import annotations

import math
from functools import cmp_to_key, lru_cache

import gmpy2

from exactgrasp.numbers._flint import (
    arb,
    arb_from_interval,
    fmpq_poly,
    fmpz_poly,
    to_fmpq,
    workprec,
)
from exactgrasp.numbers._isolate import isolate, pick_root, refine
from exactgrasp.numbers._poly import (
    irrational_hash,
    poly_from_coeffs,
    poly_tuple,
    primitive_positive,
    rational_coeffs,
    reciprocal,
    reflect,
    scale,
    shift,
    sign_at,
)
from exactgrasp.numbers._resultant import rational_function_resultant, resultant_of
from exactgrasp.numbers._rounding import decimal_from_enclosure, float_from_enclosure
from exactgrasp.numbers import limits
from exactgrasp.numbers.context import active_stats
from exactgrasp.numbers._text import format_root, looks_like_root, parse_root
from exactgrasp.numbers.errors import (
    EngineLimitError,
    InvalidNumberError,
    InvalidNumberTypeError,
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

__all__ = [
    "Algebraic",
    "real_roots",
    "real_roots_in",
    "COMPARISON_STATS",
]



class _ActiveComparisonStats:
    """The comparison counters of the active number field (a live view, not a global).

    Reads and ``reset`` act on :func:`exactgrasp.numbers.context.active_stats`, so each
    engine call (and each thread) sees its own counts.
    """

    def _d(self):
        return active_stats().comparisons

    def __getitem__(self, key):
        return self._d()[key]

    def __iter__(self):
        return iter(self._d())

    def __len__(self):
        return len(self._d())

    def keys(self):
        return self._d().keys()

    def values(self):
        return self._d().values()

    def items(self):
        return self._d().items()

    def reset(self) -> None:
        self._d().reset()

    def total(self) -> int:
        return self._d().total()

    def __repr__(self) -> str:
        return repr(self._d())


#: How comparisons were decided in the active field; see :class:`~.stats.ComparisonStats`.
COMPARISON_STATS = _ActiveComparisonStats()


def _count(stage: str) -> None:
    active_stats().comparisons[stage] += 1

_mpq = gmpy2.mpq
_MPQ = type(_mpq(1))
_SIXTEENTH = _mpq(1, 16)


class Algebraic:
    """An exact real algebraic number (immutable).

    Parameters
    ----------
    coeffs : sequence of int or Rational
        A squarefree polynomial, low -> high degree, vanishing at the
        number.  It is replaced by its irreducible factor that has the root.
    lo, hi : Rational (or exact text)
        ``lo <= hi``; the closed interval must contain exactly one real root
        of the polynomial.

    Raises
    ------
    InvalidNumberError
        When the polynomial is zero, constant, not squarefree, or the
        interval does not hold exactly one of its real roots.

    Attributes
    ----------
    poly : tuple of int
        Minimal polynomial, low -> high.
    lo, hi : Rational
        An isolating interval (``lo == hi`` for a rational).
    degree : int
    is_rational : bool

    Examples
    --------
    >>> x = Algebraic([-2, 0, 1], 1, 2)
    >>> x.poly, x.lo, x.hi, x.degree
    ((-2, 0, 1), mpq(1,1), mpq(2,1), 2)
    >>> Algebraic([-4, 0, 1], 0, 5)          # reduced to the factor x - 2
    Algebraic.from_text('2')
    >>> from exactgrasp.numbers.quadratic import Quadratic
    >>> x * x == 2, x > Rational(7, 5), x < Quadratic(0, 1, 3)
    (True, True, True)
    """

    __slots__ = (
        "_f", "_df", "_poly", "_lo", "_hi", "_q", "_s",
        "_wlo", "_whi", "_arbs", "_hash", "_text",
    )

    def __new__(cls, coeffs, lo, hi):
        return _from_root_data(
            poly_from_coeffs(coeffs), parse_rational(lo), parse_rational(hi), None
        )

    # -- construction ------------------------------------------------------

    @classmethod
    def from_rational(cls, q) -> "Algebraic":
        """The rational ``q`` (int, Rational, Fraction or text) as an Algebraic.

        Examples
        --------
        >>> Algebraic.from_rational("-3/4").poly
        (3, 4)
        """
        return _rational(parse_rational(q))

    @classmethod
    def sqrt(cls, q) -> "Algebraic":
        """The non negative square root of a rational ``q >= 0``.

        Raises
        ------
        InvalidNumberError
            For ``q < 0``.

        Examples
        --------
        >>> Algebraic.sqrt("9/4"), Algebraic.sqrt(8).poly
        (Algebraic.from_text('3/2'), (-8, 0, 1))
        """
        q = parse_rational(q)
        if q < 0:
            raise InvalidNumberError(
                f"the square root of {rational_to_text(q)} is not real",
                text=rational_to_text(q),
            )
        num, den = int(q.numerator), int(q.denominator)
        if gmpy2.is_square(num) and gmpy2.is_square(den):
            return _rational(_mpq(int(gmpy2.isqrt(num)), int(gmpy2.isqrt(den))))
        product = num * den
        k = max(0, 70 - product.bit_length() // 2)
        t = int(gmpy2.isqrt(product << (2 * k)))
        lo = _mpq(t, den << k)
        hi = _mpq(t + 1, den << k)
        f = fmpz_poly([-num, 0, den])
        return _irrational(f, lo, hi, sign_at(f, lo))

    @classmethod
    def from_quadratic(cls, value) -> "Algebraic":
        """Convert a :class:`~exactgrasp.numbers.quadratic.Quadratic`.

        Examples
        --------
        >>> from exactgrasp.numbers.quadratic import Quadratic
        >>> Algebraic.from_quadratic(Quadratic(1, 1, 2)).poly
        (-1, -2, 1)
        """
        if not _is_quadratic(value):
            raise InvalidNumberTypeError(
                f"expected a Quadratic, got {type(value).__name__}",
                text=repr(value), type_name=type(value).__name__,
            )
        return value.to_algebraic()

    @classmethod
    def root_of(cls, coeffs, index: int) -> "Algebraic":
        """The ``index``-th distinct real root (ascending, from 0) of a polynomial.

        Negative indices count from the largest root, as for lists.

        Raises
        ------
        InvalidNumberError
            When there is no such root (``.index``, ``.count``).

        Examples
        --------
        >>> Algebraic.root_of([-2, 0, 1], 0).to_decimal(5)
        '-1.4142'
        """
        roots = real_roots(coeffs)
        if not -len(roots) <= index < len(roots):
            raise InvalidNumberError(
                f"the polynomial has {len(roots)} distinct real roots, "
                f"so there is no root number {index}",
                index=index, count=len(roots),
            )
        return roots[index]

    @classmethod
    def from_text(cls, text: str) -> "Algebraic":
        """Read the exact text form (see :meth:`to_text`).

        Accepts a rational (``"3/8"``, ``"-2"``, also decimals) or
        ``root([c0, ..., cn], [lo, hi])`` with integer coefficients and a
        closed interval holding exactly one real root of the (squarefree)
        polynomial.

        Raises
        ------
        InvalidNumberError
            With ``.text``, when the text is malformed or does not define
            exactly one number.

        Examples
        --------
        >>> Algebraic.from_text("root([-2, 0, 1], [7/5, 3/2])").to_decimal(6)
        '1.41421'
        >>> Algebraic.from_text("root([-2, 0, 1], [-2, 2])")
        Traceback (most recent call last):
        ...
        exactgrasp.errors.InvalidNumberError: 'root([-2, 0, 1], [-2, 2])': the interval [-2, 2] holds 2 real roots of the polynomial, not exactly one
        """
        if not isinstance(text, str):
            raise InvalidNumberTypeError(
                f"exact text must be a str, not {type(text).__name__}",
                text=repr(text), type_name=type(text).__name__,
            )
        if not looks_like_root(text):
            return _rational(parse_rational(text))
        coeffs, lo, hi = parse_root(text)
        return _from_root_data(fmpz_poly(coeffs), lo, hi, text)

    # -- attributes ----------------------------------------------------------

    @property
    def poly(self) -> tuple:
        """Minimal polynomial as a tuple of ints, low -> high degree."""
        if self._poly is None:
            self._poly = poly_tuple(self._f)
        return self._poly

    @property
    def lo(self) -> Rational:
        """Lower end of the isolating interval."""
        return self._lo

    @property
    def hi(self) -> Rational:
        """Upper end of the isolating interval."""
        return self._hi

    @property
    def degree(self) -> int:
        """Degree of the minimal polynomial (1 for rationals)."""
        return self._f.degree()

    @property
    def is_rational(self) -> bool:
        """Whether the number is rational."""
        return self._q is not None

    def as_rational(self) -> Rational:
        """The exact rational value.

        Raises
        ------
        InvalidNumberError
            If the number is irrational.

        Examples
        --------
        >>> (Algebraic.sqrt(2) ** 2).as_rational()
        mpq(2,1)
        """
        if self._q is None:
            raise InvalidNumberError(
                f"{self._repr_text()} is irrational", text=self._repr_text()
            )
        return self._q

    # -- enclosures ----------------------------------------------------------

    def _exclude_zero(self) -> None:
        if self._wlo < 0 < self._whi:
            # 0 is never a root (f irreducible of degree >= 2): its sign says
            # on which side of 0 the root is.
            if sign_at(self._f, 0) == self._s:
                self._wlo = _mpq(0)
            else:
                self._whi = _mpq(0)

    def _tighten_relative(self, bits: int) -> None:
        self._exclude_zero()
        factor = _mpq(1, 1 << bits)
        while True:
            lo, hi = self._wlo, self._whi
            target = min(abs(lo), abs(hi)) * factor
            if hi - lo <= target:
                return
            if target == 0:
                target = (hi - lo) / 4
            self._wlo, self._whi = refine(self._f, self._df, lo, hi, self._s, target)

    def _relative_enclosure(self, bits: int):
        self._tighten_relative(bits)
        return self._wlo, self._whi

    def enclosure(self, bits: int = 53) -> tuple:
        """Rationals ``lo <= x <= hi`` with ``hi - lo <= 2**-bits * max(1, |x|)``.

        Exact (``lo == hi``) for rationals.  The tighter interval is kept
        for later use; the value never changes.

        Examples
        --------
        >>> lo, hi = Algebraic.sqrt(2).enclosure(100)
        >>> lo * lo < 2 < hi * hi and hi - lo <= Rational(1, 2**100) * 2
        True
        """
        if self._q is not None:
            return self._q, self._q
        self._exclude_zero()
        lo, hi = self._wlo, self._whi
        target = max(_mpq(1), min(abs(lo), abs(hi))) * _mpq(1, 1 << bits)
        if hi - lo > target:
            self._wlo, self._whi = refine(self._f, self._df, lo, hi, self._s, target)
        return self._wlo, self._whi

    def refine(self, bits: int = 53) -> tuple:
        """Tighten the working interval; same result as :meth:`enclosure`.

        Examples
        --------
        >>> lo, hi = Algebraic.sqrt(3).refine(60)
        >>> lo < hi
        True
        """
        return self.enclosure(bits)

    def to_arb(self, prec: int = 53):
        """An arb ball containing the number, of relative radius ~2**-prec.

        Cached per precision on the instance (internal; the ball is a flint
        object).

        Examples
        --------
        >>> Algebraic.sqrt(2).to_arb(53).contains(arb(2).sqrt())
        True
        """
        ball = self._arbs.get(prec)
        if ball is None:
            if self._q is not None:
                with workprec(prec):
                    ball = arb(to_fmpq(self._q))
            else:
                self._tighten_relative(max(prec - 10, 2))
                with workprec(prec):
                    ball = arb_from_interval(self._wlo, self._whi)
            self._arbs[prec] = ball
        return ball

    # -- sign, comparisons, hashing ----------------------------------------

    def sign(self) -> int:
        """-1, 0 or 1.

        Examples
        --------
        >>> (Algebraic.sqrt(2) - Algebraic.sqrt(3)).sign()
        -1
        """
        if self._q is not None:
            return (self._q > 0) - (self._q < 0)
        self._exclude_zero()
        return 1 if self._wlo >= 0 else -1

    def __bool__(self) -> bool:
        return self.sign() != 0

    def __eq__(self, other):
        other = _coerce(other)
        if other is NotImplemented:
            return NotImplemented
        return _equal(self, other)

    def __ne__(self, other):
        other = _coerce(other)
        if other is NotImplemented:
            return NotImplemented
        return not _equal(self, other)

    def __lt__(self, other):
        other = _coerce(other)
        return NotImplemented if other is NotImplemented else _compare(self, other) < 0

    def __le__(self, other):
        other = _coerce(other)
        return NotImplemented if other is NotImplemented else _compare(self, other) <= 0

    def __gt__(self, other):
        other = _coerce(other)
        return NotImplemented if other is NotImplemented else _compare(self, other) > 0

    def __ge__(self, other):
        other = _coerce(other)
        return NotImplemented if other is NotImplemented else _compare(self, other) >= 0

    def __hash__(self) -> int:
        if self._hash is None:
            self._hash = hash(self._q) if self._q is not None else irrational_hash(self.poly)
        return self._hash

    # -- arithmetic ----------------------------------------------------------

    def __neg__(self) -> "Algebraic":
        if self._q is not None:
            return _rational(-self._q)
        f = reflect(self._f)
        out = _irrational(f, -self._hi, -self._lo, sign_at(f, -self._hi))
        out._wlo, out._whi = -self._whi, -self._wlo
        return out

    def __pos__(self) -> "Algebraic":
        return self

    def __abs__(self) -> "Algebraic":
        return -self if self.sign() < 0 else self

    def __add__(self, other):
        other = _coerce(other)
        return NotImplemented if other is NotImplemented else _add(_value(self), other)

    __radd__ = __add__

    def __sub__(self, other):
        other = _coerce(other)
        return NotImplemented if other is NotImplemented else _sub(_value(self), other)

    def __rsub__(self, other):
        other = _coerce(other)
        return NotImplemented if other is NotImplemented else _sub(other, _value(self))

    def __mul__(self, other):
        other = _coerce(other)
        return NotImplemented if other is NotImplemented else _mul(_value(self), other)

    __rmul__ = __mul__

    def __truediv__(self, other):
        other = _coerce(other)
        return NotImplemented if other is NotImplemented else _div(_value(self), other)

    def __rtruediv__(self, other):
        other = _coerce(other)
        return NotImplemented if other is NotImplemented else _div(other, _value(self))

    def __pow__(self, exponent):
        if isinstance(exponent, bool) or not isinstance(exponent, int):
            return NotImplemented
        if self._q is not None:
            if self._q == 0 and exponent < 0:
                raise NumberZeroDivisionError("0 cannot be raised to a negative power", value="0")
            return _rational(self._q**exponent)
        if exponent == 0:
            return _rational(_mpq(1))
        if exponent > 0:
            return self.apply_rational_function([0] * exponent + [1], [1])
        return self.apply_rational_function([1], [0] * -exponent + [1])

    def apply_rational_function(self, num_coeffs, den_coeffs=(1,)) -> "Algebraic":
        """The exact value ``N(x) / D(x)`` at this number ``x``.

        Parameters
        ----------
        num_coeffs, den_coeffs : sequence of int or Rational
            Coefficients of ``N`` and ``D``, low -> high degree.

        Raises
        ------
        NumberZeroDivisionError
            (a ``ZeroDivisionError``) if ``D(x) == 0`` exactly; ``.value``,
            ``.numerator``, ``.denominator`` hold the texts.

        Examples
        --------
        >>> t = Algebraic.sqrt(2)
        >>> t.apply_rational_function([1, 0, 1], [0, 1])    # (1 + t^2) / t
        Algebraic.from_text('root([-9, 0, 2], [19/9, 13/6])')
        >>> t.apply_rational_function([1], [-2, 0, 1])
        Traceback (most recent call last):
        ...
        exactgrasp.errors.NumberZeroDivisionError: the denominator D(x) = -2 + x^2 is zero at x = root([-2, 0, 1], [7/5, 10/7])
        """
        num = rational_coeffs(num_coeffs)
        den = rational_coeffs(den_coeffs)
        if self._q is not None:
            d_value = _horner(den, self._q)
            if d_value == 0:
                raise _zero_denominator(self, num, den)
            return _rational(_horner(num, self._q) / d_value)
        p = fmpq_poly(self._f)
        n_red = fmpq_poly([to_fmpq(c) for c in num]) % p
        d_red = fmpq_poly([to_fmpq(c) for c in den]) % p
        if d_red.is_zero():
            raise _zero_denominator(self, num, den)
        if n_red.is_zero():
            return _rational(_mpq(0))
        if n_red.degree() == 0 and d_red.degree() == 0:
            return _rational(_mpq(_fmpq_to_mpq(n_red[0]) / _fmpq_to_mpq(d_red[0])))
        # Integer polynomials with the same ratio as the reduced N / D.
        n_int = n_red.numer() * d_red.denom()
        d_int = d_red.numer() * n_red.denom()
        poly = rational_function_resultant(self._f, n_int, d_int)

        def approx(prec: int):
            x = self.to_arb(prec + 16)
            return n_int(x) / d_int(x)

        return _from_pick(pick_root(poly, approx))

    def __floor__(self) -> int:
        if self._q is not None:
            return int(math.floor(self._q))
        lo = int(math.floor(self._wlo))
        hi = int(math.floor(self._whi))
        # An irrational number is never an integer: tightening its enclosure below the
        # distance to the nearest integer settles the floor (a few refinement steps), where
        # bisection over [lo, hi] would take log2(hi - lo) exact comparisons -- thousands for
        # the reciprocals of tiny numbers met when writing them (1e-2200).
        bits = max(abs(lo).bit_length(), abs(hi).bit_length()) + 64
        for _ in range(4):
            if lo == hi:
                return lo
            wlo, whi = self.enclosure(bits)
            lo, hi = int(math.floor(wlo)), int(math.floor(whi))
            bits *= 2
        # Largest integer below x, by exact bisection on [lo, hi].
        while lo < hi:
            mid = (lo + hi + 1) // 2
            if _compare(self, _mpq(mid)) > 0:
                lo = mid
            else:
                hi = mid - 1
        return lo

    def __ceil__(self) -> int:
        return -math.floor(-self)

    def __trunc__(self) -> int:
        return math.floor(self) if self.sign() >= 0 else math.ceil(self)

    def __int__(self) -> int:
        return self.__trunc__()

    # -- conversions ---------------------------------------------------------

    def __float__(self) -> float:
        """Nearest double (``OverflowError`` beyond the double range)."""
        if self._q is not None:
            return float(self._q)
        return float_from_enclosure(self._relative_enclosure)

    def to_decimal(self, digits: int = 30) -> str:
        """Correctly rounded decimal text with ``digits`` significant digits.

        Same layout as :func:`exactgrasp.numbers.rational.to_decimal`.

        Examples
        --------
        >>> Algebraic.sqrt(2).to_decimal(30)
        '1.41421356237309504880168872421'
        """
        digits = _check_digits(digits)
        if self._q is not None:
            return _rational_to_decimal(self._q, digits)
        return decimal_from_enclosure(self._relative_enclosure, digits)

    def to_text(self) -> str:
        """Exact text: ``"p/q"`` for a rational, else ``root([c0, ..., cn], [lo, hi])``.

        The interval is canonical (the same number always gives the same
        text, whatever its history): its ends are the simplest rationals
        between the number and its neighbouring real conjugates, within
        1/16 of the number.

        Examples
        --------
        >>> (Algebraic.sqrt(8) / 2).to_text()
        'root([-2, 0, 1], [7/5, 10/7])'
        >>> Algebraic.from_text(_).to_text()
        'root([-2, 0, 1], [7/5, 10/7])'
        """
        if self._q is not None:
            return rational_to_text(self._q)
        if self._text is None:
            self._text = _canonical_text(self)
        return self._text

    def _repr_text(self) -> str:
        if self._q is not None:
            return rational_to_text(self._q)
        return format_root(self.poly, self._lo, self._hi)

    def __repr__(self) -> str:
        return f"Algebraic.from_text({self.to_text()!r})"

    def __str__(self) -> str:
        return self.to_text()

    def __reduce__(self):
        return (Algebraic.from_text, (self._repr_text(),))

    def __copy__(self) -> "Algebraic":
        return self

    def __deepcopy__(self, memo) -> "Algebraic":
        return self


# -- internal constructors ------------------------------------------------------


def _blank() -> Algebraic:
    out = object.__new__(Algebraic)
    out._poly = None
    out._arbs = {}
    out._hash = None
    out._text = None
    return out


def _rational(q) -> Algebraic:
    out = _blank()
    out._q = q
    out._f = fmpz_poly([-int(q.numerator), int(q.denominator)])
    out._df = None
    out._lo = out._hi = out._wlo = out._whi = q
    out._s = 0
    return out


def _irrational(f, lo, hi, s) -> Algebraic:
    out = _blank()
    out._q = None
    out._f = f
    out._df = f.derivative()
    out._lo = out._wlo = lo
    out._hi = out._whi = hi
    out._s = s
    return out


def _from_pick(picked) -> Algebraic:
    if isinstance(picked, _MPQ):
        return _rational(picked)
    f, lo, hi, s = picked
    return _irrational(f, lo, hi, s)


def _fmpq_to_mpq(f) -> Rational:
    return _mpq(int(f.p), int(f.q))


def _horner(coeffs, x):
    acc = _mpq(0)
    for c in reversed(coeffs):
        acc = acc * x + c
    return acc


def _poly_text(coeffs) -> str:
    terms = []
    for i, c in enumerate(coeffs):
        if c == 0:
            continue
        power = "" if i == 0 else ("x" if i == 1 else f"x^{i}")
        if i == 0:
            terms.append(rational_to_text(c))
        elif c == 1:
            terms.append(power)
        else:
            terms.append(f"{rational_to_text(c)}*{power}")
    return " + ".join(terms) if terms else "0"


def _zero_denominator(x: Algebraic, num, den) -> NumberZeroDivisionError:
    return NumberZeroDivisionError(
        f"the denominator D(x) = {_poly_text(den)} is zero at x = {x.to_text()}",
        value=x.to_text(),
        numerator=tuple(rational_to_text(c) for c in num),
        denominator=tuple(rational_to_text(c) for c in den),
    )


def _from_root_data(f: fmpz_poly, lo, hi, text) -> Algebraic:
    where = text if text is not None else format_root(poly_tuple(f), lo, hi)

    def reject(message: str) -> InvalidNumberError:
        return InvalidNumberError(f"{where!r}: {message}", text=where)

    if lo > hi:
        raise reject("the interval is empty (lo > hi)")
    if f.is_zero():
        raise reject("the zero polynomial does not define a number")
    if f.degree() < 1:
        raise reject("a constant polynomial has no root")
    if f.gcd(f.derivative()).degree() > 0:
        raise reject("the polynomial is not squarefree")
    inside = [r for r in _real_roots_of(f) if lo <= r <= hi]
    if len(inside) != 1:
        raise reject(
            f"the interval [{rational_to_text(lo)}, {rational_to_text(hi)}] holds "
            f"{len(inside)} real roots of the polynomial, not exactly one"
        )
    root = inside[0]
    if root._q is not None:
        return root
    out = _irrational(root._f, lo, hi, sign_at(root._f, lo))
    out._wlo, out._whi = max(lo, root._wlo), min(hi, root._whi)
    return out


# -- coercion and arithmetic ------------------------------------------------------


def _coerce(value):
    """Rational operands become mpq, irrational ones Algebraic."""
    q = as_rational(value)
    if q is not None:
        return q
    if isinstance(value, Algebraic):
        return value._q if value._q is not None else value
    if _is_quadratic(value):
        return value.a if value.is_rational else value.to_algebraic()
    return NotImplemented


def _is_quadratic(value) -> bool:
    # Quadratic numbers sit one layer above this module (they convert *to* Algebraic):
    # recognised by their interface, so the two modules do not import each other.
    return hasattr(value, "to_algebraic") and hasattr(value, "minimal_polynomial") and hasattr(value, "d")


def _value(x: Algebraic):
    return x._q if x._q is not None else x


def _translate(x: Algebraic, r) -> Algebraic:
    if r == 0:
        return x
    f = shift(x._f, r)
    out = _irrational(f, x._wlo + r, x._whi + r, 0)
    out._s = sign_at(f, out._lo)
    return out


def _scale(x: Algebraic, r) -> Algebraic:
    if r == 1:
        return x
    f = scale(x._f, r)
    lo, hi = sorted((x._wlo * r, x._whi * r))
    return _irrational(f, lo, hi, sign_at(f, lo))


def _reciprocal(x: Algebraic, r) -> Algebraic:
    """``r / x`` for rational ``r != 0``."""
    x._tighten_relative(2)  # both ends now non zero and of the sign of x
    f = reciprocal(x._f, r)
    lo, hi = sorted((r / x._wlo, r / x._whi))
    return _irrational(f, lo, hi, sign_at(f, lo))


_ARB_OPS = {
    "add": lambda a, b: a + b,
    "sub": lambda a, b: a - b,
    "mul": lambda a, b: a * b,
    "div": lambda a, b: a / b,
}


def _combine(op: str, x: Algebraic, y: Algebraic) -> Algebraic:
    d1, d2 = x._f.degree(), y._f.degree()
    degree = d1 * d2
    if degree > limits.MAX_RESULTANT_DEGREE:
        raise EngineLimitError(
            f"{op} of algebraic numbers of degrees {d1} and {d2} needs a polynomial of degree "
            f"{degree}, beyond the limit of {limits.MAX_RESULTANT_DEGREE} "
            "(exactgrasp.numbers.limits.MAX_RESULTANT_DEGREE)", limit="max_resultant_degree",
            degree=degree)
    # The resultant's coefficients have about d2 * bits(f) + d1 * bits(g) bits.
    size = degree * (d2 * x._f.height_bits() + d1 * y._f.height_bits())
    if size > limits.MAX_RESULTANT_SIZE:
        raise EngineLimitError(
            f"{op} of algebraic numbers of degrees {d1} and {d2} with {x._f.height_bits()}- and "
            f"{y._f.height_bits()}-bit coefficients needs a polynomial of about {size} bits "
            f"(degree x coefficient bits), beyond the limit of {limits.MAX_RESULTANT_SIZE} "
            "(exactgrasp.numbers.limits.MAX_RESULTANT_SIZE)", limit="max_resultant_size", size=size)
    poly = resultant_of(op, x._f, y._f)
    arb_op = _ARB_OPS[op]

    def approx(prec: int):
        return arb_op(x.to_arb(prec + 8), y.to_arb(prec + 8))

    return _from_pick(pick_root(poly, approx))


def _add(x, y) -> Algebraic:
    if isinstance(x, _MPQ):
        if isinstance(y, _MPQ):
            return _rational(x + y)
        x, y = y, x
    if isinstance(y, _MPQ):
        return _translate(x, y)
    return _combine("add", x, y)


def _sub(x, y) -> Algebraic:
    if isinstance(y, _MPQ):
        return _rational(x - y) if isinstance(x, _MPQ) else _translate(x, -y)
    if isinstance(x, _MPQ):
        return _translate(-y, x)
    return _combine("sub", x, y)


def _mul(x, y) -> Algebraic:
    if isinstance(x, _MPQ):
        if isinstance(y, _MPQ):
            return _rational(x * y)
        x, y = y, x
    if isinstance(y, _MPQ):
        return _rational(_mpq(0)) if y == 0 else _scale(x, y)
    if x is y:
        # A square has a polynomial of the operand's degree d, the product's resultant d^2.
        return x.apply_rational_function([0, 0, 1])
    return _combine("mul", x, y)


def _div(x, y) -> Algebraic:
    if isinstance(y, _MPQ):
        if y == 0:
            dividend = rational_to_text(x) if isinstance(x, _MPQ) else x._repr_text()
            raise NumberZeroDivisionError(f"division of {dividend} by zero", value=dividend)
        return _rational(x / y) if isinstance(x, _MPQ) else _scale(x, 1 / y)
    if isinstance(x, _MPQ):
        return _rational(_mpq(0)) if x == 0 else _reciprocal(y, x)
    return _combine("div", x, y)


# -- comparisons ------------------------------------------------------------------


def _compare_rational(x: Algebraic, q) -> int:
    """Sign of ``x - q`` for irrational ``x``."""
    if q < x._wlo:
        _count("arb53")
        return 1
    if q > x._whi:
        _count("arb53")
        return -1
    _count("exact")
    # q is not a root: the sign of f(q) tells on which side of x it lies,
    # and q becomes a tighter end of the working interval for free.
    if sign_at(x._f, q) == x._s:
        x._wlo = q
        return 1
    x._whi = q
    return -1


def _same_root(x: Algebraic, y: Algebraic) -> bool:
    """For equal minimal polynomials: do the intervals hold the same root?"""
    lo, hi = max(x._wlo, y._wlo), min(x._whi, y._whi)
    if lo < hi and sign_at(x._f, lo) != sign_at(x._f, hi):
        x._wlo = y._wlo = lo
        x._whi = y._whi = hi
        return True
    return False


def _separate(x: Algebraic, y: Algebraic) -> int:
    """Order two numbers known to be different, by refinement."""
    bits = 256
    while True:
        x._tighten_relative(bits)
        y._tighten_relative(bits)
        if x._whi <= y._wlo:
            return -1
        if y._whi <= x._wlo:
            return 1
        bits *= 2


def _compare(x: Algebraic, y) -> int:
    """Sign of ``x - y``; ``y`` is a Rational or an Algebraic."""
    if x._q is not None:
        if isinstance(y, _MPQ) or y._q is not None:
            _count("rational")
            other = y if isinstance(y, _MPQ) else y._q
            return (x._q > other) - (x._q < other)
        return -_compare_rational(y, x._q)
    if isinstance(y, _MPQ):
        return _compare_rational(x, y)
    if y._q is not None:
        return _compare_rational(x, y._q)
    a, b = x.to_arb(53), y.to_arb(53)
    if a < b:
        _count("arb53")
        return -1
    if a > b:
        _count("arb53")
        return 1
    a, b = x.to_arb(128), y.to_arb(128)
    if a < b:
        _count("arb128")
        return -1
    if a > b:
        _count("arb128")
        return 1
    _count("exact")
    if x._f == y._f and _same_root(x, y):
        return 0
    return _separate(x, y)


def _equal(x: Algebraic, y) -> bool:
    """Equality: exact tests first when they are cheaper than enclosures."""
    if isinstance(y, _MPQ):
        if x._q is not None:
            _count("rational")
            return x._q == y
        _count("exact")
        return False
    if x._q is not None or y._q is not None:
        _count("rational" if x._q is not None and y._q is not None else "exact")
        return x._q == y._q
    if x is y:
        _count("exact")
        return True
    if x._f != y._f:
        _count("exact")
        return False
    if not x.to_arb(53).overlaps(y.to_arb(53)):
        _count("arb53")
        return False
    _count("exact")
    return _same_root(x, y)


# -- real roots -----------------------------------------------------------------


def _sorted(roots: list) -> list:
    roots.sort(key=lambda r: r._wlo)
    # Ends are never roots of an irrational (and a rational's interval is its point), so
    # intervals that only touch are ordered too: exact isolation leaves touching neighbours.
    if all(a._whi <= b._wlo for a, b in zip(roots, roots[1:])):
        return roots
    return sorted(roots, key=cmp_to_key(lambda a, b: _compare(a, _value(b))))


def _real_roots_of(f: fmpz_poly) -> list:
    if f.degree() <= 0:
        return []
    _content, factors = f.factor()
    roots = []
    for g, _mult in factors:
        g = primitive_positive(g)
        if g.degree() == 1:
            c0, c1 = g.coeffs()
            roots.append(_rational(_mpq(-int(c0), int(c1))))
        else:
            roots.extend(_irrational(g, lo, hi, s) for lo, hi, s in isolate(g))
    return _sorted(roots)


def real_roots(coeffs) -> list:
    """The distinct real roots of a polynomial, ascending.

    Parameters
    ----------
    coeffs : sequence of int or Rational
        Coefficients, low -> high degree.  Repeated roots are listed once.

    Returns
    -------
    list of Algebraic

    Raises
    ------
    InvalidNumberError
        For the zero polynomial (every number is a root) or a coefficient
        that is not exact.

    Examples
    --------
    >>> [r.to_decimal(6) for r in real_roots([2, -1, -2, 1])]
    ['-1.00000', '1.00000', '2.00000']
    >>> [str(r) for r in real_roots([1, -2, 1])]                # (x - 1)^2
    ['1']
    >>> real_roots([1, 0, 1])
    []
    """
    if not isinstance(coeffs, (str, bytes)):
        coeffs = list(coeffs)
    f = poly_from_coeffs(coeffs)
    if f.is_zero():
        raise InvalidNumberError(
            "the zero polynomial has every number as a root",
            text=repr(coeffs),
        )
    return _real_roots_of(f)


def _bound(value):
    if value is None:
        return None
    bound = _coerce(value)
    if bound is NotImplemented:
        bound = parse_rational(value)  # raises a clear InvalidNumberError
    return bound


def real_roots_in(coeffs, lo, hi, closed: bool = True) -> list:
    """The distinct real roots of a polynomial in an interval, ascending.

    Parameters
    ----------
    coeffs : sequence of int or Rational
        Coefficients, low -> high degree.
    lo, hi : Rational, int, Algebraic, Quadratic or None
        Ends of the interval (``None`` for an unbounded side).
    closed : bool
        Whether roots equal to an end are included.

    Examples
    --------
    >>> [str(r) for r in real_roots_in([0, -1, 0, 1], 0, 1)]
    ['0', '1']
    >>> [str(r) for r in real_roots_in([0, -1, 0, 1], 0, 1, closed=False)]
    []
    >>> len(real_roots_in([-2, 0, 1], Algebraic.sqrt(2), None))
    1
    """
    lower, upper = _bound(lo), _bound(hi)
    out = []
    for root in real_roots(coeffs):
        if lower is not None:
            c = _compare(root, lower)
            if c < 0 or (c == 0 and not closed):
                continue
        if upper is not None:
            c = _compare(root, upper)
            if c > 0 or (c == 0 and not closed):
                continue
        out.append(root)
    return out


# -- canonical text ---------------------------------------------------------------


@lru_cache(maxsize=1024)
def _isolated(poly: tuple) -> tuple:
    # Equal numbers reached by different routes share the isolation work.
    return tuple(isolate(fmpz_poly(list(poly))))


def _canonical_text(x: Algebraic) -> str:
    conjugates = [_irrational(x._f, lo, hi, s) for lo, hi, s in _isolated(x.poly)]
    index = next(i for i, r in enumerate(conjugates) if _equal(x, r))
    left = x - _SIXTEENTH
    if index > 0 and conjugates[index - 1] > left:
        left = conjugates[index - 1]
    right = x + _SIXTEENTH
    if index + 1 < len(conjugates) and conjugates[index + 1] < right:
        right = conjugates[index + 1]
    lo = _simplest_between(_value(left), x)
    hi = _simplest_between(x, _value(right))
    return format_root(x.poly, lo, hi)


def _enclosure(v, bits: int) -> tuple:
    return (v, v) if isinstance(v, _MPQ) else v.enclosure(bits)


def _simplest_between(a, b):
    """:func:`simplest_between` of two exact numbers ``a < b`` (rationals or :class:`Algebraic`;
    ``b`` may be ``None`` for plus infinity), the same rational, from rational enclosures instead of algebraic arithmetic.

    The Stern-Brocot descent needs only floors, comparisons with integers and the maps
    ``t -> 1/(t - k)``; each is decided on enclosures (a Moebius map sends an interval to an
    interval exactly), and a step the enclosures cannot decide restarts the descent with
    enclosures twice as tight.  An irrational number lies strictly inside its enclosure, so
    every decision taken is the exact one: the same answer, without building an algebraic
    number (a resultant) per step.
    """
    bits = 64
    while True:
        out = _simplest_in(_enclosure(a, bits), None if b is None else _enclosure(b, bits))
        if out is not None:
            return out
        bits *= 2


def _cmp_q(q, enc):
    """The sign of ``q - v`` for ``v`` in ``enc`` (exact when ``enc`` is a point, else an
    irrational strictly inside it), or ``None`` when ``enc`` does not decide it."""
    lo, hi = enc
    if lo == hi:
        return (q > lo) - (q < lo)
    if q <= lo:
        return -1
    if q >= hi:
        return 1
    return None


def _floor_of(enc):
    lo, hi = enc
    k = math.floor(lo)
    if lo == hi or k == math.ceil(hi) - 1:  # no integer strictly inside: floor decided
        return k
    return None


def _simplest_in(ea, eb):
    """:func:`simplest_between`'s descent on the enclosures ``ea`` of ``a`` and ``eb`` of ``b``
    (``None``: plus infinity); ``None`` when the enclosures are too wide."""
    sign = 1
    c = -1 if eb is None else _cmp_q(0, eb)  # the sign of 0 - b
    if c is None:
        return None
    if c >= 0:  # b <= 0
        ea, eb, sign = (-eb[1], -eb[0]), (-ea[1], -ea[0]), -1
    else:
        c = _cmp_q(0, ea)
        if c is None:
            return None
        if c > 0:  # a < 0 < b
            return _mpq(0)
    parts = []
    while True:
        whole = _floor_of(ea)
        if whole is None:
            return None
        candidate = whole + 1
        if eb is None:
            below = True
        else:
            c = _cmp_q(candidate, eb)
            if c is None:
                return None
            below = c < 0
        if below:
            value = _mpq(candidate)
            break
        parts.append(whole)
        if ea[0] == ea[1] == whole:  # a is that integer
            lo = eb[0] - whole
            if lo <= 0:
                return None
            ea, eb = (1 / (eb[1] - whole), 1 / lo), None
        else:
            blo, alo = eb[0] - whole, ea[0] - whole
            if blo <= 0 or alo <= 0:
                return None
            ea, eb = (1 / (eb[1] - whole), 1 / blo), (1 / (ea[1] - whole), 1 / alo)
    for whole in reversed(parts):
        value = whole + 1 / value
    return sign * _mpq(value)
