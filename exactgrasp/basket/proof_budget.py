"""The proofs' default budgets and how a batch of splits is held to them (one place; imported
without the proofs' numpy/scipy).

A proof stopped by a budget reports its certified bracket, never a guess
(:mod:`exactgrasp.basket.proved`, :mod:`exactgrasp.basket.proved_dropoff`).
"""
import math
import time
from numbers import Integral

from ..errors import InvalidOptionError

#: Wall-clock seconds per proof: typical parts finish in well under it (benchmarks/README.md).
DEFAULT_BUDGET_SECONDS = 30.0
#: Boxes of the escape proof's 3-D subdivision (about 1.1 kB each, peaks included: a proof
#: stopped here stays under 0.8 GiB resident; benchmarks/README.md).
DEFAULT_MAX_BOXES = 700_000
#: Boxes of the drop-off proof's 4-D subdivision: a 4-D box has about 40 neighbours, twice a
#: 3-D one's, so the same memory holds fewer (stopped here: 0.93 GiB resident on the 128-edge
#: star part, whose peak jumps with an adjacency repack between 400 k and 500 k boxes;
#: benchmarks/README.md, "The proved drop-off opening on random scenes").
DEFAULT_PASSAGE_MAX_BOXES = 500_000


def check_budgets(budget_seconds, max_boxes) -> None:
    """Refuse budgets no proof can run under: seconds a number ``>= 0`` (0: the proof stops at
    once and reports its certified bracket; ``inf``: no time limit), boxes an integer ``>= 1``.

    Raises
    ------
    InvalidOptionError
        Naming ``budget_seconds`` or ``max_boxes`` (exit status 2 on the command line).

    Examples
    --------
    >>> check_budgets(30.0, 500_000)
    >>> check_budgets(-1, 10)
    Traceback (most recent call last):
    ...
    exactgrasp.errors.InvalidOptionError: budget_seconds: a proof's time budget must be a number >= 0, got -1
    """
    if isinstance(budget_seconds, bool) or not isinstance(budget_seconds, (int, float)) or \
            math.isnan(budget_seconds) or budget_seconds < 0:
        raise InvalidOptionError(f"budget_seconds: a proof's time budget must be a number >= 0, got {budget_seconds!r}",
                                 field="budget_seconds")
    if isinstance(max_boxes, bool) or not isinstance(max_boxes, Integral) or max_boxes < 1:
        raise InvalidOptionError(f"max_boxes: a proof's box budget must be an integer >= 1, got {max_boxes!r}",
                                 field="max_boxes")


def within_budget(ids, size: int, max_boxes: int, deadline: float):
    """The first of ``ids`` (a sequence in order of priority) that may be split now.

    A split adds one leaf, so a subdivision of ``size`` leaves may split ``max_boxes - size``
    more (none past the ``deadline``, a ``time.monotonic()`` value): one batch never carries a
    proof past its box budget.  Leaves left unsplit stay undecided; the caller records the
    budget when nothing is left.

    Examples
    --------
    >>> within_budget([7, 3, 9], size=98, max_boxes=100, deadline=float("inf"))
    [7, 3]
    """
    if time.monotonic() > deadline:
        return ids[:0]
    return ids[:max(0, max_boxes - size)]


def over_budget(search) -> bool:
    """Whether a proof's search (``deadline``, ``stop``, ``tree``, ``max_boxes``, ``budget``, as
    both proofs' searches have) must stop now; the first budget found spent is recorded on it:
    the time, the caller's ``stop`` (``"stopped"``), then the boxes."""
    if time.monotonic() > search.deadline:
        search.budget = "budget_seconds"
    elif search.stop is not None and search.stop():
        search.budget = "stopped"
    elif search.tree.size() > search.max_boxes:
        search.budget = "max_boxes"
    return search.budget is not None


def allowed_splits(search, ids):
    """:func:`within_budget` for a proof's search (``tree``, ``max_boxes``, ``deadline``,
    ``budget`` and ``over_budget()``, as both proofs' searches have, and an optional ``stop``
    callable: nothing may split once it returns true), the budget recorded on it when nothing is
    left of a non-empty batch."""
    if search.stop is not None and search.stop():
        out = ids[:0]
    else:
        out = within_budget(ids, search.tree.size(), search.max_boxes, search.deadline)
    if len(ids) and not len(out):
        search.over_budget()
        search.budget = search.budget or "max_boxes"
    return out
