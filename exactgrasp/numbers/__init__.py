"""Exact number kernel of exactgrasp.

* :data:`Rational` (``gmpy2.mpq``) and exact parsing/printing of rationals;
* :class:`Quadratic`: ``a + b sqrt(d)``, cheap and closed within one field;
* :class:`Algebraic`: any real algebraic number, with certified real root
  isolation (:func:`real_roots`), exact arithmetic and filtered comparisons
  (:data:`COMPARISON_STATS` counts how they were decided);
* :func:`number_to_json` / :func:`number_from_json` for serialisation;
* the fast path: :mod:`~exactgrasp.numbers.ball` (filtered intervals),
  :mod:`~exactgrasp.numbers.field` (the number field of a call, a value held in a
  context variable), :mod:`~exactgrasp.numbers.kernel` (the one sign and root
  oracle over every field) and :mod:`~exactgrasp.numbers.stats` (how predicates
  were decided).

This package imports no other part of exactgrasp except :mod:`exactgrasp.errors`.

Examples
--------
>>> from exactgrasp.numbers import Algebraic, real_roots, number_to_json
>>> x = real_roots([-1, 0, 2])[1]            # 1 / sqrt 2
>>> x * x
Algebraic.from_text('1/2')
>>> number_to_json(x)["decimal"]
'0.707106781186547524400844362105'
"""
from exactgrasp.numbers._json import number_from_json, number_to_json
from exactgrasp.numbers.algebraic import (
    COMPARISON_STATS,
    Algebraic,
    real_roots,
    real_roots_in,
)
from exactgrasp.numbers.errors import (
    IncompatibleFieldsError,
    InvalidNumberError,
    InvalidNumberTypeError,
    NumberZeroDivisionError,
)
from exactgrasp.numbers.quadratic import Quadratic, sqrt_of_rational
from exactgrasp.numbers import field as _field  # noqa: F401  (installs the default exact field)
from exactgrasp.numbers.rational import (
    Rational,
    is_rational,
    parse_rational,
    rational_to_text,
    to_decimal,
)

__all__ = [
    "Rational",
    "parse_rational",
    "rational_to_text",
    "to_decimal",
    "is_rational",
    "Quadratic",
    "sqrt_of_rational",
    "Algebraic",
    "real_roots",
    "real_roots_in",
    "COMPARISON_STATS",
    "number_to_json",
    "number_from_json",
    "InvalidNumberError",
    "InvalidNumberTypeError",
    "IncompatibleFieldsError",
    "NumberZeroDivisionError",
]
