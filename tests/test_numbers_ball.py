"""The filtered number type of the fast path (exactgrasp.numbers.ball)."""
from __future__ import annotations

import pytest
from hypothesis import example, given, strategies as st

from exactgrasp.errors import UncertainPredicateError
from exactgrasp.numbers import Algebraic, Rational, real_roots
from exactgrasp.numbers.ball import (Ball, ball_quadratic_roots, ball_real_roots, filter_stats, no_root_between,
                                     rational_quadratic_roots)
from exactgrasp.numbers._dball import dq
from exactgrasp.numbers.field import FloatField, using

small = st.fractions(min_value=-50, max_value=50, max_denominator=40).map(lambda f: Rational(f.numerator, f.denominator))


def test_enclosure_and_exact_shadow():
    x = Ball.lazy(Rational(1, 3))
    y = (x * 3 - 1) / 7
    assert y.v.contains(0) and y.exact() == 0
    before = filter_stats()["fallback"]
    assert y.sign() == 0 and filter_stats()["fallback"] == before + 1


def test_float_ball_without_shadow_raises_on_an_undecidable_sign():
    x = Ball.float(Rational(1, 3))
    y = x * 3 - 1
    with pytest.raises(UncertainPredicateError):
        y.sign()
    assert (x * 3 - Rational(1, 2)).sign() == 1


@given(small, small, small)
@example(Rational(1, 3), Rational(1, 3), Rational(0))
def test_arithmetic_encloses_exact_values(a, b, c):
    A, B, C = Ball.lazy(a), Ball.lazy(b), Ball.lazy(c)
    expr = (A * B - C) * (A - B) + 3
    exact = (a * b - c) * (a - b) + 3
    lo, hi = expr.bounds()
    assert lo <= exact <= hi
    assert expr.exact() == exact
    assert (expr > c) == (exact > c) and (expr == exact)


@given(st.lists(small, min_size=2, max_size=5).filter(lambda cs: cs[-1] != 0))
@example([Rational(1), Rational(-2), Rational(1)])          # a double root: must fall back
@example([Rational(-2), Rational(0), Rational(1)])          # sqrt 2
@example([Rational(0), Rational(-1), Rational(0), Rational(1)])
def test_real_roots_certified_or_exact(cs):
    exact = real_roots(cs)
    balls = ball_real_roots([Ball.lazy(c) for c in cs])
    assert len(balls) == len(exact)
    for b, e in zip(balls, exact):
        lo, hi = b.bounds()
        assert Algebraic.from_rational(lo) <= e <= Algebraic.from_rational(hi)
        x = b.exact()
        assert (x if isinstance(x, Algebraic) else Algebraic.from_rational(x)) == e


def test_double_root_in_float_mode_is_uncertain():
    with using(FloatField()), pytest.raises(UncertainPredicateError):
        ball_real_roots([Ball.lazy(Rational(c)) for c in (1, -2, 1)])


def test_root_against_rational_is_decided_without_algebraic_arithmetic():
    with using(FloatField()):
        # x^2 - 2x - 1 = 0 has root 1 + sqrt 2; compare with rationals near it and with 1 (not a root).
        (lo, _), (hi, _) = ball_quadratic_roots([Ball.lazy(Rational(c)) for c in (-1, -2, 1)])
        assert hi.root is not None and not hi.has_exact
        assert hi > Ball.lazy(Rational(2)) and hi < Ball.lazy(Rational(5, 2))
        # x^2 - 3x + 2: roots 1 and 2 exactly; a tie with the rational 2 is decided.
        (r1, _), (r2, _) = ball_quadratic_roots([Ball.lazy(Rational(c)) for c in (2, -3, 1)])
        assert r2 == Ball.lazy(Rational(2)) and r1 < Ball.lazy(Rational(2))


def test_balls_are_not_hashable():
    with pytest.raises(TypeError):
        hash(Ball.lazy(Rational(1)))


@given(st.lists(small, min_size=2, max_size=5).filter(lambda cs: cs[-1] != 0), small, small)
@example([Rational(-2), Rational(0), Rational(1)], Rational(1), Rational(2))         # sqrt 2 inside
@example([Rational(-1), Rational(0), Rational(1)], Rational(1), Rational(2))         # a root at an end
@example([Rational(1), Rational(-2), Rational(1)], Rational(0), Rational(1, 10**9))  # near a double root
def test_no_root_between_is_a_certificate(cs, a, b):
    """``True`` only when no exact real root lies in the closed interval (ends exact or balls)."""
    lo, hi = min(a, b), max(a, b)
    inside = [r for r in real_roots(cs) if lo <= r <= hi]
    for ends in ((lo, hi), (Ball.lazy(lo), Ball.lazy(hi))):
        if no_root_between(cs, *ends):
            assert not inside
    if not inside and hi - lo < Rational(1, 10**6) and all(abs(r - lo) > 1 for r in real_roots(cs)):
        assert no_root_between(cs, lo, hi)  # a short interval far from the roots is decided


@given(small, small, small)
@example(Rational(-2), Rational(0), Rational(1))          # sqrt 2
@example(Rational(1), Rational(3), Rational(-1))          # negative leading coefficient
@example(Rational(1, 10**6), Rational(1), Rational(1))    # roots far apart in magnitude
def test_rational_quadratic_roots_match_the_lazy_ball_path(c, b, a):
    disc = b * b - 4 * a * c
    if a == 0 or disc <= 0 or real_roots([c, b, a])[0].is_rational:
        return
    fast = rational_quadratic_roots(c, b, a, disc)
    slow = ball_quadratic_roots([Ball.lazy(v) for v in (c, b, a)])
    exact = real_roots([c, b, a])
    assert [x.exact() for x, _ in fast] == [x.exact() for x, _ in slow] == exact
    for (x, m), r in zip(fast, exact):
        assert m == 1 and x.bounds()[0] <= r <= x.bounds()[1]


# -- double balls (numbers/_dball.py) and what the walk builds from them ------------------
_SMALLQ = st.builds(lambda p, q: Rational(p, q), st.integers(-10 ** 12, 10 ** 12), st.integers(1, 10 ** 9))


@given(st.lists(_SMALLQ, min_size=1, max_size=5), _SMALLQ, st.lists(_SMALLQ, min_size=1, max_size=3))
@example([Rational(-2), Rational(0), Rational(1)], Rational(3, 2), [Rational(1)])
def test_double_balls_enclose_the_exact_values(cs, x, den):
    """dpoly / dquot / dcmp: the exact value lies in the ball; a decided sign is the exact sign."""
    from exactgrasp.numbers._dball import dcmp, dpoly, dq, dquot, dsign
    from exactgrasp.numbers.exactops import poly_at_exact

    dc, dd, dx = [dq(c) for c in cs], [dq(c) for c in den], dq(x)
    m, r = dpoly(dc, *dx)
    exact = poly_at_exact(cs, x)
    assert abs(Rational(m) - exact) <= Rational(r)
    s = dsign(m, r)
    assert s is None or s == (exact > 0) - (exact < 0)
    q = dquot((m, r), dpoly(dd, *dx))
    de = poly_at_exact(den, x)
    if q is not None:
        assert de != 0 and abs(Rational(q[0]) - exact / de) <= Rational(q[1])
    c = dcmp(dx, dq(cs[0]))
    assert c is None or c == (x > cs[0]) - (x < cs[0])


@given(_SMALLQ, _SMALLQ, _SMALLQ)
@example(Rational(-2), Rational(0), Rational(1))
def test_quadratic_root_balls_from_doubles_are_the_exact_roots(c, b, a):
    from exactgrasp.numbers.ball import quadratic_root_ball, quadratic_root_dballs
    from exactgrasp.numbers.exactops import quadratic_roots_exact
    from exactgrasp.numbers.field import LazyField

    disc = b * b - 4 * a * c
    if a == 0 or c == 0 or disc <= 0:
        return
    got = quadratic_root_dballs(c, b, a, disc)
    if got is None:
        return
    from exactgrasp.numbers.ball import quadratic_root_dballs_of

    assert quadratic_root_dballs_of(dq(a), dq(b), dq(c), dq(disc)) == got  # the converted-once form
    exact = [r for r, _ in quadratic_roots_exact([c, b, a])]
    for (m, r), e in zip(got, exact):
        lo, hi = Rational(m) - Rational(r), Rational(m) + Rational(r)
        assert lo <= e <= hi
    with using(LazyField()):
        x = quadratic_root_ball([c, b, a], 1, got[1], False)
        assert x.exact() == exact[1]


@given(st.lists(_SMALLQ, min_size=2, max_size=5), _SMALLQ, _SMALLQ)
@example([Rational(-6), Rational(11), Rational(-6), Rational(1)], Rational(1), Rational(4))  # a root at an end
def test_real_roots_between_doubles_are_the_exact_roots_strictly_inside(cs, lo, hi):
    from exactgrasp.numbers.ball import real_roots_between_doubles
    from exactgrasp.numbers.field import LazyField

    if lo >= hi or cs[-1] == 0:
        return
    with using(LazyField()):
        got = real_roots_between_doubles(cs, lo, hi)
        if got is None:
            return
        exact = [r for r in real_roots(cs) if lo < r < hi]
        assert len(got) == len(exact)
        for g, e in zip(got, exact):
            assert g.exact() == e
            b0, b1 = g.bounds()
            assert b0 <= e <= b1
        # The caller's cached double balls (contact/contour.py's per-rectangle ones) give the same
        # roots, with or without the derivative's.
        trimmed = list(cs)
        while trimmed and trimmed[-1] == 0:
            trimmed.pop()
        dc = [dq(c) for c in trimmed]
        if None not in dc:
            from exactgrasp.numbers.ball import _dderiv

            for dcs in ((dc, None), (dc, _dderiv(dc))):
                again = real_roots_between_doubles(cs, lo, hi, dcs)
                assert again is not None and [x.exact() for x in again] == exact
