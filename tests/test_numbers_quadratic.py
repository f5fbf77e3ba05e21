"""Tests of exactgrasp.numbers.quadratic (a + b sqrt d), with sympy/mpmath as oracles."""
from __future__ import annotations

import math
import pickle
from fractions import Fraction

import mpmath
import pytest
import sympy
from hypothesis import example, given, settings
from hypothesis import strategies as st

from exactgrasp.errors import InvalidNumberError
from exactgrasp.numbers import Algebraic, Quadratic, Rational, sqrt_of_rational
from exactgrasp.numbers.errors import IncompatibleFieldsError, NumberZeroDivisionError

small_q = st.fractions(min_value=-50, max_value=50, max_denominator=30)
radicand = st.integers(min_value=0, max_value=60)


def quadratics(d=None):
    return st.builds(lambda a, b, dd: Quadratic(a, b, dd), small_q, small_q,
                     radicand if d is None else st.just(d))


def to_sympy(x: Quadratic):
    return sympy.Rational(str(x.a)) + sympy.Rational(str(x.b)) * sympy.sqrt(x.d)


def mp_value(x: Quadratic, dps=80):
    with mpmath.workdps(dps):
        a = mpmath.mpf(int(x.a.numerator)) / int(x.a.denominator)
        b = mpmath.mpf(int(x.b.numerator)) / int(x.b.denominator)
        return a + b * mpmath.sqrt(x.d)


# -- normalisation ----------------------------------------------------------------


def test_normalisation():
    assert Quadratic.sqrt(12) == Quadratic(0, 2, 3)
    assert (Quadratic.sqrt(12).b, Quadratic.sqrt(12).d) == (2, 3)
    half = Quadratic.sqrt(Rational(3, 4))
    assert (half.a, half.b, half.d) == (0, Rational(1, 2), 3)
    assert Quadratic(1, 2, 9) == 7 and Quadratic(1, 2, 9).is_rational
    assert Quadratic(5, 3, 0) == 5 and Quadratic(5, 3, 1) == 8
    assert Quadratic(2, 0, 7).d == 1
    assert Quadratic(0, 1, "8/9") == Quadratic(0, Rational(2, 3), 2)
    assert Quadratic.sqrt("9/4") == Rational(3, 2)
    assert sqrt_of_rational(50) == Quadratic(0, 5, 2)
    assert Quadratic("1/2", "0.25", 2) == Quadratic(Rational(1, 2), Rational(1, 4), 2)


def test_invalid_arguments():
    with pytest.raises(InvalidNumberError, match="not real"):
        Quadratic(0, 1, -2)
    with pytest.raises(InvalidNumberError):
        Quadratic(0.5, 1, 2)
    with pytest.raises(InvalidNumberError):
        Quadratic.sqrt(-1)


# -- sign -------------------------------------------------------------------------


@settings(max_examples=30, deadline=None)
@given(quadratics())
@example(Quadratic(577, -408, 2))          # 577 - 408 sqrt 2 ~ 8.7e-4
@example(Quadratic(-577, 408, 2))
@example(Quadratic(0, -1, 3))
@example(Quadratic(0))
@example(Quadratic(Rational(-1, 2), 0, 5))
def test_sign_matches_sympy(x):
    assert x.sign() == sympy.sign(to_sympy(x))


def test_sign_of_pell_near_cancellation():
    # (3 - 2 sqrt 2)^20 is ~ 5e-16 positive although both terms are ~ 1e15.
    x = Quadratic(3, -2, 2) ** 20
    assert x.sign() == 1 and (-x).sign() == -1
    with mpmath.workdps(60):
        assert float(x) == float((3 - 2 * mpmath.sqrt(2)) ** 20)
    assert x.norm() == 1


# -- field arithmetic -------------------------------------------------------------


@settings(max_examples=30, deadline=None)
@given(st.integers(min_value=2, max_value=30), small_q, small_q, small_q, small_q)
@example(2, Fraction(1), Fraction(1), Fraction(1), Fraction(-1))
def test_field_operations_match_sympy(d, a1, b1, a2, b2):
    x, y = Quadratic(a1, b1, d), Quadratic(a2, b2, d)
    sx, sy = to_sympy(x), to_sympy(y)
    pairs = [(x + y, sx + sy), (x - y, sx - sy), (x * y, sx * sy), (x + 3, sx + 3),
             (Rational(1, 2) * x, sx / 2), (2 - x, 2 - sx)]
    if y:
        pairs.append((x / y, sx / sy))
        pairs.append((1 / y, 1 / sy))
        assert (x / y) * y == x
    for mine, theirs in pairs:
        assert sympy.expand(sympy.radsimp(to_sympy(mine) - theirs)) == 0
    assert x * x.conjugate() == x.norm()
    assert x + y - y == x


def test_mixing_fields_raises_with_data():
    with pytest.raises(IncompatibleFieldsError) as info:
        Quadratic.sqrt(2) + Quadratic.sqrt(3)
    assert isinstance(info.value, ValueError)
    assert (info.value.left, info.value.right) == (2, 3)
    with pytest.raises(ValueError):
        Quadratic.sqrt(2) * Quadratic.sqrt(5)
    # a rational Quadratic combines with any field
    assert Quadratic(3) + Quadratic.sqrt(5) == Quadratic(3, 1, 5)


def test_division_by_zero():
    with pytest.raises(NumberZeroDivisionError) as info:
        Quadratic.sqrt(2) / Quadratic(0)
    assert isinstance(info.value, ZeroDivisionError)
    with pytest.raises(ZeroDivisionError):
        Quadratic(0) ** -1


def test_powers():
    x = Quadratic(1, 1, 2)
    assert x**2 == Quadratic(3, 2, 2)
    assert x**-1 == Quadratic(-1, 1, 2)
    assert x**0 == 1


# -- comparisons ----------------------------------------------------------------


@settings(max_examples=30, deadline=None)
@given(quadratics(), quadratics())
@example(Quadratic(0, 1, 2), Quadratic(0, 1, 3))
@example(Quadratic(1, 1, 2), Quadratic(Rational(5, 2)))
@example(Quadratic(0, 2, 2), Quadratic.sqrt(8))
@example(Quadratic(1, 1, 3), Quadratic(0, 1, 2) + 1)
def test_comparisons_match_sympy(x, y):
    diff = to_sympy(x) - to_sympy(y)
    expected = int(sympy.sign(diff))
    with mpmath.workdps(100):
        numeric = mp_value(x, 100) - mp_value(y, 100)
    if numeric != 0 and abs(numeric) > mpmath.mpf(10) ** -80:
        assert expected == (1 if numeric > 0 else -1)
    assert (x < y) == (expected < 0) and (x > y) == (expected > 0)
    assert (x == y) == (expected == 0) and (x <= y) == (expected <= 0)


def test_cross_field_comparison_close_values():
    # 1 + sqrt 2 ~ 2.4142 and sqrt 6 ~ 2.4495 are in different fields
    assert Quadratic(1, 1, 2) < Quadratic(0, 1, 6)
    assert Quadratic(0, 1, 6) > Quadratic(1, 1, 2)
    assert Quadratic.sqrt(2) < Rational(1414214, 1000000)
    assert Quadratic.sqrt(2) > Rational(1414213, 1000000)
    assert Quadratic(Rational(1, 2), 1, 3) > Quadratic(Rational(1, 3), 1, 3)
    assert Quadratic(0, 1, 10**6 + 1) > Quadratic(1000)


# -- hashing and equality -----------------------------------------------------------


def test_hash_consistency():
    assert hash(Quadratic(3)) == hash(3) == hash(Rational(3))
    assert hash(Quadratic(Rational(1, 2))) == hash(Fraction(1, 2))
    assert Quadratic.sqrt(8) == 2 * Quadratic.sqrt(2)
    assert hash(Quadratic.sqrt(8)) == hash(2 * Quadratic.sqrt(2))
    a = Quadratic(1, 1, 2).to_algebraic()
    assert a == Quadratic(1, 1, 2) and hash(a) == hash(Quadratic(1, 1, 2))
    assert Algebraic.sqrt(2) + 1 == Quadratic(1, 1, 2)
    assert hash(Algebraic.sqrt(2) + 1) == hash(Quadratic(1, 1, 2))
    assert len({Quadratic.sqrt(2), Algebraic.sqrt(2), Quadratic.sqrt(8) / 2}) == 1


# -- conversions ----------------------------------------------------------------


@settings(max_examples=30, deadline=None)
@given(quadratics(), st.integers(min_value=1, max_value=40))
@example(Quadratic(577, -408, 2), 25)
@example(Quadratic(0, 1, 2), 30)
def test_to_decimal_and_float_match_mpmath(x, digits):
    with mpmath.workdps(120):
        exact = mp_value(x, 120)
        text = x.to_decimal(digits)
        if exact == 0:
            assert text == "0"
            return
        got = mpmath.mpf(text)
        e = int(mpmath.floor(mpmath.log10(abs(exact))))
        half_ulp = mpmath.mpf(10) ** (e - digits + 1) / 2
        assert abs(got - exact) <= half_ulp * (1 + mpmath.mpf(10) ** -30)
    nearest = float(mpmath.mpf(exact))
    assert float(x) == nearest or abs(float(x) - nearest) <= math.ulp(nearest)


def test_float_of_huge_parts_does_not_overflow():
    big = Rational(10**400)
    x = Quadratic(big, 1, 2) - big
    assert x == Quadratic.sqrt(2)
    y = Quadratic(0, big, 2) / big
    assert float(y) == math.sqrt(2)
    tiny = Quadratic(0, Rational(1, 10**400), 3)
    assert float(tiny) == 0.0
    with pytest.raises(OverflowError):
        float(Quadratic(0, big, 2))


def test_to_algebraic_and_text():
    x = Quadratic(Rational(1, 2), -3, 5)
    a = x.to_algebraic()
    assert a == x and a.poly == tuple(x.minimal_polynomial())
    assert Algebraic.from_text(x.to_text()) == x
    assert Quadratic(3).to_text() == "3"
    assert Algebraic.from_quadratic(x) == x


@given(quadratics(), st.integers(0, 12))
@example(Quadratic(Rational(1, 3), Rational(1, 100), 2), 0)    # the conjugate nearer than 1/16 (b > 0)
@example(Quadratic(Rational(-1, 3), Rational(-1, 100), 2), 0)  # ... and b < 0
@example(Quadratic(0, Rational(1, 32), 2), 0)                  # 2 |b| sqrt d just above 1/16
def test_text_is_the_algebraic_canonical_text(x, scale):
    # Quadratic.to_text finds the canonical interval in quadratic arithmetic; Algebraic.to_text
    # (through the conversion, resultants and root isolation) is the independent reference.
    x = Quadratic(x.a / 7**scale, x.b / 7**scale, x.d)  # conjugates ever closer
    assert x.to_text() == Quadratic(x.a, x.b, x.d).to_algebraic().to_text()
    if not x.is_rational:
        assert Algebraic.from_text(x.to_text()) == x


def test_repr_str_pickle():
    x = Quadratic(Rational(1, 2), -3, 5)
    assert eval(repr(x), {"Quadratic": Quadratic}) == x
    assert str(x) == "1/2 - 3*sqrt(5)"
    assert str(Quadratic(0, -1, 2)) == "-sqrt(2)"
    assert pickle.loads(pickle.dumps(x)) == x
