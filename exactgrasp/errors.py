"""Exceptions raised by exactgrasp.

Every exception carries the data that explains it (as attributes) and
subclasses a builtin, so callers can catch either the precise class or the
builtin family (``ValueError``, ``ArithmeticError``...).  The command line
turns any :class:`ExactGraspError` into one line on stderr and exit status 2.
"""
from __future__ import annotations

from typing import Any


class ExactGraspError(Exception):
    """Base class of every error exactgrasp raises on purpose."""

    def __init__(self, message: str, **data: Any) -> None:
        super().__init__(message)
        self.message = message
        self.data = data
        for key, value in data.items():
            setattr(self, key, value)

    def __str__(self) -> str:
        return self.message


class InvalidSceneError(ExactGraspError, ValueError):
    """A scene (polygon, centre of mass, fingers, radii) is not valid.

    Attributes
    ----------
    field : str
        The JSON path of the offending field, e.g. ``"vertices[3]"``.
    """

    def __init__(self, message: str, field: str = "", **data: Any) -> None:
        super().__init__(message, field=field, **data)

    def __str__(self) -> str:
        return f"{self.field}: {self.message}" if self.field else self.message


class InvalidNumberError(ExactGraspError, ValueError):
    """A text or value cannot be read as an exact number."""


class NotAGraspError(ExactGraspError, ValueError):
    """The fingers of a scene do not form the grasp an operation needs."""


class UncertainPredicateError(ExactGraspError, ArithmeticError):
    """A floating-point sign could not be certified and no exact fallback was allowed."""


class InvalidCertificateError(ExactGraspError, ValueError):
    """A certificate is malformed or one of its claims does not hold."""
