"""Dense univariate polynomials as coefficient lists (low -> high degree).

Generic over the coefficient field (rationals on the exact path, floats on
the fast path), so every coefficient builder is written once.  These are the
tiny polynomials (degree <= 4) of one contact-space rectangle; anything that
needs root isolation goes to :mod:`exactgrasp.numbers`.
"""
from __future__ import annotations

from typing import Any, List, Sequence

Poly = List[Any]


def trim(p: Sequence) -> Poly:
    """Drop zero leading coefficients (exact zero test).

    Examples
    --------
    >>> trim([1, 2, 0, 0])
    [1, 2]
    """
    q = list(p)
    while q and q[-1] == 0:
        q.pop()
    return q


def padd(a: Sequence, b: Sequence) -> Poly:
    """``a + b``.

    Examples
    --------
    >>> padd([1, 2], [0, 0, 3])
    [1, 2, 3]
    """
    n = max(len(a), len(b))
    return trim([(a[i] if i < len(a) else 0) + (b[i] if i < len(b) else 0) for i in range(n)])


def psub(a: Sequence, b: Sequence) -> Poly:
    """``a - b``.

    Examples
    --------
    >>> psub([1, 2], [1, 2, 3])
    [0, 0, -3]
    """
    n = max(len(a), len(b))
    return trim([(a[i] if i < len(a) else 0) - (b[i] if i < len(b) else 0) for i in range(n)])


def pscale(k: Any, a: Sequence) -> Poly:
    """``k * a``.

    Examples
    --------
    >>> pscale(2, [1, 0, 3])
    [2, 0, 6]
    """
    return trim([k * c for c in a])


def pmul(a: Sequence, b: Sequence) -> Poly:
    """``a * b``.

    Examples
    --------
    >>> pmul([1, 1], [-1, 1])
    [-1, 0, 1]
    """
    if not a or not b:
        return []
    out = [0] * (len(a) + len(b) - 1)
    for i, x in enumerate(a):
        if type(x) is int and x == 0:  # skip structural zeros only: no sign test on a ball
            continue
        for j, y in enumerate(b):
            out[i + j] = out[i + j] + x * y
    return trim(out)


def pderiv(a: Sequence) -> Poly:
    """Derivative.

    Examples
    --------
    >>> pderiv([5, 1, 3])
    [1, 6]
    """
    return trim([i * a[i] for i in range(1, len(a))])


def peval(a: Sequence, x: Any) -> Any:
    """Horner evaluation at ``x`` (any ring element: rational, Quadratic, float).

    Examples
    --------
    >>> peval([1, 0, 1], 3)
    10
    """
    acc: Any = 0
    for c in reversed(a):
        acc = acc * x + c
    return acc


def degree(a: Sequence) -> int:
    """Degree, ``-1`` for the zero polynomial."""
    return len(trim(a)) - 1
