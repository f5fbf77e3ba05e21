"""The one sign and root oracle of the engine, over every number type it meets.

Contact-space computations produce rationals (``gmpy2.mpq``), quadratic
irrationals (:class:`~exactgrasp.numbers.Quadratic`, e.g. a finger reaching a
vertex: a root of a rational quadratic) and general real algebraic numbers
(:class:`~exactgrasp.numbers.Algebraic`, e.g. a root of the degree-4 moment
polynomial).  This module decides signs and comparisons across them without
ever rounding: same-field quadratics are compared in their field, anything
else through the filtered comparisons of :class:`Algebraic`.

On the fast path the same functions receive :class:`~exactgrasp.numbers.ball.Ball`
numbers (interval enclosures) and decide by their filtered predicates; what an
irrational construction returns (an exact number or a ball) is the choice of the
active number field (:mod:`exactgrasp.numbers.field`).  The engine code above this
module never asks which field it runs in.  :class:`OrderKey` is the one key that
orders engine numbers exactly (sorts, heaps, minima).
"""
from __future__ import annotations

from typing import Any, List, Sequence, Tuple

import gmpy2

from .algebraic import Algebraic
from .ball import Ball, ball_quadratic_roots, ball_ratfun, ball_real_roots, ball_sqrt, poly_sign_filter
from .exactops import poly_at_exact, quadratic_roots_exact, ratfun_at_exact
from .field import current
from .quadratic import Quadratic
from .rational import Rational
from .upoly import pderiv, trim


_MPQ = type(Rational(0))


def is_rat(x: Any) -> bool:
    t = type(x)
    return t is _MPQ or t is int or isinstance(x, int)


def to_algebraic(x: Any) -> Algebraic:
    """Convert a rational, Quadratic or Algebraic to :class:`Algebraic` (a Ball stays a Ball)."""
    if isinstance(x, (Algebraic, Ball)):
        return x
    if isinstance(x, Quadratic):
        return x.to_algebraic()
    return Algebraic.from_rational(Rational(x))


def sign(x: Any) -> int:
    """Exact sign (-1, 0, 1).

    Examples
    --------
    >>> sign(Rational(-1, 3)), sign(Quadratic(1, -1, 2))
    (-1, -1)
    """
    if is_rat(x):
        return (x > 0) - (x < 0)
    return int(x.sign())


def compare(a: Any, b: Any) -> int:
    """Exact three-way comparison of any two engine numbers.

    Examples
    --------
    >>> compare(Quadratic.sqrt(2), Rational(3, 2)), compare(Quadratic.sqrt(8), 2 * Quadratic.sqrt(2))
    (-1, 0)
    """
    ta, tb = type(a), type(b)
    if (ta is _MPQ or ta is int) and (tb is _MPQ or tb is int):
        return (a > b) - (a < b)
    if is_rat(a) and is_rat(b):
        return (a > b) - (a < b)
    if a is b:
        return 0
    if type(a) is Ball:
        return a._cmp(b)
    if type(b) is Ball:
        return -b._cmp(a)
    if isinstance(a, Quadratic) and isinstance(b, Quadratic) and (a.d == b.d or a.is_rational or b.is_rational):
        return sign(a - b)
    if (isinstance(a, Quadratic) and is_rat(b)) or (is_rat(a) and isinstance(b, Quadratic)):
        return sign(a - b)
    x, y = to_algebraic(a), to_algebraic(b)
    return (x > y) - (x < y)


def equal(a: Any, b: Any) -> bool:
    return compare(a, b) == 0


def poly_at(p: Sequence, x: Any) -> Any:
    """Value of a rational polynomial at ``x`` (rational, Quadratic, Algebraic or Ball)."""
    if type(x) is Ball:
        return ball_ratfun(list(p) or [0], [1], x)
    return poly_at_exact(p, x)


def ratfun_at(num: Sequence, den: Sequence, x: Any) -> Any:
    """``num(x) / den(x)`` exactly (a Ball ``x``: an enclosure with an exact recipe)."""
    if type(x) is Ball:
        return ball_ratfun(list(num) or [0], list(den), x)
    return ratfun_at_exact(num, den, x)


def poly_sign_at(p: Sequence, x: Any) -> int:
    if type(x) is Ball:
        if x.root is not None and _same_poly(p, x.root[0]):
            return 0  # a polynomial at its own isolated root
        q = trim(p)
        if not q:
            return 0
        s = poly_sign_filter(q, x)  # the enclosure decides most signs: no recipe built
        if s is not None:
            return s
    return sign(poly_at(p, x)) if trim(p) else 0


def _same_poly(p: Sequence, q: Sequence) -> bool:
    """The same coefficient list (identical objects, or equal exact rationals)."""
    p, q = trim(list(p)), list(q)
    return len(p) == len(q) and all(a is b or (_leaf(a) is not None and _leaf(a) == _leaf(b))
                                    for a, b in zip(p, q))


def _leaf(c: Any) -> Any:
    if type(c) is Ball:
        return c._x if c._op is None and c.has_exact else None
    return c if is_rat(c) else None


def sign_beside(p: Sequence, x: Any, direction: int, vanishes: bool = False) -> int:
    """Sign of ``p`` just beside ``x`` on the side ``direction`` (+1 right, -1 left).

    Uses the first non-vanishing derivative: ``p(x + d eps) ~ p^(k)(x) (d eps)^k / k!``.
    ``vanishes=True`` states that ``p(x) == 0`` is known by construction (the
    value is then not tested: on balls that test could only be uncertain).

    Examples
    --------
    >>> sign_beside([0, 0, 1], Rational(0), -1), sign_beside([0, 0, 0, 1], Rational(0), -1)
    (1, -1)
    """
    q = trim(p)
    k = 0
    if vanishes and q:
        q = pderiv(q)
        k = 1
    while q:
        s = poly_sign_at(q, x)
        if s != 0:
            return s * (direction ** k)
        q = pderiv(q)
        k += 1
    return 0


def vanishing_order(p: Sequence, x: Any) -> Tuple[int, int]:
    """``(k, s)``: the first ``k`` with ``p^(k)(x) != 0`` and that value's sign (``(-1, 0)`` for p == 0)."""
    q = trim(p)
    k = 0
    while q:
        s = poly_sign_at(q, x)
        if s != 0:
            return k, s
        q = pderiv(q)
        k += 1
    return -1, 0


def quadratic_roots(p: Sequence) -> List[Tuple[Any, int]]:
    """Real roots of a polynomial of degree <= 2 with multiplicities, ascending.

    Rational coefficients with an irrational pair of roots: what the active field
    constructs (two :class:`Quadratic` numbers of one field, or two balls); ball
    coefficients: filtered predicates on the discriminant.

    Examples
    --------
    >>> quadratic_roots([Rational(-2), 0, 1])[1][0] == Quadratic.sqrt(2)
    True
    >>> quadratic_roots([1, 2, 1])
    [(mpq(-1,1), 2)]
    """
    q = trim(p)
    if len(q) > 3:
        raise ValueError("degree > 2")
    if len(q) <= 1:
        return []
    if any(type(c) is Ball for c in q):
        return ball_quadratic_roots(q)
    if len(q) == 3:
        c, b, a = (Rational(v) for v in q)
        disc = b * b - 4 * a * c
        if disc > 0 and not _is_square(disc):
            return current().irrational_quadratic_roots(c, b, a, disc)
    return quadratic_roots_exact(q)


def real_roots(p: Sequence) -> List[Any]:
    """Distinct real roots, ascending, of a polynomial over the active field.

    Rational coefficients: what the active field constructs (exact :class:`Algebraic`
    roots, or certified balls).  Ball coefficients: certified enclosures
    (:func:`~exactgrasp.numbers.ball.ball_real_roots`).
    """
    if any(type(c) is Ball for c in p):
        return ball_real_roots([c if type(c) is Ball else Ball.lazy(Rational(c)) for c in p])
    return current().rational_real_roots(p)


def sqrt(q: Any, exact_type: Any = Quadratic) -> Any:
    """``sqrt(q)`` of a non-negative rational (``exact_type.sqrt``: Quadratic or Algebraic) or Ball."""
    if type(q) is Ball:
        return ball_sqrt(q)
    if not _is_square(q):
        return current().irrational_sqrt(q, exact_type)
    return exact_type.sqrt(q)


def times_sqrt(a: Any, d: Any) -> Any:
    """``a * sqrt(d)`` for rationals ``a``, ``d >= 0`` (a Quadratic) or balls."""
    if type(a) is Ball or type(d) is Ball:
        return a * ball_sqrt(d)
    if not _is_square(d):
        return current().irrational_times_sqrt(a, d)
    return Quadratic(0, a, d)


class OrderKey:
    """Sort and heap key ordering engine numbers exactly along ``direction`` (+1 or -1).

    Only ``<`` is defined (by :func:`compare`): exact ties are neither smaller nor larger,
    so sorting is stable on them and a heap pops tied keys in its own order.

    Examples
    --------
    >>> sorted([Quadratic.sqrt(2), Rational(1), Rational(3, 2)], key=OrderKey)
    [mpq(1,1), Quadratic('0', '1', 2), mpq(3,2)]
    >>> [str(x) for x in sorted([Rational(1), Rational(2)], key=lambda v: OrderKey(v, -1))]
    ['2', '1']
    """

    __slots__ = ("v", "d")

    def __init__(self, v: Any, direction: int = 1) -> None:
        self.v = v
        self.d = direction

    def __lt__(self, other: "OrderKey") -> bool:
        return compare(self.v, other.v) * self.d < 0


def _is_square(q: Any) -> bool:
    q = Rational(q)
    return q >= 0 and gmpy2.is_square(q.numerator) and gmpy2.is_square(q.denominator)


def bounds(x: Any, bits: int = 60) -> Tuple[Any, Any]:
    """Rational ``lo <= x <= hi`` for any engine number (a ball's certified enclosure).

    Examples
    --------
    >>> lo, hi = bounds(Quadratic.sqrt(2)); lo < hi and lo * lo < 2 < hi * hi
    True
    >>> bounds(Rational(1, 3))
    (mpq(1,3), mpq(1,3))
    """
    if is_rat(x):
        q = Rational(x)
        return q, q
    if type(x) is Ball:
        if x.has_exact:
            return bounds(x.exact(), bits)
        return x.bounds()
    return x.enclosure(bits)


def exact_value(x: Any) -> Any:
    """The exact value of an engine number (a ball's shadow, or ``x`` itself).

    Examples
    --------
    >>> exact_value(Ball.lazy(Rational(1, 3)) * 3), exact_value(Rational(2))
    (mpq(1,1), mpq(2,1))
    """
    return x.exact() if type(x) is Ball else x


def is_exact_zero(x: Any) -> bool:
    """``x`` is the exact constant 0 (a structural zero, not a computed one)."""
    return type(x) is not Ball and x == 0
