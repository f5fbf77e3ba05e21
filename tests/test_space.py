"""Arclengths in contact space: correctly rounded decimals from integer arithmetic.

The reference is independent of the code under test: the exact rational value rounded half to
even where every length summed is rational, otherwise mpmath at three times the working
precision (a 30-digit decimal that differs from it would need the exact value within 1e-80 of
a rounding boundary).  The text layout is mpmath's ``nstr`` (the form reports have always used).
"""
from __future__ import annotations

import gc
import math
import random

import mpmath
import pytest
from hypothesis import example, given, strategies as st

from exactgrasp.contact import space
from exactgrasp.contact.space import arclength_decimal, arclength_float, arclengths, perimeter_decimal
from exactgrasp.geometry.polygon import Polygon
from exactgrasp.numbers import Quadratic, Rational
from exactgrasp.numbers.ball import Ball
from exactgrasp.numbers.rational import decimal_digits
from exactgrasp.testing import any_polygons


def _mp_value(x, dps):
    if isinstance(x, Quadratic):
        return mpmath.mpf(x.a.numerator) / x.a.denominator + (
            mpmath.mpf(x.b.numerator) / x.b.denominator) * mpmath.sqrt(x.d)
    return mpmath.mpf(int(x.numerator)) / int(x.denominator)


def _reference(P, e, u, digits):
    """The arclength to 3x the digits in mpmath, written by ``nstr`` at ``digits``."""
    dps = 3 * digits + 40
    with mpmath.workdps(dps):
        lengths = [mpmath.sqrt(_mp_value(P.edge_length2(j), dps)) for j in range(P.n)]
        s = mpmath.fsum(lengths[:e]) + (_mp_value(u, dps) * lengths[e] if e < P.n else 0)
        return mpmath.nstr(s, digits, strip_zeros=False)


def _nstr_of_rational(q, digits):
    """A rational rounded half to even, laid out as ``mpmath.nstr`` lays out its digits."""
    if q == 0:
        return "0.0"
    _, text, e = decimal_digits(q, digits)
    with mpmath.workdps(digits + 10):
        # nstr of a number that has exactly these digits (exact in binary at this precision:
        # the layout only depends on the digits and the exponent).
        return mpmath.nstr(mpmath.mpf(f"{text[0]}.{text[1:]}e{e}"), digits, strip_zeros=False)


@given(any_polygons().map(Polygon.from_vertices), st.data())
def test_arclength_is_the_correctly_rounded_value(P, data):
    for _ in range(3):
        e = data.draw(st.integers(0, P.n - 1))
        u = data.draw(st.fractions(0, 1, max_denominator=10**6).map(lambda f: Rational(f.numerator, f.denominator)))
        for digits in (17, 20, 30):
            assert arclength_decimal(P, e, u, digits) == _reference(P, e, u, digits)
            assert perimeter_decimal(P, digits) == _reference(P, P.n, 0, digits)


@given(st.integers(1, 40), st.integers(1, 40), st.fractions(0, 1, max_denominator=2**12), st.integers(1, 31))
@example(1, 1, Rational(1, 8), 2)  # s = 0.125 exactly: a tie, half to even gives 0.12
@example(1, 1, Rational(3, 8), 2)  # 0.375 -> 0.38
@example(4, 3, Rational(1, 2), 2)  # 3-4-5 edges: s = 4 + 5/2 on edge 1 of the triangle
@example(25, 1, Rational(0), 1)  # s = 25 at the start of edge 1 (irrational hypotenuse): 2.e+1
def test_rational_lengths_are_rounded_exactly(a, b, u, digits):
    # A right triangle with rational legs a, b and (for 3-4-5 multiples) a rational hypotenuse;
    # on edge 0 (length a) the arclength u * a is rational whatever the hypotenuse.
    u = Rational(u.numerator, u.denominator)
    P = Polygon.from_vertices([(0, 0), (a, 0), (0, b)])
    assert arclength_decimal(P, 0, u, digits) == _nstr_of_rational(u * a, digits)
    c2 = a * a + b * b
    if math.isqrt(c2) ** 2 == c2:  # every length rational: the perimeter and edge 1 too
        c = math.isqrt(c2)
        assert perimeter_decimal(P, digits) == _nstr_of_rational(Rational(a + b + c), digits)
        assert arclength_decimal(P, 1, u, digits) == _nstr_of_rational(a + u * c, digits)
    elif u == 0:
        # The start of edge 1 is at s = a, rational although the hypotenuse is not: a tie at
        # `digits` (25 at one digit) rounds half to even, which mpmath's layout of the
        # irrational reference does not model.
        assert arclength_decimal(P, 1, u, digits) == _nstr_of_rational(Rational(a), digits)
    else:
        assert arclength_decimal(P, 1, u, digits) == _reference(P, 1, u, digits)


def test_ties_round_half_to_even():
    P = Polygon.from_vertices([(0, 0), (1, 0), (1, 1), (0, 1)])
    assert arclength_decimal(P, 0, Rational(1, 8), 2) == "0.12"
    assert arclength_decimal(P, 0, Rational(3, 8), 2) == "0.38"
    # 1.5 and 2.5 at one digit: both 2 (nstr writes one digit as "2.")
    assert arclength_decimal(P, 1, Rational(1, 2), 1) == arclength_decimal(P, 2, Rational(1, 2), 1) == "2."
    assert arclength_decimal(P, 2, Rational(1, 2), 3) == "2.50"


def test_irrational_parameters_and_many_edges():
    rnd = random.Random(7)
    pts = []
    n = 300
    for i in range(n):  # a star-shaped polygon with 300 edges of assorted lengths
        a = 2 * math.pi * i / n
        r = Rational(rnd.randrange(500, 1000), 1000)
        pts.append((r * Rational(round(1000 * math.cos(a)), 1000), r * Rational(round(1000 * math.sin(a)), 1000)))
    P = Polygon.from_vertices(pts)
    for _ in range(60):
        e = rnd.randrange(P.n)
        u = Quadratic(Rational(1, 3), Rational(1, rnd.randrange(2, 40)), rnd.choice([2, 3, 5]))
        for digits in (20, 30):
            assert arclength_decimal(P, e, u, digits) == _reference(P, e, u, digits)
        # The ball of the same number (auto mode) is written by its exact value.
        assert arclength_decimal(P, e, Ball.lazy(u), 30) == arclength_decimal(P, e, u, 30)


def test_far_below_the_first_precision_and_the_layout_of_exponents():
    # s = u |e_0| far below 2^-bits: the table refines; tiny and huge values switch to exponents
    # where mpmath's nstr does (leading digit 10^-11 and 10^30 for 30 digits).
    P = Polygon.from_vertices([(0, 0), (1, 0), (0, 1)])
    for k in (5, 9, 10, 11, 12, 40, 100):
        u = Rational(1, 10**k) * Rational(7, 3)
        assert arclength_decimal(P, 0, u, 30) == _reference(P, 0, u, 30)
    big = Polygon.from_vertices([(0, 0), (10**30, 0), (0, 10**30)])
    for e, u in ((0, Rational(1, 3)), (0, Rational(1, 20)), (1, Rational(1, 7)), (2, 0)):
        assert arclength_decimal(big, e, u, 30) == _reference(big, e, u, 30)
    assert arclength_decimal(P, 0, 0, 30) == "0.0"


def test_float_mode_ball_uses_its_display_double():
    P = Polygon.from_vertices([(0, 0), (3, 0), (0, 4)])
    b = Ball.float(Rational(1, 3))
    assert arclength_decimal(P, 1, b, 25) == _reference(P, 1, Rational(float(b)), 25)


def test_one_table_per_polygon_and_precision_released_with_the_polygon():
    P = Polygon.from_vertices([(0, 0), (3, 0), (0, 4)])
    a = arclengths(P)
    assert arclengths(P) is a and arclengths(P, 2 * a.bits) is a.finer() and a.finer() is not a
    key = id(P)
    assert key in space._CACHE
    del P, a
    gc.collect()
    assert key not in space._CACHE


@pytest.mark.parametrize("u, want", [(Rational(0), "3.0000"), (Rational(1), "8.0000")])
def test_edge_ends(u, want):
    P = Polygon.from_vertices([(0, 0), (3, 0), (0, 4)])
    assert arclength_decimal(P, 1, u, 5) == want
    assert arclength_float(P, 1, u) == float(want)
