"""How the predicates of an engine call were decided: the one filter-statistics system.

Every number field (:mod:`exactgrasp.numbers.field`) owns one :class:`FilterStats`;
the filters of the kernel count into the stats of the field that is active in the
current context (:func:`exactgrasp.numbers.context.active_stats`), so two calls in
two threads, or two modes in one batch, never mix their counts.

Counters:

``certified`` / ``fallback`` / ``uncertain``
    Ball predicates (fast path): decided by the interval, re-decided exactly, or
    declined (float mode).
``fallbacks``
    The fallbacks by filter: ``sign`` (a ball sign re-decided from its exact shadow),
    ``root-vs-rational`` (a root compared with a rational by exact polynomial signs),
    ``real-roots`` (root isolation redone exactly), ``structure`` (decided by a fact known
    by construction, e.g. a contour point is a piece end).
``comparisons``
    Comparisons of exact algebraic numbers by stage (:data:`STAGES`).

Examples
--------
>>> s = FilterStats()
>>> s.count_fallback("sign"); s.certified += 2
>>> s.as_dict()["fallback"], s.as_dict()["fallback_sign"], s.as_dict()["certified"]
(1, 1, 2)
>>> s.comparisons["arb53"] += 1; s.comparisons.total()
1
"""
from __future__ import annotations

from typing import Dict

__all__ = ["STAGES", "FALLBACK_KINDS", "ComparisonStats", "FilterStats"]

#: Stages of an algebraic comparison, cheapest first: both operands rational; arb
#: enclosures at 53 bits; at 128 bits; exact algebra (signs at rational points, minimal
#: polynomials, refinement until separation).
STAGES = ("rational", "arb53", "arb128", "exact")

#: The filters whose fallbacks are counted separately.
FALLBACK_KINDS = ("sign", "root-vs-rational", "real-roots", "structure")


class ComparisonStats(dict):
    """A dict of counters, one per stage of :data:`STAGES`, with ``reset`` and ``total``.

    Examples
    --------
    >>> c = ComparisonStats(); c["exact"] += 3; c.total(), c.reset(), c["exact"]
    (3, None, 0)
    """

    def __init__(self) -> None:
        super().__init__((stage, 0) for stage in STAGES)

    def reset(self) -> None:
        """Set every counter back to zero."""
        for stage in STAGES:
            self[stage] = 0

    def total(self) -> int:
        """Number of comparisons counted."""
        return sum(self.values())


class FilterStats:
    """Counters of one number field (see the module docstring).

    Examples
    --------
    >>> FilterStats().as_dict()
    {'certified': 0, 'fallback': 0, 'uncertain': 0, 'fallback_sign': 0, 'fallback_root-vs-rational': 0, 'fallback_real-roots': 0, 'fallback_structure': 0}
    """

    __slots__ = ("certified", "fallback", "uncertain", "fallbacks", "comparisons")

    def __init__(self) -> None:
        self.certified = 0
        self.fallback = 0
        self.uncertain = 0
        self.fallbacks: Dict[str, int] = {k: 0 for k in FALLBACK_KINDS}
        self.comparisons = ComparisonStats()

    def count_fallback(self, kind: str) -> None:
        """Count one predicate re-decided exactly, by filter ``kind`` (one of :data:`FALLBACK_KINDS`)."""
        self.fallback += 1
        self.fallbacks[kind] += 1

    def reset(self) -> None:
        """Zero every counter."""
        self.certified = self.fallback = self.uncertain = 0
        for k in self.fallbacks:
            self.fallbacks[k] = 0
        self.comparisons.reset()

    def as_dict(self) -> Dict[str, int]:
        """The ball counters and the fallbacks by filter (``fallback_<kind>``), as reported in JSON."""
        out = {"certified": self.certified, "fallback": self.fallback, "uncertain": self.uncertain}
        out.update({f"fallback_{k}": v for k, v in self.fallbacks.items()})
        return out

    def __getstate__(self):
        return (self.certified, self.fallback, self.uncertain, dict(self.fallbacks), dict(self.comparisons))

    def __setstate__(self, state) -> None:
        self.certified, self.fallback, self.uncertain, fb, cmp_ = state
        self.fallbacks = dict(fb)
        self.comparisons = ComparisonStats()
        self.comparisons.update(cmp_)
