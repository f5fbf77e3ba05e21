"""Tests of exactgrasp.numbers.algebraic, with sympy and mpmath as independent oracles."""
from __future__ import annotations

import math
import pickle
from fractions import Fraction

import mpmath
import pytest
import sympy
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st

from exactgrasp.errors import InvalidNumberError
from exactgrasp.numbers import (
    COMPARISON_STATS,
    Algebraic,
    Quadratic,
    Rational,
    number_from_json,
    number_to_json,
    real_roots,
    real_roots_in,
)
from exactgrasp.numbers.errors import NumberZeroDivisionError

X = sympy.Symbol("x")
SQRT2, SQRT3 = Algebraic.sqrt(2), Algebraic.sqrt(3)


# -- helpers ------------------------------------------------------------------------


def poly_mul(p, q):
    out = [0] * (len(p) + len(q) - 1)
    for i, a in enumerate(p):
        for j, b in enumerate(q):
            out[i + j] += a * b
    return out


def sympy_poly(coeffs):
    return sympy.Poly(list(reversed([sympy.Rational(str(c)) for c in coeffs])), X)


def sympy_distinct_real_roots(coeffs):
    roots = sympy_poly(coeffs).real_roots()
    distinct = []
    for r in roots:
        if not distinct or r != distinct[-1]:
            distinct.append(r)
    return distinct


def close(text: str, value, digits: int = 40) -> bool:
    """``text`` (at least ``digits`` correct digits) agrees with the sympy value."""
    reference = sympy.N(value, digits + 20)
    got = sympy.Float(text, digits + 20)
    scale = max(abs(reference), sympy.Float(10) ** -200)
    return abs(got - reference) <= scale * sympy.Float(10) ** (1 - digits)


def check_roots_against_sympy(coeffs):
    mine = real_roots(coeffs)
    theirs = sympy_distinct_real_roots(coeffs)
    assert len(mine) == len(theirs), (coeffs, [str(r) for r in mine], theirs)
    for a, b in zip(mine, theirs):
        assert close(a.to_decimal(40), b), (coeffs, a.to_decimal(40), sympy.N(b, 45))
    assert all(a < b for a, b in zip(mine, mine[1:]))


# -- strategies --------------------------------------------------------------------

coeff = st.integers(min_value=-20, max_value=20)
random_polys = st.lists(coeff, min_size=2, max_size=7).filter(lambda c: c[-1] != 0)


@st.composite
def structured_polys(draw):
    """Products of linear factors (with multiplicity), quadratics and clustered pairs."""
    factors = []
    degree = 0
    while degree < 6 and (not factors or draw(st.booleans())):
        kind = draw(st.sampled_from(["linear", "quadratic", "cluster", "cluster2"]))
        if kind == "linear":
            p, q = draw(st.integers(-9, 9)), draw(st.integers(1, 5))
            mult = draw(st.integers(1, 3))
            new = [[-p, q]] * mult
        elif kind == "quadratic":
            new = [[draw(st.integers(-9, 9)), draw(st.integers(-9, 9)), draw(st.integers(1, 3))]]
        elif kind == "cluster":  # (x - r)(x - r - 10^-k)
            p, k = draw(st.integers(-5, 5)), draw(st.integers(5, 35))
            new = [[-p, 1], [-(p * 10**k + 1), 10**k]]
        else:  # (x^2 - n)(10^k x^2 - (n 10^k + 1)): irrational pairs 10^-k apart
            n, k = draw(st.integers(2, 7)), draw(st.integers(5, 35))
            new = [[-n, 0, 1], [-(n * 10**k + 1), 0, 10**k]]
        size = sum(len(f) - 1 for f in new)
        if degree + size > 6 and factors:
            break
        factors += new
        degree += size
    out = [1]
    for f in factors:
        out = poly_mul(out, f)
    return out


# -- real roots ----------------------------------------------------------------------


@settings(max_examples=30, deadline=None)
@given(random_polys)
@example([-2, 0, 1])
@example([0, 0, 0, 1])
@example([1, 0, 1])
@example([-1, 0, 0, 0, 0, 0, 1])
def test_real_roots_random_polys_match_sympy(coeffs):
    check_roots_against_sympy(coeffs)


@settings(max_examples=30, deadline=None)
@given(structured_polys())
@example(poly_mul([-1, 1], [-(10**30 + 1), 10**30]))             # (x-1)(x-1-1e-30)
@example(poly_mul([-2, 0, 1], [-(2 * 10**30 + 1), 0, 10**30]))
@example(poly_mul(poly_mul([-1, 1], [-1, 1]), [-1, 1]))          # (x-1)^3
@example(poly_mul([-2, 0, 1], [-2, 0, 1]))                       # (x^2-2)^2
def test_real_roots_structured_polys_match_sympy(coeffs):
    check_roots_against_sympy(coeffs)


def test_real_roots_hard_cases():
    # Mignotte-like: two roots 1e-12 +- 1e-60, plus huge coefficients.
    mignotte = [-2, 4 * 10**12, -2 * 10**24, 0, 0, 0, 0, 0, 1]
    roots = real_roots(mignotte)
    assert len(roots) == 4
    assert roots[1] < Rational(1, 10**12) < roots[2]
    assert roots[2] - roots[1] < Rational(1, 10**59)
    check_roots_against_sympy([10**50 + 7, -3 * 10**49, 0, 5, -10**60, 1, 3, 0, 2])
    chebyshev8 = [1, 0, -32, 0, 160, 0, -256, 0, 128]
    assert len(real_roots(chebyshev8)) == 8
    assert [r.to_decimal(5) for r in real_roots(["1/2", "-3/2", 1])] == ["0.50000", "1.0000"]


def test_real_roots_degenerate_inputs():
    with pytest.raises(InvalidNumberError, match="zero polynomial"):
        real_roots([0, 0, 0])
    with pytest.raises(InvalidNumberError):
        real_roots([])
    with pytest.raises(InvalidNumberError):
        real_roots([1.5, 1])
    assert real_roots([7]) == []
    assert real_roots([0, 1]) == [0]


def test_real_roots_in():
    cubic = [0, -1, 0, 1]  # -1, 0, 1
    assert real_roots_in(cubic, 0, 1) == [0, 1]
    assert real_roots_in(cubic, 0, 1, closed=False) == []
    assert real_roots_in(cubic, Rational(-1, 2), None) == [0, 1]
    assert real_roots_in(cubic, None, None) == [-1, 0, 1]
    quartic = [1, 0, -10, 0, 1]  # +-sqrt2 +- sqrt3
    assert real_roots_in(quartic, SQRT2, SQRT2 + SQRT3) == [SQRT2 + SQRT3]
    assert real_roots_in(quartic, SQRT3 - SQRT2, SQRT2 + SQRT3) == [SQRT3 - SQRT2, SQRT2 + SQRT3]
    assert real_roots_in(quartic, SQRT3 - SQRT2, SQRT2 + SQRT3, closed=False) == []
    assert real_roots_in(quartic, 2, 1) == []


def test_root_of():
    assert Algebraic.root_of([-2, 0, 1], 1) == SQRT2
    assert Algebraic.root_of([-2, 0, 1], -2) == -SQRT2
    with pytest.raises(InvalidNumberError) as info:
        Algebraic.root_of([1, 0, 1], 0)
    assert info.value.count == 0


# -- comparisons -------------------------------------------------------------------


def sqrt_sum(terms):
    total = Algebraic.from_rational(0)
    for t in terms:
        total = total + Algebraic.sqrt(t)
    return total


terms_st = st.lists(st.integers(min_value=0, max_value=30), min_size=1, max_size=3)


@settings(max_examples=30, deadline=None)
@given(terms_st, terms_st)
@example([2, 8], [18])
@example([2, 3], [5])
@example([1, 9], [16])
@example([5, 5], [20])
@example([10], [2, 3])
def test_sqrt_sum_comparisons_match_sympy(left, right):
    a, b = sqrt_sum(left), sqrt_sum(right)
    expected = int(sympy.sign(sum(sympy.sqrt(t) for t in left) - sum(sympy.sqrt(t) for t in right)))
    assert (a < b, a == b, a > b) == (expected < 0, expected == 0, expected > 0)
    assert (a <= b, a != b, a >= b) == (expected <= 0, expected != 0, expected >= 0)
    if expected == 0:
        assert hash(a) == hash(b)
        assert a.to_text() == b.to_text()


def test_comparisons_with_other_types():
    assert SQRT2 > Rational(7, 5) and SQRT2 < Fraction(3, 2) and SQRT2 > 1
    assert SQRT2 < Quadratic.sqrt(3) and Quadratic.sqrt(3) > SQRT2
    assert SQRT2 == Quadratic.sqrt(2) and Quadratic.sqrt(2) == SQRT2
    assert Algebraic.from_rational(3) == 3 and hash(Algebraic.from_rational(3)) == hash(3)
    assert SQRT2 != 1.4142135623730951  # floats are never equal to exact numbers
    with pytest.raises(TypeError):
        SQRT2 < 1.5


def test_comparison_stats_count_stages():
    COMPARISON_STATS.reset()
    assert COMPARISON_STATS.total() == 0
    a, b = real_roots([1, -3, -5, 0, 1])[:2]
    assert a < b
    assert COMPARISON_STATS["arb53"] >= 1
    close_pair = real_roots(poly_mul([-2, 0, 1], [-(2 * 10**30 + 1), 0, 10**30]))
    COMPARISON_STATS.reset()
    assert close_pair[2] < close_pair[3]          # 3.5e-31 apart: 53 bits do not separate
    assert COMPARISON_STATS["arb53"] == 0
    assert COMPARISON_STATS["arb128"] + COMPARISON_STATS["exact"] == 1
    COMPARISON_STATS.reset()
    assert Algebraic.root_of([1, 0, -10, 0, 1], 3) == SQRT2 + SQRT3
    assert COMPARISON_STATS["exact"] >= 1
    COMPARISON_STATS.reset()
    assert set(COMPARISON_STATS) >= {"arb53", "arb128", "exact"}
    assert all(v == 0 for v in COMPARISON_STATS.values())


# -- equality through different routes ----------------------------------------------


def test_equal_numbers_from_different_routes():
    assert SQRT2 * Algebraic.sqrt(8) == 4
    assert (SQRT2 * Algebraic.sqrt(8)).is_rational
    assert (1 + SQRT2) ** 2 == 3 + 2 * SQRT2
    assert Algebraic.root_of([1, 0, -10, 0, 1], 3) == SQRT2 + SQRT3
    assert (SQRT2 + SQRT3) * (SQRT3 - SQRT2) == 1
    assert SQRT2 - SQRT2 == 0 and (SQRT2 / SQRT2) == 1
    assert SQRT2 / SQRT3 == Algebraic.sqrt(Rational(2, 3))
    assert 1 / (SQRT2 - 1) == SQRT2 + 1
    assert SQRT2.apply_rational_function([0, 0, 0, 1], [1]) == 2 * SQRT2
    assert SQRT2 ** 3 == 2 * SQRT2 and SQRT2 ** -2 == Rational(1, 2)
    pairs = [
        (SQRT2 * Algebraic.sqrt(8), Algebraic.from_rational(4)),
        ((1 + SQRT2) ** 2, 3 + 2 * SQRT2),
        (Algebraic.root_of([1, 0, -10, 0, 1], 3), SQRT2 + SQRT3),
        (Algebraic.from_quadratic(Quadratic(1, 1, 2)), SQRT2 + 1),
    ]
    for a, b in pairs:
        assert hash(a) == hash(b) and a.to_text() == b.to_text()
    assert len({a for pair in pairs for a in pair}) == 4


# -- arithmetic against sympy -------------------------------------------------------


@st.composite
def root_and_sympy(draw):
    """A real root of a random polynomial of degree 2..4, and the same as a sympy CRootOf."""
    coeffs = draw(st.lists(st.integers(-9, 9), min_size=3, max_size=5).filter(lambda c: c[-1] != 0))
    roots = real_roots(coeffs)
    assume(roots)
    index = draw(st.integers(0, len(roots) - 1))
    theirs = sympy_distinct_real_roots(coeffs)
    return roots[index], theirs[index]


rat_coeffs = st.lists(st.fractions(min_value=-5, max_value=5, max_denominator=7), min_size=1, max_size=3)


@settings(max_examples=30, deadline=None)
@given(root_and_sympy(), rat_coeffs, rat_coeffs)
@example((SQRT2, sympy.sqrt(2)), [Fraction(1), Fraction(0), Fraction(1)], [Fraction(0), Fraction(1)])
@example((SQRT2, sympy.sqrt(2)), [Fraction(1)], [Fraction(-2), Fraction(0), Fraction(1)])
@example((Algebraic.from_rational(2), sympy.Integer(2)), [Fraction(1)], [Fraction(-2), Fraction(1)])
def test_apply_rational_function_matches_sympy(pair, num, den):
    x, sx = pair
    n_expr = sum(sympy.Rational(c.numerator, c.denominator) * sx**i for i, c in enumerate(num))
    d_expr = sum(sympy.Rational(c.numerator, c.denominator) * sx**i for i, c in enumerate(den))
    try:
        y = x.apply_rational_function(num, den)
    except ZeroDivisionError as err:
        assert isinstance(err, NumberZeroDivisionError)
        assert abs(sympy.N(d_expr, 80)) < sympy.Float(10) ** -60
        return
    value = n_expr / d_expr
    assert close(y.to_decimal(50), value, 50)
    value = sympy.nsimplify(value) if sx.is_Rational else value
    if value.is_Rational:
        assert y.is_rational and sympy.Rational(str(y.as_rational())) == value


@settings(max_examples=15, deadline=None)
@given(root_and_sympy(), root_and_sympy())
def test_binary_operations_match_sympy(p, q):
    (x, sx), (y, sy) = p, q
    cases = [(x + y, sx + sy), (x - y, sx - sy), (x * y, sx * sy)]
    if y != 0:
        cases.append((x / y, sx / sy))
    for mine, expr in cases:
        if mine == 0:  # e.g. x + y with y = -x: sympy's numeric zero is only tiny
            assert abs(sympy.N(expr, 80)) < sympy.Float(10) ** -60
        else:
            assert close(mine.to_decimal(40), expr, 40)


def test_zero_denominator_error_carries_data():
    with pytest.raises(NumberZeroDivisionError) as info:
        SQRT2.apply_rational_function([1], [-4, 0, 2])
    err = info.value
    assert isinstance(err, ZeroDivisionError)
    assert err.denominator == ("-4", "0", "2") and err.value == SQRT2.to_text()
    with pytest.raises(ZeroDivisionError):
        SQRT2 / 0
    with pytest.raises(ZeroDivisionError):
        Algebraic.from_rational(0) ** -1


def test_arithmetic_with_mixed_types():
    assert SQRT2 + Quadratic.sqrt(3) == SQRT2 + SQRT3
    assert Quadratic.sqrt(3) + SQRT2 == SQRT2 + SQRT3
    assert SQRT2 * Fraction(1, 2) == Algebraic.sqrt(Rational(1, 2))
    assert -(-SQRT2) == SQRT2 and abs(-SQRT2) == SQRT2
    assert (SQRT2 - 2).sign() == -1 and Algebraic.from_rational(0).sign() == 0
    assert math.floor(SQRT2 * 1000) == 1414 and math.ceil(-SQRT2) == -1 and int(-SQRT2) == -1
    with pytest.raises(TypeError):
        SQRT2 + 0.5


# -- conversions ---------------------------------------------------------------------


@settings(max_examples=30, deadline=None)
@given(root_and_sympy(), st.integers(min_value=1, max_value=40))
@example((SQRT2, sympy.sqrt(2)), 30)
@example((Algebraic.root_of([-1, -1, 1], 1), (1 + sympy.sqrt(5)) / 2), 1)
def test_to_decimal_and_float_match_mpmath(pair, digits):
    x, sx = pair
    with mpmath.workdps(120):
        exact = mpmath.mpf(str(sympy.N(sx, 110)))
        text = x.to_decimal(digits)
        if exact == 0:
            assert text == "0"
            return
        e = int(mpmath.floor(mpmath.log10(abs(exact))))
        half_ulp = mpmath.mpf(10) ** (e - digits + 1) / 2
        assert abs(mpmath.mpf(text) - exact) <= half_ulp * (1 + mpmath.mpf(10) ** -40)
        assert float(x) == float(exact)


def test_float_huge_and_tiny():
    assert float(SQRT2 * 10**300) == float(mpmath.sqrt(2) * mpmath.mpf(10) ** 300)
    assert float(SQRT2 / 10**300) == float(mpmath.sqrt(2) / mpmath.mpf(10) ** 300)
    assert float(SQRT2 / 10**400) == 0.0
    with pytest.raises(OverflowError):
        float(SQRT2 * 10**400)
    assert SQRT2.to_decimal(5) == "1.4142" and (SQRT2 * 10**50).to_decimal(3) == "1.41e+50"


def test_enclosure_width():
    x = Algebraic.root_of([1, 0, -10, 0, 1], 3)
    for bits in (10, 60, 200):
        lo, hi = x.enclosure(bits)
        assert lo <= x <= hi and hi - lo <= Rational(1, 2**bits) * max(1, abs(lo))
    assert SQRT2.refine(100)[0] < SQRT2
    assert Algebraic.from_rational(Rational(1, 3)).enclosure(10) == (Rational(1, 3),) * 2


# -- text ---------------------------------------------------------------------------


@settings(max_examples=30, deadline=None)
@given(st.one_of(random_polys, structured_polys()), st.integers(0, 7))
@example([-2, 0, 1], 1)
@example([1, 0, -10, 0, 1], 0)
def test_text_round_trip(coeffs, index):
    roots = real_roots(coeffs)
    assume(roots)
    x = roots[index % len(roots)]
    text = x.to_text()
    back = Algebraic.from_text(text)
    assert back == x and back.to_text() == text and hash(back) == hash(x)
    assert number_from_json(number_to_json(x)) == x


@settings(max_examples=25, deadline=None)
@given(root_and_sympy(), root_and_sympy(), st.fractions(min_value=-3, max_value=3, max_denominator=5))
@example((SQRT2, sympy.sqrt(2)), (Algebraic.from_rational(3), sympy.Integer(3)), Fraction(0))
@example((-SQRT2, -sympy.sqrt(2)), (SQRT2, sympy.sqrt(2)), Fraction(0))
@example((SQRT2, sympy.sqrt(2)), (SQRT2, sympy.sqrt(2)), Fraction(1, 16))
def test_simplest_between_from_enclosures_is_the_descent_on_numbers(p, q, shift):
    # The canonical text's interval ends come from enclosures (algebraic._simplest_between); the
    # reference is the Stern-Brocot descent on the numbers themselves (_text.simplest_between,
    # algebraic arithmetic), checked against sympy for the order.
    from exactgrasp.numbers.algebraic import _simplest_between, _value
    from exactgrasp.numbers._text import simplest_between

    a, b = p[0], q[0] + Rational(shift.numerator, shift.denominator)
    assume(a != b)
    if a > b:
        a, b = b, a
    a, b = _value(a), _value(b)
    r = _simplest_between(a, b)
    assert r == simplest_between(a, b)
    assert a < r < b
    assert _simplest_between(a, None) == simplest_between(a, None) > a
    assert _simplest_between(-b, -a) == -r


@settings(max_examples=25, deadline=None)
@given(st.lists(st.integers(-9, 9), min_size=3, max_size=5).filter(lambda c: c[-1] != 0),
       st.lists(st.integers(-9, 9), min_size=3, max_size=5).filter(lambda c: c[-1] != 0),
       st.lists(st.tuples(st.integers(0, 12), st.integers(0, 12)), min_size=4, max_size=12))
@example([-8, 0, 1], [-10, 0, 1], [(1, 1), (2, 0), (0, 3), (4, 4)])  # sqrt 8 < 3 < sqrt 10
def test_simplest_in_wide_enclosures_is_undecided_or_right(f, g, widths):
    # The descent on enclosures either answers exactly or asks for tighter ones: each of its
    # decisions (a floor, a comparison with an integer, a Moebius map) must hold for every
    # point of the enclosures, however wide they still are.
    from exactgrasp.numbers.algebraic import _simplest_in
    from exactgrasp.numbers._text import simplest_between

    roots = [r for c in (f, g) for r in real_roots(c) if not r.is_rational]
    assume(len(roots) >= 2)

    def widened(x, k):  # an enclosure of x, 2^-k wider on one side than a tight one
        lo, hi = x.enclosure(200)
        return lo - Rational(1, 2 ** k[0]) * (k[0] < 12), hi + Rational(1, 2 ** k[1]) * (k[1] < 12)

    for a in roots:
        for b in roots:
            if not a < b:
                continue
            want = simplest_between(a, b)
            for i, k in enumerate(widths):
                got = _simplest_in(widened(a, k), widened(b, widths[-1 - i]))
                assert got is None or got == want, (a, b, k)
            assert _simplest_in(a.enclosure(200), b.enclosure(200)) == want


def test_text_form():
    assert SQRT2.to_text() == "root([-2, 0, 1], [7/5, 10/7])"
    assert Algebraic.from_text("root([-2, 0, 1], [7/5, 3/2])") == SQRT2
    assert Algebraic.from_text(" root( [-2,0,1] , [1, 2] ) ") == SQRT2
    assert Algebraic.from_text("root([-8, 0, 2], [0, 5])") == 2       # reducible poly, rational root
    assert Algebraic.from_text("root([-4, 0, 1], [0, 5])").is_rational
    assert Algebraic.from_text("-3/4") == Rational(-3, 4)
    assert Algebraic.from_text("root([-2, 0, 0, 1, 0, 0, 0], [1, 2])") is not None
    x = Algebraic([-2, 0, "1/2"], 1, 3)  # the constructor validates like from_text
    assert x == 2
    assert Algebraic.from_text(repr(SQRT2)[len("Algebraic.from_text('"):-2]) == SQRT2


@pytest.mark.parametrize(
    "text, words",
    [
        ("root([-2, 0, 1], [-2, 2])", "2 real roots"),
        ("root([-2, 0, 1], [2, 3])", "0 real roots"),
        ("root([-2, 0, 1], [3/2, 7/5])", "empty"),
        ("root([0, 0, 0], [0, 1])", "zero polynomial"),
        ("root([5], [0, 1])", "constant"),
        ("root([-2, 0, 1], [1, 3/0])", "denominator"),
        ("root([1, -2, 1], [0, 2])", "squarefree"),
        ("root([1.5, 1], [0, 2])", "not an integer"),
        ("root([1, 1], [0])", "two ends"),
        ("root([1, 1], [0, 1]", "form"),
        ("sqrt(2)", "not an exact number"),
        ("", "empty"),
    ],
)
def test_from_text_rejects(text, words):
    with pytest.raises(InvalidNumberError, match=words) as info:
        Algebraic.from_text(text)
    assert info.value.text == text


def test_from_text_type_error():
    with pytest.raises(TypeError):
        Algebraic.from_text(2)


def test_json_helpers():
    for value in (3, Rational(-1, 3), Quadratic(1, 1, 2), SQRT2 + SQRT3, Algebraic.from_rational(5)):
        data = number_to_json(value)
        assert set(data) == {"exact", "decimal", "float"}
        assert len(data["decimal"].lstrip("-").replace(".", "").lstrip("0")) >= 30
        assert number_from_json(data) == value and number_from_json(data["exact"]) == value
        assert isinstance(data["float"], float)
    assert number_to_json(Quadratic(0, 1, 2))["exact"] == SQRT2.to_text()
    assert type(number_from_json("5/2")) is type(Rational(1))
    assert number_to_json(SQRT2 * 10**400)["float"] is None
    with pytest.raises(InvalidNumberError):
        number_from_json({"decimal": "1"})


def test_immutable_value_semantics():
    x = SQRT2 + SQRT3
    assert pickle.loads(pickle.dumps(x)) == x
    before = (x.poly, x.lo, x.hi, x.degree)
    x.enclosure(300)
    assert (x.poly, x.lo, x.hi, x.degree) == before
    assert x.degree == 4 and not x.is_rational
    with pytest.raises(InvalidNumberError):
        x.as_rational()
    with pytest.raises(AttributeError):
        x.foo = 1


def test_long_quadratics_are_isolated_from_the_discriminant():
    """Above ``QUADRATIC_EXACT_BITS`` a quadratic's roots come from ``isqrt`` of its discriminant;
    below it from flint's root finder: on random irreducible quadratics both give one interval
    per real root, each holding it (the intervals meet), with the same signs."""
    import random

    from flint import fmpz_poly

    from exactgrasp.numbers._isolate import _isolate_quadratic, isolate
    from exactgrasp.numbers._poly import sign_at

    rng = random.Random(7)
    seen = 0
    for _ in range(400):
        a = rng.choice([-1, 1]) * rng.randint(1, 10 ** 6)
        f = fmpz_poly([rng.randint(-10 ** 6, 10 ** 6), rng.randint(-10 ** 6, 10 ** 6), a])
        _, factors = f.factor()
        if len(factors) != 1 or factors[0][0].degree() != 2 or factors[0][1] != 1:
            continue
        g = factors[0][0]
        exact, flint_ = _isolate_quadratic(g), isolate(g)
        assert len(exact) == len(flint_)
        for (l1, h1, s1), (l2, h2, s2) in zip(exact, flint_):
            assert s1 == s2 and max(l1, l2) < min(h1, h2)
            assert s1 * sign_at(g, h1) < 0  # a sign change inside: the root is there
        seen += bool(exact)
    assert seen > 50


def test_the_text_of_a_quadratic_with_huge_coefficients_is_quick():
    """``cos^2 + sin^2`` of a certificate's rotation ``["1e400", root(...)]`` is a quadratic with
    5,000-bit coefficients whose roots agree to 800 digits: its canonical text asked flint's
    root finder for every conjugate, which ran for minutes (a fuzzed certificate hung
    ``verify``).  Run in a subprocess so that a regression fails here instead of hanging."""
    import subprocess
    import sys

    code = ("from exactgrasp.numbers.algebraic import Algebraic\n"
            "c = Algebraic.from_text('1e400').as_rational()\n"
            "s = Algebraic.from_text('root([27, 96, 73], [-3/7, -2/5])')\n"
            "x = c * c + s * s\n"
            "t = x.to_text()\n"
            "assert Algebraic.from_text(t) == x and t.startswith('root([')\n"
            "print('ok')\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr[-2000:]


def test_the_text_of_a_cubic_with_huge_coefficients_is_quick():
    """The same sum with a cubic ``sin`` (the real root of ``x^3 + x - 1``) is a cubic with
    8,000-bit coefficients, and Mignotte's ``x^16 - 2 (2^128 x - 1)^2`` (258 bits) has two
    roots 2^-1152 apart: flint's complex root finder ran for minutes on each (it has no
    precision bound); the exact Descartes isolation takes a fraction of a second.  In a
    subprocess, so that a regression fails here instead of hanging."""
    import subprocess
    import sys

    code = ("from exactgrasp.numbers.algebraic import Algebraic, real_roots\n"
            "c = Algebraic.from_text('1e400').as_rational()\n"
            "s = Algebraic.from_text('root([-1, 1, 0, 1], [0, 1])')\n"
            "x = c * c + s * s\n"
            "t = x.to_text()\n"
            "assert Algebraic.from_text(t) == x and t.startswith('root([') and x.degree == 3\n"
            "m = [0] * 17\n"
            "m[16], m[2], m[1], m[0] = 1, -2 * 4 ** 128, 4 * 2 ** 128, -2\n"
            "r = real_roots(m)\n"
            "assert len(r) == 4 and r[1] < r[2] and (r[2] - r[1]) * 2 ** 1100 < 1\n"
            "assert [Algebraic.from_text(v.to_text()) for v in r] == r\n"
            "print('ok')\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr[-2000:]


def test_a_square_keeps_the_degree_of_its_operand():
    """``x * x`` is ``x ** 2`` (a polynomial of degree d, not a product's resultant of d^2)."""
    x = Algebraic.from_text("root([-1, 1, 0, 1], [0, 1])")
    assert x * x == x ** 2 and (x * x).degree == 3
    y = SQRT2 + SQRT3
    assert (y * y).degree == 2 and y * y == 5 + 2 * Algebraic.sqrt(6)


def test_arithmetic_beyond_the_resultant_degree_is_an_engine_limit(monkeypatch):
    from exactgrasp.errors import EngineLimitError
    from exactgrasp.numbers import limits

    x, y = SQRT2 + SQRT3, SQRT2 - SQRT3 + 1  # degree 4 each
    monkeypatch.setattr(limits, "MAX_RESULTANT_DEGREE", 15)
    assert (x * x).degree == 2 and (SQRT2 * SQRT3).degree == 2  # degrees 4 and 2 * 2
    with pytest.raises(EngineLimitError) as info:
        x + y
    assert info.value.limit == "max_resultant_degree" and info.value.exit_status == 4
    monkeypatch.setattr(limits, "MAX_RESULTANT_DEGREE", 16)
    assert (x + y).degree <= 16
    # 16 * (4 * 4 + 4 * 4) for two quartics of 4-bit coefficients (x^4 - 10 x^2 + 1, ...)
    size = 16 * (4 * x._f.height_bits() + 4 * y._f.height_bits())
    monkeypatch.setattr(limits, "MAX_RESULTANT_SIZE", size - 1)
    with pytest.raises(EngineLimitError) as info:
        x * y
    assert info.value.limit == "max_resultant_size" and info.value.size == size
    monkeypatch.setattr(limits, "MAX_RESULTANT_SIZE", size)
    assert x * y == (SQRT2 + SQRT3) * (SQRT2 - SQRT3 + 1)
