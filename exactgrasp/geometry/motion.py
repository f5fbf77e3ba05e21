"""Rigid motions of the plane with exact (rational or algebraic) rotations.

A rotation is stored by its cosine and sine, never by an angle: exact
rotations come from the half-angle parameter ``t = tan(theta/2)`` (a rational
``t`` gives a Pythagorean rotation) or from two vectors of equal length.
``math.sin`` never enters the exact path (design rule 4).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from .vector import Vec, add, cross, dot, norm2, sub


@dataclass(frozen=True)
class Rotation:
    """Rotation matrix ``[[c, -s], [s, c]]`` with ``c**2 + s**2 == 1``.

    Examples
    --------
    >>> from exactgrasp.numbers import Rational
    >>> r = Rotation.from_half_angle_tangent(Rational(1, 2))
    >>> r.c, r.s
    (mpq(3,5), mpq(4,5))
    >>> r.apply((1, 0))
    (mpq(3,5), mpq(4,5))
    """

    c: Any
    s: Any

    @staticmethod
    def identity() -> "Rotation":
        return Rotation(1, 0)

    @staticmethod
    def from_half_angle_tangent(t: Any) -> "Rotation":
        """Rotation by ``theta = 2 atan(t)``: ``c = (1-t^2)/(1+t^2)``, ``s = 2t/(1+t^2)``."""
        q = 1 + t * t
        return Rotation((1 - t * t) / q, (2 * t) / q)

    @staticmethod
    def between(a: Vec, b: Vec) -> "Rotation":
        """The rotation taking vector ``a`` to vector ``b``; requires ``|a| == |b|``.

        Exact whenever the coordinates are: ``c = a.b/|a|^2``, ``s = a x b/|a|^2``.

        Examples
        --------
        >>> from exactgrasp.numbers import Rational as Q
        >>> Rotation.between((Q(3), Q(4)), (Q(5), Q(0))).apply((Q(3), Q(4)))
        (mpq(5,1), mpq(0,1))
        """
        n = norm2(a)
        return Rotation(dot(a, b) / n, cross(a, b) / n)

    def apply(self, p: Vec) -> Vec:
        """``R p``."""
        return (self.c * p[0] - self.s * p[1], self.s * p[0] + self.c * p[1])

    def apply_inverse(self, p: Vec) -> Vec:
        """``R^T p``."""
        return (self.c * p[0] + self.s * p[1], -self.s * p[0] + self.c * p[1])

    def compose(self, other: "Rotation") -> "Rotation":
        """``self * other``."""
        return Rotation(self.c * other.c - self.s * other.s, self.s * other.c + self.c * other.s)

    def half_angle_tangent(self) -> Any:
        """``t = tan(theta/2) = s / (1 + c)``; raises ZeroDivisionError at ``theta = pi``."""
        return self.s / (1 + self.c)

    def degrees(self) -> float:
        """The angle in degrees as a float, for display only (never used in decisions)."""
        import math

        return math.degrees(math.atan2(float(self.s), float(self.c)))


@dataclass(frozen=True)
class RigidMotion:
    """``x -> R x + d``: the part's configuration ``q = (d, theta)`` (body -> world).

    Examples
    --------
    >>> m = RigidMotion(Rotation(0, 1), (1, 0))
    >>> m.apply((1, 0))
    (1, 1)
    >>> m.apply_inverse(m.apply((2, 3)))
    (2, 3)
    """

    rotation: Rotation
    d: Vec

    @staticmethod
    def identity() -> "RigidMotion":
        return RigidMotion(Rotation.identity(), (0, 0))

    def apply(self, p_body: Vec) -> Vec:
        return add(self.rotation.apply(p_body), self.d)

    def apply_inverse(self, p_world: Vec) -> Vec:
        return self.rotation.apply_inverse(sub(p_world, self.d))
