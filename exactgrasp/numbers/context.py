"""The number field of the running computation, held in a :class:`contextvars.ContextVar`.

The engine's algorithms are written once over "the number field"; which field a call
runs in (:mod:`exactgrasp.numbers.field`) is a value, set for the duration of the call
with :func:`exactgrasp.numbers.field.using`.  A context variable (not a module global)
makes that per thread and per task: two threads running two modes at once each see their
own field and count into their own statistics.

This module is the bottom of the kernel: it imports nothing, so the low-level number
types can count into the active statistics without depending on the field classes.

Examples
--------
>>> from exactgrasp.numbers.field import ExactField, using
>>> f = ExactField()
>>> with using(f):
...     active() is f
True
"""
from __future__ import annotations

from contextvars import ContextVar
from typing import Any

__all__ = ["FIELD", "active", "active_stats", "set_default"]

#: The active number field (``None``: the default exact field).
FIELD: ContextVar = ContextVar("exactgrasp_number_field", default=None)

_default: Any = None


def set_default(field: Any) -> None:
    """Install the field used where no call set one (done once by :mod:`exactgrasp.numbers.field`)."""
    global _default
    _default = field


def active() -> Any:
    """The number field of the current context."""
    f = FIELD.get()
    return _default if f is None else f


def active_stats() -> Any:
    """The :class:`~exactgrasp.numbers.stats.FilterStats` of the active field."""
    f = FIELD.get()
    return (_default if f is None else f).stats
