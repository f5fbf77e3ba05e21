"""sigma^2 on contact space's bounding lines: coded intervals, piece templates, row screens.

The pieces of the drop-off's water filling are built from sign tests (no root of a line's
quadratic is constructed); these tests check them against the definition computed with
the roots themselves (exact quadratic numbers), and the numpy row screen against the
exact patterns.
"""
from __future__ import annotations

import random

import pytest
from hypothesis import example, given, strategies as st

from exactgrasp import load_scene
from exactgrasp.api import problem_of
from exactgrasp.basket import sigma_space as S
from exactgrasp.geometry.polygon import Polygon
from exactgrasp.numbers import Rational
from exactgrasp.numbers.exactops import quadratic_roots_exact
from exactgrasp.numbers.kernel import compare
from exactgrasp.testing import any_polygons

Q = Rational


def _by_roots(poly, s0):
    """The high intervals of sigma^2 >= s0 on [0, 1], from the exact roots (the definition)."""
    f = [poly[0] - s0, poly[1], poly[2]]
    roots = [r for r, _ in quadratic_roots_exact(f)]
    if len(roots) < 2:
        return [(Q(0), Q(1), False, False)]
    r1, r2 = roots
    out = []
    if compare(r1, 0) > 0:
        out.append((Q(0), r1 if compare(r1, 1) < 0 else Q(1), False, compare(r1, 1) < 0))
    elif compare(r1, 0) == 0:
        out.append((Q(0), Q(0), True, True))
    if compare(r2, 1) < 0:
        out.append((r2 if compare(r2, 0) > 0 else Q(0), Q(1), compare(r2, 0) > 0, False))
    elif compare(r2, 1) == 0:
        out.append((Q(1), Q(1), True, True))
    return out


_small = st.integers(-6, 6).map(Q)


@given(st.tuples(_small, _small, st.integers(1, 6).map(Q)), st.integers(0, 12).map(lambda v: Q(v, 2)))
@example((Q(0), Q(0), Q(1)), Q(0))        # a double root at 0
@example((Q(1), Q(-2), Q(1)), Q(0))       # a double root at 1
@example((Q(2), Q(-3), Q(1)), Q(2))       # roots 0 and 3
@example((Q(2), Q(-3), Q(1)), Q(0))       # roots 1 and 2
def test_coded_intervals_are_the_intervals_between_the_roots(poly, s0):
    line = S._Line(list(poly), s0)
    got = [(line.value(a), line.value(b), ca, cb) for a, b, ca, cb in line.ivs]
    want = _by_roots(poly, s0)
    assert len(got) == len(want)
    for (a, b, ca, cb), (x, y, cx, cy) in zip(got, want):
        assert compare(a, x) == 0 and compare(b, y) == 0 and (ca, cb) == (cx, cy)
    # Exact comparisons of the coded ends with rational points, against the roots' values.
    for code in {c for iv in line.ivs for c in iv[:2]}:
        for y in (Q(-1), Q(0), Q(1, 3), Q(1, 2), Q(1), Q(2), line.h):
            assert line.cmp(code, y) == compare(line.value(code), y)


def _numeric_rect(cs, j, k):
    """Rectangle (j, k)'s pieces built from numeric interval ends, as the definition states."""
    arcs = []
    for side in range(4):
        poly, rev = cs.side_poly(j, k, side)
        loc = []
        for a, b, _, _ in _by_roots(poly, cs.s0):
            if rev:
                a, b = 1 - b, 1 - a
            loc.append([side + a, side + b])
        loc.sort(key=lambda ab: float(ab[0]))
        for ab in loc:
            if arcs and compare(arcs[-1][1], ab[0]) == 0:
                arcs[-1][1] = ab[1]
            else:
                arcs.append(ab)
    if len(arcs) == 1 and compare(arcs[0][0], 0) == 0 and compare(arcs[0][1], 4) == 0:
        return [(Q(0), Q(4))]
    if len(arcs) > 1 and compare(arcs[0][0], 0) == 0 and compare(arcs[-1][1], 4) == 0:
        first = arcs.pop(0)
        arcs[-1][1] = first[1] + 4
    return [tuple(a) for a in arcs]


@given(any_polygons().map(Polygon.from_vertices), st.data())
def test_templates_are_the_pieces_of_the_definition(P, data):
    rnd = random.Random(data.draw(st.integers(0, 10**6)))
    ab = [(P.vertices[i], P.vertices[(i + 1) % P.n]) for i in range(P.n)]
    (x, y), (z, w) = ab[0]
    for _ in range(2):
        s0 = Q(rnd.randrange(1, 200), rnd.randrange(1, 20))
        cs = S.ContactSpaceSigma(P, s0)
        for _ in range(6):
            j, k = rnd.randrange(P.n), rnd.randrange(P.n)
            want = _numeric_rect(cs, j, k)
            got = cs.pieces(j, k)
            assert len(got) == len(want) == cs.count(j, k)
            for (a, b), (c, d) in zip(got, want):
                assert compare(a, c) == 0 and compare(b, d) == 0
            # Rational positions (corners included) are located exactly.
            for pos in [Q(c) for c in range(4)] + [Q(rnd.randrange(0, 400), 100) for _ in range(6)]:
                hit = None
                for i, (a, b) in enumerate(want):
                    if any(compare(a, p) <= 0 <= compare(b, p) for p in (pos, pos + 4)):
                        hit = i
                        break
                assert cs.piece_at(j, k, pos) == hit
            # Each high interval belongs to the piece that contains its midpoint.
            for side in range(4):
                poly, rev = cs.side_poly(j, k, side)
                for idx, (a, b, _, _) in enumerate(_by_roots(poly, s0)):
                    mid = (a + b) / 2
                    pos = side + (1 - mid if rev else mid)
                    hit = next(i for i, (c, d) in enumerate(want)
                               if any(compare(c, p) <= 0 <= compare(d, p) for p in (pos, pos + 4)))
                    assert cs.interval_piece(j, k, side, idx) == hit


@pytest.mark.parametrize("name", ["convex-generic-128.json", "star-128.json"])
def test_row_screen_gives_the_exact_patterns(name, bench_scene):
    p = problem_of(load_scene(bench_scene(name)))
    P, s0 = p.polygons[0], p.sigma0_squared
    cs = S.ContactSpaceSigma(P, s0)
    assert cs._vector
    for kind in ("H", "V"):
        for i in (0, 1, P.n // 3, P.n - 1):
            row = cs._row(kind, i)
            for b in range(P.n):
                exact = S._pattern_id(cs.exact_line((kind, i, b)).ivs)
                assert row[b] in (exact, -1)
            assert (row >= 0).mean() > 0.99  # the doubles decide nearly every line


@pytest.mark.parametrize("family", ["convex", "star-generic"])
def test_row_blocks_are_the_rows(family):
    """The line-pattern screen a block of rows at a time gives each row's own verdicts."""
    import sys
    from pathlib import Path

    import numpy as np

    sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "benchmarks"))
    import scenes

    from exactgrasp.basket.dropoff_filter import line_signs, line_signs_rows

    s = load_scene(scenes.scene_input(scenes.make_scene(family, 96, 0)))
    pr = problem_of(s)
    cs = S.ContactSpaceSigma(pr.polygons[0], pr.sigma0_squared, pr.polygons[1])
    for kind in ("H", "V"):
        block = line_signs_rows(cs, kind, range(10, 40))
        for i in range(10, 40):
            assert np.array_equal(block[i - 10], line_signs(cs, kind, i))
