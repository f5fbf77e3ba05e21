"""The proved escape (exactgrasp.basket.proved) and its format /3 certificate.

The proof brackets the escape level by boxes (``proofs/escape_critical_values.md`` section 5)
and names the one critical value inside the bracket.  These tests pin exact answers, check
that the answer moves with the part exactly as geometry says it must (translation, mirror,
scale), that a stopped proof reports a bound and never a value, and that a third party's
checker (exactgrasp.verify, which never imports the search) rejects every tampering of the
box evidence.
"""
from __future__ import annotations

import base64
import copy
import json
import os
from fractions import Fraction

import pytest

from _proof_helpers import watch_sizes
from exactgrasp import depth, load_scene
from exactgrasp.api import problem_of
from exactgrasp.io.certificate import depth_certificate
from exactgrasp.numbers.kernel import compare
from exactgrasp.verify import verify

EX = os.path.join(os.path.dirname(__file__), "..", "examples")


def _scene(name):
    with open(os.path.join(EX, name + ".json"), encoding="utf-8") as fh:
        return json.load(fh)


def _transform(d, f):
    """The scene with every point (vertices, fingers, centre of mass) mapped by ``f``."""
    d = copy.deepcopy(d)
    pts = lambda ps: [[str(c) for c in f(Fraction(p[0]), Fraction(p[1]))] for p in ps]  # noqa: E731
    d["vertices"] = pts(d["vertices"])
    d["fingers"] = pts(d["fingers"])
    if "center_of_mass" in d:
        d["center_of_mass"] = pts([d["center_of_mass"]])[0]
    return d


@pytest.fixture(scope="module")
def diamond():
    s = problem_of(load_scene(_scene("diamond")))
    r = depth(s)
    return s, r, json.loads(json.dumps(depth_certificate(s, r)))


def test_diamond_depth_is_sqrt2_minus_1_exactly(diamond):
    _, r, _ = diamond
    assert r.escape.certified and not r.caged
    # sqrt(2) - 1 is the positive root of d^2 + 2d - 1; the proved value is that root.
    assert r.depth.to_decimal(30) == "0.414213562373095048801688724210"
    assert compare(r.depth * r.depth + 2 * r.depth, 1) == 0
    assert r.escape.lower < r.depth + r.h0 <= r.escape.upper
    assert compare(r.fast_depth, r.depth) == 0


@pytest.mark.parametrize("name", ["diamond", pytest.param("hexagon", marks=pytest.mark.slow)])
def test_proved_depth_moves_with_the_part(name):
    d = _scene(name)
    base = depth(load_scene(d))
    assert base.escape.certified
    moved = depth(load_scene(_transform(d, lambda x, y: (x + Fraction(7, 3), y - Fraction(5, 2)))))
    assert compare(moved.depth, base.depth) == 0
    scaled = depth(load_scene(_transform(d, lambda x, y: (3 * x, 3 * y))))
    assert compare(scaled.depth, 3 * base.depth) == 0
    # A mirror image (x -> -x) reverses the orientation; the loader puts it back counter-clockwise.
    mirrored = depth(load_scene(_transform(d, lambda x, y: (-x, y))))
    assert compare(mirrored.depth, base.depth) == 0


def test_the_cups_contour_value_is_below_its_proved_depth():
    for name in ("cup",):
        r = depth(load_scene(_scene(name)))
        assert r.escape.certified
        assert compare(r.fast_depth, r.depth) <= 0


#: A finger in the reflex corner of an L-shaped part (random draw, seed 283): the escape passes a
#: two-contact vertex point on another component of the two-contact set, below every exit of
#: the grasp's contour (proofs/escape_critical_values.md section 6).
L_REFLEX = {"vertices": [["2", "-1"], ["2", "-7"], ["4", "-7"], ["4", "-3"], ["5", "-3"], ["5", "-1"]],
            "fingers": [["4", "-3"], ["2", "-9/8"]]}


def test_theorem1_is_not_a_lower_bound(monkeypatch):
    """The contour search's value and Theorem 1's first puncture lie above the proved escape
    height, and an exact route below them is checked by the independent checker."""
    from exactgrasp.basket import proved as pr
    from exactgrasp.numbers import Rational

    s = load_scene(L_REFLEX)
    r = depth(s)
    assert r.escape.certified and r.depth == Rational(89, 56)
    assert compare(r.fast_depth, r.depth) > 0 and compare(r.first_puncture, r.depth) > 0
    assert r.escape.critical[0].kind == "two-contact-vertex"
    # The proof with its upper level set just above the candidate: the route's certified
    # height 1431/896 is itself below the contour search's value.
    real = pr._level_between
    monkeypatch.setattr(pr, "_level_between", lambda a, b, f: real(a, b, Fraction(1, 160) if f == 15 / 16 else f))
    low = depth(s)
    up = low.escape.upper - low.escape.U0
    assert up == Rational(1431, 896) and compare(up, r.fast_depth) < 0
    rep = verify(json.loads(json.dumps(depth_certificate(problem_of(s), low))))
    assert rep.ok and rep.verdict == "verified"


def test_a_stopped_proof_reports_a_bound_not_a_value():
    s = problem_of(load_scene(_scene("hexagon")))
    r = depth(s, budget_seconds=0.0)
    assert r.depth is None and not r.escape.certified and r.escape.budget == "budget_seconds"
    assert any("stopped the proof" in n for n in r.notes)
    rep = verify(json.loads(json.dumps(depth_certificate(s, r))))
    assert rep.ok and rep.verdict == "partial"
    assert "budget" in rep.unchecked[0]


def test_the_certificate_verifies(diamond):
    _, _, c = diamond
    rep = verify(c)
    assert rep.ok and rep.verdict in ("verified", "partial"), rep.failure


def _rejected(c):
    """The checker refuses the certificate: a failed claim or a malformed-certificate error."""
    from exactgrasp.errors import InvalidCertificateError

    try:
        rep = verify(c)
    except InvalidCertificateError:
        return True
    return not rep.ok


def _bits(text):
    raw = base64.b64decode(text)
    return [(byte >> (7 - k)) & 1 for byte in raw for k in range(8)]


def _pack(bits):
    out = bytearray()
    for i in range(0, len(bits), 8):
        chunk = bits[i:i + 8] + [0] * (8 - len(bits[i:i + 8]))
        out.append(sum(b << (7 - k) for k, b in enumerate(chunk)))
    return base64.b64encode(bytes(out)).decode("ascii")


def test_tampered_boxes_are_rejected(diamond):
    _, r, c = diamond
    esc = c["escape"]
    # The domain moved: every box is somewhere else, the classifications no longer hold.
    t = copy.deepcopy(c)
    t["escape"]["domain"]["x0"] = str(Fraction(esc["domain"]["x0"]) + Fraction(1, 8))
    assert _rejected(t)
    # A box taken out of the sealed region leaves the region open to it.
    region = _bits(esc["region"])
    ones = [i for i, b in enumerate(region) if b][:12]
    assert ones
    for i in ones:
        t = copy.deepcopy(c)
        bits = list(region)
        bits[i] = 0
        t["escape"]["region"] = _pack(bits)
        assert _rejected(t), f"region leaf {i} removed and still accepted"
    # Levels restated to a stronger claim than the boxes prove.
    level = r.depth + r.h0
    t = copy.deepcopy(c)
    t["escape"]["lower"] = esc["upper"]
    assert _rejected(t)
    t = copy.deepcopy(c)
    t["escape"]["upper"] = esc["lower"]
    assert _rejected(t)
    t = copy.deepcopy(c)
    t["depth"] = str(Fraction(esc["lower"]) - Fraction(r.h0) + Fraction(1, 1000))
    assert Fraction(t["depth"]) + Fraction(r.h0) < float(level)
    assert _rejected(t)


def test_a_broken_chain_is_rejected(diamond):
    _, _, c = diamond
    chain = c["escape"]["chain"]
    assert len(chain) >= 3
    t = copy.deepcopy(c)
    t["escape"]["chain"] = [chain[0], chain[-1]]  # the first and last leaves do not touch
    t2 = copy.deepcopy(c)
    t2["escape"]["chain"] = []
    t3 = copy.deepcopy(c)
    t3["escape"]["lift"]["length"] = "1/1024"  # the lift ends inside the fingers' reach
    t4 = copy.deepcopy(c)
    t4["escape"]["chain"] = chain + [10 ** 6]  # no such leaf
    for k, x in enumerate((t, t2, t3, t4)):
        assert _rejected(x), k


def test_a_corrupted_tree_is_never_accepted_silently(diamond):
    _, _, c = diamond
    raw = bytearray(base64.b64decode(c["escape"]["tree"]))
    for k in range(0, min(len(raw), 24), 3):
        t = copy.deepcopy(c)
        bad = bytearray(raw)
        bad[k] ^= 0xFF
        t["escape"]["tree"] = base64.b64encode(bytes(bad)).decode("ascii")
        assert _rejected(t), f"tree byte {k} flipped and still accepted"


@pytest.mark.parametrize("k", [-30, pytest.param(-330, marks=pytest.mark.slow), pytest.param(400, marks=pytest.mark.slow)])
def test_the_proof_works_at_any_scale_and_offset(k):
    """Beyond the doubles' comfortable range the search runs on the exactly moved and scaled
    part (a similarity): the depth scales exactly and the certificate, in the part's own
    coordinates, verifies."""
    d = _scene("diamond")
    base = depth(load_scene(d))
    f = Fraction(10) ** k
    s = problem_of(load_scene(_transform(d, lambda x, y: (x * f + 7 * f * f, y * f - 3))))
    r = depth(s)
    assert r.escape.certified and compare(r.depth, base.depth * f) == 0
    rep = verify(json.loads(json.dumps(depth_certificate(s, r))))
    assert rep.ok, rep.failure


def test_unequal_disc_fingers_give_a_verified_two_polygon_certificate():
    """Disc fingers of radii 1/4 and 1/8: the proof runs on the certified polygonal problem
    (one polygon per finger, reduced at the front door); its format-/3 certificate states finger
    2's polygon and verifies."""
    d = dict(_scene("diamond"), finger_radius=["1/4", "1/8"])
    s = load_scene(d)
    r = depth(s)
    assert r.escape.certified and r.depth is not None
    c = json.loads(json.dumps(depth_certificate(s, r)))
    assert c["format"] == "exactgrasp-certificate/3" and "finger2_vertices" in c["scene"]
    rep = verify(c)
    assert rep.ok and rep.verdict == "verified", (rep.failure, rep.unchecked)


def test_a_plateau_of_both_fingers_on_one_edge_is_a_candidate(bench_scene):
    """The seeded 8-edge star rests flat on its bottom edge at 0.077 above the grasp: a plateau
    of both fingers on one edge, below the escape at 0.0877.  It must be a candidate (a flat
    ridge can join two lower regions), so the proof's lower bound has to pass it; the checker's
    own enumeration has it, and the certificate verifies."""
    s = problem_of(load_scene(bench_scene("star-8")))
    r = depth(s)
    assert r.escape.certified and r.depth is not None
    from exactgrasp.basket.critical import CriticalKind, critical_values

    plateaus = [c for c in critical_values(s) if c.kind == CriticalKind.CONTOUR_PLATEAU
                and c.features[0] == c.features[1]]
    assert any(0 < float(c.height - r.h0) < float(r.depth) for c in plateaus)
    assert r.escape.lower - r.h0 > max(float(c.height - r.h0) for c in plateaus if c.height - r.h0 < r.depth)
    rep = verify(json.loads(json.dumps(depth_certificate(s, r))))
    assert rep.ok and rep.verdict == "verified", rep.failure


@pytest.mark.parametrize("name", ["cup", "hexagon", "notched-block"])
def test_the_box_budget_is_never_exceeded(name, monkeypatch):
    # One batch of splits (a seal round's leaks and their halves, a way's tube) once carried the
    # subdivision a few per cent past its budget: it may reach the budget, never pass it.
    from exactgrasp.basket import boxes

    most = watch_sizes(monkeypatch, boxes.BoxTree)
    r = depth(load_scene(os.path.join(EX, f"{name}.json")), budget_seconds=60, max_boxes=1500)
    assert r.escape.budget == "max_boxes" and not r.escape.certified
    assert most[0] <= 1500 and r.escape.boxes <= 1500
