"""Finger shapes, reduced once, at the front door, to a point-finger problem.

:func:`reduce` is the one place a scene's fingers become the
:class:`~exactgrasp.geometry.problem.Problem` every engine module computes on; no module
of numbers, geometry, mechanics, contact, statics or basket knows which finger shape the
user had.  Each shape is one module:

* :mod:`~exactgrasp.fingers.point` -- point fingers: the scene itself;
* :mod:`~exactgrasp.fingers.disc` -- disc fingers: point fingers on a certified polygonal
  approximation of the part expanded by each radius (``proofs/disc_bound.md``), the grasp
  status decided exactly on the part.

A new shape (say a rounded-rectangle finger) is a new module here that builds its
obstacle polygons, contacts and exact grasp status and a reduction record with a
``report(result, depth_of)`` method, plus one line in :func:`reduce`.

Examples
--------
>>> from exactgrasp import load_scene
>>> s = load_scene({"vertices": [["0", "0"], ["4", "0"], ["4", "4"], ["0", "4"]],
...                 "fingers": [["1", "0"], ["3", "0"]], "finger_radius": "1/2"})
>>> p = reduce(s)
>>> p.polygons[0].n > 4, p.finger_points[0], type(p.reduction).__name__
(True, (mpq(1,1), mpq(-1,2)), 'DiscReduction')
>>> reduce(s) is p      # reduced once per scene
True
"""
from __future__ import annotations

import weakref

from ..geometry.problem import Problem
from ..numbers.field import ExactField, using
from . import disc, point

__all__ = ["reduce", "report_for", "disc", "point"]

# One reduction per scene object: a disc scene's certified polygon is built once however many
# results (depth, drop-off, certificate, report, plots) are computed from it.
_CACHE: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()


def reduce(scene) -> Problem:
    """The point-finger problem of ``scene`` (a :class:`~exactgrasp.geometry.problem.Problem` is returned as is).

    The reduction is exact rational work, done in the exact field whatever field the
    caller is in, and cached per scene.
    """
    if isinstance(scene, Problem):
        return scene
    got = _CACHE.get(scene)
    if got is not None:
        return got
    with using(ExactField()):
        problem = disc.reduce(scene) if disc.has_discs(scene) else point.reduce(scene)
    try:
        _CACHE[scene] = problem
    except TypeError:  # pragma: no cover - an unhashable scene-like object: no caching
        pass
    return problem


def report_for(problem: Problem, result, depth_of):
    """What a result computed on ``problem`` says about its reduction (``None`` for point fingers).

    Each reduction record knows its own report (``reduction.report(result, depth_of)``);
    ``depth_of(problem)`` computes a depth in the caller's mode, for reductions whose
    report bounds the depth by a second, plainer problem.
    """
    if problem.reduction is None:
        return None
    return problem.reduction.report(result, depth_of)
