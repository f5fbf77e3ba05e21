"""Planar vector helpers, generic over the number field.

Vectors are plain ``(x, y)`` tuples whose entries may be any field element
that supports ``+ - *`` (gmpy2 rationals, :class:`~exactgrasp.numbers.Quadratic`,
:class:`~exactgrasp.numbers.Algebraic`, or floats on the fast path).  Writing the
helpers once keeps the exact and float paths identical (design rule 2).
"""
from __future__ import annotations

from typing import Any, Tuple

Vec = Tuple[Any, Any]


def add(a: Vec, b: Vec) -> Vec:
    """Sum ``a + b``.

    Examples
    --------
    >>> add((1, 2), (3, 4))
    (4, 6)
    """
    return (a[0] + b[0], a[1] + b[1])


def sub(a: Vec, b: Vec) -> Vec:
    """Difference ``a - b``.

    Examples
    --------
    >>> sub((1, 2), (3, 5))
    (-2, -3)
    """
    return (a[0] - b[0], a[1] - b[1])


def scale(k: Any, a: Vec) -> Vec:
    """Scalar multiple ``k * a``.

    Examples
    --------
    >>> scale(2, (1, -3))
    (2, -6)
    """
    return (k * a[0], k * a[1])


def dot(a: Vec, b: Vec) -> Any:
    """Dot product.

    Examples
    --------
    >>> dot((1, 2), (3, 4))
    11
    """
    return a[0] * b[0] + a[1] * b[1]


def cross(a: Vec, b: Vec) -> Any:
    """z-component of ``a x b`` (positive when ``b`` is counter-clockwise of ``a``).

    Examples
    --------
    >>> cross((1, 0), (0, 1))
    1
    """
    return a[0] * b[1] - a[1] * b[0]


def rot90(a: Vec) -> Vec:
    """Rotate by +90 degrees: the inward normal of a counter-clockwise edge direction.

    Examples
    --------
    >>> rot90((1, 0))
    (0, 1)
    """
    return (-a[1], a[0])


def norm2(a: Vec) -> Any:
    """Squared length (exact for rational vectors).

    Examples
    --------
    >>> norm2((3, 4))
    25
    """
    return a[0] * a[0] + a[1] * a[1]


def lerp(a: Vec, b: Vec, u: Any) -> Vec:
    """Affine point ``a + u (b - a)``.

    Examples
    --------
    >>> lerp((0, 0), (4, 2), 1/2)
    (2.0, 1.0)
    """
    return (a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1]))
