"""Midpoint-radius balls in plain doubles: the cheapest certified filter of the fast path.

A python-flint ``arb`` operation costs a few hundred nanoseconds, but *making* an arb from a
``gmpy2.mpq`` costs several microseconds, and the contour walk meets thousands of fresh
rational coefficients.  The filters here work on pairs of doubles ``(m, r)`` that enclose a
real number (``|x - m| <= r``), with every rounding error of the arithmetic bounded:

* a rational converts with ``r = 2^-52 |m|`` (one unit in the last place: correct for a
  rounded and for a truncated conversion of a normal double); zero is ``(0, 0)``; a number
  outside the normal range of the doubles (overflow, or a non-zero number below ``2^-1000``)
  has no double ball (``None``) and the caller takes its arb path;
* ``fl(a * b)`` and ``fl(a + b)`` are within ``2^-53`` (relative) of the exact result of
  their rounded operands; each step below adds ``2^-52`` times the result's magnitude for it,
  and the propagated radius ``|a| rb + ra |b| + ra rb`` (exact interval product bounds);
* the radius computations round too, at most a few dozen roundings of positive terms per
  evaluation (relative error far below ``2^-40``): the final radius is inflated by
  ``1 + 2^-40`` and ``2^-1000`` is added for underflowed terms.

A non-finite intermediate gives a non-finite radius (or a NaN midpoint), which no test
below accepts: the caller then decides with arb or exactly.  The sign of a ball is certain
when ``|m| > r`` (a comparison of doubles, exact).

Examples
--------
>>> import gmpy2
>>> m, r = dpoly([dq(gmpy2.mpq(-2)), (0.0, 0.0), (1.0, 0.0)], 1.5, 0.0)    # x^2 - 2 at 3/2
>>> dsign(m, r)
1
"""
from __future__ import annotations

import math
from typing import Any, List, Optional, Sequence, Tuple

import gmpy2

__all__ = ["dq", "dpoly", "dpolys", "dsign", "dcmp", "dquot", "dhull", "dadd", "dsub", "dmul"]

_MPQ = type(gmpy2.mpq(0))
U2 = 2.0 ** -52          # a unit in the last place, relative (covers rounding and truncation)
TINY = 2.0 ** -1000      # absorbs underflowed error terms
INFLATE = 1.0 + 2.0 ** -40
_SMALL = 2.0 ** -1000
_BIG = 2.0 ** 1000

DBall = Tuple[float, float]


def dq(x: Any) -> Optional[DBall]:
    """The double ball of an exact rational or int (``None`` outside the safe range).

    Examples
    --------
    >>> import gmpy2
    >>> m, r = dq(gmpy2.mpq(1, 3)); abs(m - 1 / 3) <= r
    True
    >>> dq(gmpy2.mpq(10) ** 400) is None
    True
    """
    try:
        f = float(x)
    except OverflowError:
        return None
    a = abs(f)
    if a == 0.0:
        return (0.0, 0.0) if x == 0 else None
    if not (_SMALL <= a <= _BIG):
        return None
    return (f, a * U2)


def dpoly(cs: Sequence[DBall], m: float, r: float) -> DBall:
    """A double ball of ``p(x)`` for every ``x`` in ``[m - r, m + r]`` and every coefficient
    vector in the coefficients' balls (``cs`` lowest degree first, non-empty)."""
    am, ar = cs[-1]
    absm = abs(m)
    for i in range(len(cs) - 2, -1, -1):
        cm, cr = cs[i]
        pm = am * m
        pr = abs(am) * r + ar * (absm + r) + abs(pm) * U2
        am = pm + cm
        ar = pr + cr + abs(am) * U2 + TINY
    return am, ar * INFLATE


def dsign(m: float, r: float) -> Optional[int]:
    """The sign of every number of the ball, or ``None`` when the ball meets zero (or is not finite)."""
    if m > r:
        return 1
    if m < -r:
        return -1
    return None


def dcmp(a: DBall, b: DBall) -> Optional[int]:
    """The sign of ``x - y`` for every ``x`` in ``a`` and ``y`` in ``b``, or ``None``."""
    d = a[0] - b[0]
    e = (a[1] + b[1] + abs(d) * U2) * INFLATE + TINY
    if d > e:
        return 1
    if d < -e:
        return -1
    return None


def dquot(n: DBall, d: DBall) -> Optional[DBall]:
    """A double ball of ``x / y`` for ``x`` in ``n`` and ``y`` in ``d`` (``None`` if ``d`` meets zero)."""
    nm, nr = n
    dm, dr = d
    ad = abs(dm)
    if not ad > dr:
        return None
    q = nm / dm
    rad = (nr + abs(q) * dr) / (ad - dr) * INFLATE + abs(q) * U2 + TINY
    if not (rad < math.inf and q == q):
        return None
    return q, rad


def dhull(a: DBall, b: DBall) -> DBall:
    """The smallest double ball (up to rounding, outward) holding both balls."""
    lo = min(a[0] - a[1], b[0] - b[1])
    hi = max(a[0] + a[1], b[0] + b[1])
    m = 0.5 * (lo + hi)
    # lo, hi and m are each within one rounding of their exact values.
    return m, (0.5 * (hi - lo) + 2 * max(abs(lo), abs(hi)) * U2 + TINY) * INFLATE


def dpolys(cs: Sequence[Any]) -> Optional[List[DBall]]:
    """Double balls of exact coefficients (``None`` if one has none)."""
    out = []
    for c in cs:
        b = dq(c)
        if b is None:
            return None
        out.append(b)
    return out


def dadd(a: DBall, b: DBall) -> DBall:
    """A double ball of ``x + y``."""
    m = a[0] + b[0]
    return m, (a[1] + b[1] + abs(m) * U2) * INFLATE + TINY


def dsub(a: DBall, b: DBall) -> DBall:
    """A double ball of ``x - y``."""
    m = a[0] - b[0]
    return m, (a[1] + b[1] + abs(m) * U2) * INFLATE + TINY


def dmul(a: DBall, b: DBall) -> DBall:
    """A double ball of ``x * y``."""
    m = a[0] * b[0]
    return m, (abs(a[0]) * b[1] + a[1] * (abs(b[0]) + b[1]) + abs(m) * U2) * INFLATE + TINY
