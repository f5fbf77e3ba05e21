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
import math
from fractions import Fraction
from pathlib import Path

import pytest
from hypothesis import example, given, strategies as st

from exactgrasp import depth, load_scene
from exactgrasp.api import problem_of
from exactgrasp.basket.critical import Critical, CriticalKind, _may_cross, critical_values, merges
from exactgrasp.basket.proved import clusters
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


# ----------------------------------------------------------------------------------------------
# The four scenes of the certified-rate run (``crosscheck_random.py escape --families all
# --fingers both --examples 80 --cells 40 --seed 7``) that stopped at the default budget with
# only a bracket.  Their brute-force brackets (``tests/bruteforce.py``) are recorded beside them:
# for the three variants of one 9-vertex star the brute force finds no escape at 40 or at 70
# cells (``[0, inf)``, not caged): the way out, if there is one, is narrower than its grid.
STAR9_A = {"vertices": [["-40/29", "-42/29"], ["-77/25", "-264/25"], ["0", "-2"], ["30/13", "-72/13"],
                        ["96/17", "180/17"], ["45/13", "108/13"], ["-126/29", "120/29"], ["-8/5", "6/5"], ["-5", "0"]],
           "fingers": [["-360259272609368905681/232661693665489172500", "-273882070991126242171/116330846832744586250"],
                       ["-98796148466470609/605199436839172500", "-742487591201670619/302599718419586250"]]}
STAR9_B = {"vertices": [["-14/25", "-48/25"], ["0", "-11"], ["10/13", "-24/13"], ["48/17", "-90/17"],
                        ["240/29", "-252/29"], ["72/17", "135/17"], ["-126/29", "120/29"], ["-36/5", "27/5"], ["-5", "0"]],
           "fingers": [["-751104987744464641/1499708469299576250", "-60454272054141268993/20995918570194067500"],
                       ["3397201929806411/4864490940364770", "-7695704340774223/2861465259038100"]]}
STAR9_C = {"vertices": [["-14/25", "-48/25"], ["0", "-11"], ["10/13", "-24/13"], ["48/17", "-90/17"],
                        ["240/29", "-252/29"], ["16/17", "30/17"], ["-126/29", "120/29"], ["-36/5", "27/5"], ["-5", "0"]],
           "fingers": [["-45010219979018449/85224202829707500", "-2907207300537767077/1193138839615905000"],
                       ["152541270350162989/213352765539187716", "-312729002214191357/125501626787757480"]]}
# A diamond on two disc fingers of radius 1/10: its least width 3 sqrt 2 = 4.243 is just above
# the gap between the discs (4.113), so the walls of the free space are thin where it is turned
# by about 45 degrees; the reduction's polygon also gives pairs of escape candidates 7.5e-14
# apart (the nearly mirror-symmetric escapes over its rounded corners).
DISC_DIAMOND = {"vertices": [["3", "0"], ["0", "3"], ["-3", "0"], ["0", "-3"]],
                "fingers": [["-69/32", "-27/32"], ["69/32", "-27/32"]], "finger_radius": "1/10"}
#: (scene, brute-force bracket of the depth at 40 cells, widened for disc fingers by 3 (eta_1 + eta_2)).
FORMER_STALLS = [(STAR9_A, (0.0, math.inf)), (STAR9_B, (0.0, math.inf)), (STAR9_C, (0.568785456465547, math.inf)),
                 (DISC_DIAMOND, (0.7455 - 0.0045, 1.5045 + 0.0045))]
_STALL_IDS = ["star9-a", "star9-b", "star9-c", "disc-diamond"]


@pytest.mark.slow
@pytest.mark.parametrize("data, bracket", FORMER_STALLS, ids=_STALL_IDS)
def test_former_stalls_stay_inside_the_brute_force_bracket(data, bracket):
    s = load_scene(data)
    r = depth(s)
    e = r.escape
    lo, hi = bracket
    if e.certified and not e.caged:
        assert lo - 1e-9 <= float(r.depth) <= hi + 1e-9
    elif not e.certified:
        blo = float(e.lower - e.U0) if e.lower is not None else 0.0
        bhi = float(e.upper - e.U0) if e.upper is not None else math.inf
        assert blo <= hi + 1e-9 and bhi >= lo - 1e-9, (e, r.notes)
        assert e.budget is not None or e.notes, e


_STILL = {"star9-a": "a way out along a thin channel beside the two-contact curve: 652k boxes and about 25 s CPU "
                      "at the 700k box budget, so within the 30 s wall budget on a quiet machine only",
          "disc-diamond": "the certified bracket holds the reduction's two escapes 7.7e-14 apart (one candidate "
                          "is needed to name the depth)"}


@pytest.mark.slow
@pytest.mark.parametrize("data, bracket", [
    pytest.param(d, b, id=i, marks=[pytest.mark.xfail(reason=f"issue 14: {_STILL[i]}", strict=False)] if i in _STILL else [])
    for (d, b), i in zip(FORMER_STALLS, _STALL_IDS)])
def test_former_stalls_are_certified_within_the_default_budget(data, bracket):
    r = depth(load_scene(data))
    assert r.escape.certified, (r.escape, r.notes)


def _crit(h):
    return Critical(CriticalKind.SINGLE_EDGE, h, (None, None), (Rational(1), Rational(0)), (None, None))


@given(st.lists(st.fractions(min_value=-2, max_value=2, max_denominator=64), max_size=8),
       st.sampled_from([Fraction(0), Fraction(1, 64), Fraction(1, 10)]))
@example([Fraction(1), Fraction(1), Fraction(2)], Fraction(0))           # equal values share a cluster
@example([Fraction(1, 2), Fraction(1, 2) + Fraction(1, 128), Fraction(1)], Fraction(1, 64))  # a near tie
@example([Fraction(0), Fraction(-1)], Fraction(1, 10))                   # nothing above the grasp
def test_candidate_clusters_partition_the_values_above_the_grasp(values, tie):
    crits = [_crit(Rational(v)) for v in values]
    lows, highs, members = clusters(crits, Rational(0), float(tie))
    above = sorted(v for v in values if v > 0)
    # Every value above the grasp in exactly one cluster, in order; nothing at or below it.
    assert [Fraction(str(c.height)) for m in members for c in m] == above
    for lo, hi, m in zip(lows, highs, members):
        hs = [Fraction(str(c.height)) for c in m]
        assert Fraction(str(lo)) == hs[0] and Fraction(str(hi)) == hs[-1]
        # Inside a cluster consecutive values are equal or closer than the tie (the rule is
        # stated on the values' doubles: it only steers the search).
        assert all(a == b or float(b) - float(a) < float(tie) for a, b in zip(hs, hs[1:]))
    # Between clusters the values differ, by at least the tie.
    for hi, lo in zip(highs, lows[1:]):
        assert lo != hi and float(lo) - float(hi) >= float(tie)


@pytest.mark.slow
def test_a_bracket_over_a_cluster_of_genuine_candidates_is_reported_not_certified(monkeypatch):
    # A tie of 2^-6 of the domain groups the hexagon's escape candidates 0.2026 ... 1.0465 into
    # one cluster: the bounds are then set around all of them and the proof may not name one.
    from exactgrasp.basket import proved

    monkeypatch.setattr(proved, "TIE", 2.0 ** -6)
    p = problem_of(load_scene(json.loads((Path(__file__).resolve().parent.parent / "examples" / "hexagon.json").read_text())))
    r = proved.prove_escape(p)
    assert not r.certified and r.depth is None and r.upper is not None
    assert any("candidate values within" in n for n in r.notes), r.notes
    # The hexagon's proved depth (benchmarks, README) lies in the reported bracket.
    assert float(r.lower - r.U0) < 0.2026445877 <= float(r.upper - r.U0)
