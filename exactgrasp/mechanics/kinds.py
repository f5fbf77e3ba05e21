"""The kinds of stances and their roles, as enums (string-valued: JSON and text stay as before).

Examples
--------
>>> StanceKind.VERTEX_EDGE.mirrored(), StanceKind.of(("edge", 3), ("vertex", 1))
(<StanceKind.EDGE_VERTEX: 'edge-vertex'>, <StanceKind.EDGE_VERTEX: 'edge-vertex'>)
>>> f"{Role.MAX}", Role.MAX == "max"
('max', True)
"""
from __future__ import annotations

from enum import StrEnum
from typing import Tuple

__all__ = ["StanceKind", "Role"]


class StanceKind(StrEnum):
    """Which features of the part the two fingers touch (finger 1 first)."""

    EDGE_EDGE = "edge-edge"
    VERTEX_EDGE = "vertex-edge"
    EDGE_VERTEX = "edge-vertex"
    VERTEX_VERTEX = "vertex-vertex"
    #: Both fingers on horizontal edges (a 2-D patch of level stances) or a neutral plateau.
    DEGENERATE = "degenerate"

    def mirrored(self) -> "StanceKind":
        """The kind with the fingers swapped."""
        return _MIRROR.get(self, self)

    @staticmethod
    def of(f1: Tuple[str, int], f2: Tuple[str, int]) -> "StanceKind":
        """The kind of a pair of features ``("edge" | "vertex", index)``."""
        return StanceKind(f"{f1[0]}-{f2[0]}")


_MIRROR = {StanceKind.VERTEX_EDGE: StanceKind.EDGE_VERTEX, StanceKind.EDGE_VERTEX: StanceKind.VERTEX_EDGE}


class Role(StrEnum):
    """What a stance is for the centre-of-mass height along the contour through it."""

    MAX = "max"
    MIN = "min"
    DEGENERATE = "degenerate"
