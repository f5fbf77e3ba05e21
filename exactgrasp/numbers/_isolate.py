"""Certified real root isolation and refinement for integer polynomials.

Three jobs, all on irreducible ``fmpz_poly`` of degree >= 2 (their roots are
simple and irrational, so no rational point is ever a root):

* :func:`isolate` -- rational isolating intervals of every real root.  Long
  polynomials of degree 3 and more: Descartes' rule of signs on integer polynomials
  (:func:`~exactgrasp.numbers._descartes.isolate_exact`), exact and bounded by the
  input's size; long quadratics: the integer square root of the discriminant; short
  ones: flint's ``complex_roots``, which returns pairwise
  disjoint boxes, each holding exactly one root; a box meeting the real axis
  holds a *real* root iff the polynomial changes sign across its real segment,
  which is checked exactly.
* :func:`refine` -- shrink an isolating interval by exact bisection combined
  with interval Newton steps in arb (quadratic convergence).
* :func:`pick_root` -- given a polynomial known to vanish at a number and
  arb enclosures of that number, find which irreducible factor and which
  root it is.  A factor that does not vanish on the enclosure is excluded;
  when one factor is left and its derivative does not vanish on the
  enclosure, the enclosure isolates the number (a monotone function has one
  root at most).

Examples
--------
>>> p = fmpz_poly([-2, 0, 1])
>>> [(float(lo), float(hi)) for lo, hi, s in isolate(p)]  # doctest: +ELLIPSIS
[(-1.414..., -1.414...), (1.414..., 1.414...)]
"""
from __future__ import annotations

from typing import Callable

import gmpy2

from exactgrasp.numbers._flint import (
    arb,
    arb_bounds,
    arb_from_interval,
    fmpz_poly,
    to_fmpq,
    workprec,
)
from exactgrasp.numbers._descartes import isolate_exact
from exactgrasp.numbers._poly import primitive_positive, sign_at

__all__ = ["isolate", "refine", "pick_root", "log2_floor", "ISOLATION_PREC", "FLINT_ISOLATION_SIZE"]

#: Precision of the first isolation; flint raises it internally as needed.
ISOLATION_PREC = 64

# Safety net against an internal bug turning into an endless loop; exact
# arithmetic never needs anywhere near this many bits for sane inputs.
_MAX_PREC = 1 << 22

_mpq = gmpy2.mpq


def log2_floor(q) -> int:
    """``floor(log2(q))`` within one, for a rational ``q > 0`` (cheap).

    Examples
    --------
    >>> log2_floor(gmpy2.mpq(1, 8)), log2_floor(gmpy2.mpq(1000))
    (-3, 9)
    """
    return int(q.numerator).bit_length() - int(q.denominator).bit_length()


#: Quadratics with a coefficient longer than this are isolated from the discriminant's integer
#: square root (:func:`_isolate_quadratic`): flint's complex root finder, asked for the roots of
#: a quadratic with thousands of bits whose two roots agree to hundreds of digits (a certificate
#: may hold a rational like ``1e400``), was seen to run for minutes at 64 bits.  Shorter
#: quadratics keep the root finder's intervals (the same numbers either way).
QUADRATIC_EXACT_BITS = 512


#: Polynomials of degree 3 and more with ``degree x coefficient bits`` up to this keep flint's
#: root finder, whose boxes are tight (later enclosures need no refinement): on Mignotte's
#: polynomials ``x^d - 2 (2^k x - 1)^2``, the hardest family known for it, it stays under
#: 0.1 s there.  Beyond, the exact Descartes isolation (bounded, but wider intervals).
FLINT_ISOLATION_SIZE = 512


def _isolate_quadratic(f: fmpz_poly) -> list:
    """:func:`isolate` of an irreducible quadratic ``a x^2 + b x + c``, exactly.

    Irreducible, so the discriminant ``D = b^2 - 4ac`` is not a square: no real root when it is
    negative, else ``r = (-b +- sqrt(D)) / 2a`` with ``s = isqrt(D)``, ``s < sqrt(D) < s + 1``
    and ``s >= 1`` (``D >= 2``), which puts the two roots strictly inside disjoint intervals.

    Examples
    --------
    >>> [(str(lo), str(hi), s) for lo, hi, s in _isolate_quadratic(fmpz_poly([-2, 0, 1]))]
    [('-3/2', '-1', 1), ('1', '3/2', -1)]
    """
    c, b, a = (int(v) for v in f.coeffs())
    D = b * b - 4 * a * c
    if D < 0:
        return []
    r = gmpy2.isqrt(D)
    two_a = 2 * a
    ends = [(-b - r - 1, -b - r), (-b + r, -b + r + 1)]
    out = []
    for u, v in ends:
        lo, hi = _mpq(u, two_a), _mpq(v, two_a)
        if lo > hi:
            lo, hi = hi, lo
        out.append((lo, hi, sign_at(f, lo)))
    out.sort(key=lambda item: item[0])
    return out


def isolate(f: fmpz_poly) -> list:
    """Isolating intervals of the real roots of an irreducible ``f``.

    Degree 3 and more beyond :data:`FLINT_ISOLATION_SIZE` go to the exact Descartes
    isolation: flint's complex root finder (Durand-Kerner iterations under a doubling
    precision, with no bound of its own) was seen to run for minutes on inputs a certificate
    may hold -- the cubic ``c^2 + s^2`` of a rotation ``["1e400", root([-1, 1, 0, 1], [0, 1])]``
    (8,000-bit coefficients), or the Mignotte polynomial ``x^16 - 2 (2^128 x - 1)^2``
    (258 bits, two roots 2^-1152 apart).  The exact intervals are wider than the root
    finder's (dyadic, from root bounds down); the numbers, and every canonical text, are the
    same.

    Parameters
    ----------
    f : fmpz_poly
        Irreducible, degree >= 2.

    Returns
    -------
    list of (lo, hi, s)
        Ascending, one per real root; ``lo < root < hi`` are rationals and
        ``s`` is the sign of ``f(lo)`` (non zero).

    Examples
    --------
    >>> [s for lo, hi, s in isolate(fmpz_poly([-1, -1, 1]))]
    [1, -1]
    >>> isolate(fmpz_poly([1, 0, 1]))
    []
    """
    degree = f.degree()
    bits = max(abs(int(c)).bit_length() for c in f.coeffs())
    if degree > 2:
        return isolate_exact(f) if degree * bits > FLINT_ISOLATION_SIZE else _isolate_flint(f)
    if bits > QUADRATIC_EXACT_BITS:
        return _isolate_quadratic(f)
    return _isolate_flint(f)


def _isolate_flint(f: fmpz_poly) -> list:
    """:func:`isolate` from flint's complex root finder (any degree; unbounded in time on
    long polynomials with close roots, hence used for short quadratics only).

    Examples
    --------
    >>> [s for lo, hi, s in _isolate_flint(fmpz_poly([-1, 1, 0, 1]))]
    [-1]
    """
    degree = f.degree()
    prec = ISOLATION_PREC
    while prec <= _MAX_PREC:
        with workprec(prec):
            boxes = f.complex_roots()
        real = []
        nonreal = 0
        consistent = True
        for box, _mult in boxes:
            if not box.imag.contains(0):
                nonreal += 1
                continue
            lo, hi = arb_bounds(box.real)
            s_lo = sign_at(f, lo)
            if s_lo * sign_at(f, hi) < 0:
                real.append((lo, hi, s_lo))
            elif box.imag.is_zero():
                consistent = False  # flint called it real: refuse to guess
            else:
                nonreal += 1  # no real root on the box's real segment
        if consistent and len(real) + nonreal == degree and nonreal % 2 == 0:
            real.sort(key=lambda item: item[0])
            return real
        prec *= 2
    raise ArithmeticError(f"could not isolate the real roots of {f}")


def refine(f: fmpz_poly, df: fmpz_poly, lo, hi, s: int, width):
    """Shrink an isolating interval of a root of ``f`` to ``hi - lo <= width``.

    Parameters
    ----------
    f, df : fmpz_poly
        The polynomial (irreducible, degree >= 2) and its derivative.
    lo, hi : Rational
        Isolating interval, ``lo < hi``.
    s : int
        Sign of ``f(lo)``; it is also the sign of ``f`` at every point left
        of the root in the interval, which is what bisection needs.
    width : Rational
        Target width (> 0).

    Returns
    -------
    (Rational, Rational)

    Examples
    --------
    >>> lo, hi = refine(fmpz_poly([-2, 0, 1]), fmpz_poly([0, 2]),
    ...                 gmpy2.mpq(1), gmpy2.mpq(2), -1, gmpy2.mpq(1, 10**40))
    >>> hi - lo <= gmpy2.mpq(1, 10**40) and lo * lo < 2 < hi * hi
    True
    """
    while hi - lo > width:
        w = hi - lo
        # A dyadic point close to the middle keeps the numbers short.
        k = max(0, 4 + int(w.denominator).bit_length() - int(w.numerator).bit_length())
        mid = (lo + hi) / 2
        m = _mpq((int(mid.numerator) << k) // int(mid.denominator), 1 << k)
        value = f(to_fmpq(m))
        if (value > 0) == (s > 0):
            lo = m
        else:
            hi = m
        magnitude = max(abs(lo), abs(hi), 1)
        prec = max(64, log2_floor(magnitude) - log2_floor(width) + 32)
        with workprec(prec):
            box = arb_from_interval(lo, hi)
            slope = df(box)
            if not slope.contains(0):
                # Interval Newton: the root is m - f(m)/f'(xi) for some xi in box.
                step = arb(to_fmpq(m)) - arb(value) / slope
                if step.is_finite():
                    new_lo, new_hi = arb_bounds(step)
                    if new_lo > lo:
                        lo = new_lo
                    if new_hi < hi:
                        hi = new_hi
        if lo >= hi:
            raise ArithmeticError(f"interval refinement of a root of {f} failed")
    return lo, hi


def pick_root(poly: fmpz_poly, approx: Callable[[int], arb]):
    """Identify the number enclosed by ``approx`` among the roots of ``poly``.

    Parameters
    ----------
    poly : fmpz_poly
        Non zero; the number is one of its real roots.
    approx : callable
        ``approx(prec)`` returns an arb ball containing the number, whose
        radius tends to zero as ``prec`` grows (non finite balls allowed).

    Returns
    -------
    Rational or (fmpz_poly, Rational, Rational, int)
        The rational value, or ``(f, lo, hi, s)``: the irreducible factor
        (primitive, positive leading coefficient), an isolating interval and
        the sign of ``f(lo)``.

    Examples
    --------
    >>> p = fmpz_poly([-2, 0, 1]) * fmpz_poly([-3, 1])
    >>> pick_root(p, lambda prec: arb(3))
    mpq(3,1)
    >>> f, lo, hi, s = pick_root(p, lambda prec: -arb(2).sqrt())
    >>> f, float(lo) < -1.41421 and float(hi) > -1.41422
    (x^2 + (-2), True)
    """
    _content, factors = poly.factor()
    candidates = [primitive_positive(f) for f, _mult in factors]
    prec = 64
    while prec <= _MAX_PREC:
        with workprec(prec):
            ball = approx(prec)
            if ball.is_finite():
                live = [f for f in candidates if f(ball).contains(0)]
                if not live:
                    raise ArithmeticError("no factor vanishes on the enclosure")
                candidates = live
                if len(live) == 1:
                    f = live[0]
                    if f.degree() == 1:
                        c0, c1 = f.coeffs()
                        return _mpq(-int(c0), int(c1))
                    if not f.derivative()(ball).contains(0):
                        lo, hi = arb_bounds(ball)
                        return f, lo, hi, sign_at(f, lo)
        prec *= 2
    raise ArithmeticError("could not identify the root")
