"""The passage certificate of the proved drop-off opening and its independent checker.

Genuine certificates (``exactgrasp.io.certificate.dropoff_certificate``, the ``passage`` block)
of the bundled hexagon (sigma1 = sigma0: the closed lower bound, no region) and of a convex
square (sigma1 = its minimum width, computed here from the vertices: a region at
``lam_lower > 1``) verify; every tampering is rejected, refused as malformed, or at most
partial -- never verified.  The checker's own enumeration of candidate openings
(``verify/passage_values.py``) is checked against minimum widths computed here.
"""
from __future__ import annotations

import base64
import copy
import json
import os

import pytest
from hypothesis import example, given, settings

from _proof_helpers import boxes_only
from exactgrasp import drop_off, load_scene
from exactgrasp.api import problem_of
from exactgrasp.errors import InvalidCertificateError
from exactgrasp.io.certificate import dropoff_certificate
from exactgrasp.numbers import Rational
from exactgrasp.numbers.kernel import compare
from exactgrasp.testing import basket_scenes, convex_polygons
from exactgrasp.verify import verify
from exactgrasp.verify.passage import PassageBoxes, decode_mask, decode_tree
from exactgrasp.verify.passage_values import passage_values

EX = os.path.join(os.path.dirname(__file__), "..", "examples")

#: A square (side 2 sqrt 2) on two fingers 1 apart near its lowest corner: convex and wider
#: than the opening, so sigma1 is its minimum width 2 sqrt 2 (mu = 8), proved in a few seconds
#: with a region at lam_lower > 1.  The fingers' contact forces meet below the centre of mass:
#: not a basket grasp, so ``drop_off`` does not run the proof; the passage problem (the least
#: opening at which the part passes between the fingers, proofs/passage.md section 1) is
#: defined all the same, and the certificate is assembled from ``prove_drop_off`` directly.
SQUARE = {"vertices": [["-2", "0"], ["0", "-2"], ["2", "0"], ["0", "2"]], "fingers": [["-1/2", "-3/2"], ["1/2", "-3/2"]]}
#: The same square as a basket grasp (fingers farther up its lower sides): the full user flow,
#: slower (about 10 s).
SQUARE_BASKET = {"vertices": [["-2", "0"], ["0", "-2"], ["2", "0"], ["0", "2"]],
                 "fingers": [["-5/4", "-3/4"], ["5/4", "-3/4"]]}


def _example(name):
    with open(os.path.join(EX, name + ".json"), encoding="utf-8") as fh:
        return json.load(fh)


def min_width2(vertices):
    """Squared minimum width of a convex polygon: min over edges of the largest squared distance
    of a vertex from the edge's line."""
    V = [(Rational(x), Rational(y)) for x, y in vertices]
    best = None
    for i in range(len(V)):
        a, b = V[i], V[(i + 1) % len(V)]
        e = (b[0] - a[0], b[1] - a[1])
        e2 = e[0] ** 2 + e[1] ** 2
        far = max((e[0] * (v[1] - a[1]) - e[1] * (v[0] - a[0])) ** 2 / e2 for v in V)
        best = far if best is None else min(best, far)
    return best


def _cert(data, lemma=False, **kw):
    s = problem_of(load_scene(data))
    if lemma:
        return json.loads(json.dumps(dropoff_certificate(s, drop_off(s, **kw)))), s
    with boxes_only():
        return json.loads(json.dumps(dropoff_certificate(s, drop_off(s, **kw)))), s


@pytest.fixture(scope="module")
def hexagon():
    return _cert(_example("hexagon"))


@pytest.fixture(scope="module")
def square():
    from exactgrasp.basket.proved_dropoff import prove_drop_off
    from exactgrasp.io.certificate import passage_certificate_block, problem_mapping
    from exactgrasp.numbers import rational_to_text

    s = problem_of(load_scene(SQUARE))
    c = {"format": "exactgrasp-certificate/3", "scene": problem_mapping(s), "basket": True,
         "sigma0_squared": rational_to_text(s.sigma0_squared), "h0": rational_to_text(s.center_of_mass[1]),
         "passage": passage_certificate_block(s, prove_drop_off(s, lemma=False))}
    return json.loads(json.dumps(c)), s


def _verdict(c):
    try:
        rep = verify(c)
    except InvalidCertificateError:
        return "malformed"
    return rep.verdict if rep.ok else "rejected"


def test_genuine_hexagon_is_verified_with_sigma1_equal_sigma0(hexagon):
    c, s = hexagon
    psg = c["passage"]
    assert psg["certified"] and psg["lam_lower"] == "1" and psg["region"] is None and psg["mu"] == "1"
    rep = verify(c)
    assert rep.verdict == "verified", rep.failure or rep.unchecked
    assert rep.passage["exact"] and rep.passage["lower_closed"] and rep.passage["mu"] == "1"
    assert any(p.startswith("sigma1 = ") for p in rep.proved)
    assert len(json.dumps(c)) < 4000  # the closed bound needs no region: a chain of boxes


def test_genuine_square_is_verified_at_its_minimum_width(square):
    c, s = square
    psg = c["passage"]
    assert psg["certified"] and psg["region"] is not None
    assert Rational(psg["mu"]) * s.sigma0_squared == min_width2(SQUARE["vertices"])
    rep = verify(c)
    assert rep.verdict == "verified", rep.failure or rep.unchecked
    assert rep.passage == {"sigma1": psg["sigma1"], "mu": "8", "lower_over_sigma0": psg["lam_lower"],
                           "lower_closed": False, "upper_over_sigma0": psg["lam_upper"], "exact": True}
    assert any("blocked walls re-decided exactly" in x for x in rep.checked)


def _leaf_facts(c):
    """Decoded leaves, region mask and the checker's boxes of a certificate's passage entry."""
    from exactgrasp.verify import Checker

    ch = Checker(c)
    ch.scene()
    psg = c["passage"]
    leaves, _ = decode_tree(psg["tree"], psg["nodes"], "t")
    polys, b = ch._passage_frame(psg, "passage")
    d = psg["domain"]
    boxes = PassageBoxes(polys, b, (Rational(d["x0"]), Rational(d["size"]), Rational(d["width"])))
    region = decode_mask(psg["region"], len(leaves), "r") if psg["region"] else None
    return leaves, region, boxes


def _code_positions(psg):
    """Preorder position of every split node's code (the tree decoded as the checker does)."""
    from exactgrasp.verify.passage import ROOTS, children

    raw = base64.b64decode(psg["tree"])
    bits, total = int.from_bytes(raw, "big"), 8 * len(raw)
    k, out = 0, {}
    stack = list(ROOTS[::-1])
    while stack:
        key = stack.pop()
        code = (bits >> (total - 3 * k - 3)) & 7
        if code:
            out[key] = k
            lo, hi = children(key, code - 1)
            stack += [hi, lo]
        k += 1
    return out


def _is_ancestor(node, leaf) -> bool:
    """Whether the box ``node`` contains the box ``leaf`` (same chart, dyadic cells)."""
    for d in range(4):
        ln, lf = node[2 * d], leaf[2 * d]
        if ln > lf or (leaf[2 * d + 1] >> (lf - ln)) != node[2 * d + 1]:
            return False
    return True


def _set_mask_bit(data, count, i, value):
    raw = bytearray(base64.b64decode(data))
    byte, bit = divmod(i, 8)
    if value:
        raw[byte] |= 0x80 >> bit
    else:
        raw[byte] &= ~(0x80 >> bit) & 0xFF
    return base64.b64encode(bytes(raw)).decode("ascii")


def _forgeries(c, facts):
    """(name, forged certificate) pairs of a genuine certificate with a passage entry."""
    leaves, region, boxes = facts
    psg = c["passage"]
    out = []

    def f(name, fn):
        d = copy.deepcopy(c)
        fn(d["passage"])
        out.append((name, d))

    def flip(p, bit):
        raw = bytearray(base64.b64decode(p["tree"]))
        raw[bit // 8] ^= 0x80 >> (bit % 8)
        p["tree"] = base64.b64encode(bytes(raw)).decode("ascii")

    # Flips of the codes the claims rest on: a root's split, and the split just above the chain's
    # last (Passed) leaf and above its first one (each moves that box).  A flip elsewhere may leave
    # another valid proof (a wholly blocked subtree split along another coordinate): the checker
    # decides the boxes it reads, so such a flip is not a forgery of a claim.
    pos = _code_positions(psg)
    targets = [0, 1, 2, psg["nodes"] * 3 - 1]
    for leaf in (leaves[psg["chain"][-1]], leaves[psg["chain"][0]]):
        parent = max((k for k in pos if _is_ancestor(k, leaf)), key=lambda k: sum(k[0::2]))
        targets += [3 * pos[parent] + b for b in range(3)]
    for bit in targets:
        f(f"tree bit {bit} flipped", lambda p, bit=bit: flip(p, bit))
    f("tree truncated", lambda p: p.__setitem__("tree", p["tree"][: len(p["tree"]) // 2]))
    f("tree garbage base64", lambda p: p.__setitem__("tree", "!!not base64!!"))
    f("tree with a code > 4", lambda p: p.__setitem__("tree", base64.b64encode(b"\xff" * len(
        base64.b64decode(p["tree"]))).decode("ascii")))
    f("oversized nodes", lambda p: p.__setitem__("nodes", 10 ** 9))
    f("nodes off by one", lambda p: p.__setitem__("nodes", p["nodes"] + 1))
    f("frame fixed flipped", lambda p: p["frame"].__setitem__("fixed", 1 - p["frame"]["fixed"]))
    f("frame origin moved", lambda p: p["frame"].__setitem__("origin", [p["frame"]["d"][0], p["frame"]["origin"][1]]))
    f("frame direction scaled", lambda p: p["frame"].__setitem__("d", [str(2 * Rational(x)) for x in p["frame"]["d"]]))
    f("domain shrunk", lambda p: p["domain"].__setitem__("size", str(Rational(p["domain"]["size"]) / 2)))
    chain = psg["chain"]
    f("chain cut to its ends", lambda p: p.__setitem__("chain", [chain[0], chain[-1]]))
    # A chain may run on through Passed leaves; cut before the first one it no longer reaches B.
    first = next(i for i, k in enumerate(chain) if boxes.passed(leaves[k]))
    f("chain cut before its first Passed leaf", lambda p: p.__setitem__("chain", chain[:first]))
    f("chain index out of range", lambda p: p.__setitem__("chain", chain[:-1] + [len(leaves)]))
    notfree = next(i for i, k in enumerate(leaves) if not boxes.free(k) and i not in chain)
    f("a chain leaf replaced by one not free", lambda p: p.__setitem__("chain", chain[:1] + [notfree] + chain[1:]))
    lam_lo, lam_hi = Rational(psg["lam_lower"]), Rational(psg["lam_upper"])
    top = max(boxes.box(leaves[i])[8] for i in chain)  # the chain's highest opening
    f("lam_upper lowered below the chain", lambda p: p.__setitem__("lam_upper", str((lam_lo + top) / 2)))
    f("lam_upper lowered to lam_lower", lambda p: p.__setitem__("lam_upper", psg["lam_lower"]))
    f("lam_lower raised", lambda p: p.__setitem__("lam_lower", str((lam_lo + lam_hi) / 2)))
    f("lam_lower raised to lam_upper", lambda p: p.__setitem__("lam_lower", psg["lam_upper"]))
    f("sigma1 restated", lambda p: p.__setitem__("sigma1", "3"))
    f("mu restated", lambda p: p.__setitem__("mu", str(Rational(psg["mu"]) + Rational(1, 7))))
    f("certified without an upper bound", lambda p: p.__setitem__("lam_upper", None))
    f("critical stance of another kind", lambda p: p.__setitem__("critical", [{"kind": "finger-at-com",
                                                                              "features": [None, None]}]))
    f("unknown method", lambda p: p.__setitem__("method", "passage-boxes/9"))
    if region is None:
        f("a region stated for the closed bound", lambda p: p.__setitem__("region", base64.b64encode(
            b"\x00" * ((len(leaves) + 7) // 8)).decode("ascii")))
    else:
        reg = [i for i, r in enumerate(region) if r]
        f("region dropped", lambda p: p.__setitem__("region", None))
        f("region emptied", lambda p: p.__setitem__("region", _set_mask_bit(
            base64.b64encode(b"\x00" * ((len(leaves) + 7) // 8)).decode("ascii"), len(leaves), 0, False)))
        mid = reg[len(reg) // 2]
        f("a region leaf taken out", lambda p: p.__setitem__("region", _set_mask_bit(p["region"], len(leaves),
                                                                                      mid, False)))
        wall = next(i for i, k in enumerate(leaves) if not region[i] and boxes.blocked(k))
        f("a blocked leaf marked in the region", lambda p: p.__setitem__("region", _set_mask_bit(
            p["region"], len(leaves), wall, True)))
        free_out = next(i for i, k in enumerate(leaves) if not region[i] and boxes.free(k)
                        and not boxes.cannot_hold_passed(k))
        f("a leaf that may hold a Passed pose marked in the region", lambda p: p.__setitem__(
            "region", _set_mask_bit(p["region"], len(leaves), free_out, True)))
        f("region mask truncated", lambda p: p.__setitem__("region", p["region"][:4]))
    return out


#: The forgeries also run against the square (the one with a region): those of its lower bound
#: and its bracket; the rest (tree, frame, chain, numbers) are the hexagon's, a cheaper check.
SQUARE_FORGERIES = ("region", "a region leaf", "a blocked leaf", "a leaf that may", "lam_lower", "lam_upper",
                    "a chain leaf", "tree bit 0", "domain")


@pytest.mark.parametrize("which", ["hexagon", "square"])
def test_no_passage_forgery_is_verified(which, request):
    c, _ = request.getfixturevalue(which)
    facts = _leaf_facts(c)
    verdicts = {name: _verdict(forged) for name, forged in _forgeries(c, facts)
                if which == "hexagon" or name.startswith(SQUARE_FORGERIES)}
    # Against a verified certificate every forgery is caught outright (rejected or malformed).
    assert not [n for n, v in verdicts.items() if v not in ("rejected", "malformed")], verdicts


@pytest.mark.parametrize("which", ["hexagon", "square"])
def test_the_numpy_path_decides_as_the_python_one(which, request, monkeypatch):
    """Every tree through the numpy decoder and adjacency enumeration (verify/passage.py, used
    from ``NUMPY_LEAVES`` leaves on): the genuine certificate is verified with the same claims,
    and every forgery is still caught."""
    import exactgrasp.verify.passage as vp

    c, _ = request.getfixturevalue(which)
    base = verify(c)
    monkeypatch.setattr(vp, "NUMPY_LEAVES", 1)
    rep = verify(c)
    assert rep.verdict == base.verdict == "verified" and rep.checked == base.checked
    facts = _leaf_facts(c)
    verdicts = {name: _verdict(forged) for name, forged in _forgeries(c, facts)
                if which == "hexagon" or name.startswith(SQUARE_FORGERIES)}
    assert not [n for n, v in verdicts.items() if v not in ("rejected", "malformed")], verdicts


def test_another_candidate_with_its_stance_is_rejected(hexagon):
    """sigma1 moved to another candidate value (its stance stated with it, the bracket widened to
    hold it): the boxes no longer match, or the bracket holds two candidates."""
    c, s = hexagon
    vals = passage_values(s.polygons, s.center_of_mass, s.sigma0_squared, Rational(1), Rational(100), False)
    other = min((v for v in vals if v.kind == "saddle"), key=lambda v: float(v.mu))
    d = copy.deepcopy(c)
    p = d["passage"]
    from exactgrasp.io.certificate import exact_text
    from exactgrasp.numbers import Algebraic

    p["mu"] = exact_text(other.mu)
    p["sigma1"] = exact_text(Algebraic.sqrt(other.mu * s.sigma0_squared))
    p["critical"] = [{"kind": other.kind, "features": [list(f) if f else None for f in other.features]}]
    assert _verdict(d) in ("rejected", "malformed")
    p["lam_upper"] = str(Rational(int(float(other.mu) ** 0.5 * 64) + 1, 64))
    assert _verdict(d) in ("rejected", "malformed")


def test_a_bracket_only_certificate_is_partial():
    c, s = _cert(SQUARE_BASKET, max_boxes=4000)
    psg = c["passage"]
    assert not psg["certified"] and psg["lam_upper"] is None and psg["budget"] == "max_boxes"
    rep = verify(c)
    assert rep.verdict == ("partial" if psg["region"] is not None or psg["lam_lower"] == "1" else "rejected")
    assert rep.passage["exact"] is False and rep.passage["sigma1"] is None
    assert any("stopped the proof" in u for u in rep.unchecked)
    forged = copy.deepcopy(c)
    forged["passage"]["sigma1"] = "2"
    assert _verdict(forged) == "rejected"


def test_cli_verify_names_the_passage_claims(hexagon, tmp_path, capsys):
    from exactgrasp.cli import main

    path = tmp_path / "hex.cert.json"
    path.write_text(json.dumps(hexagon[0]), encoding="utf-8")
    assert main(["verify", str(path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["verdict"] == "verified" and out["passage"]["exact"] is True
    assert main(["verify", str(path)]) == 0
    text = capsys.readouterr().out
    assert "proved: sigma1 = " in text and "sigma1 >= sigma0 (by definition)" in text
    # The writer of ``exactgrasp drop-off --certificate`` (the water filling with --fast: ms).
    fast = tmp_path / "fast.cert.json"
    assert main(["drop-off", os.path.join(EX, "hexagon.json"), "--fast", "--certificate", str(fast)]) == 0
    capsys.readouterr()
    assert main(["verify", str(fast)]) == 5  # partial: the water filling is not the proved opening
    assert "not proved: the drop-off block is the paper's water filling" in capsys.readouterr().out


def test_fast_drop_off_certificate_is_the_water_filling_and_partial(tmp_path):
    s = problem_of(load_scene(_example("hexagon")))
    c = json.loads(json.dumps(dropoff_certificate(s, drop_off(s, fast=True))))
    assert "passage" not in c and "drop_off" in c and "depth" not in c
    rep = verify(c)
    assert rep.verdict == "partial" and rep.passage is None
    forged = copy.deepcopy(c)
    forged["stances"] = []
    assert _verdict(forged) == "malformed"  # a depth entry without 'depth'


@settings(max_examples=8)
@given(basket_scenes(convex_polygons(max_vertices=7)))
@example({"vertices": [["-2", "0"], ["0", "-2"], ["2", "0"], ["0", "2"]], "fingers": [["-1/2", "-3/2"], ["1/2", "-3/2"]]})
@example({"vertices": [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]], "fingers": [["1", "-1"], ["3", "-1"]]})
def test_the_minimum_width_is_a_candidate_opening(data):
    """For a convex part the drop-off opening is its minimum width (when wider than the grasp):
    the checker's enumeration must list it, as a class-2 saddle."""
    s = problem_of(load_scene(data))
    w2 = min_width2(data["vertices"])
    mu = w2 / s.sigma0_squared
    if mu <= 1:
        return
    vals = passage_values(s.polygons, s.center_of_mass, s.sigma0_squared, mu, mu, True)
    assert any(v.kind == "saddle" and compare(v.mu, mu) == 0 for v in vals), (data, mu)
    # Nothing is listed outside the window.
    assert all(compare(v.mu, mu) == 0 for v in vals)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["cup", "notched-block"])
def test_genuine_bundled_examples_are_verified(name):
    c, _ = _cert(_example(name))
    assert c["passage"]["mu"] == "1"  # each hull is narrower than the grasp opening
    assert verify(c).verdict == "verified"


@pytest.mark.slow
def test_genuine_convex_basket_is_verified_at_its_minimum_width():
    c, s = _cert(SQUARE_BASKET)
    psg = c["passage"]
    assert Rational(psg["mu"]) * s.sigma0_squared == min_width2(SQUARE_BASKET["vertices"])
    rep = verify(c)
    assert rep.verdict == "verified", rep.failure
    verdicts = {name: _verdict(forged) for name, forged in _forgeries(c, _leaf_facts(c))}
    assert not [n for n, v in verdicts.items() if v not in ("rejected", "malformed")], verdicts


@pytest.mark.slow
def test_swapped_fingers_put_the_second_finger_at_the_origin():
    """Fingers listed right to left: the frame fixes finger 2 (``fixed`` 1); the checker
    re-derives that and the certificate verifies."""
    d = {k: v for k, v in _example("hexagon").items() if k in ("vertices", "fingers")}
    d["fingers"] = d["fingers"][::-1]
    c, _ = _cert(d)
    assert c["passage"]["frame"]["fixed"] == 1
    assert verify(c).verdict == "verified"
    forged = copy.deepcopy(c)
    forged["passage"]["frame"]["fixed"] = 0
    assert _verdict(forged) == "rejected"


# -- the convex lemma (proofs/passage.md section 9): a certificate entry without boxes ---------

#: The convex pentagon of tests/test_proved_dropoff.py hanging from its fingers (support lines at
#: the contacts meeting above the finger line): it drops at sigma0, below its width.
HANGING = {"vertices": [["-2", "-4"], ["3", "-4"], ["1", "0"], ["1/2", "1/2"], ["0", "0"]],
           "fingers": [["0", "0"], ["1", "0"]]}
#: Not convex (a notch in the top edge), fingers on its lower corners' sides.
NOTCHED = {"vertices": [["-2", "0"], ["0", "-2"], ["2", "0"], ["1", "1"], ["0", "0"], ["-1", "1"]],
           "fingers": [["-5/4", "-3/4"], ["5/4", "-3/4"]]}


@pytest.fixture(scope="module")
def lemma_square():
    return _cert(SQUARE_BASKET, lemma=True)


def _lemma_claim(data, mu=None):
    """A ``passage-convex/1`` entry for ``data`` assembled by hand (the engine would not write
    it for a part that misses a hypothesis): its genuine frame, ``mu`` (default: the polygon's
    own squared width over sigma0^2, at least 1) and the matching ``sigma1``."""
    from exactgrasp.basket.proved_dropoff import frame_of
    from exactgrasp.io.certificate import exact_text, problem_mapping
    from exactgrasp.numbers import Algebraic, rational_to_text

    s = problem_of(load_scene(data))
    fr = frame_of(s)
    if mu is None:
        mu = max(min_width2([[str(x), str(y)] for x, y in s.polygons[0].vertices]) / s.sigma0_squared, Rational(1))
    q = rational_to_text
    psg = {"method": "passage-convex/1",
           "frame": {"origin": [q(fr.origin[0]), q(fr.origin[1])], "d": [q(fr.d[0]), q(fr.d[1])], "fixed": fr.fixed},
           "mu": exact_text(mu), "sigma1": exact_text(Algebraic.sqrt(mu * s.sigma0_squared)), "certified": True,
           "budget": None}
    c = json.loads(json.dumps(dropoff_certificate(s, drop_off(s, fast=True))))
    if not c["basket"]:  # not a basket grasp: assembled as the square's fixture is
        c = {"format": "exactgrasp-certificate/3", "scene": problem_mapping(s), "basket": True,
             "sigma0_squared": rational_to_text(s.sigma0_squared), "h0": rational_to_text(s.center_of_mass[1])}
    c.pop("drop_off", None)
    c["passage"] = psg
    return c


def test_genuine_convex_lemma_certificate_is_verified(lemma_square):
    c, s = lemma_square
    psg = c["passage"]
    assert psg["method"] == "passage-convex/1" and "tree" not in psg
    assert Rational(psg["mu"]) * s.sigma0_squared == min_width2(SQUARE_BASKET["vertices"])
    rep = verify(c)
    assert rep.verdict == "verified", rep.failure or rep.unchecked
    assert rep.passage["exact"] and rep.passage["lemma"] == "convex" and rep.passage["mu"] == psg["mu"]
    assert any("convex lemma" in p for p in rep.proved)
    assert _verdict(_lemma_claim(SQUARE_BASKET)) == "verified"  # the hand-made entry is the same claim
    assert len(json.dumps(psg)) < 1000


def test_convex_lemma_forgeries_are_rejected(lemma_square):
    c, s = lemma_square
    w2 = min_width2(SQUARE_BASKET["vertices"]) / s.sigma0_squared

    def forged(**kw):
        d = copy.deepcopy(c)
        d["passage"].update(kw)
        return _verdict(d)

    from exactgrasp.io.certificate import exact_text
    from exactgrasp.numbers import Algebraic

    wrong = w2 * Rational(1001, 1000)
    assert forged(mu=exact_text(wrong), sigma1=exact_text(Algebraic.sqrt(wrong * s.sigma0_squared))) == "rejected"
    assert forged(mu="1", sigma1=exact_text(Algebraic.sqrt(s.sigma0_squared))) == "rejected"  # the grasp opening
    assert forged(sigma1="3") == "rejected"  # sigma1^2 != mu sigma0^2
    assert forged(certified=False) == "rejected"
    assert forged(method="passage-convex/2") == "malformed"
    d = copy.deepcopy(c)
    d["passage"]["frame"]["fixed"] = 1 - d["passage"]["frame"]["fixed"]
    assert _verdict(d) == "rejected"


@pytest.mark.parametrize("data", [NOTCHED, HANGING], ids=["not-convex", "hanging"])
def test_the_convex_lemma_claimed_for_a_part_it_does_not_cover_is_rejected(data):
    c = _lemma_claim(data)
    rep = verify(c)
    assert not rep.ok and "passage.convex" in rep.failure
    for mu in ("1", "4"):
        assert _verdict(_lemma_claim(data, Rational(mu))) == "rejected"


def test_the_convex_lemma_for_unequal_disc_fingers_states_the_mixed_width():
    # Disc fingers of two radii: one grown polygon per finger, nested (proofs/passage.md section
    # 9.1).  The value is the two polygons' mixed width, not finger 1's polygon's own width (the
    # hand-made claim's mu): that claim is rejected, the engine's verifies.
    data = dict(SQUARE_BASKET, finger_radius=["1/4", "0"])
    c = _lemma_claim(data)
    rep = verify(c)
    assert not rep.ok and "passage.convex: mu" in rep.failure
    s = load_scene(data)
    genuine = json.loads(json.dumps(dropoff_certificate(s, drop_off(s))))
    assert genuine["passage"]["method"] == "passage-convex/1"
    assert _verdict(genuine) == "verified"


def test_a_value_stated_beside_an_uncertified_bracket_is_not_verified(square):
    # 'certified': false with an upper bound: only the bracket is claimed, and a stated value
    # is listed as not checked instead of being passed over.
    c, s = square
    d = copy.deepcopy(c)
    d["passage"]["certified"] = False
    d["passage"]["sigma1"] = "3"
    rep = verify(d)
    assert rep.ok and rep.verdict == "partial"
    assert rep.passage["sigma1"] is None
    assert any("'passage.sigma1' is stated but not checked" in u for u in rep.unchecked), rep.unchecked


def test_an_unknown_passage_entry_is_not_verified(lemma_square):
    c, s = lemma_square
    d = copy.deepcopy(c)
    d["passage"]["paper_sigma1"] = "5"
    rep = verify(d)
    assert rep.ok and rep.verdict == "partial"
    assert any("'passage.paper_sigma1'" in u for u in rep.unchecked), rep.unchecked


def test_a_budget_of_a_wrong_type_is_malformed_not_a_crash():
    # 'budget' names what stopped a search (the report words the bracket with it): a string or null.
    c, s = _cert(SQUARE_BASKET, max_boxes=4000)
    for value in ([], {}, 3):
        d = copy.deepcopy(c)
        d["passage"]["budget"] = value
        with pytest.raises(InvalidCertificateError):
            verify(d)
