"""JSON form of exact numbers.

A number is written as ``{"exact": text, "decimal": text, "float": x}``:
the exact text (see ``Algebraic.to_text``) is the value, the 30 digit
decimal and the double are conveniences for readers and plotting.

Examples
--------
>>> from exactgrasp.numbers.quadratic import Quadratic
>>> number_to_json(Quadratic(0, 1, 2))["exact"]
'root([-2, 0, 1], [7/5, 10/7])'
>>> number_from_json({"exact": "3/4"})
mpq(3,4)
"""
from __future__ import annotations

from exactgrasp.numbers.algebraic import Algebraic
from exactgrasp.numbers.errors import InvalidNumberError, InvalidNumberTypeError
from exactgrasp.numbers.quadratic import Quadratic
from exactgrasp.numbers.rational import as_rational, rational_to_text, to_decimal

__all__ = ["number_to_json", "number_from_json", "JSON_DIGITS"]

#: Significant digits of the ``"decimal"`` field.
JSON_DIGITS = 30


def _exact_text(x) -> str:
    q = as_rational(x)
    if q is not None:
        return rational_to_text(q)
    if isinstance(x, (Algebraic, Quadratic)):
        return x.to_text()
    raise InvalidNumberTypeError(
        f"cannot write a {type(x).__name__} as an exact number",
        text=repr(x), type_name=type(x).__name__,
    )


def number_to_json(x) -> dict:
    """``{"exact", "decimal", "float"}`` of an int, Rational, Quadratic or Algebraic.

    ``"float"`` is the nearest double, or ``None`` if the number is beyond
    the range of doubles (JSON has no infinity).

    Examples
    --------
    >>> from exactgrasp.numbers.rational import Rational
    >>> number_to_json(Rational(1, 3))["decimal"]
    '0.333333333333333333333333333333'
    >>> number_to_json(2)
    {'exact': '2', 'decimal': '2.00000000000000000000000000000', 'float': 2.0}
    """
    exact = _exact_text(x)
    try:
        approx = float(x)
    except OverflowError:
        approx = None
    return {"exact": exact, "decimal": to_decimal(x, JSON_DIGITS), "float": approx}


def number_from_json(obj):
    """Inverse of :func:`number_to_json`: a Rational or an irrational Algebraic.

    Parameters
    ----------
    obj : dict or str
        The dict (only ``"exact"`` is read) or its ``"exact"`` text.

    Raises
    ------
    InvalidNumberError
        If the text is not an exact number (``.text``).

    Examples
    --------
    >>> number_from_json("root([-2, 0, 1], [1, 2])").to_decimal(5)
    '1.4142'
    >>> number_from_json("root([-3, 1], [0, 5])")
    mpq(3,1)
    """
    if isinstance(obj, dict):
        if "exact" not in obj:
            raise InvalidNumberError(
                "a JSON number needs an 'exact' field", text=repr(obj)
            )
        obj = obj["exact"]
    q = as_rational(obj)
    if q is not None:
        return q
    if not isinstance(obj, str):
        raise InvalidNumberTypeError(
            f"an exact number is written as text, not {type(obj).__name__}",
            text=repr(obj), type_name=type(obj).__name__,
        )
    value = Algebraic.from_text(obj)
    return value.as_rational() if value.is_rational else value
