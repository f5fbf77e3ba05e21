"""A certified double filter for the checker's distance pre-tests: disks around features.

The checker's enumerations (``critical.py``) open every feature pair with the exact test
"some point of feature 1 is at distance ``sigma0`` from some point of feature 2", i.e.
``dmin <= sigma0^2 <= dmax`` for the squared minimum and maximum distances of two closed
segments or points.  On a part with ``n`` edges that is ``n^2`` exact segment distances, most
of them far from the tie.  This module decides the same test in double precision wherever the
doubles *prove* it fails, and says "undecided" otherwise (the caller then runs the exact test).

The pre-test is the one opening classes 4 and 5 of ``proofs/escape_critical_values.md``
section 3 (two fingers on two edges; a vertex contact).  The proof that the filter decides it
correctly:

*Disks, certified exactly.*  Each feature (a segment ``ac`` or a point ``a``) gets a disk
``D = (m, rho)`` whose centre ``m`` and radius ``rho`` are doubles (exact rationals) with
``|p - m| <= rho`` for its endpoints ``p``, checked once per feature in exact rational
arithmetic (``rho^2 >= |p - m|^2``); a disk is convex, so it holds the whole segment.
Likewise ``s_lo <= sigma0 <= s_hi`` are doubles checked exactly (``s_lo^2 <= sigma0^2 <=
s_hi^2``).  How the doubles were rounded does not matter: only these exact checks are used.

*Bounds from disks.*  For features ``F1, F2`` in disks ``(m1, r1)``, ``(m2, r2)`` and
``s = |m1 - m2|``: every point is within ``r_i`` of ``m_i``, so ``sqrt(dmin) >= s - r1 - r2``
and ``sqrt(dmax) <= s + r1 + r2``.  Hence ``s > r1 + r2 + s_hi`` proves ``dmin > sigma0^2``
and ``s + r1 + r2 < s_lo`` proves ``dmax < sigma0^2``: the exact test fails either way.

*Rounding.*  IEEE double, round to nearest, ``u = 2^-53``; every ``+ - * sqrt`` of doubles
returns the exact result times ``(1 + d)``, ``|d| <= u``, when no overflow or underflow occurs.
With ``t = fl(sqrt(fl(fl(dx^2) + fl(dy^2))))``, ``dx = fl(m1x - m2x)`` (the differences of
doubles are correctly rounded too), ``t = s w`` with ``(1 - u)^3 <= w <= (1 + u)^3`` (the sum
has non-negative terms, so relative errors do not grow; the square root halves them).  The
tests, with the constant ``c = 1 + 2^-40``, evaluated left to right:

* far: ``t > fl(fl(fl(r1 + r2) + s_hi) * c)``.  The right side is at least
  ``(r1 + r2 + s_hi) (1 - u)^3 c``, so ``s >= t / (1 + u)^3 > (r1 + r2 + s_hi) c ((1 - u) /
  (1 + u))^3 >= r1 + r2 + s_hi`` because ``c >= ((1 + u) / (1 - u))^3`` (``2^-40 > 7u``).
* near: ``fl(fl(fl(t + r1) + r2) * c) < s_lo``.  The left side is at least
  ``(s + r1 + r2) (1 - u)^6 c >= s + r1 + r2`` (``c (1 - u)^6 >= 1``), so ``s + r1 + r2 < s_lo``.

*Range.*  The filter is built only when every disk's coordinates and radius are at most
``2^400`` in magnitude and ``s_lo >= 2^-400`` (otherwise :func:`pair_filter` returns ``None``
and every pair is decided exactly): squares stay below ``2^803``, no overflow.  A difference
``0 < |dx| < 2^-500`` could underflow when squared; such a pair is left undecided.  Zero
differences are exact (two doubles subtract to zero only when equal).
"""
from __future__ import annotations

import math
from typing import Any, Optional, Sequence, Tuple

from ..numbers import Rational

__all__ = ["Disk", "cover", "PairFilter", "pair_filter"]

Disk = Tuple[float, float, float]  # (mx, my, rho): doubles, rho certified exactly

_C = 1.0 + 2.0 ** -40
_BIG = 2.0 ** 400
_TINY_S = 2.0 ** -400
_TINY_D = 2.0 ** -500


def _up_sqrt(q) -> Optional[float]:
    """A double ``r >= 0`` with ``r^2 >= q`` (``q`` a non-negative rational), checked exactly."""
    try:
        r = math.sqrt(float(q))
    except (OverflowError, ValueError):
        return None
    r = r * _C + 2.0 ** -1000
    while Rational(r) ** 2 < q:  # at most a few rounds: each one grows r by a factor 1 + 2^-40
        r = r * _C + 2.0 ** -1000
        if r > _BIG:
            return None
    return r


def _down_sqrt(q) -> float:
    """A double ``0 <= r`` with ``r^2 <= q`` (``q`` a non-negative rational), checked exactly."""
    try:
        r = math.sqrt(float(q)) / _C
    except (OverflowError, ValueError):
        return 0.0
    while r > 0 and Rational(r) ** 2 > q:
        r = r / _C - 2.0 ** -1000 if r > 2.0 ** -900 else 0.0
    return max(r, 0.0)


def cover(points: Sequence[Tuple[Any, Any]]) -> Optional[Disk]:
    """A disk of doubles holding the given exact points (one or two), checked exactly.

    ``None`` when the coordinates are out of the filter's range (module docstring).

    Examples
    --------
    >>> from exactgrasp.numbers import Rational as Q
    >>> mx, my, rho = cover([(Q(0), Q(0)), (Q(1), Q(1, 3))])
    >>> all(Q(rho) ** 2 >= (Q(mx) - x) ** 2 + (Q(my) - y) ** 2 for x, y in [(0, 0), (1, Q(1, 3))])
    True
    """
    try:
        k = len(points)
        mx = float(sum(Rational(p[0]) for p in points) / k)
        my = float(sum(Rational(p[1]) for p in points) / k)
    except OverflowError:
        return None
    if not (abs(mx) <= _BIG and abs(my) <= _BIG):
        return None
    Mx, My = Rational(mx), Rational(my)
    r2 = max((Rational(p[0]) - Mx) ** 2 + (Rational(p[1]) - My) ** 2 for p in points)
    rho = _up_sqrt(r2)
    if rho is None or rho > _BIG:
        return None
    return (mx, my, rho)


class PairFilter:
    """Certified rejection of ``dmin <= sigma0^2 <= dmax`` for pairs of covered features.

    Built by :func:`pair_filter`; :meth:`excluded` returns ``True`` only when the exact test
    fails (the module docstring's proof), ``False`` when undecided.
    """

    __slots__ = ("s_lo", "s_hi")

    def __init__(self, s_lo: float, s_hi: float) -> None:
        self.s_lo, self.s_hi = s_lo, s_hi

    def excluded(self, d1: Optional[Disk], d2: Optional[Disk]) -> bool:
        """Whether the features in ``d1``, ``d2`` provably have no two points at distance
        ``sigma0`` (``False``: undecided, run the exact test).

        Examples
        --------
        >>> from exactgrasp.numbers import Rational as Q
        >>> f = pair_filter(Q(1))
        >>> a, b, c = cover([(0, 0), (1, 0)]), cover([(0, 3), (1, 3)]), cover([(Q(1, 2), Q(1, 10))])
        >>> f.excluded(a, b), f.excluded(a, c), f.excluded(a, cover([(0, 1)]))
        (True, True, False)
        """
        if d1 is None or d2 is None:
            return False
        dx = d1[0] - d2[0]
        dy = d1[1] - d2[1]
        if (0.0 < abs(dx) < _TINY_D) or (0.0 < abs(dy) < _TINY_D):
            return False
        t = math.sqrt(dx * dx + dy * dy)
        r1, r2 = d1[2], d2[2]
        if t > (r1 + r2 + self.s_hi) * _C:
            return True
        return (t + r1 + r2) * _C < self.s_lo


def pair_filter(s0) -> Optional[PairFilter]:
    """The filter for the squared distance ``s0 > 0`` (a rational), or ``None`` out of range.

    Examples
    --------
    >>> from exactgrasp.numbers import Rational as Q
    >>> f = pair_filter(Q(2))
    >>> Q(f.s_lo) ** 2 <= 2 <= Q(f.s_hi) ** 2
    True
    """
    s0 = Rational(s0)
    if s0 <= 0:
        return None
    hi = _up_sqrt(s0)
    lo = _down_sqrt(s0)
    if hi is None or not lo >= _TINY_S:
        return None
    return PairFilter(lo, hi)
