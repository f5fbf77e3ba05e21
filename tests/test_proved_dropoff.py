"""The proved drop-off opening (exactgrasp/basket/proved_dropoff.py, proofs/passage.md).

Independent checks: the convex identity sigma1 = max(sigma0, minimum width) (the width computed
here from the vertices, not by the engine); the brute-force passage search of tests/bruteforce.py
on the non-convex scenes (slow); exact invariance under translation and mirror; the budget
convention (a bracket, never a guess); pickling.
"""
from __future__ import annotations

import json
import os
import pickle

import pytest

from _proof_helpers import boxes_only, watch_sizes
from crosscheck_passage import _min_width2
from exactgrasp import drop_off, load_scene, problem_of
from exactgrasp.basket.proved_dropoff import frame_of, prove_drop_off, sqrt_exact
from exactgrasp.basket.sigma_critical import PassageKind, distinct_values, passage_candidates
from exactgrasp.geometry.vector import norm2, sub
from exactgrasp.numbers import Rational
from exactgrasp.numbers.kernel import compare
from exactgrasp.numbers.field import ExactField, using

HERE = os.path.dirname(__file__)
with open(os.path.join(HERE, "data", "dropoff_scenes.json")) as fh:
    SCENES = {k: {kk: vv for kk, vv in v.items() if kk != "description"} for k, v in json.load(fh).items()}

DIAMOND = {"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]], "fingers": [["1", "-1"], ["3", "-1"]]}
# A notched block whose centre of mass lies close above the finger line: the first exact lift off
# both fingers would carry it across the line off the gap (sigma1 = 5; the brute force passes at
# 5.5, not at 4.5).
LIFT_NEAR_LINE = {"vertices": [["-2", "-2"], ["-2", "9"], ["-7", "9"], ["-7", "4"], ["-5", "3"], ["-7", "2"],
                               ["-7", "-2"]],
                  "fingers": [["-2", "6037/1272"], ["-16673/3180", "19853/6360"]]}
# A block with a V notch in its top edge, finger 1 in the notch's reflex corner (0, 4), finger 2
# on the bottom edge (seed 31-36 cross-check): the leaves holding the grasp pose are never
# proved free, and a chain search routed through them gave up at every level (no upper bound
# after 200k boxes).  sigma1 = 3, the block's height.
REFLEX_CORNER = {"vertices": [["-2", "2"], ["4", "2"], ["4", "5"], ["1", "5"], ["0", "4"], ["-1", "5"], ["-2", "5"]],
                 "fingers": [["0", "4"], ["81/136", "2"]]}
with open(os.path.join(HERE, "..", "exactgrasp", "examples", "hexagon.json")) as fh:
    HEXAGON = {k: v for k, v in json.load(fh).items() if k in ("vertices", "fingers")}


def min_width2(vertices):
    """Squared minimum width of a convex polygon given as strings (the cross-check's own formula)."""
    return _min_width2([(Rational(x), Rational(y)) for x, y in vertices])


def _proof(scene, **kw):
    # The box proof (these tests are about it): the convex lemma, which settles a convex part
    # without boxes (proofs/passage.md section 9), is switched off unless asked for.
    kw.setdefault("lemma", False)
    with using(ExactField()):
        return prove_drop_off(problem_of(load_scene(scene)), **kw)


@pytest.fixture(scope="module")
def hexagon_result():
    with boxes_only():
        return drop_off(load_scene(HEXAGON))


def test_grasp_opening_above_the_width_passes_at_sigma0(hexagon_result):
    # The hexagon's minimum width (about 5.80) is below its grasp opening (about 7.14): off the
    # fingers it turns and passes through the gap without any opening, sigma1 = sigma0 exactly,
    # while the paper's water filling (the part carried on the fingers) reports more.
    p = problem_of(load_scene(HEXAGON))
    assert min_width2(HEXAGON["vertices"]) < p.sigma0_squared
    r = hexagon_result.passage
    assert r.certified and r.lam_lower == 1 and r.lam_upper > 1
    assert r.sigma1 * r.sigma1 == p.sigma0_squared
    assert r.chain and r.lift is not None
    # The guess was the minimum width (below sigma0: candidate 0), settled by one chain.
    assert r.hint_index == 0 and r.steps[-1] == ("chain", 0, True)
    assert all(kind == "chain" for kind, _, _ in r.steps)


def test_convex_sigma1_is_the_minimum_width_in_two_tests():
    # The guess for a convex part is its minimum width (computed by the engine); the proof is
    # one chain in the gap above it and one seal in the gap below, checked here against the
    # width computed independently from the vertices.
    r = _proof(DIAMOND, budget_seconds=600)
    assert r.certified
    assert r.sigma1 * r.sigma1 == min_width2(DIAMOND["vertices"])
    assert compare(r.lower, r.sigma1) < 0 and compare(r.sigma1, r.upper) <= 0
    assert r.hint_index == 1 and r.steps == [("chain", 1, True), ("seal", 0, True)]


def test_a_wrong_hint_is_corrected_by_bisection():
    # The hexagon's water filling (7.77, candidate 1) is not its drop-off opening (sigma0 =
    # 7.14, candidate 0): started at the hint, the chain above candidate 1 holds, the seal
    # below it cannot, and the bisection's chain above candidate 0 settles it.
    p = problem_of(load_scene(HEXAGON))
    hint = drop_off(load_scene(HEXAGON), fast=True).paper_sigma1
    with using(ExactField()):
        r = prove_drop_off(p, hint=hint, budget_seconds=600, guess="hint", lemma=False)
    assert r.hint_index == 1
    assert r.steps[0] == ("chain", 1, True) and r.steps[-1] == ("chain", 0, True)
    assert ("seal", 0, True) not in r.steps
    assert r.certified and r.lam_lower == 1 and r.sigma1 * r.sigma1 == p.sigma0_squared


@pytest.mark.slow
def test_bisection_from_the_start():
    p = problem_of(load_scene(HEXAGON))
    with using(ExactField()):
        b = prove_drop_off(p, budget_seconds=600, guess="none", lemma=False)
    assert b.hint_index is None and b.steps[0] == ("chain", 1, True) and b.steps[-1] == ("chain", 0, True)
    assert b.certified and b.sigma1 * b.sigma1 == p.sigma0_squared


def test_the_api_headline_and_the_paper_value_side_by_side(hexagon_result):
    s = load_scene(HEXAGON)
    fast = drop_off(s, fast=True)
    assert fast.passage is None and fast.paper_sigma1 == fast.sigma1
    res = hexagon_result
    assert res.passage.certified
    assert res.paper_sigma1 == fast.sigma1  # the water filling is kept unchanged
    assert res.sigma1 * res.sigma1 == problem_of(s).sigma0_squared and res.margin == 0
    assert any("paper_sigma1" in n for n in res.notes)
    back = pickle.loads(pickle.dumps(res))
    assert back.sigma1 == res.sigma1 and back.passage.certified and back.passage.tree is None


def test_a_budget_gives_a_bracket_never_a_guess():
    with boxes_only():
        res = drop_off(load_scene(DIAMOND), max_boxes=2000)
    assert res.passage.budget == "max_boxes" and not res.passage.certified
    assert res.sigma1 is None and res.margin is None
    assert res.paper_sigma1 is not None
    lo = res.passage.lower
    assert lo is not None and compare(lo, res.sigma0) >= 0
    assert any("bracket" in n for n in res.notes)


@pytest.mark.parametrize("scene", [REFLEX_CORNER, LIFT_NEAR_LINE, HEXAGON], ids=["reflex", "lift", "hexagon"])
def test_the_box_budget_is_never_exceeded(scene, monkeypatch):
    # A chain's tube once split 1.5 million boxes in one batch past a 400 k budget (12 GiB):
    # the subdivision may reach the budget, never pass it, at any moment of the proof.
    from exactgrasp.basket import boxes

    most = watch_sizes(monkeypatch, boxes.PassageTree)
    r = _proof(scene, budget_seconds=60, max_boxes=1500, lemma=False)  # the hexagon is convex: boxes
    assert r.budget == "max_boxes" and not r.certified
    assert most[0] <= 1500 and r.boxes <= 1500


def test_translation_and_mirror_keep_the_candidates_exactly():
    base = problem_of(load_scene(SCENES["step-block"]))
    moved = {"vertices": [[str(Rational(x) + Rational(7, 3)), str(Rational(y) - 5)] for x, y in SCENES["step-block"]["vertices"]],
             "center_of_mass": [str(Rational(SCENES["step-block"]["center_of_mass"][0]) + Rational(7, 3)),
                                str(Rational(SCENES["step-block"]["center_of_mass"][1]) - 5)],
             "fingers": [[str(Rational(x) + Rational(7, 3)), str(Rational(y) - 5)] for x, y in SCENES["step-block"]["fingers"]]}
    mirror = {"vertices": [[str(-Rational(x)), y] for x, y in SCENES["step-block"]["vertices"][::-1]],
              "center_of_mass": [str(-Rational(SCENES["step-block"]["center_of_mass"][0])),
                                 SCENES["step-block"]["center_of_mass"][1]],
              "fingers": [[str(-Rational(x)), y] for x, y in SCENES["step-block"]["fingers"][::-1]]}
    with using(ExactField()):
        a = distinct_values(passage_candidates(base))
        for other in (moved, mirror):
            b = distinct_values(passage_candidates(problem_of(load_scene(other))))
            assert len(a) == len(b) and all(compare(x, y) == 0 for x, y in zip(a, b))


@pytest.mark.slow
@pytest.mark.parametrize("how", ["translate", "mirror"])
def test_translation_and_mirror_keep_sigma1_exactly(how):
    sc = SCENES["step-block"]
    if how == "translate":
        f = lambda p: [str(Rational(p[0]) + Rational(7, 3)), str(Rational(p[1]) - 5)]  # noqa: E731
        other = {"vertices": [f(v) for v in sc["vertices"]], "center_of_mass": f(sc["center_of_mass"]),
                 "fingers": [f(x) for x in sc["fingers"]]}
    else:
        f = lambda p: [str(-Rational(p[0])), p[1]]  # noqa: E731
        other = {"vertices": [f(v) for v in sc["vertices"][::-1]], "center_of_mass": f(sc["center_of_mass"]),
                 "fingers": [f(x) for x in sc["fingers"][::-1]]}
    a, b = _proof(sc, budget_seconds=600), _proof(other, budget_seconds=600)
    assert a.certified and b.certified and a.sigma1 == b.sigma1


def test_frame_puts_the_basket_side_up_and_the_fingers_on_the_axis():
    for sc in (DIAMOND, HEXAGON, *SCENES.values()):
        p = problem_of(load_scene(sc))
        f = frame_of(p)
        x = [f.point(q) for q in p.finger_points]
        assert sorted(x) == [(0, 0), (1, 0)]
        # The basket side is the upper side of the finger line (the world's +y side).
        up = f.vector((Rational(0), Rational(1)))
        assert up[1] > 0


def test_finger_at_the_centre_of_mass_candidates_are_distances():
    # A cup (centre of mass in its cavity, outside the part): class 4 lists the squared
    # distances from the centre of mass to the features, over sigma0^2.
    p = problem_of(load_scene(SCENES["deep-cup"]))
    c4 = [c.mu for c in passage_candidates(p, classes=(4,)) if c.kind is PassageKind.FINGER_AT_COM]
    b = p.center_of_mass
    s0 = p.sigma0_squared
    assert c4 and all(c > 1 for c in c4)
    expect = {norm2(sub(v, b)) / s0 for v in p.polygons[0].vertices}
    assert expect & set(c4)


def test_sqrt_exact_of_an_algebraic_number():
    with using(ExactField()):
        p = problem_of(load_scene(SCENES["deep-cup"]))
        alg = [c.mu for c in passage_candidates(p, classes=(3,)) if c.kind is PassageKind.WALL_EDGES]
    for mu in alg[:3]:
        r = sqrt_exact(mu)
        assert compare(r * r, mu) == 0 and compare(r, 0) > 0


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(SCENES) + ["lift-near-line", "reflex-corner"])
def test_non_convex_scenes_against_the_brute_force(name):
    """Against the independent voxel search with the definition's rule (``rule="com-gap"``: the
    centre of mass crosses the finger line only between the fingers, proofs/passage.md section 1),
    so both sides are checked whatever the centre of mass: the part passes at 1.1 sigma1 and, when
    0.9 sigma1 is an opening, not at 0.9 sigma1.  The deep cup's centre of mass is in its cavity
    (it passes at sigma0), the step block's is interior, lift-near-line's is close above the line.
    """
    bf = pytest.importorskip("bruteforce")
    sc = {"lift-near-line": LIFT_NEAR_LINE, "reflex-corner": REFLEX_CORNER}.get(name) or SCENES[name]
    r = _proof(sc, budget_seconds=120)
    assert r.certified
    s1 = float(r.sigma1)
    s0 = float(r.sigma0)
    com = [float(Rational(c)) for c in load_scene(sc).center_of_mass]
    assert bf.brute_force_passes(sc["vertices"], sc["fingers"], 1.1 * s1, cells=24, com=com, rule="com-gap")
    if 0.9 * s1 > s0:
        assert not bf.brute_force_passes(sc["vertices"], sc["fingers"], 0.9 * s1, cells=24, com=com,
                                         rule="com-gap")
    if name == "deep-cup":
        assert s1 == pytest.approx(s0)


def test_a_lift_towards_the_finger_line_is_kept_off_it():
    # The centre of mass starts just above the finger line and the first exact lift would take it
    # across off the gap (the wall): the proof keeps the lift's first part, so the upper bound
    # has a start (it had none: "the lift crosses the finger line").
    r = _proof(LIFT_NEAR_LINE, budget_seconds=60, max_boxes=3000)
    assert not any("crosses the finger line" in n for n in r.notes), r.notes


def _in_box(bb, p):
    x, y, chart, t, lam = p
    return bb[0] <= x <= bb[1] and bb[2] <= y <= bb[3] and bb[4] == chart and bb[5] <= t <= bb[6] and bb[7] <= lam <= bb[8]


def test_the_upper_chain_checked_exactly_at_its_corners(hexagon_result):
    """An exact re-check of the chain's claims at every corner and centre of every leaf (rational
    poses, exact rotations): no finger in the interior of its polygon, consecutive leaves share a
    point (across the finger line only inside the gap), the lift ends in the first leaf at the
    grasp opening, and the last leaf's poses are all beyond the finger line."""
    from itertools import product

    from exactgrasp.basket.boxes import rotation_of
    from exactgrasp.geometry.polygon import point_in_polygon

    r = hexagon_result.passage
    t = r.tree
    assert t is not None
    Qa, Qb = t.polygons
    b = t.b
    boxes = [t.bounds(t.key(i)) for i in r.chain]
    e = r.lift.end(problem_of(load_scene(HEXAGON)).center_of_mass)
    c1 = r.frame.point((e[0], e[1]))
    assert _in_box(boxes[0], (c1[0], c1[1], 0, e[2], Rational(1)))
    lam_hi = r.lam_upper
    for bb in boxes:
        assert bb[8] <= lam_hi
        for x, y, tt, lam in product((bb[0], bb[1], (bb[0] + bb[1]) / 2), (bb[2], bb[3]), (bb[5], bb[6]),
                                     (bb[7], bb[8])):
            co, si = rotation_of(bb[4], tt)
            for Q, fx in ((Qa, Rational(0)), (Qb, lam)):
                vx, vy = fx - x, -y
                p = (b[0] + co * vx + si * vy, b[1] - si * vx + co * vy)
                assert not point_in_polygon(Q.vertices, p, strict=True)
    for A, B in zip(boxes, boxes[1:]):
        lo = [max(A[k], B[k]) for k in (0, 2, 7)]
        hi = [min(A[k + 1], B[k + 1]) for k in (0, 2, 7)]
        assert all(a <= h for a, h in zip(lo, hi))
        if (A[2] >= 0) != (B[2] >= 0):  # across the finger line: through the gap
            assert hi[0] > 0 and lo[0] < hi[2]
    last = boxes[-1]
    for x, y, tt in product((last[0], last[1]), (last[2], last[3]), (last[5], last[6])):
        co, si = rotation_of(last[4], tt)
        for Q in (Qa, Qb):
            for v in Q.vertices:
                assert y + si * (v[0] - b[0]) + co * (v[1] - b[1]) < 0


def test_no_candidate_above_sigma0_is_settled_by_a_chain():
    # A square (minimum width 2 sqrt 2) held in a V by fingers 3 apart: no candidate opening lies
    # above sigma0, so sigma0 is the only value sigma1 can take, proved by an upper chain alone --
    # the convex identity sigma1 = max(sigma0, width) = 3; the certificate verifies.
    from exactgrasp.io.certificate import dropoff_certificate
    from exactgrasp.numbers.kernel import compare
    from exactgrasp.verify import verify

    s = load_scene({"vertices": [["-2", "0"], ["0", "-2"], ["2", "0"], ["0", "2"]],
                    "fingers": [["-3/2", "-1/2"], ["3/2", "-1/2"]]})
    d = drop_off(s)
    assert d.passage.certified and compare(d.sigma1, Rational(3)) == 0
    rep = verify(json.loads(json.dumps(dropoff_certificate(s, d))))
    assert rep.verdict == "verified", (rep.failure, rep.unchecked)


def test_a_finger_in_a_reflex_corner_gets_an_upper_chain_within_a_small_box_budget():
    """The chain search never routes through a leaf it can neither use nor split (one holding the
    grasp pose, where a finger touches the part): with a finger in a reflex corner every chain
    used to end there, at every level (no upper bound within 200k boxes).  Now one within 10k
    boxes; it is an upper bound of sigma1 = 3 (the brute force, rule com-gap at 48 cells,
    passes at 3.1 and not at 2.9)."""
    r = _proof(REFLEX_CORNER, hint=Rational(3), budget_seconds=120, max_boxes=10000)
    assert r.upper is not None, (r, r.steps)
    assert compare(r.upper, 3) >= 0 and r.chain


def test_the_search_cuts_gaps_at_the_checkers_saddle_values():
    """The certificate checker's enumeration keeps the vertex pair at the reflex corner a finger
    sits in (mu = 147968/80545, below the answer); section V's conditions drop it.  The search's
    list holds it too, so that no certified bracket holds a second value of the checker's."""
    from exactgrasp.basket.proved_dropoff import _checker_saddles
    from exactgrasp.verify.passage_values import saddle_values

    p = problem_of(load_scene(REFLEX_CORNER))
    cands = passage_candidates(p)
    extra = _checker_saddles(p, cands)
    mus = distinct_values(cands + extra)
    assert any(compare(m, Rational(147968, 80545)) == 0 for m in mus)
    assert not any(compare(c.mu, Rational(147968, 80545)) == 0 for c in cands)
    top = max(mus, key=float)
    for v in saddle_values(p.polygons, p.sigma0_squared, Rational(1), top):
        assert any(compare(v.mu, m) == 0 for m in mus), v.describe()


@pytest.mark.slow
def test_a_finger_in_a_reflex_corner_is_certified_and_verified():
    """The full flow on the reflex corner: certified sigma1 = 3 within 200k boxes (124k; it took
    about 50k before the proof's search changed, 151k at c534197), the certificate verified by
    the independent checker."""
    from exactgrasp.io.certificate import dropoff_certificate
    from exactgrasp.verify import verify

    s = load_scene(REFLEX_CORNER)
    d = drop_off(s, budget_seconds=300, max_boxes=200000)
    assert d.passage.certified, d.passage
    assert compare(d.sigma1, Rational(3)) == 0
    rep = verify(json.loads(json.dumps(dropoff_certificate(s, d))))
    assert rep.verdict == "verified", (rep.failure, rep.unchecked)


#: A convex triangle whose minimum width (4.72896) is within 0.4 % of its grasp opening (4.71189):
#: a box seal must resolve that clearance at every orientation, and with a 30 s budget the box
#: proof stops with the bracket (4.71, 6.92] (random cross-check seed 61, scene 22 of its
#: failures).  The convex lemma (proofs/passage.md section 9) settles it exactly, without boxes.
THIN_CLEARANCE = {"vertices": [["-10", "6"], ["12", "9"], ["-1", "12"]],
                  "fingers": [["-149/104", "609/52"], ["6563/11832", "58681/7888"]]}
#: A convex quadrilateral whose centre of mass lies *below* the finger line in the normalised
#: frame (the line through its interior, the support lines at the contacts meeting below it:
#: hypothesis (H4b) of section 9); width within 0.9 % of sigma0.
COM_BELOW = {"vertices": [["80/17", "-150/17"], ["147/29", "140/29"], ["-14/5", "48/5"], ["-9/5", "12/5"]],
             "fingers": [["-135276436381827/67418270637580", "327566755020387/84272838296975"],
                         ["312778443453283921/61868484636077880", "26744028095537027/6186848463607788"]]}


@pytest.mark.parametrize("scene", [THIN_CLEARANCE, COM_BELOW, DIAMOND, HEXAGON], ids=["thin", "com-below", "diamond",
                                                                                     "hexagon"])
def test_the_convex_lemma_gives_max_of_sigma0_and_the_width(scene):
    # The width computed here from the vertices, independently of the engine and the checker.
    p = problem_of(load_scene(scene))
    r = _proof(scene, budget_seconds=5, lemma=True)
    assert r.method == "convex-lemma" and r.certified and r.boxes == 0 and r.seconds < 5
    w2 = min_width2(scene["vertices"])
    assert r.sigma1 * r.sigma1 == max(w2, p.sigma0_squared)
    assert r.mu == max(w2 / p.sigma0_squared, Rational(1))
    assert r.lower == r.sigma1 == r.upper
    if w2 > p.sigma0_squared:
        assert r.critical and all(c.kind is PassageKind.SADDLE for c in r.critical)


def test_the_thin_clearance_part_through_the_front_door():
    res = drop_off(load_scene(THIN_CLEARANCE), budget_seconds=5)
    assert res.passage.method == "convex-lemma" and res.sigma1 * res.sigma1 == min_width2(THIN_CLEARANCE["vertices"])
    assert pickle.loads(pickle.dumps(res)).passage.sigma1 == res.sigma1


#: A convex pentagon hanging from the fingers: the finger line crosses it near its top, the
#: support lines at the contacts (two vertices) meet above the line, and the part drops straight
#: down at sigma0 although its width is larger -- hypothesis (H4) fails, the lemma must not apply.
HANGING = {"vertices": [["-2", "-4"], ["3", "-4"], ["1", "0"], ["1/2", "1/2"], ["0", "0"]],
           "fingers": [["0", "0"], ["1", "0"]]}


def test_the_convex_lemma_refuses_a_part_hanging_below_the_fingers():
    from exactgrasp.basket.proved_dropoff import convex_lemma

    p = problem_of(load_scene(HANGING))
    assert p.polygons[0].is_convex and min_width2(HANGING["vertices"]) > p.sigma0_squared
    assert convex_lemma(p, frame_of(p)) is None
    r = _proof(HANGING, max_boxes=3000, lemma=True)
    assert r.method == "boxes"


def test_a_test_stops_at_the_end_of_its_time_share():
    # proofs/passage.md section 8: a seal or a chain runs for its share of the budget (in
    # seconds, not rounds): past the share's end neither refines a single box.
    import time

    from exactgrasp.basket.proved_dropoff import _Search
    from exactgrasp.basket.boxes import PassageDomain, PassageTree

    p = problem_of(load_scene(REFLEX_CORNER))
    fr = frame_of(p)
    P = p.polygons[0]
    from exactgrasp.geometry.polygon import Polygon

    Q = Polygon.from_vertices([fr.point(v) for v in P.vertices])
    b = fr.point(p.center_of_mass)
    tree = PassageTree((Q, Q), b, PassageDomain.of(Rational(8), Rational(3)))
    tree.uniform(1)
    s = _Search(tree, (b[0], b[1], 0, Rational(0), Rational(1)), time.monotonic() + 60, 10 ** 6)
    n = tree.size()
    s.slice_end = time.monotonic() - 1
    assert s.seal(Rational(5, 4), rounds=50) is None and tree.size() == n
    assert s.chain(tree.leaves()[0], Rational(5, 4), 1.1, rounds=50) is None and tree.size() == n
    assert s.budget is None  # the share ran out, not the budget
    s.slice_end = None
    s.seal(Rational(5, 4), rounds=1)
    assert tree.size() > n


#: A notched block (random cross-check seed 31-36, scene 4 of the 45 that stopped): the water
#: filling's hint (candidate 5, 1.9328 sigma0) is below the answer (candidate 6, 2.1778), and the
#: seal in the answer's own gap can never hold.  With round shares the search spent 73 of the 97
#: CPU seconds it needed on that seal; with time shares it certifies in about 15-30 s of CPU (the
#: test's wall budget leaves room for a loaded machine).
NOTCH_ABOVE_HINT = {"vertices": [["0", "-1"], ["-6", "-1"], ["-6", "-9"], ["-4", "-9"], ["-7/2", "-5"], ["-3", "-9"],
                                 ["0", "-9"]], "fingers": [["-6", "-2045/368"], ["-5323/1495", "-8199/1495"]]}


@pytest.mark.slow
def test_a_hint_below_the_answer_is_overcome():
    from exactgrasp.io.certificate import dropoff_certificate
    from exactgrasp.verify import verify

    s = load_scene(NOTCH_ABOVE_HINT)
    res = drop_off(s, budget_seconds=300)
    r = res.passage
    assert r.certified and compare(r.mu, Rational(2)) > 0, r
    assert abs(float(r.sigma1 / r.sigma0) - 2.17782) < 1e-4
    assert verify(json.loads(json.dumps(dropoff_certificate(problem_of(s), res)))).verdict == "verified"
    # Started at the water filling's candidate instead of the voxel planner's guess: the same
    # answer (the guess orders the tests, nothing else).
    with using(ExactField()):
        h = prove_drop_off(problem_of(s), hint=res.paper_sigma1, budget_seconds=300, guess="hint", lemma=False)
    assert h.hint_index == 5 and h.first_guess == "hint" and h.certified and h.mu == r.mu, h


def _reflex_search():
    """A drop-off search on the reflex corner's normalised problem, its tree uniform at level 2."""
    import time

    from exactgrasp.basket.boxes import PassageDomain, PassageTree
    from exactgrasp.basket.proved_dropoff import _Search
    from exactgrasp.geometry.polygon import Polygon

    p = problem_of(load_scene(REFLEX_CORNER))
    fr = frame_of(p)
    Q = Polygon.from_vertices([fr.point(v) for v in p.polygons[0].vertices])
    b = fr.point(p.center_of_mass)
    tree = PassageTree((Q, Q), b, PassageDomain.of(Rational(8), Rational(3)))
    tree.uniform(2)
    return tree, _Search(tree, (b[0], b[1], 0, Rational(0), Rational(1)), time.monotonic() + 60, 10 ** 6)


def test_the_seal_flood_is_scipys_search_on_the_explicit_graph():
    # _Search._bfs reads the flood off the tree's adjacency rows level by level; scipy's
    # breadth-first search on the explicit graph (_Search._graph, the outer node and the
    # virtual source included, its rows sorted) is the independent check: the same order, the same search tree,
    # at several levels of a tree refined unevenly (stale arcs in the rows, leaves split since).
    import numpy as np
    from scipy.sparse.csgraph import breadth_first_order

    tree, s = _reflex_search()
    rng = np.random.default_rng(7)
    checked = 0
    for level in (Rational(9, 8), Rational(3, 2), Rational(5, 2)):
        for _ in range(3):
            live = tree.leaves()
            tree.split(rng.choice(live, size=min(len(live), 300), replace=False))
            el = s.eligible_lower(level)
            for outer in (True, False):
                n = tree.n
                G = s._graph(el, outer, s.starts())
                G.sum_duplicates()  # rows sorted: the order _bfs keeps
                want_order, want_pred = breadth_first_order(G, n, directed=True, return_predecessors=True)
                order, pred = s._bfs(el, outer, s.starts())
                assert order.tolist() == want_order.tolist()
                assert pred.tolist() == want_pred.tolist()
                checked += len(order)
    assert checked > 1000


def _with_extra_candidates(monkeypatch, mus):
    """Make the search's candidate list a superset: extra values only cost tests (the proof
    never relies on a candidate being real, only on every real one being listed)."""
    from exactgrasp.basket import proved_dropoff as PD
    from exactgrasp.basket.sigma_critical import PassageCritical

    real = PD.passage_candidates
    monkeypatch.setattr(PD, "passage_candidates",
                        lambda p: real(p) + [PassageCritical(PassageKind.SADDLE, m, (None, None)) for m in mus])


def test_two_candidates_closer_than_a_level_separates_are_bracketed_not_an_error(monkeypatch):
    # The diamond passes at its width 2 sqrt(2) (mu = 2 over sigma0 = 2).  A second candidate
    # 2^-60 above the answer leaves no 48-bit level between the two: that gap is not tested,
    # and the proof reports the two-candidate bracket (both sides proved) with a note, instead
    # of stopping with an engine limit before any box.
    _with_extra_candidates(monkeypatch, [Rational(2) + Rational(1, 2 ** 60)])
    r = _proof(DIAMOND, budget_seconds=120)
    assert not r.certified and r.boxes > 0
    assert r.lower is not None and r.upper is not None
    s1 = sqrt_exact(Rational(8))
    assert compare(r.lower, s1) < 0 < compare(r.upper, s1)
    assert compare(r.lam_lower * r.lam_lower, 2) < 0 and compare(r.lam_upper * r.lam_upper, Rational(2) + Rational(1, 2 ** 60)) > 0
    assert any("two candidates closer" in n for n in r.notes), r.notes


def test_an_untestable_gap_away_from_the_answer_does_not_stop_the_proof(monkeypatch):
    _with_extra_candidates(monkeypatch, [Rational(3), Rational(3) + Rational(1, 2 ** 60)])
    r = _proof(DIAMOND, budget_seconds=120)
    assert r.certified and r.mu == 2, (r, r.steps, r.notes)
    assert any("too narrow for a test" in n for n in r.notes)


#: A block with a V notch in its top edge, finger 1 in the notch's reflex corner (8, 3), finger 2
#: on the bottom edge (random rate run, seed 17).  Its leaves holding the grasp pose stayed as
#: wide as the gap (the old rule stopped their splitting at ``4 (level - 1)``), and every seal
#: just below the answer leaked through them from the grasp to a leaf at the finger line
#: rotated by 53 degrees: no certificate in 400k boxes.
NOTCH_CORNER = {"vertices": [["3", "-2"], ["14", "-2"], ["14", "8"], ["9", "8"], ["8", "3"], ["7", "8"], ["3", "8"]],
                "fingers": [["8", "3"], ["235/28", "-2"]]}


@pytest.mark.slow
@pytest.mark.parametrize("factor", [0.05, 4.0], ids=["now", "old-rule"])
def test_the_grasp_leaves_are_split_on_a_leak(factor, monkeypatch):
    from exactgrasp.basket import proved_dropoff as PD

    monkeypatch.setattr(PD._Search, "start_factor", factor)
    r = _proof(NOTCH_CORNER, budget_seconds=90, max_boxes=350000)
    if factor < 1:
        assert r.certified, (r, r.steps)
    else:
        assert not r.certified, "the old rule certified: this test no longer pins the start leaves"


def test_a_chain_round_halves_its_tube_at_most_twice():
    # proofs/passage.md section 8, "A chain round": the way's unresolved leaves and their
    # unresolved mixed neighbours are halved, and the children that still need it once more;
    # nothing born in the round is split a third time in it (halving the children twice more,
    # as before, spent a chain below the answer's boxes and left the seal beside it no room).
    import numpy as np

    from exactgrasp.basket.boxes import FREE

    tree, s = _reflex_search()
    live = tree.leaves()
    free_above = live[(tree.cls[live] == FREE) & tree.upper_side[live] & ~tree.lower_target[live]]
    start = int(free_above[0])
    again = 0
    for _ in range(4):
        before = tree.n
        way = s.chain(start, Rational(5, 2), 2.0, rounds=1)
        born = np.arange(before, tree.n)
        split = born[~tree.alive[born]]
        again += len(split)
        kids = np.concatenate([tree.kid[split], tree.kid[split] + 1]).astype(np.int64)
        assert tree.alive[kids].all(), "a leaf born in the round was halved a third time in it"
        if way is not None or not tree.alive[start]:
            break
    assert again > 0  # the children were halved once more


#: A J-shaped hook (issue-14 rate run, seed 179 no. 18): a finger in the reflex corner where the
#: hook meets the stem, the other on the stem's outer side.  sigma1 is the first candidate above
#: sigma0 (1.23259 sigma0): the chain above it holds at once, the seal below it needs about 200 k
#: boxes, and with the default 30 s budget the chains below the answer that the walk down tries
#: beside it used to fill the 500 k box budget first (proofs/passage.md section 8, "A chain
#: round"; ``test_a_chain_round_halves_its_tube_at_most_twice`` pins the change).  Here with a
#: budget a loaded machine cannot miss: the whole flow, the certificate and one forgery.
J_HOOK = {"vertices": [["3", "-3"], ["3", "4"], ["1", "4"], ["1", "3"], ["2", "3"], ["2", "-2"], ["1", "-2"], ["1", "-3"]],
          "fingers": [["2", "3"], ["3", "57/16"]]}


@pytest.mark.slow
def test_a_finger_in_the_reflex_corner_of_a_hook_is_certified_within_the_box_budget():
    from exactgrasp.io.certificate import dropoff_certificate
    from exactgrasp.verify import verify

    s = load_scene(J_HOOK)
    d = drop_off(s, budget_seconds=240, max_boxes=500000)
    r = d.passage
    assert r.certified, (r, r.steps)
    assert abs(float(r.sigma1 / r.sigma0) - 1.23259) < 1e-4 and compare(r.lam_lower, 1) > 0
    c = json.loads(json.dumps(dropoff_certificate(problem_of(s), d)))
    assert verify(c).verdict == "verified"
    # A lower bound raised above the claimed value is caught.
    forged = json.loads(json.dumps(c))
    forged["passage"]["lam_lower"] = forged["passage"]["lam_upper"]
    try:
        rep = verify(forged)
        assert not (rep.ok and rep.verdict == "verified")
    except Exception as exc:  # refused as malformed
        assert "lam" in str(exc) or exc.__class__.__name__ == "InvalidCertificateError"


def _fake_tests(monkeypatch, cost):
    """Replace the search's two tests by fakes that never hold (a chain's cheapest way costing
    ``cost(k)`` at its ``k``-th attempt) and run the search for 12 of them."""
    from exactgrasp.basket import proved_dropoff as PD

    calls = []

    def chain(self, start, level, within, rounds=40, goal=None, guide=None):
        if goal is None:
            self.way_cost = min(self.way_cost, cost(sum(1 for c in calls if c == "chain")))
            calls.append("chain")
        return None

    def seal(self, level, rounds=200, paths=16):
        calls.append("seal")
        return None

    monkeypatch.setattr(PD._Search, "chain", chain)
    monkeypatch.setattr(PD._Search, "seal", seal)
    r = _proof(REFLEX_CORNER, stop=lambda: len(calls) >= 12, budget_seconds=60)
    assert r.budget == "stopped" and len(r.steps) == 12, r.steps
    return [k for k, _, _ in r.steps]


def test_a_chain_that_makes_no_progress_yields_its_turn_to_the_seal(monkeypatch):
    # proofs/passage.md section 8, "Progress": of a chain and a seal in neighbouring gaps one can
    # never succeed; a chain whose cheapest way got no cheaper in an attempt counts that attempt
    # twice, so the seal beside it runs twice as often (the old rule alternated them strictly).
    kinds = _fake_tests(monkeypatch, lambda k: 100.0)
    # (The first two attempts are the evidence: the second made no progress.)
    assert kinds == ["chain", "seal", "chain"] + ["seal", "seal", "chain"] * 3, kinds
    # A chain whose way keeps getting cheaper keeps its turns: strict alternation.
    monkeypatch.undo()
    kinds = _fake_tests(monkeypatch, lambda k: 100.0 / 2 ** k)
    assert kinds == ["chain", "seal"] * 6, kinds
    # Stalled, then making progress again: the turns yielded are not won back (no two chains in
    # a row once the way gets cheaper).
    monkeypatch.undo()
    kinds = _fake_tests(monkeypatch, lambda k: 100.0 if k < 3 else 100.0 / 2 ** k)
    assert kinds == ["chain", "seal", "chain", "seal", "seal", "chain", "seal", "seal", "chain", "seal", "chain",
                     "seal"], kinds


def test_a_chain_records_the_cost_of_its_cheapest_way():
    # The evidence of progress the order reads (floats: it orders the tests, proves nothing).
    import math

    from exactgrasp.basket.boxes import FREE

    tree, s = _reflex_search()
    live = tree.leaves()
    start = int(live[(tree.cls[live] == FREE) & tree.upper_side[live] & ~tree.lower_target[live]][0])
    assert s.way_cost == math.inf
    s.chain(start, Rational(5, 2), 2.0, rounds=2)
    assert 0 < s.way_cost < math.inf
