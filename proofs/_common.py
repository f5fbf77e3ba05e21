"""Shared first-principles machinery for the ``proofs/`` derivations (not a test module).

Everything here is written from the mechanics of the paper (sections II, III,
V), *not* from the engine:

* a configuration of the part is a rigid motion ``x -> R(theta) x + d``;
* a point finger fixed at ``x_i`` (world) touching edge ``e`` of the part at
  the body point ``P + u V`` means ``R(theta) (P + u V) + d = x_i``;
* the potential is the height of the centre of mass, ``e . (R(theta) b + d)``
  with ``e = (0, 1)``.

The helpers solve these constraints with sympy, exactly, and convert the
engine's numbers (``gmpy2.mpq``) to sympy numbers so that engine output and
first-principles expressions can be compared as polynomial / rational-function
identities.  Floats never appear.
"""
from __future__ import annotations

import functools
import importlib.util
import random
import sys
from pathlib import Path
from typing import Any, Dict, List, Sequence, Tuple

if importlib.util.find_spec("exactgrasp") is None:  # plain ``pytest`` run from elsewhere
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import sympy as sp  # noqa: E402

T = sp.Symbol("t", real=True)          # half-angle chart parameter t = tan(phi/2)
THETA = sp.Symbol("theta", real=True)  # part orientation
E_UP = (sp.Integer(0), sp.Integer(1))  # upward direction e


# --------------------------------------------------------------------------- numbers
def S(x: Any) -> sp.Expr:
    """An engine scalar (int, ``gmpy2.mpq``, sympy) as an exact sympy number/expression."""
    if isinstance(x, sp.Basic):
        return x
    if isinstance(x, int):
        return sp.Integer(x)
    if hasattr(x, "numerator") and hasattr(x, "denominator"):
        return sp.Rational(int(x.numerator), int(x.denominator))
    raise TypeError(f"not an exact scalar: {x!r} ({type(x).__name__})")


def Sv(v: Sequence) -> Tuple[sp.Expr, sp.Expr]:
    return (S(v[0]), S(v[1]))


def mpq(x: Any):
    """A sympy Rational (or int) as the engine's rational type."""
    from exactgrasp.numbers import Rational

    x = sp.Rational(x)
    return Rational(int(x.p), int(x.q))


def mpqv(v: Sequence):
    return (mpq(v[0]), mpq(v[1]))


def poly(coeffs: Sequence, t: sp.Symbol = T) -> sp.Expr:
    """The engine's coefficient list (low -> high degree) as a sympy expression in ``t``."""
    return sp.Add(*[S(c) * t ** i for i, c in enumerate(coeffs)])


def is_zero(expr: Any) -> bool:
    """Exact zero test of a rational function (numerator of the normal form)."""
    num, _den = sp.fraction(sp.together(sp.sympify(expr)))
    return sp.expand(num) == 0


def same(a: Any, b: Any) -> bool:
    return is_zero(sp.sympify(a) - sp.sympify(b))


def degree_in(expr: Any, x: sp.Symbol) -> int:
    e = sp.expand(expr)
    return -1 if e == 0 else sp.Poly(e, x).degree()


# --------------------------------------------------------------------------- vectors
def cross(a: Sequence, b: Sequence):
    return a[0] * b[1] - a[1] * b[0]


def dot(a: Sequence, b: Sequence):
    return a[0] * b[0] + a[1] * b[1]


def sub(a: Sequence, b: Sequence):
    return (a[0] - b[0], a[1] - b[1])


def add(a: Sequence, b: Sequence):
    return (a[0] + b[0], a[1] + b[1])


def scale(k, a: Sequence):
    return (k * a[0], k * a[1])


def rot90(a: Sequence):
    """``(-a_y, a_x)``: inward normal of a counter-clockwise edge vector."""
    return (-a[1], a[0])


def rot_apply(c, s, v: Sequence):
    """``R v`` with ``R = [[c, -s], [s, c]]``."""
    return (c * v[0] - s * v[1], s * v[0] + c * v[1])


def rot_apply_T(c, s, v: Sequence):
    """``R^T v``."""
    return (c * v[0] + s * v[1], -s * v[0] + c * v[1])


def symbols_vec(name: str, **kw) -> Tuple[sp.Symbol, sp.Symbol]:
    return sp.symbols(f"{name}x {name}y", real=True, **kw)


# --------------------------------------------------------------------------- rotations
@functools.lru_cache(maxsize=None)
def chart_cos_sin(q: int, t: sp.Symbol = T) -> Tuple[sp.Expr, sp.Expr]:
    """``cos theta, sin theta`` for ``theta = q pi/2 + 2 atan(t)``, derived by sympy's trig rules.

    This is the half-angle (Weierstrass) substitution done from the definition
    of the angle, not copied from the engine: sympy expands
    ``cos(q pi/2 + 2 atan t)`` with the addition theorems and evaluates
    ``cos(atan t) = 1/sqrt(1+t^2)``, ``sin(atan t) = t/sqrt(1+t^2)``.
    """
    theta = q * sp.pi / 2 + 2 * sp.atan(t)
    c = sp.cancel(sp.expand_trig(sp.cos(theta)))
    s = sp.cancel(sp.expand_trig(sp.sin(theta)))
    assert is_zero(c * c + s * s - 1)
    return c, s


def rational_rotation(rng: random.Random) -> Tuple[sp.Rational, sp.Rational]:
    """A random exact rotation (Pythagorean cosine and sine)."""
    a = sp.Rational(rng.randint(-9, 9), rng.randint(1, 9))
    return (1 - a * a) / (1 + a * a), 2 * a / (1 + a * a)


def unit_from_param(a: Any):
    """The unit vector ``((1-a^2), 2a)/(1+a^2)`` (rational in ``a``: no square roots)."""
    return ((1 - a * a) / (1 + a * a), 2 * a / (1 + a * a))


# --------------------------------------------------------------------------- rigid motion
def solve_two_finger_motion(lines: Sequence[Tuple[Sequence, Sequence]], fingers: Sequence[Sequence],
                            c, s) -> Dict[str, Any]:
    """Solve the contact constraints of two fixed fingers, from first principles.

    ``lines[i] = (P_i, V_i)``: finger ``i`` touches the body line ``P_i + u_i V_i``;
    ``fingers[i] = x_i`` its fixed world position.  The unknowns are ``u_1, u_2``
    and the translation ``d``; the orientation enters through ``c = cos theta,
    s = sin theta``.  The four scalar equations

        R(theta) (P_i + u_i V_i) + d = x_i,   i = 1, 2

    are linear in ``(u_1, u_2, d_x, d_y)`` and solved by sympy.
    Returns ``{"u1", "u2", "d"}`` (rational functions of the inputs and c, s).
    """
    u1, u2, dx, dy = sp.symbols("u1_ u2_ dx_ dy_")
    us = (u1, u2)
    eqs = []
    for (P, V), x, u in zip(lines, fingers, us):
        body = (P[0] + u * V[0], P[1] + u * V[1])
        w = rot_apply(c, s, body)
        eqs += [w[0] + dx - x[0], w[1] + dy - x[1]]
    sol = sp.solve(eqs, [u1, u2, dx, dy], dict=True)
    assert len(sol) == 1, sol
    sol = sol[0]
    return {"u1": sol[u1], "u2": sol[u2], "d": (sol[dx], sol[dy])}


def com_height(b: Sequence, c, s, d: Sequence):
    """Potential = centre-of-mass height ``e . (R(theta) b + d)``."""
    return rot_apply(c, s, b)[1] + d[1]


def d_dtheta(expr, c: sp.Symbol, s: sp.Symbol):
    """``d/dtheta`` of an expression in ``c = cos theta, s = sin theta`` (``c' = -s, s' = c``)."""
    return -s * sp.diff(expr, c) + c * sp.diff(expr, s)


# --------------------------------------------------------------------------- random instances
def rq(rng: random.Random, lo: int = -6, hi: int = 6, den: int = 4) -> sp.Rational:
    """A random exact rational in ``[lo, hi]`` with denominator dividing ``den``-ish."""
    d = rng.randint(1, den)
    return sp.Rational(rng.randint(lo * d, hi * d), d)


def random_star_polygon(rng: random.Random, n: int):
    """A random simple CCW polygon (star-shaped about the origin) as an engine :class:`Polygon`.

    Directions are distinct integer vectors sorted exactly by angle; radii are
    random rationals, so consecutive vertices advance in angle by less than pi
    and the polygon is simple.  The engine validates it anyway.
    """
    from exactgrasp.geometry.polygon import Polygon

    while True:
        dirs = set()
        while len(dirs) < n:
            v = (rng.randint(-7, 7), rng.randint(-7, 7))
            if v == (0, 0):
                continue
            g = sp.igcd(v[0], v[1])
            dirs.add((v[0] // g, v[1] // g))
        dirs = sorted(dirs, key=functools.cmp_to_key(_angle_cmp))
        ok = all(cross(dirs[i], dirs[(i + 1) % n]) > 0 for i in range(n))
        if not ok:
            continue
        pts = []
        for v in dirs:
            r = sp.Rational(rng.randint(4, 12), rng.randint(2, 4))
            pts.append((mpq(r * v[0] / 2), mpq(r * v[1] / 2)))
        try:
            return Polygon.from_vertices(pts)
        except Exception:  # pragma: no cover - retried with fresh randomness
            continue


def _half(v) -> int:
    return 0 if (v[1] > 0 or (v[1] == 0 and v[0] > 0)) else 1


def _angle_cmp(a, b) -> int:
    ha, hb = _half(a), _half(b)
    if ha != hb:
        return ha - hb
    c = cross(a, b)
    return -1 if c > 0 else (1 if c < 0 else 0)


def polygon_edges(P) -> List[Tuple[Tuple[sp.Expr, sp.Expr], Tuple[sp.Expr, sp.Expr]]]:
    """``[(P_j, V_j)]`` of an engine polygon, as sympy numbers."""
    return [(Sv(P.vertex(j)), Sv(P.edge_vector(j))) for j in range(P.n)]


def centroid(P) -> Tuple[sp.Expr, sp.Expr]:
    """Area centroid from the shoelace formula (independent of the engine's)."""
    vs = [Sv(v) for v in P.vertices]
    n = len(vs)
    a2 = sum((cross(vs[i], vs[(i + 1) % n]) for i in range(n)), sp.Integer(0))
    cx = sum(((vs[i][0] + vs[(i + 1) % n][0]) * cross(vs[i], vs[(i + 1) % n]) for i in range(n)), sp.Integer(0))
    cy = sum(((vs[i][1] + vs[(i + 1) % n][1]) * cross(vs[i], vs[(i + 1) % n]) for i in range(n)), sp.Integer(0))
    return (cx / (3 * a2), cy / (3 * a2))


def quadratic_sign_equal(engine_value: Any, expected: sp.Expr) -> bool:
    """Whether an engine number (rational or ``Quadratic``) equals ``expected = a + b sqrt(d)``.

    Uses only ring operations and the engine's exact sign on the difference
    with the rational part: ``x - a`` must have the sign of ``b`` and square to
    ``b^2 d`` (so no knowledge of the ``Quadratic`` internals is needed).
    """
    from exactgrasp.numbers.kernel import sign

    expected = sp.nsimplify(expected) if not isinstance(expected, sp.Basic) else expected
    a, rest = sp.S(expected).as_coeff_Add()
    rest2 = sp.expand(rest * rest)
    if not rest2.is_Rational:
        raise ValueError(f"not of the form a + b sqrt(d): {expected}")
    diff = engine_value - mpq(a)
    sb = 0 if rest == 0 else (1 if rest.is_positive else -1)
    return sign(diff) == sb and sign(diff * diff - mpq(rest2)) == 0
