"""Grasp planning: where to put the fingers, exactly (paper section VI's next step).

* :func:`place` -- every basket grasp at one exact finger opening (or the basket pieces in
  an opening range);
* :func:`select` -- the deepest basket grasps subject to a drop-off margin, over the
  layout's basket pieces and rational rotations of the part, the search stated honestly;
* :func:`snap` -- approximate fingers moved to the nearest exact basket stance (or onto
  the boundary), each move reported.

Planning sits above the API (:mod:`exactgrasp.api`): it computes layouts, depths and
drop-offs through the front door and adds no engine of its own.
"""
from __future__ import annotations

from ._grasp import DepthStatus, PlannedGrasp
from .place import OpeningPiece, PlaceResult, place
from .select import Candidate, SelectResult, select
from .snap import FingerMove, SnapResult, snap

__all__ = ["place", "select", "snap", "PlaceResult", "OpeningPiece", "SelectResult", "Candidate", "SnapResult",
           "FingerMove", "PlannedGrasp", "DepthStatus"]
