"""Contact space ``U = [0, L]^2``: boundary parameters and arclength.

A contact is exact as ``(edge, u)`` with ``u`` in ``[0, 1]``; its arclength
``s = sum_{i<edge} |e_i| + u |e_edge|`` involves square roots of the squared
edge lengths, so ``s`` is reported as a decimal (for display and plots), while
all decisions use ``(edge, u)``.

The decimal is *correctly rounded* (half to even) from the exact value, in integer
arithmetic.  Each polygon's edge lengths are enclosed once per binary precision ``bits``
(:class:`ArcLengths`, cached per polygon object): ``l_j = floor(2^bits |e_j|)``, the
integer square root of ``floor(2^(2 bits) |e_j|^2)`` (exact on the rational squared
length), and their prefix sums ``P_e``.  A contact's ``2^bits s`` then lies in
``[P_e + u l_e, P_e + e + u (l_e + 1)]`` (a few integer products); when both ends round
to the same digits, rounding being monotone, so does ``s``.  Otherwise the precision
doubles.  That terminates: ``s`` is rational only when every length it sums is (with a
rational ``u``: the square roots of distinct squarefree integers are linearly
independent over the rationals and every coefficient here is positive), and a rational
``s`` is rounded exactly; an irrational ``s`` is never on a rounding boundary.  So a
report with ``m`` contacts costs ``O(n + m)`` integer operations, and no ``mpmath``.

The text is laid out as ``mpmath.nstr(s, digits, strip_zeros=False)`` lays out its
digits (positional for a leading-digit exponent ``e`` with ``min(-(digits // 3), -5) < e
< digits``, ``d.ddde+N`` / ``d.ddde-N`` otherwise, ``0.0`` for zero), the form reports
have always used for arclengths.
"""
from __future__ import annotations

import weakref
from typing import Any, Dict, List, Optional, Tuple

import gmpy2

from ..geometry.polygon import Polygon

__all__ = ["ArcLengths", "arclengths", "edge_lengths", "perimeter_decimal", "arclength_decimal",
           "arclength_float"]

_MPQ = type(gmpy2.mpq(0))
_MPZ = type(gmpy2.mpz(0))

#: Precision past which an irrational ``u``'s arclength is taken to be on the rounding
#: boundary it has not left (see :meth:`ArcLengths.digits`).
MAX_BITS = 1 << 14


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


_P10: List[Any] = [gmpy2.mpz(10) ** i for i in range(80)]


def _pow10(e: int):
    return _P10[e] if e < len(_P10) else gmpy2.mpz(10) ** e


def _exponent(a, d) -> int:
    """``floor(log10(a / d))`` for positive integers ``a``, ``d``."""
    e = gmpy2.num_digits(a, 10) - gmpy2.num_digits(d, 10)
    # num_digits may count one digit too many: correct by exact comparisons.
    while (a >= d * _pow10(e + 1)) if e + 1 >= 0 else (a * _pow10(-e - 1) >= d):
        e += 1
    while not ((a >= d * _pow10(e)) if e >= 0 else (a * _pow10(-e) >= d)):
        e -= 1
    return e


def _round_at(a, d, shift: int):
    """``a / d * 10^shift`` rounded half to even (``a, d > 0`` integers)."""
    if shift >= 0:
        n, r = gmpy2.f_divmod(a * _pow10(shift), d)
    else:
        d = d * _pow10(-shift)
        n, r = gmpy2.f_divmod(a, d)
    t = 2 * r
    if t > d or (t == d and n & 1):
        n += 1
    return n


def _layout(n, e: int, digits: int) -> str:
    """The digits ``n`` (``digits`` of them, leading weight ``10^e``) as ``mpmath.nstr`` writes them."""
    text = str(n)
    if min(-(digits // 3), -5) < e < digits:
        if e < 0:
            return "0." + "0" * (-e - 1) + text
        return text[:e + 1] + "." + text[e + 1:]
    return text[0] + "." + text[1:] + (f"e+{e}" if e >= 0 else f"e{e}")


def _rational_digits(q, digits: int) -> str:
    """A rational ``q >= 0`` rounded half to even to ``digits`` digits, laid out as :func:`_layout`."""
    if not q:
        return "0.0"
    a, d = q.numerator, q.denominator
    e = _exponent(a, d)
    n = _round_at(a, d, digits - 1 - e)
    if n == _pow10(digits):
        n //= 10
        e += 1
    return _layout(n, e, digits)


def _rational_u(u: Any):
    """``u`` as an mpq when it is rational (a float-mode ball: its display double), else ``None``."""
    t = type(u)
    if t is _MPQ:
        return u
    if t is int or t is _MPZ or t is bool:
        return gmpy2.mpq(u)
    from ..numbers.ball import Ball

    if isinstance(u, Ball):
        if not u.has_exact:
            return gmpy2.mpq(float(u))  # float mode: the display value (as the enclosure's midpoint)
        return _rational_u(u.exact())
    if hasattr(u, "is_rational"):  # Quadratic, Algebraic
        if not u.is_rational:
            return None
        return gmpy2.mpq(u.a) if hasattr(u, "a") else gmpy2.mpq(u.as_rational())
    if isinstance(u, float):
        return gmpy2.mpq(u)
    return gmpy2.mpq(u.numerator, u.denominator)


class ArcLengths:
    """Integer enclosures of one polygon's edge lengths at ``2^-bits``, and their prefix sums.

    ``lengths[j] = floor(2^bits |e_j|)``, so ``2^bits |e_j|`` lies in ``[lengths[j],
    lengths[j] + 1)``; ``prefix[e] = sum(lengths[:e])``.  ``rational_upto`` is the number of
    leading edges whose lengths are all rational (their exact prefix sums are kept).
    :meth:`digits` rounds a contact's arclength correctly, asking :func:`arclengths` for a
    finer table when this one does not decide it.

    Examples
    --------
    >>> from exactgrasp.numbers import Rational
    >>> P = Polygon.from_vertices([(0, 0), (3, 0), (0, 4)])
    >>> a = arclengths(P)
    >>> a.digits(1, Rational(1, 2), 5), a.digits(3, 0, 5), a.rational_upto
    ('5.5000', '12.000', 3)
    >>> arclengths(Polygon.from_vertices([(0, 0), (1, 0), (0, 1)])).digits(3, 0, 30)
    '3.41421356237309504880168872421'
    """

    def __init__(self, squared: Tuple[Any, ...], bits: int) -> None:
        # No reference to the polygon: the cache that holds this table must not keep it alive.
        self.n, self.bits, self.squared = len(squared), bits, squared
        self._finer: Optional["ArcLengths"] = None
        two = 2 * bits
        lengths = []
        prefix = [gmpy2.mpz(0)]
        acc = gmpy2.mpz(0)
        rational_upto = None
        exact = [gmpy2.mpq(0)]
        for j, q in enumerate(squared):
            a, d = q.numerator, q.denominator
            ell = gmpy2.isqrt((a << two) // d)
            lengths.append(ell)
            acc += ell
            prefix.append(acc)
            if rational_upto is None:
                if gmpy2.is_square(a) and gmpy2.is_square(d):
                    exact.append(exact[-1] + gmpy2.mpq(gmpy2.isqrt(a), gmpy2.isqrt(d)))
                else:
                    rational_upto = j
        self.lengths, self.prefix = lengths, prefix
        self.rational_upto = self.n if rational_upto is None else rational_upto
        self._exact = exact  # exact prefix sums of the leading rational lengths

    def finer(self) -> "ArcLengths":
        """The table at twice the precision (built once, held by this one)."""
        if self._finer is None:
            self._finer = ArcLengths(self.squared, 2 * self.bits)
        return self._finer

    def digits(self, edge: int, u: Any, digits: int) -> str:
        """``s`` of the contact ``(edge, u)`` rounded to ``digits`` significant digits.

        ``edge`` runs over ``0 .. n`` (``(n, 0)`` is the perimeter); ``u`` is any engine
        number in ``[0, 1]`` (a float-mode ball is taken at its display double).  For an
        irrational ``u`` the arclength is enclosed through ``u``'s own rational enclosure;
        in the one case that could fail to separate -- ``s`` rational although ``u`` is
        not, exactly on a rounding boundary -- the precision stops at :data:`MAX_BITS` and
        the boundary is rounded half to even.
        """
        e = edge
        q = _rational_u(u)
        if q is not None:
            if not q:
                if e == 0:
                    return "0.0"
            elif e == self.n:
                raise ValueError("the perimeter is (n, 0)")
            if e <= self.rational_upto and (not q or e < self.rational_upto):
                # Every length summed is rational: s is, and is rounded exactly.
                s = self._exact[e]
                if q:
                    s = s + q * (self._exact[e + 1] - self._exact[e])
                return _rational_digits(s, digits)
            return self._irrational_rational_u(e, q, digits)
        return self._irrational_u(e, u, digits)

    def _irrational_rational_u(self, e: int, q, digits: int) -> str:
        t = self
        p, d = q.numerator, q.denominator
        while True:
            P = t.prefix[e]
            if p:
                ell = t.lengths[e]
                lo = P * d + p * ell
                hi = (P + e) * d + p * (ell + 1)
            else:
                lo, hi = P * d, (P + e) * d
            den = d << t.bits
            if lo > 0:
                x = _exponent(lo, den)
                shift = digits - 1 - x
                n = _round_at(lo, den, shift)
                if n == _round_at(hi, den, shift):
                    if n == _pow10(digits):
                        n //= 10
                        x += 1
                    return _layout(n, x, digits)
            if t.bits >= MAX_BITS:
                raise ValueError(f"no arclength decimal for the contact ({e}, {q}): is u in [0, 1]?")
            t = t.finer()

    def _irrational_u(self, e: int, u: Any, digits: int) -> str:
        from ..numbers.kernel import bounds

        t = self
        bits = t.bits
        while True:
            ulo, uhi = bounds(u, bits)
            ulo, uhi = gmpy2.mpq(ulo), gmpy2.mpq(uhi)
            P, ell, scale = t.prefix[e], t.lengths[e], gmpy2.mpq(1, 1 << t.bits)
            lo = (P + ulo * ell) * scale
            hi = (P + e + uhi * (ell + 1)) * scale
            if lo <= 0 and t.bits >= MAX_BITS:
                raise ValueError(f"no arclength decimal for the contact ({e}, {u}): is u in [0, 1]?")
            if lo > 0:
                a, b = lo.numerator, lo.denominator
                x = _exponent(a, b)
                shift = digits - 1 - x
                n = _round_at(a, b, shift)
                if n == _round_at(hi.numerator, hi.denominator, shift) or t.bits >= MAX_BITS:
                    if n != _round_at(hi.numerator, hi.denominator, shift):
                        mid = (lo + hi) / 2  # a boundary at 2^-MAX_BITS: half to even of the middle
                        n = _round_at(mid.numerator, mid.denominator, shift)
                    if n == _pow10(digits):
                        n //= 10
                        x += 1
                    return _layout(n, x, digits)
            t = t.finer()
            bits = t.bits


# Per polygon object (polygons are immutable; a weak reference drops the entry with it): the
# table at the starting precision (finer ones hang off it) and any other precision asked for.
_CACHE: Dict[int, Tuple[Any, ArcLengths, Dict[int, ArcLengths]]] = {}


def _forget(ref, key: int, cache: Dict = _CACHE) -> None:
    # ``cache`` is bound at definition: at interpreter exit the module globals may be gone.
    got = cache.get(key)
    if got is not None and got[0] is ref:
        del cache[key]


def _start_bits(squared: Tuple[Any, ...]) -> int:
    """A precision that decides 30 digits of most arclengths at once: ``2^-bits`` about
    ``2^-128 / n`` of the longest edge (a contact far below that scale refines)."""
    top = max((q.numerator.bit_length() - q.denominator.bit_length()) // 2 for q in squared)
    return max(64, 128 + len(squared).bit_length() - top)


def arclengths(polygon: Polygon, bits: Optional[int] = None) -> ArcLengths:
    """The :class:`ArcLengths` of ``polygon`` (at ``bits``, default :func:`_start_bits`),
    built once per polygon object and precision.

    Examples
    --------
    >>> P = Polygon.from_vertices([(0, 0), (3, 0), (0, 4)])
    >>> arclengths(P) is arclengths(P), arclengths(P).lengths[0] == 3 << arclengths(P).bits
    (True, True)
    """
    key = id(polygon)
    got = _CACHE.get(key)
    if got is None or got[0]() is not polygon:
        ref = weakref.ref(polygon, lambda r, k=key, forget=_forget: forget(r, k))
        squared = tuple(gmpy2.mpq(polygon.edge_length2(j)) for j in range(polygon.n))
        got = _CACHE[key] = (ref, ArcLengths(squared, _start_bits(squared)), {})
    a = got[1]
    if bits is None or bits == a.bits:
        return a
    while a.bits < bits:
        a = a.finer()
    if a.bits == bits:
        return a
    other = got[2].get(bits)
    if other is None:
        other = got[2][bits] = ArcLengths(a.squared, bits)
    return other


def edge_lengths(polygon: Polygon, dps: int = 40) -> List[Any]:
    """Edge lengths as mpmath numbers at ``dps`` digits (display only: plots).

    Examples
    --------
    >>> [str(x) for x in edge_lengths(Polygon.from_vertices([(0, 0), (3, 0), (0, 4)]), 5)]
    ['3.0', '5.0', '4.0']
    """
    return _lengths(polygon, dps)


def perimeter_decimal(polygon: Polygon, digits: int = 30) -> str:
    """Perimeter ``L`` as a decimal string, correctly rounded to ``digits`` significant digits.

    Examples
    --------
    >>> perimeter_decimal(Polygon.from_vertices([(0, 0), (3, 0), (0, 4)]), 5)
    '12.000'
    >>> perimeter_decimal(Polygon.from_vertices([(0, 0), (1, 0), (0, 1)]), 5)
    '3.4142'
    """
    return arclengths(polygon).digits(polygon.n, 0, digits)


def arclength_decimal(polygon: Polygon, edge: int, u: Any, digits: int = 30) -> str:
    """Arclength ``s`` of the contact ``(edge, u)`` from vertex 0, counter-clockwise, as a
    decimal correctly rounded (half to even) to ``digits`` significant digits.

    ``O(1)`` integer operations per call after the polygon's first (:func:`arclengths`);
    laid out as ``mpmath.nstr(s, digits, strip_zeros=False)`` would (module docstring).
    Paper section II (contact space, the arclength parameters ``s1, s2``).

    Examples
    --------
    >>> from exactgrasp.numbers import Rational
    >>> arclength_decimal(Polygon.from_vertices([(0, 0), (3, 0), (0, 4)]), 1, Rational(1, 2), 5)
    '5.5000'
    >>> arclength_decimal(Polygon.from_vertices([(0, 0), (1, 0), (0, 1)]), 1, Rational(1, 2), 20)
    '1.7071067811865475244'
    """
    return arclengths(polygon).digits(edge % polygon.n, u, digits)


def arclength_float(polygon: Polygon, edge: int, u: Any) -> float:
    """The arclength as a double (from its 17-digit decimal), for plots.

    Examples
    --------
    >>> arclength_float(Polygon.from_vertices([(0, 0), (3, 0), (0, 4)]), 2, 0)
    8.0
    """
    return float(arclength_decimal(polygon, edge, u, 17))
