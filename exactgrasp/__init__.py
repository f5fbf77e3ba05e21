"""exactgrasp: exact certification of two-finger basket grasps of polygons.

The pipeline mirrors the paper (``Geometric Characterization of Two-Finger
Basket Grasps of 2-D Objects: Contact Space Formulation``): exact numbers
(:mod:`exactgrasp.numbers`) -> geometry (:mod:`exactgrasp.geometry`) -> contact
space (:mod:`exactgrasp.contact`) -> statics (:mod:`exactgrasp.statics`) ->
basket depth and drop-off (:mod:`exactgrasp.basket`) -> io, cli, plots.

Examples
--------
>>> import exactgrasp
>>> s = exactgrasp.load_scene({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
...                            "fingers": [["1", "-1"], ["3", "-1"]]})
>>> exactgrasp.grasp_status(s).basket
True
"""
from __future__ import annotations

__version__ = "0.1.0"

from .errors import (ExactGraspError, InvalidCertificateError, InvalidNumberError, InvalidSceneError,
                     NotAGraspError, UncertainPredicateError)
from .scene import Contact, Scene, load_scene
from .statics.grasp import GraspStatus, grasp_status
from .statics.layout import Layout, StancePiece, layout
from .basket.depth import DepthResult, depth

__all__ = [
    "__version__",
    "ExactGraspError",
    "InvalidSceneError",
    "InvalidNumberError",
    "InvalidCertificateError",
    "NotAGraspError",
    "UncertainPredicateError",
    "Contact",
    "Scene",
    "load_scene",
    "GraspStatus",
    "grasp_status",
    "Layout",
    "StancePiece",
    "layout",
    "DepthResult",
    "depth",
]
