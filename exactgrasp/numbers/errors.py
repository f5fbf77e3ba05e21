"""Exceptions specific to the exact number kernel.

They extend :mod:`exactgrasp.errors` (which stays the library-wide home of
:class:`~exactgrasp.errors.InvalidNumberError`) with the two arithmetic
failures the kernel can raise.  Like every exactgrasp error they subclass a
builtin and carry the offending data as attributes.

Examples
--------
>>> from exactgrasp.numbers.errors import NumberZeroDivisionError
>>> try:
...     raise NumberZeroDivisionError("division by zero", value="0")
... except ZeroDivisionError as err:
...     err.value
'0'
"""
from __future__ import annotations

from exactgrasp.errors import ExactGraspError, InvalidNumberError

__all__ = [
    "InvalidNumberError",
    "IncompatibleFieldsError",
    "NumberZeroDivisionError",
    "InvalidNumberTypeError",
]


class IncompatibleFieldsError(ExactGraspError, ValueError):
    """Two :class:`~exactgrasp.numbers.quadratic.Quadratic` numbers live in
    different fields Q(sqrt d1) and Q(sqrt d2), so their sum or product is
    not a Quadratic; convert both with ``to_algebraic()`` first.

    Attributes
    ----------
    left, right : int
        The two radicands ``d``.

    Examples
    --------
    >>> err = IncompatibleFieldsError("no common field", left=2, right=3)
    >>> isinstance(err, ValueError), err.left, err.right
    (True, 2, 3)
    """


class NumberZeroDivisionError(ExactGraspError, ZeroDivisionError):
    """An exact division whose divisor is exactly zero.

    Attributes
    ----------
    value : str
        Exact text of the number at which the divisor vanished (when the
        divisor is a function of it), or of the dividend.

    Examples
    --------
    >>> err = NumberZeroDivisionError("D(x) is zero", value="2")
    >>> isinstance(err, ArithmeticError), err.value
    (True, '2')
    """


class InvalidNumberTypeError(InvalidNumberError, TypeError):
    """A value of a type that cannot be an exact number (a binary ``float``,
    a ``bool``, ``None``, a list...).

    It is an :class:`~exactgrasp.errors.InvalidNumberError` (so a
    ``ValueError``) and also a ``TypeError``, so both usual ``except``
    clauses catch it.

    Attributes
    ----------
    text : str
        ``repr`` of the rejected value.
    type_name : str
        Name of its type.

    Examples
    --------
    >>> err = InvalidNumberTypeError("floats are not exact", text="0.1",
    ...                              type_name="float")
    >>> isinstance(err, TypeError) and isinstance(err, ValueError)
    True
    """
