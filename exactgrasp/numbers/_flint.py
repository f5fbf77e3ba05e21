"""The one module of exactgrasp that imports python-flint.

Everything else in the library goes through the names re-exported here, so
a change of flint version (or a replacement backend) touches one file.  The
module also holds the few conversions between flint objects and the
library's scalar type :data:`exactgrasp.numbers.rational.Rational`
(``gmpy2.mpq``), and a context manager for the working precision of arb,
which flint keeps in a process-global setting.

Examples
--------
>>> from exactgrasp.numbers._flint import fmpz_poly, workprec, arb
>>> with workprec(100):
...     (arb(2).sqrt() ** 2).contains(2)
True
"""
from __future__ import annotations

import gmpy2
from flint import (  # noqa: F401  (re-exports)
    acb,
    acb_poly,
    arb,
    arb_poly,
    ctx,
    fmpq,
    fmpq_poly,
    fmpz,
    fmpz_mpoly,
    fmpz_mpoly_ctx,
    fmpz_poly,
)

__all__ = [
    "acb",
    "acb_poly",
    "arb",
    "arb_poly",
    "ctx",
    "fmpq",
    "fmpq_poly",
    "fmpz",
    "fmpz_mpoly",
    "fmpz_mpoly_ctx",
    "fmpz_poly",
    "workprec",
    "to_fmpq",
    "from_fmpq",
    "exact_arb_to_mpq",
    "arb_bounds",
    "arb_from_interval",
    "approximate_roots",
]

_mpq = gmpy2.mpq


class workprec:
    """Run a block with arb's working precision set to ``prec`` bits.

    flint keeps the precision in a global; this restores the previous value
    on exit, also when the block raises, so callers never leak a precision.

    Parameters
    ----------
    prec : int
        Working precision in bits.

    Examples
    --------
    >>> from exactgrasp.numbers._flint import ctx, workprec
    >>> before = ctx.prec
    >>> with workprec(200):
    ...     ctx.prec
    200
    >>> ctx.prec == before
    True
    """

    __slots__ = ("prec", "saved")

    def __init__(self, prec: int) -> None:
        self.prec = prec
        self.saved = 0

    def __enter__(self) -> "workprec":
        self.saved = ctx.prec
        ctx.prec = self.prec
        return self

    def __exit__(self, *exc: object) -> None:
        ctx.prec = self.saved


def to_fmpq(q) -> fmpq:
    """Convert a ``gmpy2.mpq`` (or int) to a flint ``fmpq`` exactly.

    Examples
    --------
    >>> import gmpy2
    >>> to_fmpq(gmpy2.mpq(-3, 4))
    -3/4
    """
    if isinstance(q, int):
        return fmpq(q)
    return fmpq(int(q.numerator), int(q.denominator))


def from_fmpq(f) -> gmpy2.mpq:
    """Convert a flint ``fmpq`` or ``fmpz`` to ``gmpy2.mpq`` exactly.

    Examples
    --------
    >>> from_fmpq(fmpq(5, 6))
    mpq(5,6)
    """
    if isinstance(f, fmpz):
        return _mpq(int(f))
    return _mpq(int(f.p), int(f.q))


def exact_arb_to_mpq(a: arb) -> gmpy2.mpq:
    """Return the exact rational value of an arb with zero radius.

    Examples
    --------
    >>> exact_arb_to_mpq(arb(3) / 8)
    mpq(3,8)
    """
    man, exp = a.man_exp()
    man = int(man)
    exp = int(exp)
    if exp >= 0:
        return _mpq(man << exp)
    return _mpq(man, 1 << -exp)


def arb_bounds(a: arb) -> tuple[gmpy2.mpq, gmpy2.mpq]:
    """Exact rational lower and upper bounds of a finite arb ball.

    Computed as ``mid -/+ rad`` in exact rational arithmetic: ``arb.lower()``
    would round to the working precision and could widen the ball enough
    to swallow a neighbouring root.

    Examples
    --------
    >>> lo, hi = arb_bounds(arb(1) / 3)
    >>> lo < gmpy2.mpq(1, 3) < hi
    True
    """
    mid = exact_arb_to_mpq(a.mid())
    rad = a.rad()
    if rad.is_zero():
        return mid, mid
    rad = exact_arb_to_mpq(rad)
    return mid - rad, mid + rad


def arb_from_interval(lo, hi) -> arb:
    """An arb ball (at the current precision) containing ``[lo, hi]``.

    ``lo`` and ``hi`` are ``gmpy2.mpq``; rounding is outward, so the ball
    always contains the whole interval.

    Examples
    --------
    >>> import gmpy2
    >>> b = arb_from_interval(gmpy2.mpq(1, 3), gmpy2.mpq(1, 2))
    >>> b.contains(arb(1) / 3) and b.contains(arb(1) / 2)
    True
    """
    if lo == hi:
        return arb(to_fmpq(lo))
    return arb(to_fmpq(lo)).union(arb(to_fmpq(hi)))


def approximate_roots(coeffs, maxprec: int = 512):
    """Approximations (complex doubles) of all complex roots of a polynomial with double
    coefficients (lowest degree first, leading coefficient non-zero), or ``None``.

    Arb's root finder on the midpoint polynomial (``acb_poly.roots``, working precision
    raised up to ``maxprec`` bits) isolates the roots; each midpoint is then polished by
    Newton steps in complex doubles (kept only while they reduce ``|p|``).  ``None`` when
    the finder does not converge (a multiple root, or roots too close).  These are
    approximations only: a caller certifies them itself.

    Examples
    --------
    >>> sorted(round(z.real, 12) for z in approximate_roots([-2.0, 0.0, 1.0]))
    [-1.414213562373, 1.414213562373]
    >>> approximate_roots([1.0, -2.0, 1.0]) is None    # a double root
    True
    """
    try:
        roots = acb_poly([acb(c) for c in coeffs]).roots(maxprec=maxprec)
    except ValueError:
        return None
    cs = [complex(c) for c in coeffs]
    dcs = [k * cs[k] for k in range(1, len(cs))]
    out = []
    for r in roots:
        z = complex(float(r.real.mid()), float(r.imag.mid()))
        pz = _horner_c(cs, z)
        for _ in range(3):
            d = _horner_c(dcs, z)
            if d == 0 or pz == 0:
                break
            w = z - pz / d
            pw = _horner_c(cs, w)
            if not abs(pw) < abs(pz):
                break
            z, pz = w, pw
        out.append(z)
    return out


def _horner_c(cs, z: complex) -> complex:
    acc = 0j
    for c in reversed(cs):
        acc = acc * z + c
    return acc

