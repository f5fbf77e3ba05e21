"""Certificates of disc fingers with unequal radii (format ``exactgrasp-certificate/2``).

Unequal radii reduce to point fingers on two polygons, finger 1 on ``P1`` and finger 2 on
``P2`` (:attr:`exactgrasp.scene.Scene.polygons`).  The certificate states ``P2`` as
``scene.finger2_vertices`` and the checker reads every finger-2 index on it.  One-polygon
certificates (point fingers, equal radii) must stay exactly as they were.
"""
from __future__ import annotations

import copy
import hashlib
import json

import pytest

from exactgrasp import InvalidCertificateError, load_scene
from exactgrasp import depth as _depth
from exactgrasp import drop_off
from exactgrasp.fingers.disc import reduce as reduce_disc_scene
from exactgrasp.io.certificate import depth_certificate
from exactgrasp.numbers import Algebraic, Rational, parse_rational, rational_to_text
from exactgrasp.verify import FORMAT, FORMAT2, verify
from test_verify import _certificate, _fails, _stance, verify_without_engine  # the same helpers


def depth(scene, **kw):
    """The contour search alone: this module tests it (the proof: tests/test_proved.py)."""
    return _depth(scene, fast=True, **kw)


DIAMOND = [["0", "0"], ["2", "-2"], ["4", "0"], ["2", "2"]]
NOTCHED = {"vertices": [["5/13", "12/13"], ["29/13", "2/13"], ["24/13", "-10/13"], ["72/13", "-30/13"],
                        ["87/13", "6/13"], ["15/13", "36/13"]],
           "fingers": [{"center": ["128/65", "3/65"]}, ["13/2", "0"]], "center_of_mass": ["111/26", "-2/13"]}
# The unequal-radius scenes of tests/test_disc.py: two discs on a diamond, and a disc wedged in
# the notched block's concave corner next to a point finger (P2 is the part itself).
UNEQUAL = {
    "diamond-1/4-1/8": {"vertices": DIAMOND, "fingers": [["1", "-1"], ["3", "-1"]], "finger_radius": ["1/4", "1/8"]},
    "notched-block-1/5-0": dict(NOTCHED, finger_radius=["1/5", "0"]),
}


@pytest.fixture(scope="module")
def certs():
    return {name: _certificate(load_scene(data)) for name, data in UNEQUAL.items()}


def _vertices(raw):
    return [(parse_rational(x), parse_rational(y)) for x, y in raw]


# -- genuine certificates ---------------------------------------------------------------------

@pytest.mark.parametrize("name", sorted(UNEQUAL))
def test_unequal_radius_certificate_verifies(certs, name):
    cert = certs[name]
    assert cert["format"] == FORMAT2 and cert["basket"] is True and "drop_off" in cert
    red = reduce_disc_scene(load_scene(UNEQUAL[name]))
    P1, P2 = red.polygons
    assert P2 is not P1
    m = cert["scene"]
    assert _vertices(m["vertices"]) == list(P1.vertices)
    assert _vertices(m["finger2_vertices"]) == list(P2.vertices)
    r = verify(cert)
    assert r.ok, r.failure
    text = "\n".join(r.checked)
    for claim in ("scene: states finger 2's polygon", "'finger2_vertices' is in normal form",
                  "the fingers touch different polygons", "R (p1 - p2) == x1 - x2", "moment balance",
                  "the other finger is not strictly inside the part", "frictionless antipodal equilibrium",
                  "lie on its rectangle's edges", "depth == height(limiting) - h0"):
        assert claim in text, claim


@pytest.mark.parametrize("name", sorted(UNEQUAL))
def test_finger2_contact_is_read_on_p2(certs, name):
    """The grasp contacts: finger 2's (edge, u) on P2 is the reduced scene's disc centre; read on
    P1 it is some other point (so a checker using one polygon would be wrong)."""
    red = reduce_disc_scene(load_scene(UNEQUAL[name]))
    P1, P2 = red.polygons
    f1, f2 = certs[name]["scene"]["fingers"]
    u1, u2 = parse_rational(f1["u"]), parse_rational(f2["u"])
    assert P1.point(f1["edge"], u1) == red.finger_points[0]
    assert P2.point(f2["edge"], u2) == red.finger_points[1]
    assert P1.point(f2["edge"], u2) != red.finger_points[1]


def test_both_fingers_single_stances_and_drop_off_present(certs):
    # The mutations below need these entries; fail loudly if the engine stops producing them.
    c = certs["notched-block-1/5-0"]
    ids = {s["id"] for s in c["stances"]}
    assert {"finger1-vertex-11", "finger2-edge-3", "contour+", "barrier7"} <= ids
    assert c["scene"]["fingers"][1]["edge"] == 3
    assert _stance(c, "contour+")["finger2"]["edge"] == 2 and _stance(c, "barrier7")["finger2"] == \
        {"edge": 4, "u": "0"}
    assert c["drop_off"]["saddles"]


def test_certificate_is_rejected_by_a_scene_loader(certs):
    """A one-polygon reader cannot misread a /2 scene: load_scene refuses the extra key."""
    from exactgrasp.errors import InvalidSceneError

    with pytest.raises(InvalidSceneError, match="finger2_vertices"):
        load_scene(certs["diamond-1/4-1/8"]["scene"])


# -- tampering ----------------------------------------------------------------------------------

def test_tampered_finger2_contact_u(certs):
    c = copy.deepcopy(certs["diamond-1/4-1/8"])
    st = _stance(c, "contour-")
    assert st["finger1"]["u"].startswith("root(")  # finger 1 on an edge, finger 2 at a vertex of P2
    st["finger2"]["u"] = "1/3"
    _fails(c, "contour-", "features agree")
    c = copy.deepcopy(certs["notched-block-1/5-0"])
    st = _stance(c, "contour-")
    u = Algebraic.from_text(st["finger2"]["u"])
    st["finger2"]["u"] = (u * Algebraic.from_text("999/1000")).to_text()
    _fails(c, "contour-", "R (p1 - p2) == x1 - x2")


def test_tampered_finger2_single_stance(certs):
    c = copy.deepcopy(certs["notched-block-1/5-0"])
    _stance(c, "finger2-edge-3")["contact"]["u"] = "1/3"
    _fails(c, "finger2-edge-3", "straight above/below")
    # The same contact read as finger 1's (on P1, a 56-gon) is another edge altogether.
    c = copy.deepcopy(certs["notched-block-1/5-0"])
    st = _stance(c, "finger2-edge-3")
    st["finger"] = 1
    _fails(c, "finger2-edge-3")


def test_tampered_finger2_grasp_contact(certs):
    c = copy.deepcopy(certs["notched-block-1/5-0"])
    c["scene"]["fingers"][1]["u"] = "4/5"
    _fails(c, "sigma0_squared == |x1 - x2|^2")
    c = copy.deepcopy(certs["notched-block-1/5-0"])
    c["scene"]["fingers"][1]["edge"] = 6  # P2 is a hexagon: no edge 6 (P1 has 56)
    _fails(c, "scene.fingers[1]: edge index in range", "finger 2's polygon P2")


def test_tampered_trace_k(certs):
    c = copy.deepcopy(certs["diamond-1/4-1/8"])
    seg = c["trace"][0]["segments"][0]
    j, k = seg["rect"]
    seg["rect"] = [j, (k + 1) % len(c["scene"]["finger2_vertices"])]
    _fails(c, "trace[0].segments[0]", "lie on its rectangle's edges", "finger 2 on edge")
    c = copy.deepcopy(certs["notched-block-1/5-0"])
    seg = c["trace"][0]["segments"][0]
    seg["rect"][1] = len(c["scene"]["finger2_vertices"])  # in range on P1, not on P2
    _fails(c, "trace[0].segments[0]", "rectangle edges in range")


def test_tampered_drop_off_finger2(certs):
    c = copy.deepcopy(certs["notched-block-1/5-0"])
    sd = c["drop_off"]["saddles"][0]
    assert sd["kind"] == "vertex-vertex"
    sd["finger2"]["u"] = "1/2"
    _fails(c, "drop_off.saddles[0]", "sigma1_squared == |p1 - p2|^2")


def test_tampered_p2_vertex(certs):
    # The start vertex of finger 2's grasp edge: finger 2's point moves.
    c = copy.deepcopy(certs["notched-block-1/5-0"])
    e = c["scene"]["fingers"][1]["edge"]
    v = c["scene"]["finger2_vertices"][e]
    v[0] = rational_to_text(parse_rational(v[0]) + Rational(1, 1000))
    _fails(c, "sigma0_squared")
    # Vertices off the grasp edge: vertex 2 starts edge 2, where 'contour+' has finger 2, and
    # vertex 5 ends edge 4, whose normal balances 'barrier7' (finger 2 at vertex 4).
    for vi, words in ((2, ("stance 'contour+'", "R (p1 - p2) == x1 - x2")),
                      (5, ("stance 'barrier7'", "force balance"))):
        c = copy.deepcopy(certs["notched-block-1/5-0"])
        assert e not in (vi, vi - 1)
        v = c["scene"]["finger2_vertices"][vi]
        v[1] = rational_to_text(parse_rational(v[1]) + Rational(1, 1000))
        _fails(c, *words)
    # P2 itself must be a valid polygon in normal form.
    c = copy.deepcopy(certs["diamond-1/4-1/8"])
    c["scene"]["finger2_vertices"][1] = c["scene"]["finger2_vertices"][0]
    _fails(c, "'finger2_vertices' is not a simple polygon")
    c = copy.deepcopy(certs["diamond-1/4-1/8"])
    c["scene"]["finger2_vertices"] = c["scene"]["finger2_vertices"][::-1]
    _fails(c, "'finger2_vertices' is in normal form")
    c = copy.deepcopy(certs["diamond-1/4-1/8"])
    c["scene"]["finger2_vertices"][0][0] = "root([-2, 0, 1], [1, 2])"
    _fails(c, "the scene's coordinates are exact rationals")


def test_swapped_polygons(certs):
    for name in sorted(UNEQUAL):
        c = copy.deepcopy(certs[name])
        m = c["scene"]
        m["vertices"], m["finger2_vertices"] = m["finger2_vertices"], m["vertices"]
        r = _fails(c)
        assert r.failure.startswith(("scene", "sigma0_squared", "h0")), r.failure


def test_dropped_finger2_vertices(certs):
    c = copy.deepcopy(certs["diamond-1/4-1/8"])
    del c["scene"]["finger2_vertices"]
    _fails(c, "scene: states finger 2's polygon ('finger2_vertices'")
    # Dropped and downgraded to /1: finger 2's contact is read on P1, where it is not the finger.
    for name in sorted(UNEQUAL):
        c = copy.deepcopy(certs[name])
        del c["scene"]["finger2_vertices"]
        c["format"] = FORMAT
        _fails(c)


def test_one_polygon_claims_are_enforced(certs):
    c = copy.deepcopy(certs["diamond-1/4-1/8"])
    c["format"] = FORMAT
    _fails(c, "format /1 has no 'finger2_vertices'")
    c = copy.deepcopy(certs["diamond-1/4-1/8"])
    c["scene"]["finger2_vertices"] = copy.deepcopy(c["scene"]["vertices"])
    _fails(c, "the fingers touch different polygons")


def test_malformed_two_polygon_scenes_raise(certs):
    c = copy.deepcopy(certs["diamond-1/4-1/8"])
    c["scene"]["finger_radius"] = ["1/4", "1/8"]  # the certificate is of the point-finger problem
    with pytest.raises(InvalidCertificateError) as info:
        verify(c)
    assert info.value.field == "scene.finger_radius"
    c = copy.deepcopy(certs["diamond-1/4-1/8"])
    c["scene"]["fingers"][1] = ["3", "-1"]
    with pytest.raises(InvalidCertificateError) as info:
        verify(c)
    assert info.value.field == "scene.fingers[1]"
    c = copy.deepcopy(certs["diamond-1/4-1/8"])
    c["format"] = "exactgrasp-certificate/3"  # a /2 body under the /3 name lacks /3's keys
    with pytest.raises(InvalidCertificateError, match="fast_depth"):
        verify(c)


# -- one polygon: unchanged ----------------------------------------------------------------------

# sha256 of json.dumps(certificate, indent=2) (depth and drop-off) written before certificates
# had a second polygon; a change here means the /1 output changed (or the engine's numbers did).
ONE_POLYGON = {
    "diamond-point": ({"vertices": DIAMOND, "fingers": [["1", "-1"], ["3", "-1"]]},
                      "0c06c6a2a09ed1583fddfa50e30926a84dc029c0164a4bddf3c70117916945a3"),
    "diamond-disc-1/4": ({"vertices": DIAMOND, "fingers": [["1", "-1"], ["3", "-1"]], "finger_radius": "1/4"},
                         "c934e2f1f91f8f797775e49de011683846998e77ff802acd10c3ee690c3b5e10"),
    "diamond-disc-pair": ({"vertices": DIAMOND, "fingers": [["1", "-1"], ["3", "-1"]],
                           "finger_radius": ["1/4", "1/4"]},
                          "c934e2f1f91f8f797775e49de011683846998e77ff802acd10c3ee690c3b5e10"),
}


@pytest.mark.parametrize("name", sorted(ONE_POLYGON))
def test_one_polygon_certificates_unchanged(name):
    data, digest = ONE_POLYGON[name]
    s = load_scene(data)
    cert = depth_certificate(s, depth(s), drop_off(s, fast=True))
    assert cert["format"] == FORMAT and "finger2_vertices" not in cert["scene"]
    text = json.dumps(cert, indent=2)
    assert hashlib.sha256(text.encode()).hexdigest() == digest
    r = verify(json.loads(text))
    assert r.ok, r.failure
    # Checked as one polygon: the /2 scene claims are not made.
    assert "scene: one polygon for both fingers (format /1 has no 'finger2_vertices')" in r.checked
    assert not any("states finger 2's polygon" in c for c in r.checked)


# -- command line and independence ------------------------------------------------------------------

def test_cli_writes_and_verifies_an_unequal_radius_certificate(tmp_path, capsys):
    from exactgrasp.cli import main

    scene = tmp_path / "scene.json"
    scene.write_text(json.dumps(UNEQUAL["diamond-1/4-1/8"]), encoding="utf-8")
    cert = tmp_path / "cert.json"
    # The contour search's certificate (format /2, finger 2's polygon beside finger 1's); the
    # proved two-polygon certificate (/3) is checked in tests/test_proved.py.
    assert main(["depth", str(scene), "--drop-off", "--certificate", str(cert), "--fast"]) == 0
    data = json.loads(cert.read_text(encoding="utf-8"))
    assert data["format"] == FORMAT2 and "drop_off" in data
    capsys.readouterr()
    # Partial (5): a contour-search depth and sigma1's water filling are not proofs.
    assert main(["verify", str(cert)]) == 5
    assert "certificate PARTIALLY verified" in capsys.readouterr().out
    _stance(data, "contour-")["finger2"]["u"] = "1/3"
    cert.write_text(json.dumps(data), encoding="utf-8")
    assert main(["verify", str(cert)]) == 1
    assert "certificate REJECTED: stance 'contour-'" in capsys.readouterr().out


def test_two_polygon_check_runs_without_the_engine(certs, tmp_path):
    res = verify_without_engine(certs["notched-block-1/5-0"], tmp_path)
    assert res["ok"], res["failure"]
    leaked = [m for m in res["modules"] if m.startswith(("exactgrasp.contact", "exactgrasp.basket",
                                                         "exactgrasp.statics"))]
    assert not leaked, leaked
