"""A disc finger at a convex vertex: the curved-obstacle term of Lemma II.2 (paper footnote 1).

Claim certified here
--------------------
Let finger 1 be a disc of radius ``r`` centred at ``w1`` touching a convex vertex ``v`` of the
part (``|v - w1| = r``; unit inward force direction ``n1 = (v - w1) / r``), and finger 2 a
disc of the same radius centred at ``w2`` touching edge ``e_k`` (unit inward normal ``n2``,
contact ``c2``, ``w2 = c2 - r n2``).  At an equilibrium stance (``lam1 n1 + lam2 n2 = e``,
the force lines meet at ``p`` on the vertical through the centre of mass) let
``p = v + rho1 n1 = c2 + rho2 n2`` and ``y_cm`` the height of the centre of mass above ``p``.
Along the 1-D stratum (both discs kept in contact, parametrised by the part's rotation
``theta``)

    dh/dtheta = 0   and   d^2h/dtheta^2 = -L,
    L = +lam1 rho1 (rho1 + r) / r  -  lam2 (rho2 + r)  +  y_cm,

i.e. the vertex contributes ``+lam rho (rho + r) / r`` instead of the edge's
``-lam (rho + r)``: the c-obstacle there is an arc of radius ``r`` about ``v``.  The
engine's :func:`exactgrasp.fingers.disc.disc_lemma_value` is this ``L`` (checked identically on
random exact instances with Pythagorean normals, so every quantity is rational), and
:func:`exactgrasp.grasp_status` classifies such stances by its sign.  Since
``rho (rho + r) / r + (rho + r) = (rho + r)^2 / r >= 0``, a disc at a convex vertex is always
*less* stable than a flat contact with the same normal -- the paper's footnote ("typically
not minima"): for ``rho1 > 0`` (force lines meeting above the vertex) the term is positive.

Derivation (first principles): the pose ``x -> R(theta) x + d(theta)``; the constraints
``|R v + d - w1|^2 = r^2`` and ``(R n2) . (w2 - R c2 - d) = -r`` are expanded to second
order in ``theta`` (``d = d1 theta + d2 theta^2 / 2``) and solved order by order; the height
is ``e . (R b + d)``.
"""
from __future__ import annotations

import random

import sympy as sp

from _common import mpq

from exactgrasp.fingers.disc import disc_lemma_value

TH = sp.Symbol("theta")


def _pyth(rng):
    t = sp.Rational(rng.randint(-9, 9), rng.randint(1, 9))
    m = 1 + t * t
    return ((1 - t * t) / m, 2 * t / m)


def _stance(rng):
    """A random exact vertex(disc)-edge(disc) equilibrium stance, or None."""
    r = sp.Rational(rng.randint(1, 8), rng.randint(2, 9))
    v = (sp.Rational(rng.randint(-5, 5), 2), sp.Rational(rng.randint(-5, 5), 2))
    n1 = _pyth(rng)   # inward force direction at the vertex (unit, rational)
    n2 = _pyth(rng)   # inward normal of the edge (unit, rational)
    if n1[1] <= 0 and n2[1] <= 0:
        return None
    det = n1[0] * n2[1] - n1[1] * n2[0]
    if det == 0:
        return None
    lam1 = -n2[0] / det            # lam1 n1 + lam2 n2 = (0, 1)
    lam2 = n1[0] / det
    if lam1 <= 0 or lam2 <= 0:
        return None
    rho1 = sp.Rational(rng.randint(-6, 12), 4)
    p = (v[0] + rho1 * n1[0], v[1] + rho1 * n1[1])
    rho2 = sp.Rational(rng.randint(-6, 12), 4)
    c2 = (p[0] - rho2 * n2[0], p[1] - rho2 * n2[1])
    b = (p[0], p[1] + sp.Rational(rng.randint(-12, 12), 4))   # CM on the vertical through p
    w1 = (v[0] - r * n1[0], v[1] - r * n1[1])
    w2 = (c2[0] - r * n2[0], c2[1] - r * n2[1])
    return dict(r=r, v=v, n1=n1, n2=n2, lam1=lam1, lam2=lam2, rho1=rho1, rho2=rho2, c2=c2, b=b, w1=w1, w2=w2, p=p)


def _height_series(st):
    c, s = sp.cos(TH), sp.sin(TH)

    def R(x):
        return (c * x[0] - s * x[1], s * x[0] + c * x[1])

    a1, a2, b1, b2 = sp.symbols("a1 a2 b1 b2")
    d = (a1 * TH + a2 * TH ** 2 / 2, b1 * TH + b2 * TH ** 2 / 2)
    Rv = R(st["v"])
    F1 = (Rv[0] + d[0] - st["w1"][0]) ** 2 + (Rv[1] + d[1] - st["w1"][1]) ** 2 - st["r"] ** 2
    Rn, Rc = R(st["n2"]), R(st["c2"])
    F2 = Rn[0] * (st["w2"][0] - Rc[0] - d[0]) + Rn[1] * (st["w2"][1] - Rc[1] - d[1]) + st["r"]
    ser = [sp.series(F, TH, 0, 3).removeO() for F in (F1, F2)]
    o1 = sp.solve([sp.expand(e).coeff(TH, 1) for e in ser], [a1, b1], dict=True)[0]
    o2 = sp.solve([sp.expand(e.subs(o1)).coeff(TH, 2) for e in ser], [a2, b2], dict=True)[0]
    h = R(st["b"])[1] + d[1]
    hs = sp.expand(sp.series(h, TH, 0, 3).removeO().subs(o1).subs(o2))
    assert sp.expand(ser[0].subs(o1).subs(o2)).coeff(TH, 0) == 0
    return hs.coeff(TH, 1), 2 * hs.coeff(TH, 2)


def _expected_L(st):
    y_cm = st["b"][1] - st["p"][1]
    r = st["r"]
    return st["lam1"] * st["rho1"] * (st["rho1"] + r) / r - st["lam2"] * (st["rho2"] + r) + y_cm


def test_vertex_disc_second_derivative_and_engine_value():
    rng = random.Random(11)
    done = 0
    signs = set()
    while done < 5:
        st = _stance(rng)
        if st is None:
            continue
        h1, h2 = _height_series(st)
        L = _expected_L(st)
        assert sp.simplify(h1) == 0                 # an equilibrium: stationary height
        assert sp.simplify(h2 + L) == 0             # d^2h/dtheta^2 = -L
        eng = disc_lemma_value(tuple(mpq(x) for x in st["v"]), tuple(mpq(x) for x in st["n1"]), "arc",
                               tuple(mpq(x) for x in st["c2"]), tuple(mpq(x) for x in st["n2"]), "edge",
                               mpq(st["lam1"]), mpq(st["lam2"]), tuple(mpq(x) for x in st["b"]), mpq(st["r"]))
        assert sp.Rational(int(eng.numerator), int(eng.denominator)) == L
        signs.add(L > 0)
        done += 1
    assert signs == {True, False}


def test_vertex_disc_less_stable_than_flat_contact():
    r, rho = sp.symbols("r rho", positive=True)
    assert sp.simplify(rho * (rho + r) / r + (rho + r) - (rho + r) ** 2 / r) == 0
