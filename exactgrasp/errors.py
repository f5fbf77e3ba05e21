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
    "InvalidPartFileError",
    "InvalidCatalogError",
    "MissingExtraError",
    "BudgetExceededError",
    "BudgetInterrupt",
    "InvalidOptionError",
    "MalformedAnswerError",
    "OracleDisagreementError",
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
    whose claims do not hold is a verdict of :func:`exactgrasp.verify.verify`, not this error.

    ``str()`` starts with the field, as for :class:`InvalidSceneError` (unless the message
    already does).

    Examples
    --------
    >>> str(InvalidCertificateError("duplicate key 'h0'", field="h0"))
    "h0: duplicate key 'h0'"
    >>> str(InvalidCertificateError("scene.fingers: expected two", field="scene.fingers"))
    'scene.fingers: expected two'
    """

    def __init__(self, message: str, field: str = "", **data: Any) -> None:
        super().__init__(message, field=field, **data)

    def __str__(self) -> str:
        if self.field and not self.message.startswith(f"{self.field}:"):
            return f"{self.field}: {self.message}"
        return self.message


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


class InvalidPartFileError(InvalidSceneError):
    """A part file (WKT, GeoJSON, DXF, SVG, a sidecar) cannot be read as one simple polygon.

    Attributes
    ----------
    path : str
        The file (``"-"`` for standard input, ``"<array>"`` and the like for Python objects).
    format : str
        The format it was read as (``"wkt"``, ``"geojson"``, ``"dxf"``, ``"svg"``, ...).

    Examples
    --------
    >>> err = InvalidPartFileError("part.dxf: no closed polyline", path="part.dxf", format="dxf")
    >>> isinstance(err, ValueError), err.exit_status, err.format
    (True, 2, 'dxf')
    """


class InvalidCatalogError(ExactGraspError, ValueError):
    """A batch catalog (JSONL, folder, glob) or a batch option is not valid (``.path`` names it)."""


class MissingExtraError(ExactGraspError, ImportError):
    """An optional dependency is not installed.

    Attributes
    ----------
    extra : str
        The optional extra that brings it (``pip install "exactgrasp[EXTRA]"``).
    module : str
        The module that could not be imported.

    Examples
    --------
    >>> err = MissingExtraError("reading DXF needs ezdxf", extra="formats", module="ezdxf")
    >>> isinstance(err, ImportError), err.exit_status, err.extra
    (True, 2, 'formats')
    """


class BudgetExceededError(EngineLimitError, TimeoutError):
    """A per-part budget ran out (``limit`` says which: ``"budget_seconds"``; ``seconds`` its value).

    Raised inside a batch worker by the wall-clock watchdog of :mod:`exactgrasp.io.batch`
    (asynchronously, so it may be created without arguments).

    Examples
    --------
    >>> err = BudgetExceededError(seconds=2)
    >>> isinstance(err, TimeoutError), err.limit, err.exit_status
    (True, 'budget_seconds', 4)
    """

    def __init__(self, message: str = "the per-part time budget ran out", **data: Any) -> None:
        data.setdefault("limit", "budget_seconds")
        super().__init__(message, **data)
class BudgetInterrupt(BaseException):
    """A run-time budget of the command line ran out (raised from its timer, at any point).

    Like ``KeyboardInterrupt`` it derives from ``BaseException`` only, so no ``except
    Exception`` in the engine can swallow it; the command line reports it as the
    :class:`EngineLimitError` of :meth:`as_error` (exit status 4).

    Attributes
    ----------
    message : str
    limit : str
        ``"budget_seconds"`` or ``"max_memory"``.

    Examples
    --------
    >>> e = BudgetInterrupt("time budget of 5 s used up", limit="budget_seconds").as_error()
    >>> type(e).__name__, e.limit, e.exit_status
    ('EngineLimitError', 'budget_seconds', 4)
    """

    def __init__(self, message: str, limit: str, **data: Any) -> None:
        super().__init__(message)
        self.message = message
        self.limit = limit
        self.data = dict(data, limit=limit)

    def as_error(self) -> EngineLimitError:
        return EngineLimitError(self.message, **self.data)
class InvalidOptionError(ExactGraspError, ValueError):
    """A command-line or API option is not valid (``.field`` names it: ``"--suite"``, ``"--field"``...)."""

    def __init__(self, message: str, field: str = "", **data: Any) -> None:
        super().__init__(message, field=field, **data)


class MalformedAnswerError(ExactGraspError, ValueError):
    """Another implementation's answer is not in the conformance schema (``.field`` names the entry).

    :mod:`exactgrasp.conform` reports it per scene (``malformed``); it never stops a run.
    """

    def __init__(self, message: str, field: str = "", **data: Any) -> None:
        super().__init__(message, field=field, **data)


class OracleDisagreementError(ExactGraspError, AssertionError):
    """An answer checked by :class:`exactgrasp.conform.GraspOracle` disagrees with the exact one.

    Attributes
    ----------
    scene : str
        The scene's name or id.
    outcomes : list
        The failing comparisons (:class:`exactgrasp.conform.compare.Outcome`), one per quantity.
    """

    exit_status = 1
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
