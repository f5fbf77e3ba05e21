"""The exceptions of the exact number kernel (defined in :mod:`exactgrasp.errors`).

Re-exported here so the kernel's own modules and their users keep one short import.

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

from exactgrasp.errors import (EngineLimitError, IncompatibleFieldsError, InvalidNumberError,
                               InvalidNumberTypeError, NumberZeroDivisionError)

__all__ = [
    "InvalidNumberError",
    "IncompatibleFieldsError",
    "NumberZeroDivisionError",
    "InvalidNumberTypeError",
    "EngineLimitError",
]
