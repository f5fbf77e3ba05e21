"""The exact real root isolation :mod:`exactgrasp.numbers._descartes`."""
from __future__ import annotations

import random

import gmpy2
import pytest
from flint import fmpz_poly

from exactgrasp.errors import EngineLimitError
from exactgrasp.numbers import algebraic, limits
from exactgrasp.numbers._descartes import isolate_exact, positive_root_bound_log2, sign_variations
from exactgrasp.numbers._isolate import _isolate_flint, refine
from exactgrasp.numbers._poly import primitive_positive, sign_at

X = fmpz_poly([0, 1])


def _irreducible_factors(f: fmpz_poly, least: int = 3):
    _, factors = f.factor()
    return [primitive_positive(g) for g, _m in factors if g.degree() >= least]


def _samples(rng: random.Random):
    """Irreducible polynomials of degree 3 to 8 of five kinds, on which flint's root finder
    terminates quickly: small and long coefficients, near-double roots, Mignotte's close pairs,
    and roots clustered far from zero."""
    for _ in range(120):
        d = rng.randint(3, 8)
        yield fmpz_poly([rng.randint(-10 ** 6, 10 ** 6) for _ in range(d)] + [rng.randint(1, 10 ** 6)])
    for _ in range(40):
        d = rng.randint(3, 5)
        bits = rng.randint(300, 700)
        yield fmpz_poly([rng.randint(-(1 << bits), 1 << bits) for _ in range(d)] + [rng.randint(1, 1 << bits)])
    for _ in range(30):
        # monic, long other coefficients: roots from about 1 to 2^300 (sorted by magnitude first)
        d = rng.randint(3, 5)
        yield fmpz_poly([rng.randint(-(1 << 300), 1 << 300) for _ in range(d)] + [1])
    for _ in range(60):
        # (q x - p)^2 h(x) + e: two roots near p/q, about sqrt(e) / q apart.
        p, q = rng.randint(-10 ** 4, 10 ** 4), rng.randint(1, 10 ** 4)
        h = fmpz_poly([rng.randint(-9, 9) for _ in range(rng.randint(1, 4))] + [1])
        yield (q * X - p) ** 2 * h + rng.choice([-1, 1]) * rng.randint(1, 5)
    for d in range(3, 9):
        for k in (4, 10, 20):
            yield X ** d - 2 * ((1 << k) * X - 1) ** 2
    for _ in range(30):
        # roots of a random cubic or quartic moved to about 10^k
        d = rng.randint(3, 4)
        g = fmpz_poly([rng.randint(-50, 50) for _ in range(d)] + [1])
        yield g(X - 10 ** rng.randint(5, 25))


def _check_isolation(f: fmpz_poly, roots) -> None:
    for lo, hi, s in roots:
        assert lo < hi and s == sign_at(f, lo) != 0 and s * sign_at(f, hi) < 0  # a root inside
    for (_, h1, _), (l2, _, _) in zip(roots, roots[1:]):
        assert h1 <= l2  # ascending, disjoint
    assert len(roots) <= f.degree() and (f.degree() - len(roots)) % 2 == 0


def test_exact_isolation_agrees_with_the_root_finder():
    """On a few hundred irreducible polynomials both isolations find the same roots (as many,
    each pair of intervals meeting, the same signs), and the exact intervals hold one root
    each (a sign change, and the count has the parity of the degree)."""
    rng = random.Random(20261218)
    seen = close = 0
    for f in _samples(rng):
        for g in _irreducible_factors(f):
            exact, numeric = isolate_exact(g), _isolate_flint(g)
            _check_isolation(g, exact)
            assert len(exact) == len(numeric), g
            for (l1, h1, s1), (l2, h2, s2) in zip(exact, numeric):
                assert s1 == s2 and max(l1, l2) < min(h1, h2), g
            seen += 1
            close += any(h - l < gmpy2.mpq(1, 10 ** 6) for l, h, _ in numeric)
    assert seen > 200 and close > 10


def test_canonical_texts_do_not_depend_on_the_isolation(monkeypatch):
    """A root's canonical text is built from its conjugates, not from their intervals: the
    texts of the roots of random cubics and quartics are the same with either isolation."""
    rng = random.Random(5)
    polys = []
    while len(polys) < 25:
        d = rng.randint(3, 4)
        polys += _irreducible_factors(fmpz_poly([rng.randint(-99, 99) for _ in range(d)] + [rng.randint(1, 9)]))

    def texts():
        algebraic._isolated.cache_clear()
        return [[r.to_text() for r in algebraic.real_roots([int(c) for c in g.coeffs()])] for g in polys]

    monkeypatch.setattr(algebraic, "isolate", isolate_exact)
    exact = texts()
    monkeypatch.setattr(algebraic, "isolate", _isolate_flint)
    assert texts() == exact and sum(map(len, exact)) > 20
    algebraic._isolated.cache_clear()


def test_sign_variations_and_the_root_bound():
    assert sign_variations([3, 0, -1, -2, 0, 4], stop=9) == 2
    assert sign_variations([1, -1, 1, -1, 1], stop=3) == 3
    assert sign_variations([0, 0, 5]) == 0
    rng = random.Random(3)
    for _ in range(200):
        d = rng.randint(1, 7)
        cs = [rng.randint(-10 ** 9, 10 ** 9) for _ in range(d)] + [rng.choice([-1, 1]) * rng.randint(1, 10 ** 3)]
        k = positive_root_bound_log2(cs)
        roots = [r for r, _ in fmpz_poly(cs).complex_roots() if r.imag.contains(0) and r.real > 0]
        if k is None:
            assert not roots
        else:
            assert all(r.real < 2 ** k for r in roots)


def test_roots_far_apart_in_size():
    """Roots 10^-300 and 10^300 (and their negatives), and a root bound below 1."""
    f = primitive_positive((10 ** 600 * X ** 2 - 2) * (X ** 2 - 3 * 10 ** 600))
    g = _irreducible_factors(f, 2)
    for h in g:
        _check_isolation(h, isolate_exact(h))
    small = X ** 3 - 3
    tiny = fmpz_poly([-3, 0, 0, 2 ** 200])  # root (3 / 2^200)^(1/3), below 1
    for h in (small, tiny):
        r = isolate_exact(h)
        _check_isolation(h, r)
        assert len(r) == 1


def test_roots_of_all_magnitudes(monkeypatch):
    """A monic quartic with 20,000-bit coefficients has roots from about 1 to 2^20000: the
    halving of the value alone took 20,000 levels to reach the small ones (and ran out of
    work), the halving of the exponent first takes 15."""
    rng = random.Random(11)
    f = fmpz_poly([rng.randint(-(1 << 20000), 1 << 20000) for _ in range(4)] + [1])
    (g,) = _irreducible_factors(f)
    sympy = pytest.importorskip("sympy")
    monkeypatch.setattr(limits, "MAX_ISOLATION_WORK", 1 << 22)  # enough by magnitude, not by value
    roots = isolate_exact(g)
    _check_isolation(g, roots)
    p = sympy.Poly([int(c) for c in reversed(g.coeffs())], sympy.Symbol("x"))
    assert len(roots) == p.count_roots() == 4  # Sturm's count
    tight = [refine(g, g.derivative(), lo, hi, s, gmpy2.mpq(1)) for lo, hi, s in roots]
    assert sum(abs(lo) < 2 ** 64 for lo, _ in tight) == p.count_roots(-2 ** 64, 2 ** 64) == 3


def test_a_cluster_far_from_zero(monkeypatch):
    """Roots ``10^3000 + r`` for the roots ``r`` of small cubics and quartics: value halving
    from zero needs 10,000 levels to split them, from their centroid a few."""
    monkeypatch.setattr(limits, "MAX_ISOLATION_WORK", 1 << 22)  # enough from the centroid only
    rng = random.Random(17)
    seen = 0
    while seen < 6:
        g = fmpz_poly([rng.randint(-50, 50) for _ in range(rng.randint(3, 4))] + [1])
        for h in _irreducible_factors(g):
            far = h(X - 10 ** 3000)
            roots, near = isolate_exact(far), _isolate_flint(h)
            _check_isolation(far, roots)
            assert len(roots) == len(near)
            for (l1, h1, _), (l2, h2, _) in zip(roots, near):
                assert max(l1 - 10 ** 3000, l2) < min(h1 - 10 ** 3000, h2)
            seen += 1


def test_a_rational_root_is_refused():
    with pytest.raises(ArithmeticError):
        isolate_exact(X * (X ** 2 - 2))
    with pytest.raises(ArithmeticError):
        isolate_exact((X - 1) * (X ** 2 - 3))  # 1 is a bisection point of (0, 4)


def test_the_work_limit_is_an_engine_limit(monkeypatch):
    f = X ** 8 - 2 * ((1 << 40) * X - 1) ** 2
    assert len(isolate_exact(f)) == 4
    monkeypatch.setattr(limits, "MAX_ISOLATION_WORK", 1000)
    with pytest.raises(EngineLimitError) as info:
        isolate_exact(f)
    assert info.value.limit == "max_isolation_work" and info.value.exit_status == 4
