"""exactgrasp: exact certification of two-finger basket grasps of polygons.

The pipeline mirrors the paper (``Geometric Characterization of Two-Finger
Basket Grasps of 2-D Objects: Contact Space Formulation``): exact numbers
(:mod:`exactgrasp.numbers`) -> geometry (:mod:`exactgrasp.geometry`) -> mechanics
(:mod:`exactgrasp.mechanics`) -> contact space (:mod:`exactgrasp.contact`) -> statics
(:mod:`exactgrasp.statics`) -> basket depth and drop-off (:mod:`exactgrasp.basket`) ->
finger shapes reduced at the front door (:mod:`exactgrasp.fingers`) -> the API
(:mod:`exactgrasp.api`) -> io, cli, plots.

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

from .errors import (EngineError, EngineLimitError, ExactGraspError, InvalidCertificateError, InvalidNumberError,
                     InvalidSceneError, NotAGraspError, UncertainPredicateError)

# Everything else is imported on first use (PEP 562): ``exactgrasp.verify`` checks
# certificates without loading the tracing and search modules, and the command line
# starts without the number kernel (gmpy2, python-flint) until a command needs it.
_LAZY = {
    "Contact": ("scene", "Contact"),
    "Scene": ("scene", "Scene"),
    "load_scene": ("scene", "load_scene"),
    "GraspStatus": ("statics.grasp", "GraspStatus"),
    "grasp_status": ("api", "grasp_status"),
    "Layout": ("statics.layout", "Layout"),
    "StancePiece": ("statics.layout", "StancePiece"),
    "layout": ("api", "layout"),
    "DepthResult": ("basket.depth", "DepthResult"),
    "depth": ("api", "depth"),
    "DropOffResult": ("basket.dropoff", "DropOffResult"),
    "drop_off": ("api", "drop_off"),
    "Problem": ("geometry.problem", "Problem"),
    "problem_of": ("api", "problem_of"),
    "verify": ("verify", "verify"),
    "batch": ("io.batch", "batch"),
    "read_scene": ("io.formats", "read_scene"),
    "read_part": ("io.formats", "read_part"),
    "place": ("planning", "place"),
    "select": ("planning", "select"),
    "snap": ("planning", "snap"),
    "PlaceResult": ("planning", "PlaceResult"),
    "SelectResult": ("planning", "SelectResult"),
    "SnapResult": ("planning", "SnapResult"),
    "PlannedGrasp": ("planning", "PlannedGrasp"),
}


def __getattr__(name: str):
    target = _LAZY.get(name)
    if target is None:
        raise AttributeError(f"module 'exactgrasp' has no attribute {name!r}")
    import importlib

    value = getattr(importlib.import_module(f".{target[0]}", __name__), target[1])
    globals()[name] = value
    return value


def __dir__():
    return sorted(list(globals()) + list(_LAZY))

__all__ = [
    "__version__",
    "ExactGraspError",
    "InvalidSceneError",
    "InvalidNumberError",
    "InvalidCertificateError",
    "NotAGraspError",
    "UncertainPredicateError",
    "EngineError",
    "EngineLimitError",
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
    "DropOffResult",
    "drop_off",
    "Problem",
    "problem_of",
    "verify",
    "batch",
    "read_scene",
    "read_part",
    "place",
    "select",
    "snap",
    "PlaceResult",
    "SelectResult",
    "SnapResult",
    "PlannedGrasp",
]
