"""The point-finger problem the engine computes on.

The user's scene may have point or disc fingers; :func:`exactgrasp.fingers.reduce`
turns it, once, at the front door, into a :class:`Problem`: two point fingers at
``finger_points`` touching the boundaries ``polygons = (P1, P2)`` (``P2 is P1`` when both
fingers see the same obstacle), the contacts located on them, and the centre of mass.
Nothing below the front door knows how the problem was made; the reduction's own record
(``reduction``) and, where the reduction decides it on the original part, the grasp
status (``grasp``) travel with the problem unread by the engine.

Examples
--------
>>> from exactgrasp.scene import load_scene
>>> s = load_scene({"vertices": [["0", "0"], ["4", "0"], ["0", "3"]], "fingers": [["1", "0"], ["0", "1"]]})
>>> p = Problem.of_points(s)
>>> p.polygons[0] is p.polygons[1] is s.polygon, p.sigma0_squared
(True, mpq(2,1))
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Optional, Tuple

from ..errors import InvalidSceneError
from ..numbers import Rational
from .polygon import Polygon
from .vector import Vec, norm2, sub

__all__ = ["Contact", "Problem"]


@dataclass(frozen=True)
class Contact:
    """A finger contact on the part boundary at the grasp pose.

    ``edge`` and ``u`` locate the point ``P[edge] + u (P[edge+1] - P[edge])`` with
    ``0 <= u < 1``; ``u == 0`` is a *vertex contact* at vertex ``edge``.

    Examples
    --------
    >>> c = Contact(edge=2, u=Rational(0))
    >>> c.is_vertex, c.vertex
    (True, 2)
    """

    edge: int
    u: Rational

    @property
    def is_vertex(self) -> bool:
        return self.u == 0

    @property
    def vertex(self) -> int:
        if not self.is_vertex:
            raise ValueError("not a vertex contact")
        return self.edge

    def features(self) -> Tuple[str, int]:
        return ("vertex", self.edge) if self.is_vertex else ("edge", self.edge)


@dataclass(frozen=True)
class Problem:
    """A point-finger problem (see the module docstring).

    Attributes
    ----------
    polygons : (Polygon, Polygon)
        The boundary finger 1 and finger 2 touch (body frame = world frame at the pose).
    center_of_mass : vector
    contacts : (Contact, Contact) or None
        Finger 1 on ``polygons[0]``, finger 2 on ``polygons[1]``.
    finger_points : (vector, vector) or None
        The point fingers in the world frame.
    name : str
    notes : tuple of str
        What validation and the reduction changed.
    grasp : GraspStatus or None
        The grasp status decided on the original part by the reduction (``None``: the
        engine decides it on ``polygons``).
    reduction : object or None
        The reduction's record (``None`` for point fingers); the engine never reads it.
    """

    polygons: Tuple[Polygon, Polygon]
    center_of_mass: Vec
    contacts: Optional[Tuple[Contact, Contact]]
    finger_points: Optional[Tuple[Vec, Vec]]
    name: str = ""
    notes: Tuple[str, ...] = ()
    grasp: Any = None
    reduction: Any = None

    @staticmethod
    def of_points(scene) -> "Problem":
        """The problem of a scene whose fingers are points on its polygon."""
        return Problem((scene.polygon, scene.polygon), scene.center_of_mass, scene.fingers, scene.finger_points,
                       scene.name, tuple(scene.notes))

    @property
    def polygon(self) -> Polygon:
        """Finger 1's boundary ``P1``."""
        return self.polygons[0]

    @property
    def shared(self) -> bool:
        """Whether both fingers touch the same boundary (``P2 is P1``)."""
        return self.polygons[1] is self.polygons[0]

    @property
    def fingers(self) -> Optional[Tuple[Contact, Contact]]:
        """The contacts (the name the scene uses)."""
        return self.contacts

    @property
    def has_fingers(self) -> bool:
        return self.contacts is not None

    def require_fingers(self) -> Tuple[Contact, Contact]:
        if self.contacts is None:
            raise InvalidSceneError("this operation needs two fingers", field="fingers")
        return self.contacts

    @property
    def sigma0_squared(self) -> Any:
        """Squared inter-finger distance (exact rational)."""
        a, b = self.finger_points
        return norm2(sub(a, b))
