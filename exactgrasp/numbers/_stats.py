"""Counters of how comparisons of algebraic numbers were decided.

Examples
--------
>>> stats = ComparisonStats()
>>> stats["arb53"] += 1
>>> stats.total(), dict(stats)
(1, {'rational': 0, 'arb53': 1, 'arb128': 0, 'exact': 0})
>>> stats.reset(); stats.total()
0
"""
from __future__ import annotations

__all__ = ["ComparisonStats", "STAGES"]

#: Stages, cheapest first: both operands rational; arb enclosures at 53
#: bits; at 128 bits; exact algebra (signs at rational points, minimal
#: polynomials, refinement until separation).
STAGES = ("rational", "arb53", "arb128", "exact")


class ComparisonStats(dict):
    """A dict of counters, one per stage of :data:`STAGES`, with ``reset``.

    Examples
    --------
    >>> ComparisonStats()["exact"]
    0
    """

    def __init__(self) -> None:
        super().__init__((stage, 0) for stage in STAGES)

    def reset(self) -> None:
        """Set every counter back to zero.

        Examples
        --------
        >>> s = ComparisonStats(); s["exact"] = 3; s.reset(); s["exact"]
        0
        """
        for stage in STAGES:
            self[stage] = 0

    def total(self) -> int:
        """Number of comparisons counted.

        Examples
        --------
        >>> ComparisonStats().total()
        0
        """
        return sum(self.values())
