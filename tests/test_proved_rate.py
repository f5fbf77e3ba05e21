"""Regressions of the proved escape's search on random basket scenes (issue 14's rate check).

Each scene here once stopped at a budget with only a bracket (``tests/crosscheck_random.py
escape --families all --fingers both --seed 5``); the fixes are in
:mod:`exactgrasp.basket.proved` (a box sitting on the level halves its longest side, not its
height; the grasp's boxes refined at high levels; the ring of an upper way refined with it)
and :mod:`exactgrasp.basket.critical` (the exact prefilter of vertex-edge pairs and the lazy
merge screen).  The exact pieces are checked against independent computations: the prefilter
against the exact roots, the lazy screen against the eager one.
"""
from __future__ import annotations

import json
from fractions import Fraction

import pytest
from hypothesis import example, given, strategies as st

from exactgrasp import depth, load_scene
from exactgrasp.api import problem_of
from exactgrasp.basket.critical import _may_cross, critical_values, merges
from exactgrasp.io.certificate import depth_certificate
from exactgrasp.numbers import Rational
from exactgrasp.numbers.kernel import compare, quadratic_roots
from exactgrasp.verify import verify

# An L-bracket hanging with one finger in its concave corner: the free space near the grasp
# is a narrow cone, and the lower flood at a level just above the grasp once leaked along
# boxes whose bottom face lies on the level (halved in height 40 times, 433 k boxes).
L_CORNER = {"vertices": [["-3", "0"], ["-14", "0"], ["-14", "-2"], ["-4", "-2"], ["-4", "-3"], ["-3", "-3"]],
            "fingers": [["-4", "-2"], ["-3", "-23/8"]]}
# A block with a square notch in its right side, one finger in the notch's upper inner corner:
# caged (the brute force finds no escape).  The grasp's box, as wide as the notch's wall, once
# let the lower flood step out of the notch, and the proof stopped with "a free path below the
# lowest candidate".
NOTCH_CAGE = {"vertices": [["-2", "3"], ["-2", "-5"], ["8", "-5"], ["8", "1"], ["7", "1"], ["7", "2"], ["8", "2"],
                           ["8", "3"]], "fingers": [["7", "2"], ["-2", "47/16"]]}
# A disc-finger (radius 1/2 on finger 1 only) quadrilateral: 95 unscreened candidates, 7 genuine.
DISC_QUAD = {"vertices": [["-12", "-1"], ["-10", "-2"], ["-1", "-1"], ["11", "12"]],
             "center_of_mass": ["-27/8", "7/4"],
             "fingers": [["-298963/123328", "-142843/123328"], ["-1958049/1049792", "4963813/1049792"]],
             "finger_radius": "1/2"}
# An 8-vertex star whose upper way once wandered between parallel chains of coarse mixed boxes.
STAR8 = {"vertices": [["1", "-3"], ["-95/37", "274/37"], ["-375/37", "178/37"], ["-351/37", "108/37"],
                      ["-106/37", "192/37"], ["-22/37", "-53/37"], ["-267/37", "-137/37"], ["-243/37", "-207/37"]],
         "center_of_mass": ["-10505/3848", "315/3848"],
         "fingers": [["-1559681/21071648", "-88717821/26339560"], ["-54826691/21071648", "372737187/84286592"]]}


def test_a_finger_in_a_concave_corner_is_proved_exactly():
    s = problem_of(load_scene(L_CORNER))
    r = depth(s)
    assert r.escape.certified and not r.caged
    assert compare(r.depth, Rational(1, 8)) == 0
    assert r.escape.boxes < 60_000  # was 433 867 and stopped by the box budget


def test_a_finger_in_a_notch_is_proved_caged():
    r = depth(load_scene(NOTCH_CAGE))
    assert r.escape.certified and r.caged and r.depth is None, (r.escape, r.notes)


@pytest.mark.slow
def test_the_concave_corner_certificate_verifies():
    s = problem_of(load_scene(L_CORNER))
    rep = verify(json.loads(json.dumps(depth_certificate(s, depth(s)))))
    assert rep.ok and rep.verdict == "verified", rep.failure


_q = st.fractions(min_value=-8, max_value=8, max_denominator=12)


@given(_q, _q, st.fractions(min_value=Fraction(1, 12), max_value=8, max_denominator=12))
@example(Fraction(1, 4), Fraction(-1), Fraction(1))      # a double root at u = 1/2
@example(Fraction(0), Fraction(-1), Fraction(1))         # roots 0 and 1: none strictly inside
@example(Fraction(1, 8), Fraction(-1), Fraction(1))      # two roots inside
@example(Fraction(-1), Fraction(0), Fraction(1))         # negative at 0, zero at 1
def test_the_vertex_edge_prefilter_never_drops_a_root_inside(c0, c1, c2):
    coeffs = [Rational(c0), Rational(c1), Rational(c2)]
    inside = [u for u, _ in quadratic_roots(coeffs) if compare(u, 0) > 0 and compare(u, 1) < 0]
    if inside:
        assert _may_cross(coeffs)


@pytest.mark.parametrize("data", [L_CORNER, pytest.param(STAR8, marks=pytest.mark.slow), {"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]],
                                                    "fingers": [["1", "-1"], ["3", "-1"]]}])
def test_the_lazy_merge_screen_keeps_exactly_the_screened_candidates(data):
    p = problem_of(load_scene(data))

    def sig(cs):
        return sorted((str(c.kind), str(c.features), float(c.height)) for c in cs)

    eager = critical_values(p)
    lazy = critical_values(p, screen=False)
    assert len(lazy) >= len(eager)
    assert sig([c for c in lazy if merges(p, c)]) == sig(eager)


@pytest.mark.slow
@pytest.mark.parametrize("data", [DISC_QUAD, STAR8], ids=["disc-quad", "star8"])
def test_once_stopped_random_scenes_are_proved_within_the_default_budget(data):
    s = load_scene(data)
    fast = depth(s, fast=True)
    r = depth(s)
    assert r.escape.certified and not r.caged, (r.escape, r.notes)
    # Both were proved at the contour search's value (the brute force's bracket holds it).
    assert compare(r.depth, fast.fast_depth) == 0
