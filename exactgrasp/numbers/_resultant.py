"""Polynomials vanishing at sums, products... of algebraic numbers.

If ``f(x) = 0`` and ``g(y) = 0`` then ``z = x + y`` is a root of
``Res_x(f(x), g(z - x))``, ``z = x * y`` of ``Res_x(f(x), x**m g(z / x))``
and so on; for a rational function ``z = N(x) / D(x)`` it is
``Res_x(f(x), z D(x) - N(x))``.  The resultants are taken with flint's
bivariate ``fmpz_mpoly`` in the variables ``(x, z)``.  None of them is the
zero polynomial under the preconditions stated (irrational operands, so
``f(0) != 0`` and ``g(0) != 0``; ``D`` not divisible by ``f``).

Examples
--------
>>> sqrt2 = fmpz_poly([-2, 0, 1])
>>> resultant_of("add", sqrt2, sqrt2)            # roots 0, +-2 sqrt 2
x^4 + (-8)*x^2
>>> rational_function_resultant(sqrt2, fmpz_poly([0, 1]), fmpz_poly([1]))
x^2 + (-2)
"""
from __future__ import annotations

from exactgrasp.numbers._flint import fmpz_mpoly_ctx, fmpz_poly

__all__ = ["resultant_of", "rational_function_resultant"]

_CTX = fmpz_mpoly_ctx.get(("x", "z"), "lex")


def _in_x(f: fmpz_poly):
    return _CTX.from_dict({(i, 0): int(c) for i, c in enumerate(f.coeffs()) if c})


def _horner(g: fmpz_poly, arg):
    """``g(arg)`` for a bivariate ``arg``."""
    acc = _CTX.constant(0)
    for c in reversed(g.coeffs()):
        acc = acc * arg + int(c)
    return acc


def _second_operand(op: str, g: fmpz_poly):
    x, z = _CTX.gens()
    coeffs = [int(c) for c in g.coeffs()]
    m = len(coeffs) - 1
    if op == "add":
        return _horner(g, z - x)
    if op == "sub":
        return _horner(g, x - z)
    if op == "mul":  # x**m g(z / x)
        return _CTX.from_dict({(m - j, j): c for j, c in enumerate(coeffs) if c})
    if op == "div":  # z**m g(x / z)
        return _CTX.from_dict({(j, m - j): c for j, c in enumerate(coeffs) if c})
    raise ValueError(f"unknown operation {op!r}")


def _to_univariate(r) -> fmpz_poly:
    terms = r.to_dict()
    degree = max(exps[1] for exps in terms)
    coeffs = [0] * (degree + 1)
    for (ex, ez), c in terms.items():
        if ex:
            raise ArithmeticError("resultant still depends on x")
        coeffs[ez] = int(c)
    return fmpz_poly(coeffs)


def resultant_of(op: str, f: fmpz_poly, g: fmpz_poly) -> fmpz_poly:
    """A non zero polynomial vanishing at ``x op y``.

    Parameters
    ----------
    op : {"add", "sub", "mul", "div"}
    f, g : fmpz_poly
        Polynomials of ``x`` and ``y``, with non zero constant terms for
        ``"mul"`` and ``"div"``.

    Examples
    --------
    >>> resultant_of("mul", fmpz_poly([-2, 0, 1]), fmpz_poly([-3, 0, 1]))
    x^4 + (-12)*x^2 + 36
    """
    r = _in_x(f).resultant(_second_operand(op, g), "x")
    if r.is_zero():
        raise ArithmeticError(f"zero resultant for {op} of {f} and {g}")
    return _to_univariate(r)


def rational_function_resultant(f: fmpz_poly, num: fmpz_poly, den: fmpz_poly) -> fmpz_poly:
    """A non zero polynomial vanishing at ``num(x) / den(x)`` for ``f(x) = 0``.

    ``den`` must not be divisible by ``f`` (else ``den(x) = 0``).

    Examples
    --------
    >>> rational_function_resultant(fmpz_poly([-2, 0, 1]), fmpz_poly([1]),
    ...                             fmpz_poly([0, 1]))
    (-2)*x^2 + 1
    """
    terms = {(i, 1): int(c) for i, c in enumerate(den.coeffs()) if c}
    for i, c in enumerate(num.coeffs()):
        if c:
            terms[(i, 0)] = -int(c)
    r = _in_x(f).resultant(_CTX.from_dict(terms), "x")
    if r.is_zero():
        raise ArithmeticError("zero resultant: the denominator vanishes")
    return _to_univariate(r)
