"""Contact space ``U = [0, L]^2``: boundary parameters and arclength.

A contact is exact as ``(edge, u)`` with ``u`` in ``[0, 1]``; its arclength
``s = sum_{i<edge} |e_i| + u |e_edge|`` involves square roots of the squared
edge lengths, so ``s`` is reported as a decimal (for display and plots), while
all decisions use ``(edge, u)``.

Every polygon's edge lengths and perimeter prefix sums are computed once per working
precision (:class:`ArcLengths`, cached per polygon object), so a report with ``m``
contacts costs ``O(n + m)`` instead of ``O(n m)``.  The prefix sums are the values
``mpmath.fsum`` gives for each prefix (the exact sum of the rounded lengths, rounded
once), built in one pass, so every arclength is the same decimal as summing the
prefix afresh.  mpmath is imported on first use (display only).
"""
from __future__ import annotations

import weakref
from typing import Any, Dict, List, Tuple

from ..geometry.polygon import Polygon

__all__ = ["ArcLengths", "arclengths", "edge_lengths", "perimeter_decimal", "arclength_decimal",
           "arclength_float"]


def _mp(x: Any, dps: int):
    import mpmath

    from ..numbers import Algebraic, Quadratic
    from ..numbers.ball import Ball

    if isinstance(x, Ball):
        if not x.has_exact:
            return mpmath.mpf(float(x))  # float mode: display value only
        x = x.exact()
    if isinstance(x, (Algebraic, Quadratic)):
        return mpmath.mpf(x.to_decimal(dps + 5))
    return mpmath.mpf(int(x.numerator)) / int(x.denominator) if hasattr(x, "numerator") else mpmath.mpf(x)


def _lengths(polygon: Polygon, dps: int) -> List[Any]:
    import mpmath

    with mpmath.workdps(dps):
        return [mpmath.sqrt(_mp(polygon.edge_length2(j), dps)) for j in range(polygon.n)]


class ArcLengths:
    """Edge lengths and perimeter prefix sums of one polygon at ``dps`` decimal digits (display only).

    ``prefix[e]`` is ``mpmath.fsum(lengths[:e])`` -- the exact sum of the first ``e``
    rounded lengths, rounded once to the working precision -- accumulated in one pass
    with the same integer arithmetic as ``mpmath.libmp.mpf_sum``, so a contact's
    arclength costs one multiplication and one addition whatever its edge.

    Examples
    --------
    >>> from exactgrasp.numbers import Rational
    >>> a = ArcLengths(Polygon.from_vertices([(0, 0), (3, 0), (0, 4)]), 15)
    >>> a.decimal(1, Rational(1, 2), 5), a.perimeter_decimal(5)
    ('5.5000', '12.000')
    """

    def __init__(self, polygon: Polygon, dps: int) -> None:
        import mpmath
        from mpmath.libmp import from_man_exp
        from mpmath.libmp.libintmath import bitcount

        # No reference to the polygon: the cache that holds this table must not keep it alive.
        self.n, self.dps = polygon.n, dps
        self.lengths = _lengths(polygon, dps)
        with mpmath.workdps(dps):
            prec, rnd = mpmath.mp._prec_rounding
            # mpf_sum's loop, with the rounded partial result kept after every term.
            man = exp = 0
            max_extra_prec = prec * 2 or 1000000
            prefix = [mpmath.mp.make_mpf(from_man_exp(0, 0, prec, rnd))]
            for x in self.lengths:
                xsign, xman, xexp, xbc = x._mpf_
                if xman:
                    if xsign:
                        xman = -xman
                    delta = xexp - exp
                    if xexp >= exp:
                        if (delta > max_extra_prec) and ((not man) or delta - bitcount(abs(man)) > max_extra_prec):
                            man, exp = xman, xexp
                        else:
                            man += xman << delta
                    else:
                        delta = -delta
                        if delta - xbc > max_extra_prec:
                            if not man:
                                man, exp = xman, xexp
                        else:
                            man = (man << delta) + xman
                            exp = xexp
                prefix.append(mpmath.mp.make_mpf(from_man_exp(man, exp, prec, rnd)))
        self.prefix = prefix

    def arclength(self, edge: int, u: Any):
        """``s`` of the contact ``(edge, u)`` as an mpmath number at this precision."""
        import mpmath

        e = edge % self.n
        with mpmath.workdps(self.dps):
            return self.prefix[e] + _mp(u, self.dps) * self.lengths[e]

    def decimal(self, edge: int, u: Any, digits: int) -> str:
        """``s`` as a decimal string with ``digits`` significant digits."""
        import mpmath

        s = self.arclength(edge, u)
        with mpmath.workdps(self.dps):
            return mpmath.nstr(s, digits, strip_zeros=False)

    def perimeter_decimal(self, digits: int) -> str:
        """The perimeter ``L`` as a decimal string with ``digits`` significant digits."""
        import mpmath

        with mpmath.workdps(self.dps):
            return mpmath.nstr(self.prefix[-1], digits, strip_zeros=False)


# Per polygon object (polygons are immutable; a weak reference drops the entry with it).
_CACHE: Dict[int, Tuple[Any, Dict[int, ArcLengths]]] = {}


def _forget(ref, key: int, cache: Dict = _CACHE) -> None:
    # ``cache`` is bound at definition: at interpreter exit the module globals may be gone.
    got = cache.get(key)
    if got is not None and got[0] is ref:
        del cache[key]


def arclengths(polygon: Polygon, dps: int) -> ArcLengths:
    """The :class:`ArcLengths` of ``polygon`` at ``dps`` digits, built once per polygon object.

    Examples
    --------
    >>> P = Polygon.from_vertices([(0, 0), (3, 0), (0, 4)])
    >>> arclengths(P, 30) is arclengths(P, 30)
    True
    """
    key = id(polygon)
    got = _CACHE.get(key)
    if got is None or got[0]() is not polygon:
        ref = weakref.ref(polygon, lambda r, k=key, forget=_forget: forget(r, k))
        got = _CACHE[key] = (ref, {})
    table = got[1]
    a = table.get(dps)
    if a is None:
        a = table[dps] = ArcLengths(polygon, dps)
    return a


def edge_lengths(polygon: Polygon, dps: int = 40) -> List[Any]:
    """Edge lengths as mpmath numbers at ``dps`` digits (display only).

    Examples
    --------
    >>> [str(x) for x in edge_lengths(Polygon.from_vertices([(0, 0), (3, 0), (0, 4)]), 5)]
    ['3.0', '5.0', '4.0']
    """
    return list(arclengths(polygon, dps).lengths)


def perimeter_decimal(polygon: Polygon, digits: int = 30) -> str:
    """Perimeter ``L`` as a decimal string with ``digits`` significant digits.

    Examples
    --------
    >>> perimeter_decimal(Polygon.from_vertices([(0, 0), (3, 0), (0, 4)]), 5)
    '12.000'
    """
    return arclengths(polygon, digits + 10).perimeter_decimal(digits)


def arclength_decimal(polygon: Polygon, edge: int, u: Any, digits: int = 30) -> str:
    """Arclength ``s`` of the contact ``(edge, u)`` from vertex 0, counter-clockwise.

    ``O(1)`` per call after the polygon's first (:func:`arclengths`).

    Examples
    --------
    >>> from exactgrasp.numbers import Rational
    >>> arclength_decimal(Polygon.from_vertices([(0, 0), (3, 0), (0, 4)]), 1, Rational(1, 2), 5)
    '5.5000'
    """
    return arclengths(polygon, digits + 10).decimal(edge, u, digits)


def arclength_float(polygon: Polygon, edge: int, u: Any) -> float:
    return float(arclength_decimal(polygon, edge, u, 17))
