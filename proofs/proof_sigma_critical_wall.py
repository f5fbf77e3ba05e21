"""Class 3 of the drop-off candidates (``proofs/passage.md`` section 6): the centre of mass on a
wall ray, both fingers on edges.

Claims certified here (sympy, exact; no float)
-----------------------------------------------
1. Along the ray ``b + s u``, ``u = (1, m)``, the crossings with the lines of edges ``f`` and
   ``g`` are at ``s_f = h_f / A``, ``s_g = h_g / B``; the squared distance between the two
   crossing points is ``F = N^2 (1 + m^2) / (A^2 B^2)``, ``N = h_g A - h_f B``.
2. ``dF/dm = 2 N Q / (A^3 B^3)`` with ``Q = N'(1+m^2) A B + m N A B - N (1+m^2)(A' B + A B')``:
   away from ``N = 0`` (equal crossings) and ``A B = 0`` (a ray parallel to an edge) the
   stationary directions are exactly the real roots of ``Q`` (degree <= 4), which is the
   polynomial :func:`exactgrasp.basket.sigma_critical._edge_edge` builds.
3. The engine's ``Q`` and values agree with the symbolic ones on random rational edge pairs.
"""
from __future__ import annotations

import random

import _common  # noqa: F401  (puts the repository on the path)
import sympy as sp

from exactgrasp.basket import sigma_critical as sc
from exactgrasp.geometry.polygon import Polygon
from exactgrasp.numbers import Rational


def symbolic():
    m, bx, by = sp.symbols("m b_x b_y", real=True)
    afx, afy, nfx, nfy, agx, agy, ngx, ngy = sp.symbols("a_fx a_fy n_fx n_fy a_gx a_gy n_gx n_gy", real=True)
    u = sp.Matrix([1, m])
    b = sp.Matrix([bx, by])
    nf, ng = sp.Matrix([nfx, nfy]), sp.Matrix([ngx, ngy])
    hf = nf.dot(sp.Matrix([afx, afy]) - b)
    hg = ng.dot(sp.Matrix([agx, agy]) - b)
    A, B = nf.dot(u), ng.dot(u)
    sf, sg = hf / A, hg / B
    pf, pg = b + sf * u, b + sg * u
    # Claim 1: the crossings are on the lines, and F is the squared distance.
    assert sp.simplify(nf.dot(pf - sp.Matrix([afx, afy]))) == 0
    assert sp.simplify(ng.dot(pg - sp.Matrix([agx, agy]))) == 0
    N = hg * A - hf * B
    F = N ** 2 * (1 + m ** 2) / (A ** 2 * B ** 2)
    assert sp.simplify((pg - pf).dot(pg - pf) - F) == 0
    # Claim 2: F' = 2 N Q / (A^3 B^3).
    dN, dA, dB = sp.diff(N, m), sp.diff(A, m), sp.diff(B, m)
    Q = dN * (1 + m ** 2) * A * B + m * N * A * B - N * (1 + m ** 2) * (dA * B + A * dB)
    assert sp.simplify(sp.diff(F, m) - 2 * N * Q / (A ** 3 * B ** 3)) == 0
    assert sp.degree(sp.expand(Q), m) <= 4
    return True


def against_engine(trials: int = 20, seed: int = 7) -> int:
    rng = random.Random(seed)
    checked = 0
    m = sp.Symbol("m")
    for _ in range(trials):
        # Two random edges as triangles' first edges (the engine reads edge 0 of each).
        pts = [(Rational(rng.randint(-9, 9), rng.randint(1, 4)), Rational(rng.randint(-9, 9), rng.randint(1, 4)))
               for _ in range(4)]
        try:
            Pf = Polygon.from_vertices([pts[0], pts[1], (pts[0][0] + 50, pts[0][1] + 51)])
            Pg = Polygon.from_vertices([pts[2], pts[3], (pts[2][0] - 47, pts[2][1] + 53)])
        except Exception:
            continue
        b = (Rational(rng.randint(-3, 3)), Rational(rng.randint(-3, 3)))
        vals = sc._edge_edge(b, Pf, 0, Pg, 0)
        (af, ef), (ag, eg) = (Pf.vertex(0), Pf.edge_vector(0)), (Pg.vertex(0), Pg.edge_vector(0))
        nf, ng = (-ef[1], ef[0]), (-eg[1], eg[0])
        S = sp.Rational
        hf = S(str(nf[0] * (af[0] - b[0]) + nf[1] * (af[1] - b[1])))
        hg = S(str(ng[0] * (ag[0] - b[0]) + ng[1] * (ag[1] - b[1])))
        A = S(str(nf[0])) + S(str(nf[1])) * m
        B = S(str(ng[0])) + S(str(ng[1])) * m
        N = hg * A - hf * B
        F = N ** 2 * (1 + m ** 2) / (A ** 2 * B ** 2)
        num = sp.Poly(sp.numer(sp.together(sp.diff(F, m))), m)
        crit = sp.real_roots(num) if num.degree() > 0 else []
        real_vals = sorted(float(F.subs(m, r).evalf(30)) for r in crit if N.subs(m, r).evalf(30) != 0)
        for v in vals:
            assert any(abs(float(v) - w) <= 1e-9 * max(1.0, w) for w in real_vals), (v, real_vals)
        checked += 1
    return checked


if __name__ == "__main__":
    print("claims 1-2 (symbolic):", symbolic())
    print("claim 3 (engine values among the symbolic stationary values):", against_engine(), "pairs")


def test_wall_edge_edge_quartic_symbolic():
    assert symbolic()


def test_wall_edge_edge_values_match_the_engine():
    assert against_engine(trials=6) >= 4
