"""Filtered numbers for the fast path: a 53-bit arb ball with an optional exact shadow.

A :class:`Ball` is an interval enclosure of a real number (an arb ball at the
double-precision working precision, so every operation is rounded outward and
the enclosure is rigorous).  Arithmetic on balls is as cheap as on doubles
plus the Python call; a *sign* or *comparison* on a ball is decided only when
the ball excludes zero.  When it does not, the ball either

* re-decides it **exactly** (``auto`` mode): the ball remembers how it was
  computed (a small expression DAG, CGAL's ``Lazy_exact_nt``), so its exact
  value is rebuilt on demand from the exact inputs with the same operations
  the exact path would have done; or
* raises :class:`~exactgrasp.errors.UncertainPredicateError` (``float``
  mode), so the caller can report the result as uncertain rather than guess.

In ``float`` mode the shadow is kept only through *rational* operations on
the input (so predicates that are polynomials in the input coordinates, such
as "is this contact pair an equilibrium", are always decided, as in CGAL's
filtered predicates); an algebraic construction (a square root, a root of a
quartic) is a float enclosure without shadow, and an undecided sign on it
raises.  Which of the two is the policy of the active number field
(:mod:`exactgrasp.numbers.field`: ``LazyField`` keeps shadows, ``FloatField`` does not),
read from the context (:mod:`exactgrasp.numbers.context`), never from a global flag.

The engine's algorithms are written once over "the number field": they see
rationals on the exact path and balls on the fast path, and call the same
``sign`` / ``compare`` / root functions of :mod:`exactgrasp.numbers.kernel`.

The decisions are counted in the active field's statistics
(:class:`~exactgrasp.numbers.stats.FilterStats`): ``certified`` (the ball decided),
``fallback`` (re-decided exactly), ``uncertain`` (raised).

Examples
--------
>>> from exactgrasp.numbers import Rational
>>> x = Ball.lazy(Rational(1, 3))
>>> y = 3 * x - 1                      # exactly zero, but the ball cannot tell
>>> y.sign()                           # re-decided from the exact shadow
0
>>> Ball.float(Rational(1, 3)) * 3 > 0
True
"""
from __future__ import annotations

import math
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

import gmpy2

from ..errors import IncompatibleFieldsError, UncertainPredicateError
from ._dball import U2, TINY, dcmp, dpoly, dq, dquot, dsign
from ._flint import acb, approximate_roots, arb, arb_bounds, arb_from_interval, fmpq, workprec
from .context import active, active_stats
from .exactops import quadratic_roots_exact, ratfun_at_exact

__all__ = ["Ball", "double_ball", "quadratic_root_dballs", "quadratic_root_dballs_of", "quadratic_root_ball", "real_roots_between_doubles", "ratfun_ball_doubles", "count_fallback", "filter_stats", "no_root_between", "rational_quadratic_roots", "enclosure",
           "certain_sign", "poly_sign_filter",
           "ball_real_roots", "ball_quadratic_roots", "ball_sqrt", "ball_ratfun", "enclosures_meet",
           "the_one_meeting"]

_mpq = gmpy2.mpq
_MPQ = type(_mpq(0))
_NA = object()  # "no exact value known yet"


def _fq(x: float):
    """The exact rational value of a finite double (``mpq(x)`` costs ten times as much)."""
    return _mpq(*x.as_integer_ratio())


def count_fallback(kind: str) -> None:
    """Count one predicate re-decided exactly, by filter ``kind``, in the active field's statistics."""
    active_stats().count_fallback(kind)


def filter_stats() -> Dict[str, int]:
    """A copy of the active field's ball counters, with the fallbacks by filter as ``fallback_<kind>``.

    Examples
    --------
    >>> sorted(filter_stats())[:3]
    ['certified', 'fallback', 'fallback_real-roots']
    """
    return active_stats().as_dict()


def _shadows_algebraic() -> bool:
    """Whether the active field keeps exact shadows through irrational constructions."""
    return active().keeps_algebraic_shadow


_ARB_CACHE: Dict[Any, arb] = {}
_SMALL_INTS = {i: arb(i) for i in range(-4, 5)}


def _arb_of(x: Any) -> arb:
    """Enclosure of an exact constant (int, mpq, Quadratic, Algebraic) at 53 bits."""
    t = type(x)
    if t is _MPQ:
        a = _ARB_CACHE.get(x)
        if a is None:
            # The exact numerator divided by the denominator: the same ball as arb(fmpq(x)),
            # without fmpq's gcd (an mpq is already in lowest terms).
            a = arb(int(x.numerator)) / int(x.denominator)
            if len(_ARB_CACHE) < 4096:
                _ARB_CACHE[x] = a
        return a
    if t is int:
        a = _SMALL_INTS.get(x)
        return a if a is not None else arb(x)
    if hasattr(x, "to_arb"):
        return x.to_arb(53)
    lo, hi = x.enclosure(53)
    return arb(fmpq(int(lo.numerator), int(lo.denominator))).union(
        arb(fmpq(int(hi.numerator), int(hi.denominator))))


_NO_DBALL = (0.0, float("inf"))  # cached "this ball has no double ball"


def _dball(x: Any):
    """The double ball (:mod:`._dball`) of a ball or an exact rational, or ``None``."""
    t = type(x)
    if t is Ball:
        got = x.d
        if got is not None:
            return got if got is not _NO_DBALL else None
        v = x.v
        if not v.is_finite():
            x.d = _NO_DBALL
            return None
        m = float(v.mid())
        # float() rounds the arb midpoint and radius to nearest: one ulp each, outward.
        r = float(v.rad()) * (1.0 + U2) + abs(m) * U2 + TINY
        if not r < 1e300 or not abs(m) < 1e300:
            x.d = _NO_DBALL
            return None
        x.d = (m, r)
        return x.d
    if t is _MPQ or t is int:
        return dq(x)
    return None


def double_ball(x: Any):
    """The double ball ``(m, r)`` of a ball or an exact rational (``|x - m| <= r``), or ``None``
    (another exact type, or outside the doubles' safe range): see :mod:`._dball`.

    Examples
    --------
    >>> from exactgrasp.numbers import Rational
    >>> m, r = double_ball(Ball.lazy(Rational(1, 3))); abs(m - 1 / 3) <= r < 1e-15
    True
    """
    return _dball(x)


def _dballs(cs: Sequence[Any]):
    out = []
    for c in cs:
        b = _dball(c)
        if b is None:
            return None
        out.append(b)
    return out


class Ball:
    """An arb enclosure plus (in ``auto`` mode) the recipe for its exact value.

    Build inputs with :meth:`lazy` (exact shadow kept) or :meth:`float` (none).
    Results of arithmetic keep a shadow iff all ball operands have one.

    Examples
    --------
    >>> from exactgrasp.numbers import Rational
    >>> x = Ball.lazy(Rational(2, 3))
    >>> (x * x).exact(), x > Rational(1, 2), x.bounds()[0] <= Rational(2, 3) <= x.bounds()[1]
    (mpq(4,9), True, True)
    """

    __slots__ = ("v", "_x", "_op", "_args", "root", "d")

    def __init__(self, v: arb, x: Any = _NA, op: Any = None, args: Tuple = ()) -> None:
        self.v = v
        self._x = x
        self._op = op
        self._args = args
        #: The double ball of the enclosure (:mod:`._dball`), once computed.
        self.d = None
        #: For a simple root of a polynomial with rational (shadowed) coefficients:
        #: ``(coefficients, lo, hi)``, ``[lo, hi]`` holding exactly that root.
        self.root = None

    # -- construction --------------------------------------------------------------
    @classmethod
    def lazy(cls, x: Any) -> "Ball":
        """A ball for the exact number ``x`` that can fall back to ``x``."""
        return cls(_arb_of(x), x)

    @classmethod
    def float(cls, x: Any) -> "Ball":
        """A ball enclosing ``x`` with no exact shadow (uncertain signs raise)."""
        return cls(_arb_of(x))

    @property
    def has_exact(self) -> bool:
        return self._x is not _NA or self._op is not None

    # -- exact shadow ---------------------------------------------------------------
    def exact(self) -> Any:
        """The exact value (rational, Quadratic or Algebraic), rebuilt from the recipe.

        Raises
        ------
        UncertainPredicateError
            If the ball was built in ``float`` mode (no exact shadow).
        """
        if self._x is not _NA:
            return self._x
        if self._op is None:
            raise UncertainPredicateError("no exact value: this number was computed in float mode",
                                          value=self.v)
        # The recipe replays the exact path's own operations (exactops builds no balls).
        return self._replay()

    def _replay(self) -> Any:
        # Iterative post-order: recipes can be long chains (a contour walk).
        stack: List[Ball] = [self]
        while stack:
            node = stack[-1]
            if node._x is not _NA:
                stack.pop()
                continue
            pending = [a for a in _ball_args(node) if a._x is _NA]
            if pending:
                for a in pending:
                    if a._op is None:
                        raise UncertainPredicateError(
                            "no exact value: this number was computed in float mode", value=a.v)
                stack.extend(pending)
                continue
            node._x = _EVAL[node._op](*[_ex(a) for a in node._args])
            node._args = ()  # the recipe is no longer needed
            stack.pop()
        return self._x

    # -- predicates ----------------------------------------------------------------
    def sign(self) -> int:
        """Sign, certified by the ball or re-decided exactly (see module docstring)."""
        v = self.v
        stats = active_stats()
        if v > 0:
            stats.certified += 1
            return 1
        if v < 0:
            stats.certified += 1
            return -1
        if v.is_zero():
            stats.certified += 1
            return 0
        if not self.has_exact:
            stats.uncertain += 1
            raise UncertainPredicateError("a floating-point sign could not be certified",
                                          value=str(v))
        stats.count_fallback("sign")
        x = self.exact()
        if type(x) is _MPQ or type(x) is int:
            return (x > 0) - (x < 0)
        return int(x.sign())

    def _cmp(self, other: Any) -> int:
        if other is self:
            return 0
        # Disjoint enclosures decide at once (no difference ball is built); against an exact
        # rational, double balls first (making an arb of a fresh rational costs microseconds).
        if type(other) is not Ball:
            ob = _dball(other)
            if ob is not None:
                sb = _dball(self)
                if sb is not None:
                    c = dcmp(sb, ob)
                    if c is not None:
                        active_stats().certified += 1
                        return c
        ov = other.v if type(other) is Ball else _arb_of(other)
        if self.v < ov:
            active_stats().certified += 1
            return -1
        if self.v > ov:
            active_stats().certified += 1
            return 1
        # A root against a rational: decided by exact signs of the root's polynomial at
        # rational points (CGAL's algebraic kernel), no algebraic arithmetic needed -- far
        # cheaper than replaying the root's exact construction (a tie of this kind is met at
        # every grasp: the grasp's own parameter is a root of the contour quartic).
        if self.root is not None and type(other) is not Ball and _rational_shadow(other) is not None:
            count_fallback("root-vs-rational")
            return _root_vs_rational(self.root, _rational_shadow(other))
        d = self - other
        v = d.v
        if (v > 0 or v < 0 or v.is_zero()) or d.has_exact:
            return d.sign()
        if self.root is not None and _rational_shadow(other) is not None:
            count_fallback("root-vs-rational")
            return _root_vs_rational(self.root, _rational_shadow(other))
        if type(other) is Ball and other.root is not None and _rational_shadow(self) is not None:
            count_fallback("root-vs-rational")
            return -_root_vs_rational(other.root, _rational_shadow(self))
        return d.sign()  # raises: uncertain

    def __lt__(self, other):
        return self._cmp(other) < 0

    def __le__(self, other):
        return self._cmp(other) <= 0

    def __gt__(self, other):
        return self._cmp(other) > 0

    def __ge__(self, other):
        return self._cmp(other) >= 0

    def __eq__(self, other):
        if not isinstance(other, (Ball, int, _MPQ)) and not hasattr(other, "enclosure"):
            return NotImplemented
        return self._cmp(other) == 0

    def __ne__(self, other):
        r = self.__eq__(other)
        return r if r is NotImplemented else not r

    __hash__ = None  # type: ignore[assignment]

    def __bool__(self) -> bool:
        return self.sign() != 0

    # -- arithmetic -----------------------------------------------------------------
    def _bin(self, other: Any, op: str, f: Callable[[arb, arb], arb], swap: bool = False) -> "Ball":
        # The hot path of every filtered computation: has_exact is inlined, and a constant
        # operand stays a plain number in the recipe (replay takes it as is).
        keep = self._x is not _NA or self._op is not None
        if type(other) is Ball:
            ov = other.v
            keep = keep and (other._x is not _NA or other._op is not None)
        else:
            ov = _arb_of(other)
        v = f(ov, self.v) if swap else f(self.v, ov)
        if not keep:
            return Ball(v)
        return Ball(v, _NA, op, (other, self) if swap else (self, other))

    def __add__(self, o):
        return self._bin(o, "+", _add)

    def __radd__(self, o):
        return self._bin(o, "+", _add, True)

    def __sub__(self, o):
        return self._bin(o, "-", _sub)

    def __rsub__(self, o):
        return self._bin(o, "-", _sub, True)

    def __mul__(self, o):
        return self._bin(o, "*", _mul)

    def __rmul__(self, o):
        return self._bin(o, "*", _mul, True)

    def __truediv__(self, o):
        return self._bin(o, "/", _div)

    def __rtruediv__(self, o):
        return self._bin(o, "/", _div, True)

    def __neg__(self):
        if not self.has_exact:
            return Ball(-self.v)
        return Ball(-self.v, _NA, "neg", (self,))

    def __pos__(self):
        return self

    def __pow__(self, k: int):
        if not isinstance(k, int) or k < 0:
            return NotImplemented
        out: Any = 1
        for _ in range(k):
            out = self * out
        return out

    def __abs__(self):
        return -self if self.sign() < 0 else self

    # -- conversions -----------------------------------------------------------------
    def __float__(self) -> float:
        return float(self.v.mid())

    def bounds(self) -> Tuple[Any, Any]:
        """Exact rational lower and upper ends of the enclosure.

        A ball can lose its finite enclosure (a division by a ball that contains zero
        although the exact divisor is not zero, at extreme scales); then the ends come
        from the exact shadow, and a float-mode ball raises.

        Raises
        ------
        UncertainPredicateError
            For a float-mode ball without a finite enclosure.
        """
        b = self.finite_bounds()
        if b is None:
            raise UncertainPredicateError("no finite enclosure: this number was computed in float mode",
                                          value=str(self.v))
        return b

    def finite_bounds(self) -> Optional[Tuple[Any, Any]]:
        """:meth:`bounds`, or ``None`` (never an exception) when there are no finite ends.

        Examples
        --------
        >>> from exactgrasp.numbers import Rational
        >>> lo, hi = Ball.lazy(Rational(1, 3)).finite_bounds()
        >>> lo < Rational(1, 3) < hi
        True
        >>> y = Ball.float(Rational(1, 3))
        >>> (1 / (y - y)).finite_bounds() is None
        True
        """
        if self.v.is_finite():
            return arb_bounds(self.v)
        if not self.has_exact:
            return None
        x = self.exact()
        if type(x) is _MPQ or type(x) is int:
            return _mpq(x), _mpq(x)
        return x.enclosure(53)

    def to_decimal(self, digits: int = 15) -> str:
        return self.v.mid().str(min(digits, 16), radius=False)

    def __repr__(self) -> str:
        tag = "" if self.has_exact else ", float"
        return f"Ball({self.v.str(17)}{tag})"

    def __reduce__(self):
        # Results cross process boundaries (pools, distributed workers).  A ball with an
        # exact shadow travels as its exact value; a float ball as its rational bounds
        # (rebuilt outward, so it still encloses the number), with its isolating data.
        if self.has_exact:
            return (_lazy_ball, (self.exact(), self.root))
        lo, hi = self.bounds()
        return (_float_ball, (lo, hi, self.root))


def _lazy_ball(x: Any, root: Any) -> "Ball":
    b = Ball.lazy(x)
    b.root = root
    return b


def _float_ball(lo: Any, hi: Any, root: Any) -> "Ball":
    with workprec(53):
        b = Ball(arb_from_interval(lo, hi))
    b.root = root
    return b


def _rational_shadow(x: Any):
    if type(x) is int or type(x) is _MPQ:
        return _mpq(x)
    if type(x) is Ball and x.has_exact and x.root is None:
        try:
            e = x.exact()
        except UncertainPredicateError:
            return None
        if type(e) is _MPQ or type(e) is int:
            return _mpq(e)
    return None


def _psign(cs: Sequence[Any], q) -> int:
    acc = _mpq(0)
    for c in reversed(cs):
        acc = acc * q + c
    return (acc > 0) - (acc < 0)


def _root_vs_rational(root: Tuple, q) -> int:
    """Sign of ``(the root) - q`` for a simple root isolated in ``[lo, hi]``."""
    coeffs, lo, hi = root
    if q < lo:
        return 1
    if q > hi:
        return -1
    cs = [_exact_of(c) for c in coeffs]
    s = _psign(cs, q)
    if s == 0:
        return 0
    s_lo = _psign(cs, lo)
    if s_lo == 0:
        return -1  # the root is lo itself, below q
    return -1 if s_lo * s < 0 else 1


def _add(a, b):
    return a + b


def _sub(a, b):
    return a - b


def _mul(a, b):
    return a * b


def _div(a, b):
    return a / b


def _ex(a: Any) -> Any:
    return a._x if type(a) is Ball else (
        [_ex(c) for c in a] if type(a) is list else a)


def _ball_args(node: Ball) -> List[Ball]:
    out = []
    for a in node._args:
        if type(a) is Ball:
            out.append(a)
        elif type(a) is list:
            out.extend(c for c in a if type(c) is Ball)
    return out


def _eval_ratfun(num, den, x):
    return ratfun_at_exact(num, den, x)


def _eval_qroot(coeffs, index):
    return quadratic_roots_exact(coeffs)[index][0]


def _eval_root(coeffs, lo, hi):
    from .algebraic import real_roots_in

    roots = real_roots_in(coeffs, lo, hi, closed=True)
    if len(roots) != 1:  # impossible: the isolation was certified for every coefficient vector
        raise AssertionError(f"isolating interval holds {len(roots)} exact roots")
    r = roots[0]
    return r.as_rational() if r.is_rational else r


def _eval_sqrt(q):
    from .algebraic import Algebraic
    from .quadratic import Quadratic

    # The engine takes square roots of rationals only (some computed as a
    # rational-valued quadratic or algebraic number).
    if isinstance(q, Quadratic) and q.is_rational:
        q = q.a
    elif isinstance(q, Algebraic) and q.is_rational:
        q = q.as_rational()
    r = Quadratic.sqrt(q)
    return r.a if r.is_rational else r


def _mixed(f: Callable) -> Callable:
    """``f`` on exact values; two quadratic fields meet in the algebraic numbers (as in ``compare``)."""

    def g(a, b):
        try:
            return f(a, b)
        except IncompatibleFieldsError:
            return f(_as_algebraic(a), _as_algebraic(b))

    return g


def _as_algebraic(x):
    from .algebraic import Algebraic

    if isinstance(x, Algebraic):
        return x
    if hasattr(x, "to_algebraic"):
        return x.to_algebraic()
    return Algebraic.from_rational(x)


_EVAL: Dict[str, Callable] = {
    "+": _mixed(lambda a, b: a + b),
    "-": _mixed(lambda a, b: a - b),
    "*": _mixed(lambda a, b: a * b),
    "/": _mixed(lambda a, b: a / b),
    "neg": lambda a: -a,
    "ratfun": _eval_ratfun,
    "qroot": _eval_qroot,
    "root": _eval_root,
    "sqrt": _eval_sqrt,
}


# ----------------------------------------------------------------------------- functions
def _lift(x: Any, like: Sequence[Any]) -> Any:
    """``x`` as a Ball that keeps a shadow iff every ball in ``like`` does."""
    if type(x) is Ball:
        return x
    if all(b.has_exact for b in like if type(b) is Ball):
        return Ball.lazy(x)
    return Ball.float(x)


def enclosure(x: Any) -> arb:
    """The 53-bit arb enclosure of an engine number (a ball's own, or of an exact value).

    Examples
    --------
    >>> from exactgrasp.numbers import Rational
    >>> enclosure(Rational(1, 3)).contains(arb(1) / 3), enclosure(Ball.lazy(Rational(2))) > 1
    (True, True)
    """
    return x.v if type(x) is Ball else _arb_of(x)


def certain_sign(v: arb) -> Optional[int]:
    """The sign of every number in the ball ``v`` when the ball decides it (counted as
    certified in the active statistics), else ``None``.

    Examples
    --------
    >>> certain_sign(arb(1) / 3), certain_sign(arb(0, 1)) is None
    (1, True)
    """
    if v > 0:
        active_stats().certified += 1
        return 1
    if v < 0:
        active_stats().certified += 1
        return -1
    return None


def poly_sign_filter(coeffs: Sequence[Any], x: "Ball") -> Optional[int]:
    """The sign of the polynomial at the ball ``x`` by interval Horner evaluation, when the
    enclosure decides it (no ball or recipe is built); ``None`` otherwise.

    Examples
    --------
    >>> from exactgrasp.numbers import Rational
    >>> r = ball_sqrt(Rational(2))
    >>> poly_sign_filter([-1, 0, 1], r), poly_sign_filter([-2, 0, 1], r) is None   # x^2 - 1, x^2 - 2
    (1, True)
    """
    xb = _dball(x)
    if xb is not None and coeffs:
        cs = _dballs(coeffs)
        if cs is not None:
            sgn = dsign(*dpoly(cs, xb[0], xb[1]))
            if sgn is not None:
                active_stats().certified += 1
                return sgn
    acc = None
    xv = x.v
    for c in reversed(coeffs):
        cv = c.v if type(c) is Ball else _arb_of(c)
        acc = cv if acc is None else acc * xv + cv
    if acc is None:
        return None
    return certain_sign(acc)


def enclosures_meet(x: Any, y: Any) -> bool:
    """Whether the enclosures of two engine numbers (balls or exact) intersect."""
    vx = x.v if type(x) is Ball else _arb_of(x)
    vy = y.v if type(y) is Ball else _arb_of(y)
    return bool(vx.overlaps(vy))


def no_root_between(coeffs: Sequence[Any], lo: Any, hi: Any) -> bool:
    """Whether the polynomial certainly has no root in the closed interval ``[lo, hi]``.

    A filter, never a decision by itself: interval Horner evaluation over the hull of
    the two ends' enclosures; ``True`` only when that enclosure excludes zero (then no
    root lies in ``[lo, hi]``, whatever the exact ends are).  ``False`` means "not
    decided here": the caller isolates the roots.

    Examples
    --------
    >>> from exactgrasp.numbers import Rational
    >>> no_root_between([-2, 0, 1], Rational(0), Rational(1)), no_root_between([-2, 0, 1], Rational(1), Rational(2))
    (True, False)
    """
    if _no_root_doubles(coeffs, lo, hi):
        return True
    a = lo.v if type(lo) is Ball else _arb_of(lo)
    b = hi.v if type(hi) is Ball else _arb_of(hi)
    v = _horner(_arbs(coeffs), a.union(b))
    return bool(v > 0 or v < 0)


def _no_root_doubles(coeffs: Sequence[Any], lo: Any, hi: Any, pieces: int = 8) -> bool:
    """:func:`no_root_between` in double balls: the hull of the ends' balls, then (the interval
    evaluation overestimates on long intervals) the hull cut into ``pieces`` equal parts, each
    evaluated on a ball holding it."""
    cs = _dballs(coeffs)
    a, b = _dball(lo), _dball(hi)
    if cs is None or a is None or b is None or not coeffs:
        return False
    left = min(a[0] - a[1], b[0] - b[1])
    right = max(a[0] + a[1], b[0] + b[1])
    # left and right are within one rounding of the hull's ends: widen by that.
    pad = 2 * max(abs(left), abs(right)) * U2 + TINY
    left, right = left - pad, right + pad
    m = 0.5 * (left + right)
    r = (0.5 * (right - left) + abs(m) * U2 + TINY) * 1.0000001
    if dsign(*dpoly(cs, m, r)) is not None:
        return True
    if not (r < 1e300):
        return False
    step = (right - left) / pieces
    for i in range(pieces):
        pm = left + (i + 0.5) * step
        # Each part's ball covers its computed ends with a margin for their rounding.
        pr = (0.5 * step + 4 * (abs(left) + abs(right)) * U2 + TINY) * 1.0000001
        if dsign(*dpoly(cs, pm, pr)) is None:
            return False
    return True


def the_one_meeting(candidates: Sequence[Any], x: Any) -> Optional[int]:
    """Index of the only candidate whose enclosure meets ``x``; ``None`` if none or several.

    For a fact known by construction -- ``x`` *is* one of ``candidates`` (a contour
    point is a piece end, an entry parameter is a root of the exit polynomial) -- the
    unique candidate meeting ``x`` is the one equal to it: a certified decision where
    the equality itself is undecidable on intervals.

    Examples
    --------
    >>> from exactgrasp.numbers import Rational
    >>> r = ball_sqrt(Rational(2))
    >>> the_one_meeting([Rational(1), r, Rational(2)], ball_sqrt(Rational(8)) / 2)
    1
    """
    hits = [i for i, c in enumerate(candidates) if enclosures_meet(c, x)]
    return hits[0] if len(hits) == 1 else None


def _arbs(coeffs: Sequence[Any]) -> List[arb]:
    return [c.v if type(c) is Ball else _arb_of(c) for c in coeffs]


def _keeps(items: Sequence[Any]) -> bool:
    return all(c.has_exact for c in items if type(c) is Ball)


def _keeps_algebraic(items: Sequence[Any]) -> bool:
    return _shadows_algebraic() and _keeps(items)


def _horner(cs: Sequence[arb], x):
    acc = arb(0) if not isinstance(x, acb) else acb(0)
    for c in reversed(cs):
        acc = acc * x + c
    return acc


def ball_ratfun(num: Sequence[Any], den: Sequence[Any], x: Ball) -> Ball:
    """``num(x) / den(x)`` for a ball ``x``: one enclosure, one exact recipe.

    Examples
    --------
    >>> from exactgrasp.numbers import Rational
    >>> y = ball_ratfun([1, 0, 1], [0, 1], Ball.lazy(Rational(1, 3)))   # (1 + x^2) / x
    >>> y.exact()
    mpq(10,3)
    """
    v = None
    xb = _dball(x)
    if xb is not None:
        ncs, dcs = _dballs(num), _dballs(den)
        if ncs is not None and dcs is not None:
            q = dquot(dpoly(ncs, xb[0], xb[1]), dpoly(dcs, xb[0], xb[1]))
            if q is not None:
                v = arb(q[0], q[1])
    if v is None:
        v = _horner(_arbs(num), x.v) / _horner(_arbs(den), x.v)
    items = list(num) + list(den) + [x]
    if not _keeps(items):
        return Ball(v)
    return Ball(v, _NA, "ratfun", (list(num), list(den), x))


def ratfun_ball_doubles(num: List[Any], den: List[Any], dnum, dden, x: "Ball", den_at=None) -> Optional["Ball"]:
    """:func:`ball_ratfun` for exact rational coefficient lists whose double balls ``dnum``,
    ``dden`` the caller keeps (the same ball kind and recipe), or ``None`` when the double
    evaluation cannot bound the denominator away from zero (the caller takes
    :func:`ball_ratfun`).  ``den_at``: ``dpoly(dden, *double_ball(x))`` when the caller has it
    (two rational functions with one denominator).

    Examples
    --------
    >>> from exactgrasp.numbers import Rational
    >>> from exactgrasp.numbers._dball import dpolys
    >>> num, den = [Rational(1), 0, Rational(1)], [0, Rational(1)]          # (1 + x^2) / x
    >>> y = ratfun_ball_doubles(num, den, dpolys(num), dpolys(den), Ball.lazy(Rational(1, 3)))
    >>> y.exact(), abs(y.d[0] - 10 / 3) <= y.d[1]
    (mpq(10,3), True)
    """
    xb = _dball(x)
    if xb is None:
        return None
    q = dquot(dpoly(dnum, xb[0], xb[1]), dpoly(dden, xb[0], xb[1]) if den_at is None else den_at)
    if q is None:
        return None
    v = arb(q[0], q[1])
    b = Ball(v, _NA, "ratfun", (num, den, x)) if (x._x is not _NA or x._op is not None) else Ball(v)
    b.d = q
    return b


def ball_sqrt(q: Any) -> Ball:
    """``sqrt(q)`` for ``q >= 0`` (decided); ``q`` a ball or an exact rational.

    Examples
    --------
    >>> from exactgrasp.numbers import Rational
    >>> r = ball_sqrt(Rational(2)); r.exact().to_text(), (r * r - 2).sign()
    ('root([-2, 0, 1], [7/5, 10/7])', 0)
    """
    qb = q if type(q) is Ball else None
    v = (qb.v if qb is not None else _arb_of(q)).sqrt()
    if not _keeps_algebraic([q]):
        return Ball(v)
    return Ball(v, _NA, "sqrt", (q,))


def ball_quadratic_roots(q: Sequence[Any]) -> List[Tuple[Any, int]]:
    """Real roots with multiplicities of a trimmed polynomial of degree 1 or 2 with ball coefficients.

    Mirrors :func:`exactgrasp.numbers.kernel.quadratic_roots`; the signs of the
    discriminant and of the leading coefficient are filtered predicates.

    Examples
    --------
    >>> from exactgrasp.numbers import Rational
    >>> [(round(float(r), 9), m) for r, m in ball_quadratic_roots([Ball.lazy(Rational(c)) for c in (-1, 0, 2)])]
    [(-0.707106781, 1), (0.707106781, 1)]
    """
    if len(q) == 2:
        return [(-_lift(q[0], q) / q[1], 1)]
    c, b, a = q
    disc = _lift(b * b - 4 * a * c, q)
    s = disc.sign()
    if s < 0:
        return []
    if s == 0:
        return [(-b / (2 * a), 2)]
    if not disc.v > 0:
        # Only the exact fallback saw disc > 0: enclose the exact roots.
        roots = _eval_qroot_exact(q)
        if not _shadows_algebraic():
            return [(Ball(_arb_of(r)), 1) for r in roots]
        return [(Ball(_arb_of(r), r), 1) for r in roots]
    av, bv = _arbs([a, b])
    return _quadratic_root_balls(list(q), av, bv, disc.v.sqrt(), _lift(a, q).sign() > 0,
                                 _keeps_algebraic(q), _keeps(q))


def _quadratic_root_balls(cs: List[Any], av: arb, bv: arb, sq: arb, a_positive: bool, shadow: bool,
                          isolate: bool) -> List[Tuple["Ball", int]]:
    """The two simple roots ``(-b -+ sqrt(disc)) / 2a``, lower first, as balls.

    ``shadow``: with the recipe ``qroot`` on the coefficients ``cs``; ``isolate``: record
    the isolating data (coefficients and the ball's rational ends) when the balls are disjoint.
    """
    r_minus = (-bv - sq) / (2 * av)
    r_plus = (-bv + sq) / (2 * av)
    lo, hi = (r_minus, r_plus) if a_positive else (r_plus, r_minus)
    if not shadow:
        out = [Ball(lo), Ball(hi)]
    else:
        out = [Ball(lo, _NA, "qroot", (cs, 0)), Ball(hi, _NA, "qroot", (cs, 1))]
    if isolate and not lo.overlaps(hi):
        for x in out:
            x.root = (cs,) + arb_bounds(x.v)
    return [(out[0], 1), (out[1], 1)]


def quadratic_root_dballs(c: Any, b: Any, a: Any, disc: Any):
    """Double balls of the two roots of ``a x^2 + b x + c`` (exact rationals, ``disc = b^2 - 4ac > 0``
    exact), lower root first, or ``None`` outside the doubles' safe range.

    The root without cancellation is ``(-b - sign(b) sqrt(disc)) / 2a``, the other ``c / (a r)``
    (Vieta): each a handful of correctly rounded operations on inputs within one ulp, so a
    relative radius of ``2^-47`` bounds both (the first-order error is below ``16`` ulps).

    Examples
    --------
    >>> from exactgrasp.numbers import Rational
    >>> (m0, r0), (m1, r1) = quadratic_root_dballs(Rational(-2), Rational(0), Rational(1), Rational(8))
    >>> abs(m1 - 2 ** 0.5) <= r1 and m0 < 0 < m1
    True
    """
    return quadratic_root_dballs_of(dq(a), dq(b), dq(c), dq(disc))


def quadratic_root_dballs_of(fa, fb, fc, fd):
    """:func:`quadratic_root_dballs` from the double balls ``dq(a), dq(b), dq(c), dq(disc)`` of
    the exact coefficients and discriminant (``None`` entries: no double ball), which a caller
    that converts them once passes in; only their midpoints enter (each is the exact value
    within one ulp), so the result is the same.

    Examples
    --------
    >>> from exactgrasp.numbers import Rational
    >>> from exactgrasp.numbers._dball import dq
    >>> quadratic_root_dballs_of(*(dq(Rational(x)) for x in (1, 0, -2, 8))) == \\
    ...     quadratic_root_dballs(Rational(-2), Rational(0), Rational(1), Rational(8))
    True
    """
    if fa is None or fb is None or fc is None or fd is None or fa[0] == 0.0 or fc[0] == 0.0:
        return None
    am, bm, cm = fa[0], fb[0], fc[0]
    sq = math.sqrt(fd[0])
    r1 = (-bm - sq) / (2.0 * am) if bm >= 0.0 else (-bm + sq) / (2.0 * am)
    if r1 == 0.0 or not math.isfinite(r1):
        return None
    r2 = cm / (am * r1)
    if not math.isfinite(r2) or r2 == 0.0:
        return None
    e1, e2 = abs(r1) * _ROOT_REL + TINY, abs(r2) * _ROOT_REL + TINY
    return ((r1, e1), (r2, e2)) if r1 < r2 else ((r2, e2), (r1, e1))


_ROOT_REL = 2.0 ** -47


def quadratic_root_ball(cs: List[Any], index: int, db: Tuple[float, float], isolated: bool) -> "Ball":
    """Root ``index`` (0 lower, 1 upper) of the rational quadratic ``cs`` as a ball from its double
    ball ``db``: the same recipe as :func:`rational_quadratic_roots` (``qroot`` on ``cs``, in a
    field that keeps shadows), with isolating data ``[m - 2r, m + 2r]`` when ``isolated`` (the
    caller has certified that the other root lies outside that interval).

    Examples
    --------
    >>> from exactgrasp.numbers import Rational
    >>> cs = [Rational(-2), Rational(0), Rational(1)]
    >>> lo, hi = quadratic_root_dballs(*cs, Rational(8))
    >>> x = quadratic_root_ball(cs, 1, hi, True)
    >>> x.exact().to_text(), x > Rational(7, 5)
    ('root([-2, 0, 1], [7/5, 10/7])', True)
    """
    m, r = db
    b = Ball(arb(m, r), _NA, "qroot", (cs, index)) if _shadows_algebraic() else Ball(arb(m, r))
    b.d = db
    if isolated:
        # 2r exceeds the rounding of m -+ 2r by far: the exact interval holds [m - r, m + r].
        b.root = (cs, _fq(m - 2 * r), _fq(m + 2 * r))
    return b


def rational_quadratic_roots(c: Any, b: Any, a: Any, disc: Any) -> List[Tuple["Ball", int]]:
    """The two roots of ``a x^2 + b x + c`` (rational, ``disc = b^2 - 4ac > 0`` exact, not a square).

    The same balls as :func:`ball_quadratic_roots` on lazy coefficients (lower root first,
    recipe ``qroot`` on the exact coefficients, isolating data when the balls are disjoint),
    without building balls for the coefficients: the discriminant's sign and the order of
    the roots are already known exactly.

    Examples
    --------
    >>> from exactgrasp.numbers import Rational
    >>> lo, hi = rational_quadratic_roots(Rational(-2), Rational(0), Rational(1), Rational(8))
    >>> round(float(lo[0]), 9), round(float(hi[0]), 9), hi[0].exact().to_text()
    (-1.414213562, 1.414213562, 'root([-2, 0, 1], [7/5, 10/7])')
    """
    return _quadratic_root_balls([c, b, a], _arb_of(a), _arb_of(b), _arb_of(disc).sqrt(), a > 0,
                                 _shadows_algebraic(), True)


def _eval_qroot_exact(q):
    return [r for r, _ in quadratic_roots_exact([_exact_of(c) for c in q])]


def _exact_of(c: Any) -> Any:
    return c.exact() if type(c) is Ball else c


def dball_hull(a, b):
    """The double interval holding both double balls ``a`` and ``b``, padded by the rounding of
    its own ends (``(left, right)``), or ``None`` when it is not finite."""
    left = min(a[0] - a[1], b[0] - b[1])
    right = max(a[0] + a[1], b[0] + b[1])
    pad = 2 * max(abs(left), abs(right)) * U2 + TINY
    left, right = left - pad, right + pad
    if not (math.isfinite(left) and math.isfinite(right)):
        return None
    return left, right


def real_roots_between_doubles(coeffs: Sequence[Any], lo: Any, hi: Any, dcs=None) -> Optional[List[Ball]]:
    """The real roots strictly between ``lo < hi`` of a polynomial with exact rational
    coefficients, ascending, isolated in double balls -- or ``None`` when that is not decided.

    The hull of the ends' double balls is bisected: a part where the polynomial's enclosure
    excludes zero holds no root; a part where the derivative's excludes zero is monotone, and
    the certain signs at its two ends (exact doubles) say whether it holds one simple root.
    A root so isolated must lie certainly above ``lo`` and below ``hi`` (or certainly outside,
    then it is skipped).  Each root is a ball with the recipe of :func:`ball_real_roots`
    (``root`` on the exact coefficients and its isolating interval, which holds exactly one
    root of the exact polynomial), so its exact value is the same number.  Multiple roots,
    roots at the ends and too many parts give ``None``: the caller isolates exactly.

    ``dcs``: the double balls (:func:`~exactgrasp.numbers._dball.dq`) of the trimmed coefficients
    and of the derivative's (``(k m, k r + |k m| 2^-52)``, as computed here, or ``None``: computed
    when needed), when the caller keeps them; used only when no end is divided out.

    Examples
    --------
    >>> from exactgrasp.numbers import Rational
    >>> [round(float(r), 12) for r in real_roots_between_doubles([Rational(-2), 0, 1], Rational(0), Rational(3))]
    [1.414213562373]
    >>> real_roots_between_doubles([Rational(-2), 0, 1], Rational(2), Rational(3))
    []
    """
    cs = [c for c in coeffs]
    while cs and cs[-1] == 0:
        cs.pop()
    if len(cs) <= 1 or not all(type(c) is _MPQ or type(c) is int for c in cs):
        return None
    work = cs
    for end in (lo, hi):
        # An exact rational end that is a root (the walk starts at the grasp, a stationary
        # point): divided out exactly, the other roots are isolated away from it.
        if (type(end) is _MPQ or type(end) is int) and len(work) > 1 and _psign(work, end) == 0:
            work = _deflate(work, _mpq(end))
    if len(work) <= 1:
        return [] if work and work[0] != 0 else None
    if dcs is not None and work is cs:
        dc, dd = dcs
    else:
        dc, dd = _dballs(work), None
    a, b = _dball(lo), _dball(hi)
    if dc is None or a is None or b is None:
        return None
    hull = dball_hull(a, b)
    if hull is None:
        return None
    left, right = hull
    found: List[Tuple[float, float]] = []
    todo = [(left, right)]
    budget = 64
    while todo:
        budget -= 1
        if budget < 0:
            return None
        pl, pr = todo.pop()
        m = 0.5 * (pl + pr)
        r = (0.5 * (pr - pl) + 2 * max(abs(pl), abs(pr)) * U2 + TINY) * 1.0000001
        if dsign(*dpoly(dc, m, r)) is not None:
            continue
        split = True
        if dd is None:
            dd = _dderiv(dc)  # only where the polynomial's own enclosure meets zero
        if dsign(*dpoly(dd, m, r)) is not None:
            sl, sr = dsign(*dpoly(dc, pl, 0.0)), dsign(*dpoly(dc, pr, 0.0))
            if sl is not None and sr is not None:
                split = False
                if sl != sr:
                    found.append(_tighten(dc, pl, pr, sl))
        if split:
            if m <= pl or m >= pr:
                return None
            todo.append((m, pr))
            todo.append((pl, m))  # popped first: the parts go in ascending order
    out = []
    keep = _shadows_algebraic()
    for pl, pr in found:
        rb = (0.5 * (pl + pr), (0.5 * (pr - pl) + 2 * max(abs(pl), abs(pr)) * U2 + TINY) * 1.0000001)
        above, below = dcmp(rb, a), dcmp(rb, b)
        if above is None or below is None:
            return None
        if above <= 0 or below >= 0:
            continue  # certainly not strictly between the ends
        ql, qr = _fq(pl), _fq(pr)
        v = arb(rb[0], rb[1])
        x = Ball(v, _NA, "root", (list(cs), ql, qr)) if keep else Ball(v)
        x.root = (list(cs), ql, qr)
        x.d = rb
        out.append(x)
    active_stats().certified += 1
    return out


def _dderiv(dc):
    """Double balls of the derivative's coefficients from the polynomial's (``k m`` rounds once)."""
    return [(k * m, k * r + abs(k * m) * U2) for k, (m, r) in enumerate(dc)][1:]


def _deflate(cs: List[Any], x: Any) -> List[Any]:
    """``p(t) / (t - x)`` for a root ``x`` of ``p`` (synthetic division, exact)."""
    out = [cs[-1]]
    for c in reversed(cs[1:-1]):
        out.append(c + x * out[-1])
    return out[::-1]


def _tighten(dc, pl: float, pr: float, sl: int) -> Tuple[float, float]:
    """A narrow part of the monotone ``[pl, pr]`` (sign ``sl`` at ``pl``, the opposite at ``pr``)
    that still brackets the root: Newton's method on the midpoints proposes, certain signs at
    the new ends decide (else ``[pl, pr]`` is kept)."""
    cm = [m for m, _ in dc]
    dm = [k * cm[k] for k in range(1, len(cm))]
    x = 0.5 * (pl + pr)
    for _ in range(8):
        f = fp = 0.0
        for c in reversed(cm):
            f = f * x + c
        for c in reversed(dm):
            fp = fp * x + c
        if fp == 0.0 or not math.isfinite(f / fp):
            break
        nx = x - f / fp
        if not pl < nx < pr:
            break
        if nx == x:
            break
        x = nx
    for rel in (2.0 ** -44, 2.0 ** -30):
        h = abs(x) * rel + TINY
        a, b = x - h, x + h
        if pl < a < b < pr and dsign(*dpoly(dc, a, 0.0)) == sl and dsign(*dpoly(dc, b, 0.0)) == -sl:
            return a, b
    return pl, pr


def ball_real_roots(coeffs: Sequence[Any]) -> List[Ball]:
    """Certified real roots (ascending) of a polynomial with ball coefficients.

    Each approximate root ``z_i`` (Arb's root finder on the midpoint polynomial,
    :func:`~exactgrasp.numbers._flint.approximate_roots`) gets the Weierstrass inclusion disc
    of radius ``n |p(z_i) / (a_n prod_{j != i} (z_i - z_j))|``, evaluated in
    complex ball arithmetic over the whole coefficient box; if the discs are
    pairwise disjoint each holds exactly one root of every polynomial in the
    box (Braess-Hadeler inclusion theorem), and a disc centred on the real
    axis holds a real root (the roots of a real polynomial come in conjugate
    pairs).  When that cannot be certified the roots are re-decided exactly
    (auto) or the call raises :class:`UncertainPredicateError` (float).
    Near-real approximations are snapped onto the axis before the test.

    Examples
    --------
    >>> from exactgrasp.numbers import Rational
    >>> [round(float(r), 12) for r in ball_real_roots([Ball.float(Rational(-2)), 0, 1])]
    [-1.414213562373, 1.414213562373]
    """
    cs = list(coeffs)
    while cs and type(cs[-1]) is not Ball and cs[-1] == 0:
        cs.pop()
    n = len(cs) - 1
    if n <= 0:
        return []
    if n == 1:
        return [-_lift(cs[0], cs) / cs[1]]
    av = _arbs(cs)
    lead = av[-1]
    reals = None
    mids = _scaled_mids(av) if (lead > 0 or lead < 0) else None
    if mids is not None:
        z = approximate_roots(mids)
        if z is not None and len(z) == n and all(math.isfinite(w.real) and math.isfinite(w.imag) for w in z):
            centres = [complex(w.real, 0.0) if abs(w.imag) <= 1e-7 * (1 + abs(w)) else complex(w)
                       for w in z]
            radii = _inclusion_radii(av, centres, n)
            if radii is not None:
                reals = _real_discs(centres, radii)
    if reals is None:
        return _exact_real_roots(cs)
    active_stats().certified += 1
    keep = _keeps_algebraic(cs)
    out = []
    rational = _keeps(cs)
    for c, r in sorted(reals):
        v = arb(c, r)
        lo, hi = arb_bounds(v)
        b = Ball(v, _NA, "root", (list(cs), lo, hi)) if keep else Ball(v)
        if rational:
            b.root = (list(cs), lo, hi)
        out.append(b)
    return out


def _scaled_mids(av: List[arb]) -> Optional[List[float]]:
    """The coefficients' midpoints as doubles, all divided by one power of two so that the
    largest is about 1: the roots do not change, and no double overflows or underflows at
    any scale of the input (a part 1e150 across has quartic coefficients near 1e600).
    ``None`` when a midpoint is not finite."""
    parts = []
    for a in av:
        m = a.mid()
        if not m.is_finite():
            return None
        if m.is_zero():
            parts.append((0, 0))
            continue
        man, exp = m.man_exp()
        parts.append((int(man), int(exp)))
    top = max((e + abs(m).bit_length() for m, e in parts if m), default=0)
    # A 53-bit mantissa converts exactly; ldexp rounds only what underflows (far below 1).
    return [math.ldexp(float(m), e - top) if m else 0.0 for m, e in parts]


def _real_discs(centres: List[complex], radii: List[float]):
    """The real discs ``(centre, radius)`` if all discs are disjoint and each is decidedly real or not."""
    n = len(centres)
    for i in range(n):
        for j in range(i + 1, n):
            if abs(centres[i] - centres[j]) <= (radii[i] + radii[j]) * (1 + 2.0 ** -40):
                return None
    out = []
    for c, r in zip(centres, radii):
        if c.imag == 0.0:
            out.append((c.real, r))
        elif abs(c.imag) <= r * (1 + 2.0 ** -40):
            return None
    return out


def _inclusion_radii(av: List[arb], centres: List[complex], n: int):
    lead = av[-1]
    radii = []
    with workprec(53):
        for i, zi in enumerate(centres):
            den = acb(1)
            for j, zj in enumerate(centres):
                if j != i:
                    den *= acb(zi.real, zi.imag) - acb(zj.real, zj.imag)
            val = _horner(av, acb(zi.real, zi.imag)) / (lead * den)
            r = abs(val) * n
            if not r.is_finite():
                return None
            # Round the radius up past the double conversion.
            radii.append(float(r.upper()) * (1 + 2.0 ** -40) + 5e-324)
    return radii


def _exact_real_roots(cs: List[Any]) -> List[Ball]:
    if not _keeps_algebraic(cs):
        active_stats().uncertain += 1
        raise UncertainPredicateError("real roots of a float polynomial could not be certified",
                                      coefficients=[str(_arbs([c])[0]) for c in cs])
    count_fallback("real-roots")
    from .algebraic import real_roots

    out = []
    for r in real_roots([_exact_of(c) for c in cs]):
        x = r.as_rational() if r.is_rational else r
        out.append(Ball(_arb_of(x), x))
    return out


