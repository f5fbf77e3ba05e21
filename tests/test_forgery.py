"""A forgery corpus: certificates that overstate are never *verified* (issue 20).

Each forgery starts from a genuine certificate and changes what it claims or what it is about;
``verify`` must reject it, refuse it as malformed, or at most call it *partial* -- never
"verified".  The genuine format-/3 certificate without a drop-off claim is verified: the box
evidence proves the bracket and the checker's own enumeration (verify/critical.py) shows the
depth is the only critical value inside it.  So is the hexagon's certificate of the proved depth
*and* the proved drop-off opening (``passage``: its box evidence and the checker's own
enumeration of candidate openings, verify/passage_values.py); tests/test_verify_passage.py
holds the passage's own forgery corpus.
"""
from __future__ import annotations

import copy
import json
import os

import pytest

from exactgrasp import depth, drop_off, load_scene
from exactgrasp.api import problem_of
from exactgrasp.errors import InvalidCertificateError
from exactgrasp.io.certificate import depth_certificate
from exactgrasp.numbers import Rational
from exactgrasp.verify import verify

EX = os.path.join(os.path.dirname(__file__), "..", "examples")


def _load(name):
    with open(os.path.join(EX, name + ".json"), encoding="utf-8") as fh:
        return json.load(fh)


@pytest.fixture(scope="module")
def genuine():
    s = problem_of(load_scene(_load("diamond")))
    r = depth(s)
    proved = json.loads(json.dumps(depth_certificate(s, r)))
    with_dropoff = json.loads(json.dumps(depth_certificate(s, r, drop_off(s, fast=True))))
    fast = json.loads(json.dumps(depth_certificate(s, depth(s, fast=True), drop_off(s, fast=True))))
    h = problem_of(load_scene(_load("hexagon")))
    # The box proof of the drop-off opening (the hexagon is convex: the convex lemma would
    # settle it without boxes, proofs/passage.md section 9; its forgeries are in
    # tests/test_verify_passage.py).
    import exactgrasp.basket.proved_dropoff as pd

    with pytest.MonkeyPatch.context() as m:
        m.setattr(pd, "convex_lemma", lambda problem, fr: None)
        with_passage = json.loads(json.dumps(depth_certificate(h, depth(h), drop_off(h))))
    return proved, with_dropoff, fast, with_passage


def _verdict(c):
    try:
        rep = verify(c)
    except InvalidCertificateError:
        return "malformed"
    return rep.verdict if rep.ok else "rejected"


def test_genuine_verdicts(genuine):
    proved, with_dropoff, fast, with_passage = genuine
    assert _verdict(proved) == "verified"
    assert _verdict(with_dropoff) == "partial"  # sigma1's water filling is not proved
    assert _verdict(fast) == "partial"  # the contour search's depth is not the escape proved
    assert "drop_off" not in with_passage and with_passage["passage"]["certified"]
    assert _verdict(with_passage) == "verified"  # the depth and sigma1, both proved


def _forgeries(c):
    """(name, forged certificate) pairs."""
    out = []

    def f(name, fn):
        d = copy.deepcopy(c)
        fn(d)
        out.append((name, d))

    f("depth restated higher", lambda d: d.__setitem__("depth", "1/2"))
    f("depth restated lower", lambda d: d.__setitem__("depth", "1/3"))
    f("a vertex moved", lambda d: d["scene"]["vertices"][2].__setitem__(0, "41/10"))
    f("centre of mass moved", lambda d: d["scene"].__setitem__("center_of_mass", ["2", "1/10"]))
    f("a disc radius added", lambda d: d["scene"].__setitem__("finger_radius", "1/10"))
    f("a finger moved along its edge", lambda d: d["scene"]["fingers"][0].__setitem__("u", "1/3"))
    f("h0 restated", lambda d: d.__setitem__("h0", "1/8"))
    f("caged claimed", lambda d: d.__setitem__("caged", True))
    if "escape" in c and c["escape"]:
        f("escape upper lowered", lambda d: d["escape"].__setitem__("upper", d["escape"]["lower"]))
        f("escape lower raised", lambda d: d["escape"].__setitem__("lower", d["escape"]["upper"]))
        f("escape chain cut", lambda d: d["escape"].__setitem__("chain", d["escape"]["chain"][:1]))
        f("critical point moved", lambda d: d["critical"][0].__setitem__("height", "1/2"))
    if c.get("path"):
        f("path step dropped", lambda d: d.__setitem__("path", d["path"][1:]))
    if len(c.get("path") or []) >= 2:
        f("path reversed", lambda d: d.__setitem__("path", d["path"][::-1]))
    if c.get("trace"):
        f("trace closed flipped", lambda d: d["trace"][0].__setitem__("closed", not d["trace"][0]["closed"]))
        f("trace direction swapped", lambda d: d["trace"][0].__setitem__(
            "direction", "+" if d["trace"][0]["direction"] == "-" else "-"))
        f("trace piece kind changed", lambda d: d["trace"][0]["segments"][0].__setitem__("kind", "line"))
    if c.get("drop_off"):
        f("sigma1 restated", lambda d: d["drop_off"].__setitem__("sigma1_squared", "16"))
        f("drop-off rotation changed", lambda d: d["drop_off"].__setitem__("rotation", ["1", "0"]))
    if c.get("passage"):
        psg = c["passage"]
        f("passage sigma1 restated", lambda d: d["passage"].__setitem__("sigma1", "7"))
        f("passage mu restated", lambda d: d["passage"].__setitem__("mu", "2"))
        f("passage upper lowered to the lower", lambda d: d["passage"].__setitem__("lam_upper", psg["lam_lower"]))
        f("passage chain cut", lambda d: d["passage"].__setitem__("chain", psg["chain"][:1]))
        f("passage frame flipped", lambda d: d["passage"]["frame"].__setitem__("fixed", 1 - psg["frame"]["fixed"]))
        f("passage lift reversed", lambda d: d["passage"]["lift"].__setitem__(
            "dc", [str(-Rational(x)) for x in psg["lift"]["dc"]]))
        f("passage critical stance invented", lambda d: d["passage"].__setitem__(
            "critical", [{"kind": "saddle", "features": [["vertex", 0], ["edge", 3]]}]))
        f("passage region invented", lambda d: d["passage"].__setitem__("region", "AA=="))
    f("huge polynomial", lambda d: d.__setitem__("depth", "root([" + ", ".join(["1"] * 2000) + "], [0, 1])"))
    return out


@pytest.mark.parametrize("which", [0, 1, 2, 3])
def test_no_forgery_is_verified(genuine, which):
    base = genuine[which]
    # The depth+passage certificate: its depth claims are those of [0]; its own are the passage's
    # (each forgery of the depth would re-check the passage's boxes first).
    verdicts = {name: _verdict(forged) for name, forged in _forgeries(base)
                if which != 3 or name.startswith("passage") or name == "a vertex moved"}
    assert not [n for n, v in verdicts.items() if v == "verified"], verdicts
    if which in (0, 3):
        # Against a certificate that is itself verified, every forgery is caught outright.
        assert not [n for n, v in verdicts.items() if v not in ("rejected", "malformed")], verdicts
