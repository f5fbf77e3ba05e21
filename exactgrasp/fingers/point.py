"""Point fingers: the scene's own polygon and contacts are the problem.

Examples
--------
>>> from exactgrasp import load_scene
>>> s = load_scene({"vertices": [["0", "0"], ["4", "0"], ["0", "3"]], "fingers": [["1", "0"], ["0", "1"]]})
>>> reduce(s).polygons[0] is s.polygon
True
"""
from __future__ import annotations

from ..geometry.problem import Problem

__all__ = ["reduce"]


def reduce(scene) -> Problem:
    """The point-finger problem of a scene whose fingers are points on its polygon."""
    return Problem.of_points(scene)
