"""Tests of exactgrasp.numbers.rational: exact parsing and printing."""
from __future__ import annotations

import decimal
from fractions import Fraction

import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from exactgrasp.errors import InvalidNumberError
from exactgrasp.numbers import Rational, is_rational, parse_rational, rational_to_text, to_decimal
from exactgrasp.numbers.errors import InvalidNumberTypeError
from exactgrasp.numbers.rational import decimal_exponent

fractions_st = st.fractions(max_denominator=10**12).filter(lambda f: abs(f) < 10**30)


# -- parse_rational: accepted forms -------------------------------------------


@pytest.mark.parametrize(
    "text, expected",
    [
        ("-12", Fraction(-12)),
        ("+7", Fraction(7)),
        ("3/8", Fraction(3, 8)),
        ("-3/8", Fraction(-3, 8)),
        (" 3/8 ", Fraction(3, 8)),
        ("6/4", Fraction(3, 2)),
        ("0/5", Fraction(0)),
        ("0.125", Fraction(1, 8)),
        ("0.1", Fraction(1, 10)),
        ("-.5", Fraction(-1, 2)),
        ("1.", Fraction(1)),
        ("1e-3", Fraction(1, 1000)),
        ("2.5E+2", Fraction(250)),
        ("-0.0", Fraction(0)),
        ("007", Fraction(7)),
        ("\t12.50\n", Fraction(25, 2)),
        ("123456789012345678901234567890.000000000000000000001",
         Fraction(123456789012345678901234567890) + Fraction(1, 10**21)),
    ],
)
def test_parse_accepted_text(text, expected):
    value = parse_rational(text)
    assert type(value) is type(Rational(1))
    assert Fraction(int(value.numerator), int(value.denominator)) == expected


def test_parse_accepted_objects():
    assert parse_rational(5) == 5 and type(parse_rational(5)) is type(Rational(1))
    assert parse_rational(Fraction(-2, 6)) == Rational(-1, 3)
    q = Rational(2, 3)
    assert parse_rational(q) is q
    assert parse_rational(decimal.Decimal("0.1")) == Rational(1, 10)
    assert parse_rational(10**100) == Rational(10**100)


# -- parse_rational: rejected forms -------------------------------------------


@pytest.mark.parametrize(
    "text",
    [
        "", "   ", "nan", "NaN", "inf", "-inf", "+Infinity", "1/0", "-3/0", "abc",
        "1/2/3", "1.5/2", "3/-8", "3 / 8", "1e", "e5", ".", "+", "-", "0x10",
        "1_000", "\u0661\u0662", "1e999999", "--1", "1..2", "1,5", "½", "1 2",
    ],
)
def test_parse_rejected_text(text):
    with pytest.raises(InvalidNumberError) as info:
        parse_rational(text)
    err = info.value
    assert isinstance(err, ValueError)
    assert err.text == text
    assert "not an exact number" in str(err) and len(str(err)) > len(repr(text)) + 25


@pytest.mark.parametrize(
    "text, words",
    [("", "empty"), ("nan", "finite"), ("inf", "finite"), ("1/0", "denominator is zero"),
     ("1e999999", "exponent"), ("3/-8", "fraction")],
)
def test_parse_messages_say_what_is_wrong(text, words):
    with pytest.raises(InvalidNumberError, match=words):
        parse_rational(text)


@pytest.mark.parametrize("value", [0.1, 1.0, float("nan"), True, False, None, [1], b"1", 1j])
def test_parse_rejected_objects(value):
    with pytest.raises(InvalidNumberError) as info:
        parse_rational(value)
    assert isinstance(info.value, TypeError)
    assert isinstance(info.value, InvalidNumberTypeError)
    assert info.value.text == repr(value)


def test_float_message_explains_inexactness():
    with pytest.raises(InvalidNumberError, match="binary float"):
        parse_rational(0.5)


def test_decimal_nan_rejected():
    with pytest.raises(InvalidNumberError):
        parse_rational(decimal.Decimal("NaN"))


@settings(max_examples=200, deadline=None)
@given(st.integers(min_value=-10**25, max_value=10**25), st.integers(min_value=-40, max_value=40))
@example(1, -1)
@example(-5, 0)
@example(0, 17)
def test_parse_decimal_text_is_exact(mantissa, exponent):
    d = decimal.Decimal(mantissa).scaleb(exponent)
    for text in (str(d), format(d, "f"), format(d, "e"), format(d, "E")):
        assert parse_rational(text) == Rational(Fraction(d))


@settings(max_examples=200, deadline=None)
@given(fractions_st)
@example(Fraction(0))
@example(Fraction(-1, 3))
def test_text_round_trip(f):
    q = parse_rational(f)
    text = rational_to_text(q)
    assert parse_rational(text) == q
    assert text == (str(f.numerator) if f.denominator == 1 else f"{f.numerator}/{f.denominator}")


# -- printing -------------------------------------------------------------------


def test_rational_to_text():
    assert rational_to_text(Rational(-6, 4)) == "-3/2"
    assert rational_to_text(Rational(10**30)) == "1" + "0" * 30
    assert rational_to_text(7) == "7"


@pytest.mark.parametrize(
    "q, digits, expected",
    [
        (Rational(1, 3), 5, "0.33333"),
        (Rational(2, 3), 5, "0.66667"),
        (Rational(1, 8), 2, "0.12"),       # tie: half to even
        (Rational(3, 8), 2, "0.38"),       # tie: half to even
        (Rational(5, 2), 1, "2"),
        (Rational(7, 2), 1, "4"),
        (Rational(9995, 1000), 3, "10.0"),  # carry into a new digit
        (Rational(-9995, 1000), 3, "-10.0"),
        (Rational(0), 30, "0"),
        (Rational(4), 5, "4.0000"),
        (Rational(123456), 3, "1.23e+05"),
        (Rational(1, 10**12), 3, "0.00000000000100"),
        (Rational(1, 10**13), 3, "1.00e-13"),
        (Rational(10**40, 3), 4, "3.333e+39"),
        (Rational(-1, 8), 3, "-0.125"),
    ],
)
def test_to_decimal_examples(q, digits, expected):
    assert to_decimal(q, digits) == expected


def _significant(text: str) -> int:
    mantissa = text.lstrip("-").split("e")[0].replace(".", "").lstrip("0")
    return len(mantissa)


@settings(max_examples=200, deadline=None)
@given(fractions_st.filter(lambda f: f != 0), st.integers(min_value=1, max_value=45))
@example(Fraction(1, 8), 2)
@example(Fraction(-999999, 1000000), 3)
@example(Fraction(10**29 - 1), 30)
def test_to_decimal_is_correctly_rounded(f, digits):
    # Independent oracle: the decimal module rounds division correctly.
    context = decimal.Context(prec=digits, rounding=decimal.ROUND_HALF_EVEN, Emax=10**6, Emin=-10**6)
    expected = context.divide(decimal.Decimal(f.numerator), decimal.Decimal(f.denominator))
    text = to_decimal(Rational(f), digits)
    assert Fraction(text) == Fraction(expected)
    assert _significant(text) == digits or Fraction(text) == 0


def test_to_decimal_rejects_bad_digits():
    with pytest.raises(InvalidNumberError):
        to_decimal(Rational(1), 0)
    with pytest.raises(InvalidNumberError):
        to_decimal(Rational(1), True)


@settings(max_examples=100, deadline=None)
@given(st.integers(min_value=1, max_value=10**40), st.integers(min_value=1, max_value=10**40))
@example(1000, 1)
@example(1, 1000)
@example(999, 1000)
def test_decimal_exponent(num, den):
    f = Fraction(num, den)
    e = decimal_exponent(Rational(f))
    assert Fraction(10) ** e <= f < Fraction(10) ** (e + 1)


def test_is_rational():
    assert is_rational(3) and is_rational(Rational(1, 2)) and is_rational(Fraction(1, 3))
    assert not is_rational(True) and not is_rational(0.5) and not is_rational("1/2")


def test_docstring_examples_of_the_number_modules_run():
    import doctest
    import importlib

    names = ["_flint", "_isolate", "_json", "_poly", "_resultant", "_rounding", "_text", "stats", "context",
             "algebraic", "errors", "quadratic", "rational", "exactops", "field", "kernel", "upoly"]
    for name in names:
        module = importlib.import_module(f"exactgrasp.numbers.{name}")
        failed, attempted = doctest.testmod(module, optionflags=doctest.ELLIPSIS)
        assert failed == 0, name
    package = importlib.import_module("exactgrasp.numbers")
    assert doctest.testmod(package).failed == 0
