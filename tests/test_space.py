"""Arclengths in contact space: one cached prefix per polygon, the same digits as summing afresh."""
from __future__ import annotations

import gc
import random

import mpmath
import pytest
from hypothesis import given, strategies as st

from exactgrasp.contact import space
from exactgrasp.contact.space import arclength_decimal, arclengths, perimeter_decimal
from exactgrasp.geometry.polygon import Polygon
from exactgrasp.numbers import Quadratic, Rational
from exactgrasp.testing import any_polygons


def _fresh_sum(P, e, u, digits):
    """The definition, summed afresh: fsum of the first e rounded lengths plus u |e_e|."""
    dps = digits + 10
    with mpmath.workdps(dps):
        lengths = [mpmath.sqrt(mpmath.mpf(int(P.edge_length2(j).numerator)) / int(P.edge_length2(j).denominator))
                   for j in range(P.n)]
        uu = (mpmath.mpf(u.to_decimal(dps + 5)) if isinstance(u, Quadratic)
              else mpmath.mpf(int(u.numerator)) / int(u.denominator))
        s = mpmath.fsum(lengths[:e]) + uu * lengths[e]
        return mpmath.nstr(s, digits, strip_zeros=False), mpmath.nstr(mpmath.fsum(lengths), digits, strip_zeros=False)


@given(any_polygons().map(Polygon.from_vertices), st.data())
def test_prefix_arclength_equals_the_fresh_sum(P, data):
    for _ in range(3):
        e = data.draw(st.integers(0, P.n - 1))
        u = data.draw(st.fractions(0, 1, max_denominator=10**6).map(lambda f: Rational(f.numerator, f.denominator)))
        for digits in (17, 20, 30):
            s, perim = _fresh_sum(P, e, u, digits)
            assert arclength_decimal(P, e, u, digits) == s
            assert perimeter_decimal(P, digits) == perim


def test_irrational_parameters_and_many_edges():
    rnd = random.Random(7)
    pts = []
    n = 300
    for i in range(n):  # a star-shaped polygon with 300 edges of assorted lengths
        import math
        a = 2 * math.pi * i / n
        r = Rational(rnd.randrange(500, 1000), 1000)
        pts.append((r * Rational(round(1000 * math.cos(a)), 1000), r * Rational(round(1000 * math.sin(a)), 1000)))
    P = Polygon.from_vertices(pts)
    for _ in range(60):
        e = rnd.randrange(P.n)
        u = Quadratic(Rational(1, 3), Rational(1, rnd.randrange(2, 40)), rnd.choice([2, 3, 5]))
        assert arclength_decimal(P, e, u, 20) == _fresh_sum(P, e, u, 20)[0]


def test_one_table_per_polygon_and_precision_released_with_the_polygon():
    P = Polygon.from_vertices([(0, 0), (3, 0), (0, 4)])
    a = arclengths(P, 30)
    assert arclengths(P, 30) is a and arclengths(P, 25) is not a
    key = id(P)
    assert key in space._CACHE
    del P, a
    gc.collect()
    assert key not in space._CACHE


@pytest.mark.parametrize("u, want", [(Rational(0), "3.0000"), (Rational(1), "8.0000")])
def test_edge_ends(u, want):
    P = Polygon.from_vertices([(0, 0), (3, 0), (0, 4)])
    assert arclength_decimal(P, 1, u, 5) == want
