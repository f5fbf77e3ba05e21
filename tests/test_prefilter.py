"""The certified double-precision pruning of layout pairs (exactgrasp/statics/prefilter.py).

Soundness is checked pair by pair: every pair a mask excludes is run through the exact
per-pair code of the layout, which must find no stance there.  The layout-level check
(pruned layout == unpruned layout) is in tests/test_layout.py.
"""
from __future__ import annotations

from fractions import Fraction

import numpy as np
from hypothesis import example, given, strategies as st

from exactgrasp import load_scene
from exactgrasp.numbers import Rational
from exactgrasp.statics.layout import _edge_edge, _vertex_edge, _vertex_vertex
from exactgrasp.statics.prefilter import _Tracked, _never_both_nonnegative, pair_filter
from exactgrasp.testing import scenes

SQUARE = {"vertices": [["0", "0"], ["2", "0"], ["2", "2"], ["0", "2"]]}
# Exact ties everywhere: mirror symmetry, horizontal edges, the centre of mass on vertex verticals.
CUP = {"vertices": [["0", "0"], ["1", "0"], ["1", "3"], ["4", "3"], ["4", "0"], ["5", "0"], ["5", "4"], ["0", "4"]]}
KITE = {"vertices": [["0", "-3"], ["4", "0"], ["0", "1"], ["-4", "0"]], "center_of_mass": ["0", "0"]}
TINY = {"vertices": [["0", "0"], ["1/3000000000", "-1/3000000000"], ["2/3000000000", "0"],
                     ["1/3000000000", "1/3000000000"]]}


def _excluded_pairs_have_no_stance(data) -> int:
    s = load_scene(data)
    P, b = s.polygon, s.center_of_mass
    f = pair_filter(P, b)
    assert f.valid
    n = P.n
    checked = 0
    for j in range(n):
        for k in range(n):
            if j != k and f.edge_pair[j, k] and not f.edge_edge[j, k]:
                assert _edge_edge(P, b, j, k) == [], ("edge-edge", j, k)
                checked += 1
            if not f.vertex_edge_moment[j, k]:
                assert _vertex_edge(P, b, j, k) == [], ("vertex-edge", j, k)
                checked += 1
            if j < k and not f.vertex_vertex_moment[j, k]:
                assert _vertex_vertex(P, b, j, k) is None, ("vertex-vertex", j, k)
                checked += 1
    return checked


@given(scenes())
@example(SQUARE)
@example(CUP)
@example(KITE)
@example(TINY)
def test_every_excluded_pair_has_no_stance(data):
    _excluded_pairs_have_no_stance(data)


def test_the_moment_tests_prune():
    # A 24-gon on an ellipse: most vertex-edge and vertex-vertex pairs cannot balance the moment.
    import math

    verts = []
    for i in range(24):
        t = Fraction(math.tan(math.pi * i / 24 - math.pi / 4)).limit_denominator(64)
        c, s_ = (1 - t * t) / (1 + t * t), 2 * t / (1 + t * t)
        verts.append([str(3 * c / 2), str(s_)])
    data = {"vertices": verts}
    checked = _excluded_pairs_have_no_stance(data)
    f = pair_filter(load_scene(data).polygon, load_scene(data).center_of_mass)
    assert checked > 24 * 24  # the assertions above ran on that many excluded pairs
    assert f.vertex_edge_moment.mean() < 0.5 and f.vertex_vertex_moment.mean() < 0.5


_RATIONALS = st.one_of(
    st.fractions(min_value=-10**6, max_value=10**6, max_denominator=10**6),
    st.integers(-10**30, 10**30).map(lambda v: Fraction(v, 7**20)),
    st.integers(1, 10**6).map(lambda v: Fraction(1, v * 10**150)),
)


@given(st.lists(_RATIONALS, min_size=6, max_size=6))
@example([Fraction(1, 3)] * 6)
@example([Fraction(10**20 + 1), Fraction(10**20), Fraction(1), Fraction(-1), Fraction(1, 10**20), Fraction(0)])
def test_tracked_error_bounds_enclose_the_exact_value(xs):
    a, b, c, d, e, g = (_Tracked.of([Rational(x.numerator, x.denominator)]) for x in xs)
    got = (a * b - c * d) * (e + g) - a.scaled(np.array([0.75]))
    A, B, C, D, E, G = xs
    exact = (A * B - C * D) * (E + G) - A * Fraction(3, 4)
    assert abs(Fraction(float(got.v[0])) - exact) <= Fraction(float(got.e[0]))
    if got.positive()[0]:
        assert exact > 0
    if got.negative()[0]:
        assert exact < 0


@given(st.lists(st.fractions(min_value=-50, max_value=50, max_denominator=50), min_size=4, max_size=4))
def test_never_both_nonnegative_is_a_certificate(vals):
    p0, p1, q0, q1 = vals
    tr = [_Tracked.of([Rational(v.numerator, v.denominator)]) for v in vals]
    if _never_both_nonnegative(tr[0], tr[1], tr[2], tr[3])[0]:
        # Exact check on a fine grid plus the crossing points of the two affine functions.
        us = [Fraction(i, 64) for i in range(65)]
        for f0, f1 in ((p0, p1), (q0, q1)):
            if f0 != f1:
                r = f0 / (f0 - f1)
                if 0 <= r <= 1:
                    us.append(r)
        for u in us:
            assert not (p0 + u * (p1 - p0) >= 0 and q0 + u * (q1 - q0) >= 0), u
