"""Exact real root isolation of integer polynomials by Descartes' rule of signs.

The isolation of last resort of :func:`exactgrasp.numbers._isolate.isolate`: integer
arithmetic only, no precision to raise, and a number of steps bounded by the degree and
the coefficients' length (see ``proofs/real_root_isolation.md``), so a polynomial with
coefficients of thousands of bits whose roots agree to hundreds of digits -- which an
untrusted certificate can produce and on which a numerical root finder can stall -- is
isolated in time polynomial in its size.

The method (Collins and Akritas, 1976): the positive roots of ``g`` lie in ``(0, 2^k)``
(:func:`positive_root_bound_log2`).  For a polynomial ``q`` of degree ``n``, the number
``V`` of sign changes in the coefficients of ``(x + 1)^n q(1 / (x + 1))`` exceeds the
number of roots of ``q`` in ``(0, 1)`` by an even number (Descartes' rule of signs
through the Moebius map ``x -> 1 / (x + 1)``, which sends ``(0, inf)`` onto ``(0, 1)``),
so ``V = 0`` means no root and ``V = 1`` exactly one.  An interval with ``V >= 2`` is
halved: ``2^n q(x / 2)`` and ``2^n q((x + 1) / 2)`` describe its halves on ``(0, 1)``.
The halving stops (Vincent's theorem, in the form of Obreshkoff's circles) once an
interval is small against the distance between roots, which bounds the depth.

Examples
--------
>>> from exactgrasp.numbers._flint import fmpz_poly
>>> [(str(lo), str(hi)) for lo, hi, s in isolate_exact(fmpz_poly([-2, 0, 1]))]
[('-4', '-1/2'), ('1/2', '4')]
"""
from __future__ import annotations

import gmpy2

from exactgrasp.numbers import limits
from exactgrasp.numbers._flint import fmpz_poly
from exactgrasp.numbers._poly import sign_at
from exactgrasp.numbers.errors import EngineLimitError

__all__ = ["isolate_exact", "positive_root_bound_log2", "sign_variations"]

_mpq = gmpy2.mpq

# The fixed cost of one bisection node, in the word operations of limits.MAX_ISOLATION_WORK.
_NODE_WORK = 1000


def sign_variations(cs, stop: int = 2) -> int:
    """Sign changes in the sequence ``cs`` (zeros skipped), counted up to ``stop``.

    Examples
    --------
    >>> sign_variations([1, 0, -2, 3, 5, -1], stop=9), sign_variations([1, -1, 1, -1])
    (3, 2)
    """
    count = 0
    last = 0
    for c in cs:
        if c:
            s = c > 0
            if last and s != (last > 0):
                count += 1
                if count >= stop:
                    return count
            last = 1 if s else -1
    return count


def positive_root_bound_log2(cs) -> int | None:
    """An integer ``k`` with every positive root of ``sum cs[i] x^i`` below ``2^k``, or ``None``
    when the polynomial has no positive root for the rule of signs (no sign change).

    Kioustelidis' bound: a positive root is below ``2 max (-a_i / a_n)^(1 / (n - i))`` over the
    coefficients ``a_i`` of sign opposite to the leading ``a_n``; each term is bounded above by
    a power of two from the bit lengths alone.

    Examples
    --------
    >>> positive_root_bound_log2([-2, 0, 1])   # sqrt(2) < 2^2
    2
    >>> positive_root_bound_log2([2, 0, 1]) is None
    True
    """
    n = len(cs) - 1
    lead = cs[n]
    lead_bits = abs(lead).bit_length() - 1  # 2^lead_bits <= |a_n|
    best = None
    for i in range(n):
        a = cs[i]
        if a and (a > 0) != (lead > 0):
            # |a_i / a_n| < 2^(bits(a_i) - lead_bits), so its (n-i)-th root is below 2^e.
            e = -((lead_bits - abs(a).bit_length()) // (n - i))  # ceil((bits - lead_bits) / (n - i))
            if best is None or e > best:
                best = e
    return None if best is None else best + 1


def _taylor1(cs: list) -> list:
    """The coefficients of ``q(x + 1)`` (classical shift: n(n+1)/2 additions)."""
    a = list(cs)
    n = len(a) - 1
    for i in range(n):
        for j in range(n - 1, i - 1, -1):
            a[j] += a[j + 1]
    return a


def _drop_twos(cs: list) -> list:
    """``cs`` divided by the largest power of two dividing every coefficient (same roots)."""
    low = min(((c & -c).bit_length() - 1 for c in cs if c), default=0)
    return [c >> low for c in cs] if low > 0 else cs


def _charge(work: list, q: list, shifts: int) -> None:
    """Count ``shifts`` Taylor shifts of ``q`` (n(n+1)/2 additions each, on integers of this
    many 64-bit words) and a node's fixed cost (about a microsecond) against the budget."""
    n = len(q) - 1
    work[0] += shifts * (n * (n + 1) // 2) * (1 + max(abs(a).bit_length() for a in q) // 64) + _NODE_WORK
    if work[0] > limits.MAX_ISOLATION_WORK:
        raise EngineLimitError(
            f"isolating the real roots of a polynomial of degree {n} needs more than "
            f"{limits.MAX_ISOLATION_WORK} word operations (exactgrasp.numbers.limits.MAX_ISOLATION_WORK): "
            "its roots are too close for their size", limit="max_isolation_work", degree=n)


def _no_rational_root() -> ArithmeticError:
    return ArithmeticError("a rational root at a bisection point; the polynomial must have no "
                           "rational root")


def _unit_roots(cs: list, work: list) -> list:
    """``(c, j)`` for each root of ``q`` (coefficients ``cs``, no multiple root) in ``(0, 1)``,
    the root lying in ``(c / 2^j, (c + 1) / 2^j)``, ascending.  ``q`` must not vanish at a
    dyadic point of ``(0, 1)`` (no rational root, for the caller's irreducible polynomials)."""
    n = len(cs) - 1
    out = []
    stack = [(cs, 0, 0)]
    while stack:
        q, c, j = stack.pop()
        _charge(work, q, 2)
        v = sign_variations(_taylor1(q[::-1]))
        if v == 0:
            continue
        if v == 1:
            out.append((c, j))
            continue
        left = _drop_twos([a << (n - i) for i, a in enumerate(q)])  # 2^n q(x / 2)
        right = _taylor1(left)  # 2^n q((x + 1) / 2)
        if right[0] == 0:
            raise _no_rational_root()
        stack.append((right, 2 * c + 1, j + 1))
        stack.append((left, 2 * c, j + 1))
    return out


def _on_interval(cs: list, a: int, b: int):
    """An integer multiple of ``g(l + w x)`` with ``l = 2^a``, ``w = 2^b - 2^a``: its roots in
    ``(0, 1)`` are those of ``g`` in ``(2^a, 2^b)``; with ``l`` and ``w`` as rationals."""
    n = len(cs) - 1
    m = max(0, -a)
    ua, v = a + m, (1 << (b + m)) - (1 << (a + m))
    # 2^(m n) g((u + v x) / 2^m) = sum_i g_i 2^(m (n - i)) (u + v x)^i, u = 2^ua.
    q = [c << (m * (n - i)) for i, c in enumerate(cs)]
    for i in range(n):  # q(y + u)
        for j in range(n - 1, i - 1, -1):
            q[j] += q[j + 1] << ua
    p = 1
    for i in range(n + 1):
        q[i] *= p
        p *= v
    return _drop_twos(q), _mpq(1 << ua, 1 << m), _mpq(v, 1 << m)


#: Above this many binary orders of magnitude between the bounds of the positive roots, they
#: are first sorted by magnitude (halving ``[lo, hi]`` in the exponent, ``(2^a, 2^b)``): from
#: a root bound of ``2^20000`` down to a root near 1 is 20,000 halvings of the value, but 15
#: of the exponent.
_WIDE = 64


def _positive_roots(cs: list, work: list) -> list:
    """Isolating intervals ``(lo, hi)`` of the positive roots of ``cs``, ascending."""
    k = positive_root_bound_log2(cs)
    if k is None:
        return []
    n = len(cs) - 1
    # Every positive root is above 2^-k_low (1 / a root of the reversed polynomial).
    k_low = positive_root_bound_log2(cs[::-1])
    if k + k_low > _WIDE:
        return _positive_roots_by_magnitude(cs, -k_low, k, work)
    # h(x) = g(2^k x) (times 2^(-k n) when k < 0): its roots in (0, 1) are g's over 2^k.
    if k >= 0:
        h = [a << (k * i) for i, a in enumerate(cs)]
    else:
        h = [a << (-k * (n - i)) for i, a in enumerate(cs)]
    h = _drop_twos(h)
    out = []
    for c, j in _unit_roots(h, work):
        e = k - j
        if e >= 0:
            out.append((_mpq(c << e), _mpq((c + 1) << e)))
        else:
            out.append((_mpq(c, 1 << -e), _mpq(c + 1, 1 << -e)))
    if out and out[0][0] == 0:
        # An interval ending at zero has no relative width; the lower bound gives it one.
        out[0] = (_mpq(1, 1 << k_low) if k_low >= 0 else _mpq(1 << -k_low), out[0][1])
    return out


def _positive_roots_by_magnitude(cs: list, lo: int, hi: int, work: list) -> list:
    """:func:`_positive_roots` of a polynomial whose positive roots lie in ``(2^lo, 2^hi)``."""
    out = []
    stack = [(lo, hi)]
    while stack:
        a, b = stack.pop()
        q, l, w = _on_interval(cs, a, b)
        _charge(work, q, 4)
        v = sign_variations(_taylor1(q[::-1]))
        if v == 0:
            continue
        if v == 1:
            out.append((l, l + w))
        elif b - a == 1:
            out.extend((l + w * _mpq(c, 1 << j), l + w * _mpq(c + 1, 1 << j)) for c, j in _unit_roots(q, work))
        else:
            mid = (a + b) // 2  # 2^mid is not a root: the polynomial has no rational root
            stack.append((mid, b))
            stack.append((a, mid))
    return out


def isolate_exact(f: fmpz_poly) -> list:
    """Isolating intervals of the real roots of ``f``, in integer arithmetic only.

    Parameters
    ----------
    f : fmpz_poly
        Square-free, degree >= 1, with no rational root (an irreducible polynomial of
        degree >= 2 qualifies); zero and the dyadic bisection points are then never roots.

    Returns
    -------
    list of (lo, hi, s)
        Ascending, one per real root; ``lo < root < hi`` are dyadic rationals, ``s`` is the
        sign of ``f(lo)`` (non zero).  Neighbouring intervals may share an end, which is
        then not a root.

    Raises
    ------
    ArithmeticError
        When a bisection point or zero is a root (a rational root: not a valid input).

    Examples
    --------
    >>> [(str(lo), str(hi), s) for lo, hi, s in isolate_exact(fmpz_poly([-1, 1, 0, 1]))]
    [('1/4', '4', -1)]
    """
    cs = [int(c) for c in f.coeffs()]
    n = len(cs) - 1
    work = [0]  # word operations so far, against limits.MAX_ISOLATION_WORK
    centre = _far_centroid(cs)
    if centre:
        # Roots 10^800 + O(1) are 2^2657 halvings deep from zero, O(1) from their centroid:
        # isolate the roots of f(y + centre) (the same roots, moved) instead.
        for i in range(n):
            for j in range(n - 1, i - 1, -1):
                cs[j] += centre * cs[j + 1]
        _charge(work, cs, 2)
    if cs[0] == 0:
        raise ArithmeticError("a root at zero or at the centroid; the polynomial must have no "
                              "rational root")
    neg = [-c if i % 2 else c for i, c in enumerate(cs)]  # f(-x)
    out = [(-hi, -lo) for lo, hi in reversed(_positive_roots(neg, work))]
    out.extend(_positive_roots(cs, work))
    return [(lo + centre, hi + centre, sign_at(f, lo + centre)) for lo, hi in out]


def _far_centroid(cs: list) -> int:
    """The integer part of the centroid ``-a_(n-1) / (n a_n)`` of the roots when every root
    (complex ones too) and the centroid are beyond ``2^_WIDE`` in size, else 0.  (One large
    root among small ones also moves the centroid far, and there moving the small ones to
    it would make a far cluster.)"""
    n = len(cs) - 1
    num, den = -cs[n - 1], n * cs[n]
    if abs(num).bit_length() - abs(den).bit_length() <= _WIDE:
        return 0
    # |root| > 2^-k: k bounds the moduli of the roots of the reversed polynomial, which are
    # those of the positive roots of sum -|a_i| x^i + |a_0| x^n (Cauchy's polynomial).
    k = positive_root_bound_log2([-abs(c) for c in cs[:0:-1]] + [abs(cs[0])])
    if k is None or -k <= _WIDE:
        return 0
    return num // den
