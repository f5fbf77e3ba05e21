"""Every exception exactgrasp raises on purpose, in one place.

Each exception carries the data that explains it (as attributes) and subclasses
a builtin, so callers can catch either the precise class or the builtin family
(``ValueError``, ``ArithmeticError``...).  Each class also states the exit status
the command line gives it (:attr:`ExactGraspError.exit_status`):

* ``2`` -- bad input: a scene, number, mode, certificate or option that is not
  valid, or fingers that do not form what the command needs;
* ``3`` -- the float path declined to guess an undecidable sign
  (:class:`UncertainPredicateError`);
* ``4`` -- a limit of the engine or an internal failure
  (:class:`EngineError` and its subclasses): the input was valid, the engine
  could not finish it.

The command line turns any of them into one line on stderr (a JSON object under
``--json``) and that exit status; a certificate that is well formed but whose
claims do not hold is a verdict (exit 1), not an error.

Examples
--------
>>> from exactgrasp.errors import InvalidSceneError, EngineError
>>> err = InvalidSceneError("expected a point", field="fingers[0]")
>>> isinstance(err, ValueError), err.field, err.exit_status, str(err)
(True, 'fingers[0]', 2, 'fingers[0]: expected a point')
>>> EngineError("too many boxes", limit="max_boxes").exit_status
4
"""
from __future__ import annotations

from typing import Any

__all__ = [
    "ExactGraspError",
    "InvalidSceneError",
    "InvalidNumberError",
    "InvalidNumberTypeError",
    "IncompatibleFieldsError",
    "NumberZeroDivisionError",
    "InvalidModeError",
    "InvalidCertificateError",
    "NotAGraspError",
    "UncertainPredicateError",
    "EngineError",
    "EngineLimitError",
    "DegenerateContourError",
    "DiscCertificateError",
    "InternalError",
    "PlanningError",
    "SnapError",
]


class ExactGraspError(Exception):
    """Base class of every error exactgrasp raises on purpose.

    Attributes
    ----------
    message : str
        One line for a person.
    data : dict
        The keyword data the error was raised with (also set as attributes).
    exit_status : int
        What the command line exits with (class attribute; see the module docstring).
    """

    exit_status = 2

    def __init__(self, message: str, **data: Any) -> None:
        super().__init__(message)
        self.message = message
        self.data = data
        for key, value in data.items():
            setattr(self, key, value)

    def __str__(self) -> str:
        return self.message

    def __reduce__(self):
        # Errors cross process and worker boundaries (batch runs): rebuild from the
        # message and the data, which is what ``__init__`` takes.
        return (_rebuild, (type(self), self.message, self.data))


def _rebuild(cls, message, data):
    return cls(message, **data)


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
    """A text or value cannot be read as an exact number (``.text`` holds it)."""


class InvalidNumberTypeError(InvalidNumberError, TypeError):
    """A value of a type that cannot be an exact number (a binary ``float``,
    a ``bool``, ``None``, a list...).

    It is an :class:`InvalidNumberError` (so a ``ValueError``) and also a
    ``TypeError``, so both usual ``except`` clauses catch it.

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


class IncompatibleFieldsError(ExactGraspError, ValueError):
    """Two quadratic numbers live in different fields Q(sqrt d1) and Q(sqrt d2), so
    their sum or product is not quadratic; convert both with ``to_algebraic()`` first.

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


class InvalidModeError(ExactGraspError, ValueError):
    """An unknown number-field mode name (``.mode`` holds it)."""


class NotAGraspError(ExactGraspError, ValueError):
    """The fingers of a scene do not form the grasp an operation needs."""


class InvalidCertificateError(ExactGraspError, ValueError):
    """A certificate is malformed (``.field`` names the entry); a well-formed certificate
    whose claims do not hold is a verdict of :func:`exactgrasp.verify.verify`, not this error."""

    def __init__(self, message: str, field: str = "", **data: Any) -> None:
        super().__init__(message, field=field, **data)


class UncertainPredicateError(ExactGraspError, ArithmeticError):
    """A floating-point sign could not be certified and no exact fallback was allowed."""

    exit_status = 3


class EngineError(ExactGraspError, RuntimeError):
    """The input is valid but the engine could not finish it (exit status 4)."""

    exit_status = 4


class EngineLimitError(EngineError):
    """A stated limit was reached: a budget (seconds, boxes, memory), a size or degree limit.

    Attributes
    ----------
    limit : str
        Which limit (``"budget_seconds"``, ``"max_boxes"``, ``"max_vertices"``, ...).
    """


class DegenerateContourError(EngineError, ArithmeticError):
    """The contour meets a configuration the tracer does not resolve (a branch point)."""


class DiscCertificateError(EngineError, AssertionError):
    """An exact check behind the disc sandwich (``proofs/disc_bound.md``, Lemma 1) failed.

    The construction of the disc-finger reduction is designed so that these checks hold;
    a failure is an internal error, never a property of the input.  The attributes name
    what failed: ``check`` (``"reach"``, ``"chain"``, ``"tag"``, ``"containment"``) and the
    offending data (triangle index, feature, vertex, squared distances, or the residual of
    the chain identity as ``(start, end, multiplicity)`` segments).
    """


class InternalError(EngineError):
    """An invariant of the engine did not hold (a bug): reported, never passed off as bad input."""


class PlanningError(ExactGraspError, ValueError):
    """A planning request (:mod:`exactgrasp.planning`) that cannot be answered as asked.

    Attributes
    ----------
    option : str
        The option at fault (``"opening"``, ``"margin"``, ``"finger_radius"``, ...).
    """

    def __init__(self, message: str, option: str = "", **data: Any) -> None:
        super().__init__(message, option=option, **data)


class SnapError(InvalidSceneError):
    """Fingers farther than the snap tolerance from every exact stance (or from the boundary).

    Attributes
    ----------
    tolerance : Rational
        The tolerance asked for.
    distance : str
        The decimal distance of the nearest candidate (the larger of the two finger moves).
    nearest : dict or None
        The nearest stance: its piece, features and exact contacts.
    """
