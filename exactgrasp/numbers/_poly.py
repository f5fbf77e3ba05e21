"""Integer polynomial helpers shared by the algebraic number code.

Polynomials are flint ``fmpz_poly``; the public API of the library speaks
of coefficient sequences low -> high degree.  The transformations here map
the minimal polynomial of ``x`` to the one of ``x + r``, ``r * x``, ``r / x``
and ``-x`` for a rational ``r``: they preserve irreducibility, so the fast
arithmetic paths of :class:`~exactgrasp.numbers.algebraic.Algebraic` never
need to factor.

Examples
--------
>>> import gmpy2
>>> p = fmpz_poly([-2, 0, 1])                      # x**2 - 2
>>> shift(p, gmpy2.mpq(1))                          # (x - 1)**2 - 2
x^2 + (-2)*x + (-1)
>>> sign_at(p, gmpy2.mpq(3, 2))
1
"""
from __future__ import annotations

from typing import Iterable

import gmpy2

from exactgrasp.numbers._flint import fmpq, fmpq_poly, fmpz, fmpz_poly, to_fmpq  # noqa: F401 (fmpz: doctests)
from exactgrasp.numbers.errors import InvalidNumberError
from exactgrasp.numbers.rational import parse_rational

__all__ = [
    "poly_from_coeffs",
    "rational_coeffs",
    "primitive_positive",
    "poly_tuple",
    "sign_at",
    "shift",
    "scale",
    "reflect",
    "reciprocal",
    "integer_coeffs",
    "irrational_hash",
]


def rational_coeffs(coeffs: Iterable) -> list:
    """Coefficients (low -> high) read exactly as Rationals.

    Raises
    ------
    InvalidNumberError
        If a coefficient is not an exact number.

    Examples
    --------
    >>> rational_coeffs([1, "1/2"])
    [mpq(1,1), mpq(1,2)]
    """
    if isinstance(coeffs, (str, bytes)):
        raise InvalidNumberError(
            "polynomial coefficients must be a sequence, not a string",
            text=str(coeffs),
        )
    return [parse_rational(c) for c in coeffs]


def poly_from_coeffs(coeffs: Iterable) -> fmpz_poly:
    """Integer polynomial with the same roots as the rational coefficients.

    Denominators are cleared by their least common multiple; the result is
    not made primitive.

    Examples
    --------
    >>> poly_from_coeffs(["1/2", 0, "1/3"])
    2*x^2 + 3
    """
    qs = rational_coeffs(coeffs)
    den = 1
    for q in qs:
        den = gmpy2.lcm(den, q.denominator)
    return fmpz_poly([int(q * den) for q in qs])


def primitive_positive(f: fmpz_poly) -> fmpz_poly:
    """``f`` divided by its content, with positive leading coefficient.

    Examples
    --------
    >>> primitive_positive(fmpz_poly([4, -6]))
    3*x + (-2)
    """
    c = f.content()
    if f.leading_coefficient() < 0:
        c = -c
    if c == 1:
        return f
    return f // c


def poly_tuple(f: fmpz_poly) -> tuple:
    """Coefficients of ``f`` as a tuple of Python ints, low -> high.

    Examples
    --------
    >>> poly_tuple(fmpz_poly([-2, 0, 1]))
    (-2, 0, 1)
    """
    return tuple(int(c) for c in f.coeffs())


def sign_at(f: fmpz_poly, q) -> int:
    """Exact sign (-1, 0, 1) of ``f(q)`` at a rational ``q``.

    Examples
    --------
    >>> sign_at(fmpz_poly([-2, 0, 1]), gmpy2.mpq(7, 5))
    -1
    """
    v = f(to_fmpq(q))
    if v > 0:
        return 1
    return -1 if v < 0 else 0


def _from_rational_poly(g: fmpq_poly) -> fmpz_poly:
    return primitive_positive(g.numer())


def shift(f: fmpz_poly, r) -> fmpz_poly:
    """Minimal polynomial of ``x + r`` from the one of ``x``: ``f(y - r)``.

    Examples
    --------
    >>> shift(fmpz_poly([-2, 0, 1]), gmpy2.mpq(1, 2))
    4*x^2 + (-4)*x + (-7)
    """
    g = fmpq_poly(f)(fmpq_poly([-to_fmpq(r), fmpq(1)]))
    return _from_rational_poly(g)


def scale(f: fmpz_poly, r) -> fmpz_poly:
    """Minimal polynomial of ``r * x`` (``r != 0``): ``f(y / r)`` cleared.

    Examples
    --------
    >>> scale(fmpz_poly([-2, 0, 1]), gmpy2.mpq(3))
    x^2 + (-18)
    """
    num, den = int(r.numerator), int(r.denominator)
    cs = [int(c) for c in f.coeffs()]
    d = len(cs) - 1
    # f(y*den/num) * num**d = sum c_i den**i num**(d-i) y**i
    out = [c * den**i * num ** (d - i) for i, c in enumerate(cs)]
    return primitive_positive(fmpz_poly(out))


def reflect(f: fmpz_poly) -> fmpz_poly:
    """Minimal polynomial of ``-x``: ``f(-y)`` with positive leading term.

    Examples
    --------
    >>> reflect(fmpz_poly([-2, 1]))
    x + 2
    """
    cs = [c if i % 2 == 0 else -c for i, c in enumerate(f.coeffs())]
    return primitive_positive(fmpz_poly(cs))


def reciprocal(f: fmpz_poly, r) -> fmpz_poly:
    """Minimal polynomial of ``r / x`` (``r != 0``, ``f(0) != 0``).

    Examples
    --------
    >>> reciprocal(fmpz_poly([-2, 0, 1]), gmpy2.mpq(1))
    2*x^2 + (-1)
    """
    cs = list(reversed(f.coeffs()))  # roots 1/x
    return scale(fmpz_poly(cs), r)


def integer_coeffs(f: fmpz_poly) -> list:
    """Coefficients as Python ints (low -> high); ``fmpz`` are converted.

    Examples
    --------
    >>> integer_coeffs(fmpz_poly([fmpz(3), 0, 1]))
    [3, 0, 1]
    """
    return [int(c) for c in f.coeffs()]


def irrational_hash(poly: tuple) -> int:
    """Hash of an irrational number from its minimal polynomial tuple.

    Equal numbers have the same minimal polynomial, so this is consistent
    with equality; only conjugates collide.  ``Quadratic`` and
    ``Algebraic`` share it so that equal values of both types hash equal.

    Examples
    --------
    >>> irrational_hash((-2, 0, 1)) == irrational_hash((-2, 0, 1))
    True
    """
    return hash(("exactgrasp.numbers.irrational", poly))
