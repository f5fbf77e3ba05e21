"""The independent certificate checker :func:`exactgrasp.verify.verify`."""
from __future__ import annotations

import ast
import copy
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from exactgrasp import InvalidCertificateError, load_scene
from exactgrasp import depth as _depth
from exactgrasp import drop_off
from exactgrasp.io.certificate import depth_certificate
from exactgrasp.numbers import Algebraic
from exactgrasp.verify import VerifyReport, verify


def depth(scene, **kw):
    """The contour search alone: this module tests it (the proof: tests/test_proved.py)."""
    return _depth(scene, fast=True, **kw)


ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = sorted((ROOT / "examples").glob("*.json"))
PACKAGE = ROOT / "exactgrasp"
# Hypothesis seeds of generated basket scenes (fast ones; see exactgrasp.io.vectors.generated_scene).
GENERATED_SEEDS = [12, 13, 14, 15, 17, 19, 20, 21, 22, 24, 25, 26]


def _certificate(scene):
    # Through JSON, as a third party would read it.
    return json.loads(json.dumps(depth_certificate(scene, depth(scene), drop_off(scene, fast=True))))


@pytest.fixture(scope="module")
def example_certs():
    return {p.stem: _certificate(load_scene(p)) for p in EXAMPLES}


@pytest.fixture(scope="module")
def generated_certs():
    from exactgrasp.io.vectors import generated_scene

    out = {}
    for s in GENERATED_SEEDS:
        data = generated_scene(s)
        if data is not None:
            out[s] = _certificate(load_scene(data))
    return out


def _fails(cert, *words):
    r = verify(cert)
    assert isinstance(r, VerifyReport)
    assert not r.ok, "tampering was not caught"
    assert r.failure is not None
    for w in words:
        assert w in r.failure, (w, r.failure)
    return r


def _stance(cert, sid):
    return next(s for s in cert["stances"] if s["id"] == sid)


def _basket(cert):
    """Id of the first basket on the escape route (a compressive minimum after the first barrier)."""
    for sid in cert["path"]:
        st = _stance(cert, sid)
        if (st.get("role") == "min" and st.get("multipliers")
                and all(Algebraic.from_text(m) >= 0 for m in st["multipliers"])):
            return sid
    raise AssertionError("no basket on the path")


def _other_number(text):
    """A valid exact number different from ``text``."""
    return (Algebraic.from_text(text) + Algebraic.from_text("1/1000")).to_text()


# -- genuine certificates verify ---------------------------------------------------------

def test_examples_exist():
    assert {p.stem for p in EXAMPLES} >= {"hexagon", "diamond", "cup", "notched-block", "not-a-basket"}


@pytest.mark.parametrize("name", [p.stem for p in EXAMPLES])
def test_example_certificates_verify(example_certs, name):
    r = verify(example_certs[name])
    assert r.ok, r.failure
    assert r.failure is None
    assert "scene: 'vertices' is a simple polygon of exact rationals" in r.checked


def test_basket_example_checks_every_claim_family(example_certs):
    r = verify(example_certs["notched-block"])
    assert r.ok, r.failure
    text = "\n".join(r.checked)
    for claim in ("sigma0_squared == |x1 - x2|^2", "h0 is the centre-of-mass height",
                  "cos^2 + sin^2 == 1", "R (p1 - p2) == x1 - x2", "force balance", "moment balance",
                  "the other finger is not strictly inside the part", "order: heights sorted",
                  "depth == height(limiting) - h0", "first_puncture == min", "sigma1_squared == |p1 - p2|^2",
                  "margin == sqrt(sigma1^2) - sqrt(sigma0^2)", "frictionless antipodal equilibrium",
                  "is entered over a barrier", "single-finger exit lets the part fall",
                  "ends where the part escapes", "limiting is the highest stance on the route",
                  "'feasible' agrees with the multipliers", "no compressive multipliers exist"):
        assert claim in text, claim
    assert r.unchecked  # what the format cannot substantiate is reported


def test_not_a_basket_certificate(example_certs):
    cert = example_certs["not-a-basket"]
    assert cert["basket"] is False
    r = verify(cert)
    assert r.ok and r.unchecked


def test_generated_certificates_verify(generated_certs):
    assert len(generated_certs) >= 10
    baskets = 0
    for s, cert in generated_certs.items():
        r = verify(cert)
        assert r.ok, (s, r.failure)
        baskets += bool(cert.get("basket"))
    assert baskets >= 10


# -- tampering is caught ------------------------------------------------------------------

def test_changed_height(example_certs):
    c = copy.deepcopy(example_certs["hexagon"])
    st = _stance(c, "contour-")
    st["height"] = _other_number(st["height"])
    _fails(c, "contour-", "height")


def test_changed_single_finger_height(example_certs):
    c = copy.deepcopy(example_certs["notched-block"])
    st = _stance(c, "finger2-edge-3")
    st["height"] = _other_number(st["height"])
    _fails(c, "finger2-edge-3", "height")


def test_changed_multiplier(example_certs):
    c = copy.deepcopy(example_certs["hexagon"])
    st = _stance(c, "contour+")
    st["multipliers"][1] = _other_number(st["multipliers"][1])
    _fails(c, "contour+", "force balance")


def test_changed_basket_multiplier_moment(example_certs):
    # Scaling all multipliers keeps neither balance: caught at the force part.
    c = copy.deepcopy(example_certs["notched-block"])
    b = _basket(c)
    st = _stance(c, b)
    st["multipliers"] = [(Algebraic.from_text(m) * 2).to_text() for m in st["multipliers"]]
    _fails(c, b, "balance")


def test_changed_u(example_certs):
    c = copy.deepcopy(example_certs["hexagon"])
    st = _stance(c, "contour+")
    st["finger1"]["u"] = _other_number(st["finger1"]["u"])
    _fails(c, "contour+", "R (p1 - p2) == x1 - x2")


def test_changed_single_finger_u(example_certs):
    c = copy.deepcopy(example_certs["hexagon"])
    st = _stance(c, "finger1-edge-0")
    st["contact"]["u"] = "1/2"
    _fails(c, "finger1-edge-0", "straight above/below")


def test_u_out_of_range_and_features(example_certs):
    c = copy.deepcopy(example_certs["hexagon"])
    _stance(c, "contour+")["finger2"]["u"] = "3/2"
    _fails(c, "contour+", "0 <= u <= 1")
    c = copy.deepcopy(example_certs["hexagon"])
    _stance(c, "contour+")["features"][1] = ["edge", 2]
    _fails(c, "contour+", "features agree")


def test_changed_depth(example_certs):
    c = copy.deepcopy(example_certs["hexagon"])
    c["depth"] = _other_number(c["depth"])
    _fails(c, "depth == height(limiting) - h0")


def test_changed_first_puncture(example_certs):
    c = copy.deepcopy(example_certs["notched-block"])
    c["first_puncture"] = "1/13"
    _fails(c, "first_puncture")


def _relative(cert, sid):
    return (Algebraic.from_text(_stance(cert, sid)["height"]) - Algebraic.from_text(cert["h0"])).to_text()


def test_wrong_limiting(example_certs):
    base = example_certs["hexagon"]
    assert base["limiting"] == ["contour+"] and base["path"][0] == "contour+"
    # A higher single-finger escape (consistent depth and route) is caught when a lower
    # single-finger exit of the basket exists: that one lets the part fall, so the depth cannot exceed it.
    c = copy.deepcopy(base)
    c["limiting"] = ["finger1-edge-0"]
    c["path"] = ["finger1-edge-0"]
    c["depth"] = _relative(c, "finger1-edge-0")
    _fails(c, "finger2-edge-2", "single-finger exit lets the part fall")
    # A route ending at a compressive barrier does not say how the part escapes.
    c = copy.deepcopy(base)
    c["limiting"] = ["contour-"]
    c["path"] = ["contour-"]
    c["depth"] = _relative(c, "contour-")
    _fails(c, "path: ends where the part escapes")
    # The limiting stance must top the route.
    c = copy.deepcopy(base)
    b = _basket(c)
    c["limiting"] = [b]
    c["depth"] = _relative(c, b)
    _fails(c, "path: limiting is the highest stance on the route")
    # The route starts at the grasp's basket.
    c = copy.deepcopy(base)
    c["path"] = c["path"][1:]
    _fails(c, "path: starts with an exit of the basket")
    # A basket is entered over a barrier.
    c = copy.deepcopy(base)
    c["path"][0] = "finger2-edge-2"
    c["limiting"] = ["finger2-edge-2"]
    c["depth"] = _relative(c, "finger2-edge-2")
    _fails(c, "is entered over a barrier")
    # The limiting stance must be on the route.
    c = copy.deepcopy(base)
    c["limiting"] = ["contour-"]
    c["depth"] = _relative(c, "contour-")
    _fails(c, "path: passes the limiting stance")


def test_dropped_stance(example_certs):
    c = copy.deepcopy(example_certs["hexagon"])
    c["stances"] = [s for s in c["stances"] if s["id"] != "contour+"]
    _fails(c, "order", "contour+", "no such entry in 'stances'")
    c = copy.deepcopy(example_certs["notched-block"])
    b = _basket(c)
    c["stances"] = [s for s in c["stances"] if s["id"] != b]
    _fails(c, b, "no such entry in 'stances'")
    c = copy.deepcopy(example_certs["notched-block"])
    b = _basket(c)
    c["stances"] = [s for s in c["stances"] if s["id"] != b]
    c["order"] = [g for g in ([i for i in g if i != b] for g in c["order"]) if g]
    _fails(c, "path: references only stances", b)


def test_swapped_order(example_certs):
    c = copy.deepcopy(example_certs["hexagon"])
    o = c["order"]
    o[0], o[1] = o[1], o[0]
    _fails(c, "order: group 1 is higher than group 0")


def test_broken_tie(example_certs):
    c = copy.deepcopy(example_certs["diamond"])
    g = c["order"][0]
    c["order"] = [g[:1], g[1:]]
    _fails(c, "order: group 1 is higher")
    c = copy.deepcopy(example_certs["hexagon"])
    c["order"] = [c["order"][0] + c["order"][1]] + c["order"][2:]
    _fails(c, "order: group 0 is an exact tie")


def test_order_missing_an_exit(example_certs):
    c = copy.deepcopy(example_certs["hexagon"])
    c["order"] = c["order"][:-1]
    _fails(c, "order: lists every stance")


def test_not_a_rotation(example_certs):
    c = copy.deepcopy(example_certs["hexagon"])
    b = _basket(c)
    st = _stance(c, b)
    st["rotation"] = [(Algebraic.from_text(x) * Algebraic.from_text("6/5")).to_text() for x in st["rotation"]]
    _fails(c, b, "cos^2 + sin^2 == 1")
    c = copy.deepcopy(example_certs["hexagon"])
    st = _stance(c, "finger2-edge-2")
    st["rotation"] = ["3/5", "4/5"]  # a rotation, but not the stance's
    _fails(c, "finger2-edge-2", "inward normal to +y")


def test_rotation_and_t_disagree(example_certs):
    c = copy.deepcopy(example_certs["hexagon"])
    b = _basket(c)
    st = _stance(c, b)
    assert "t" in st
    st["chart"] = (st["chart"] + 1) % 4
    _fails(c, b, "t and chart")


def test_wrong_sigma1(example_certs):
    c = copy.deepcopy(example_certs["hexagon"])
    c["drop_off"]["sigma1_squared"] = "61"
    _fails(c, "sigma1_squared == |p1 - p2|^2")


def test_wrong_margin(example_certs):
    c = copy.deepcopy(example_certs["cup"])
    c["drop_off"]["margin"] = "1"
    _fails(c, "margin == sqrt(sigma1^2) - sqrt(sigma0^2)")


def test_non_antipodal_saddle(example_certs):
    # The hexagon's saddle is edge 0 against vertex 4; move the edge contact (keeping sigma1
    # consistent): the chord no longer lies along the contact normals.
    from exactgrasp.geometry.vector import norm2, sub
    from exactgrasp.numbers import Rational, rational_to_text

    c = copy.deepcopy(example_certs["hexagon"])
    sd = c["drop_off"]["saddles"][0]
    assert sd["features"] == [["edge", 0], ["vertex", 4]]
    sd["finger1"]["u"] = "1/2"
    P = load_scene(c["scene"]).polygon
    c["drop_off"]["sigma1_squared"] = rational_to_text(norm2(sub(P.point(0, Rational(1, 2)), P.vertex(4))))
    _fails(c, "drop_off.saddles[0]", "antipodal")


def test_scene_tampering(example_certs):
    c = copy.deepcopy(example_certs["hexagon"])
    c["scene"]["center_of_mass"] = ["33/83", "-1/9"]
    _fails(c, "h0")
    c = copy.deepcopy(example_certs["hexagon"])
    c["sigma0_squared"] = "50"
    _fails(c, "sigma0_squared")
    c = copy.deepcopy(example_certs["hexagon"])
    c["scene"]["vertices"] = c["scene"]["vertices"][::-1]  # clockwise: indices would change meaning
    _fails(c, "normal form")
    c = copy.deepcopy(example_certs["hexagon"])
    c["scene"]["vertices"][1] = c["scene"]["vertices"][0]
    _fails(c, "scene: 'vertices' is not a simple polygon")


def test_invalid_root_number(example_certs):
    c = copy.deepcopy(example_certs["hexagon"])
    st = _stance(c, "contour-")
    st["height"] = "root([-2, 0, 1], [-2, 2])"  # the interval holds two roots
    _fails(c, "contour-", "not a valid exact number")
    st["height"] = "root([-2, 0, 1], [0, 1])"  # no root
    _fails(c, "contour-", "not a valid exact number")


def _verify_cli(cert, tmp_path, timeout=60):
    """``exactgrasp verify --json`` of ``cert`` in a child process, under a hard time limit."""
    path = tmp_path / "cert.json"
    path.write_text(json.dumps(cert), encoding="utf-8")
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-m", "exactgrasp", "verify", "--json", str(path)],
                          capture_output=True, text=True, env=env, timeout=timeout)


def test_huge_numbers_in_a_rotation_are_rejected_quickly(example_certs, tmp_path):
    """A rotation ``["1e400", root(x^3 + x - 1)]``: cos^2 + sin^2 is a cubic with 8,000-bit
    coefficients, whose canonical text (for the failure message) once needed flint's root
    finder for minutes.  An exponent beyond the limit is a bad number; a root(...) of degree
    1,000 is refused before anything is computed (exit 2); arithmetic whose polynomial would
    be of degree 4,032 is an engine limit (exit 4)."""
    c = copy.deepcopy(example_certs["hexagon"])
    b = _basket(c)
    _stance(c, b)["rotation"] = ["1e400", "root([-1, 1, 0, 1], [0, 1])"]
    out = _verify_cli(c, tmp_path)
    assert out.returncode == 1, out.stderr[-2000:]
    assert "cos^2 + sin^2 == 1" in json.loads(out.stdout)["failure"]
    _stance(c, b)["rotation"] = ["1e400000", "0"]
    out = _verify_cli(c, tmp_path)
    assert out.returncode == 1 and "exponent 400000 is out of the supported range" in out.stdout
    _stance(c, b)["rotation"] = ["root([-1, " + "0, " * 999 + "1], [0, 2])", "0"]
    out = _verify_cli(c, tmp_path)
    assert out.returncode == 2 and json.loads(out.stdout)["error"]["limit"] == "max_root_degree"
    # cos^2 + sin^2 of numbers of degrees 64 and 63: a polynomial of degree 4,032 (exit 4)
    _stance(c, b)["rotation"] = ["root([-1, -3, " + "0, " * 62 + "1], [1, 2])",
                                 "root([1, -5, " + "0, " * 61 + "1], [1, 2])"]
    out = _verify_cli(c, tmp_path)
    assert out.returncode == 4 and json.loads(out.stdout)["error"]["limit"] == "max_resultant_degree"
    # degrees 16 and 16, coefficients of 4,000 and 3,000 bits: a resultant of 57 million bits
    big = ["root([-1, -%d, " + "0, " * 14 + "1], [1, %d])", "root([1, -%d, " + "0, " * 14 + "1], [1, %d])"]
    _stance(c, b)["rotation"] = [big[0] % (2 ** 4000 + 1, 2 ** 300), big[1] % (2 ** 3000 + 3, 2 ** 300)]
    out = _verify_cli(c, tmp_path)
    assert out.returncode == 4 and json.loads(out.stdout)["error"]["limit"] == "max_resultant_size"


def test_malformed_certificates_raise(example_certs):
    with pytest.raises(InvalidCertificateError):
        verify([])
    c = copy.deepcopy(example_certs["hexagon"])
    c["format"] = "something-else"
    with pytest.raises(InvalidCertificateError):
        verify(c)
    c = copy.deepcopy(example_certs["hexagon"])
    del c["stances"]
    with pytest.raises(InvalidCertificateError):
        verify(c)
    c = copy.deepcopy(example_certs["hexagon"])
    _stance(c, "contour-")["height"] = 0.5
    with pytest.raises(InvalidCertificateError):
        verify(c)
    c = copy.deepcopy(example_certs["hexagon"])
    _stance(c, "contour-")["kind"] = "three-finger"
    with pytest.raises(InvalidCertificateError) as info:
        verify(c)
    assert "contour-" in str(info.value)


def test_report_json(example_certs):
    r = verify(example_certs["cup"]).to_json()
    assert r["ok"] is True and r["failure"] is None and r["checked"]
    json.dumps(r)


# -- independence from the engine ----------------------------------------------------------

#: What the checker may import: the exact numbers, the geometry (scene loading included),
#: the exceptions, and its own modules (the import-linter contract in pyproject.toml says the same).
ALLOWED = ("exactgrasp.numbers", "exactgrasp.geometry", "exactgrasp.errors", "exactgrasp.verify")


def test_verify_source_imports_no_engine_module():
    bad = []
    for path in sorted((PACKAGE / "verify").glob("*.py")):
        here = ["exactgrasp", "verify"] + ([] if path.stem == "__init__" else [path.stem])
        package = here if path.stem == "__init__" else here[:-1]
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom):
                base = package[: len(package) - node.level + 1] if node.level else []
                mod = ".".join(base + ([node.module] if node.module else []))
                names = [mod] if node.module else [f"{mod}.{a.name}" for a in node.names]
            elif isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            else:
                continue
            bad += [f"{path.name}: {n}" for n in names
                    if n.startswith("exactgrasp") and not n.startswith(ALLOWED)]
    assert not bad, bad


_PROBE = r"""
import json, sys, types
pkg = types.ModuleType("exactgrasp")
pkg.__path__ = [sys.argv[1]]   # the package without its __init__ (which imports the whole engine)
sys.modules["exactgrasp"] = pkg
from exactgrasp.verify import verify
report = verify(json.load(open(sys.argv[2])))
print(json.dumps({"ok": report.ok, "failure": report.failure,
                  "modules": sorted(m for m in sys.modules if m.startswith("exactgrasp"))}))
"""


def verify_without_engine(cert, tmp_path):
    """Verify ``cert`` in a child process that loads ``exactgrasp.verify`` without the package
    ``__init__``; returns ``{"ok", "failure", "modules"}`` (the exactgrasp modules it imported)."""
    path = tmp_path / "cert.json"
    path.write_text(json.dumps(cert), encoding="utf-8")
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    out = subprocess.run([sys.executable, "-c", _PROBE, str(PACKAGE), str(path)], capture_output=True,
                         text=True, env=env, check=True)
    return json.loads(out.stdout)


def test_verify_runs_without_the_engine(example_certs, tmp_path):
    res = verify_without_engine(example_certs["notched-block"], tmp_path)
    assert res["ok"], res["failure"]
    assert "exactgrasp.verify" in res["modules"]
    leaked = [m for m in res["modules"] if not m.startswith(ALLOWED) and m != "exactgrasp"]
    assert not leaked, leaked


def test_dropping_multipliers_of_an_equilibrium_is_caught(example_certs):
    # An empty multiplier list claims "no compressive forces hold this stance": refuted exactly.
    c = copy.deepcopy(example_certs["hexagon"])
    _stance(c, "contour-")["multipliers"] = []
    _fails(c, "contour-", "no compressive multipliers exist")
    c = copy.deepcopy(example_certs["notched-block"])
    b = _basket(c)
    _stance(c, b)["multipliers"] = []
    _fails(c, b, "no compressive multipliers exist")


def test_feasible_flag_must_agree(example_certs):
    c = copy.deepcopy(example_certs["cup"])
    leave = c["path"][-1]
    assert _stance(c, leave).get("feasible") is False
    _stance(c, leave)["feasible"] = True
    _fails(c, leave, "'feasible' agrees")
    c = copy.deepcopy(example_certs["cup"])
    _stance(c, "contour-")["feasible"] = False
    _fails(c, "contour-", "'feasible' agrees")


def test_cone_feasibility_kernel():
    from exactgrasp.numbers import Rational as Q
    from exactgrasp.verify import _cone_feasible

    cols = [(Q(1), Q(0), Q(0)), (Q(0), Q(1), Q(0)), (Q(1), Q(1), Q(1))]
    assert _cone_feasible(cols, (Q(2), Q(3), Q(0)))
    assert _cone_feasible(cols, (Q(1), Q(1), Q(1)))
    assert not _cone_feasible(cols, (Q(-1), Q(1), Q(0)))
    assert not _cone_feasible(cols, (Q(0), Q(0), Q(-1)))


def test_drop_off_at_a_concave_vertex_is_rejected():
    """A certificate the engine wrote (basket_scenes seed 206) whose drop-off 'saddle' is edge 7
    against the *concave* vertex 6: a saddle of sigma in contact space, but the normal cone at a
    concave vertex points away from the other finger, so no frictionless antipodal grasp squeezes
    the part there (paper section V: drop-off saddles involve a convex vertex).  Everything else in
    the certificate holds."""
    cert = json.loads((Path(__file__).parent / "data" / "concave-vertex-dropoff.cert.json")
                      .read_text(encoding="utf-8"))
    r = _fails(cert, "drop_off.saddles[0]", "antipodal")
    assert any("depth == height(limiting) - h0" in c for c in r.checked)
    del cert["drop_off"]
    assert verify(cert).ok


def test_route_climbing_above_the_limiting_height_is_rejected():
    """A certificate the engine wrote (basket_scenes seed 18): over the barrier 'contour-' the
    contour descends to a zero-slope same-edge segment (height 3.92, not recorded), then climbs to
    the neutral stance 'barrier2' at 6.42, which the route gives as its final exit, while the
    depth is that of 'contour-' (5.15).  The route does not justify the depth."""
    cert = json.loads((Path(__file__).parent / "data" / "route-above-limiting.cert.json")
                      .read_text(encoding="utf-8"))
    assert cert["path"] == ["contour-", "barrier2"] and cert["limiting"][0] == "contour-"
    _fails(cert, "path: limiting is the highest stance on the route")


def test_trace_past_a_barrier_is_rejected():
    """Extend the traced arc that ends at an edge-edge maximum a little beyond it: the checker
    finds the compressive non-minimum equilibrium strictly inside the arc."""
    import json as _json

    from exactgrasp import depth, load_scene
    from exactgrasp.io.certificate import _point_entry, depth_certificate, exact_text
    from exactgrasp.numbers import Rational

    with open(os.path.join(os.path.dirname(__file__), "data", "depth_scenes.json"), encoding="utf-8") as fh:
        scene = _json.load(fh)["star-edge-edge"]["scene"]
    s = load_scene(scene)
    r = depth(s, fast=True)  # the contour's certificate (format /1) is the point here
    cert = _json.loads(_json.dumps(depth_certificate(s, r)))
    assert verify(cert).ok
    tr_i, tr = next((i, t) for i, t in enumerate(r.traces) if t.stop is not None and t.stop.kind == "edge-edge")
    seg = tr.segments[-1]
    arc = r.tracer.arc(seg.j, seg.k)
    t_new = Rational(seg.t_end.enclosure(40)[0] if seg.direction < 0 else seg.t_end.enclosure(40)[1])
    t_new += Rational(seg.direction, 10 ** 6)
    end = r.tracer.point_on_arc(arc, t_new)
    entry = cert["trace"][tr_i]["segments"][-1]
    entry["t"][1] = exact_text(t_new)
    entry["end"] = _point_entry(end, s.polygon.n)
    cert["trace"][tr_i]["exit"] = None
    rep = verify(cert)
    assert not rep.ok and "strictly inside the arc" in rep.failure


def test_certificate_of_a_saddle_met_after_a_merge_states_both_values(example_certs):
    # A saddle met only at a merge level above its own value carries "sigma_squared" (its
    # own chord) besides the certificate's sigma1_squared (the merge level): verify accepts
    # own <= sigma1 with the chord matching, and rejects a forged own value.
    import copy

    from exactgrasp.numbers import Algebraic, rational_to_text

    cert = copy.deepcopy(example_certs["hexagon"])
    d = cert["drop_off"]
    own = d["sigma1_squared"]
    level = Algebraic.from_text(own).as_rational() + 1
    d["sigma1_squared"] = rational_to_text(level)
    d["margin"] = (Algebraic.sqrt(level) - Algebraic.sqrt(Algebraic.from_text(cert["sigma0_squared"]).as_rational())).to_text()
    for sd in d["saddles"]:
        sd["sigma_squared"] = own
    rep = verify(cert)
    assert rep.ok, rep.failure
    assert any("sigma_squared == |p1 - p2|^2 <= sigma1_squared" in c for c in rep.checked)
    bad = copy.deepcopy(cert)
    bad["drop_off"]["saddles"][0]["sigma_squared"] = "1/7"
    _fails(bad, "sigma_squared == |p1 - p2|^2")


# ----------------------------------------------------------------------------- traced arcs
def _trace_checker(cert):
    from exactgrasp.verify import Checker

    ch = Checker(cert)
    ch.scene()
    return ch


def test_an_arc_run_over_its_barrier_is_caught():
    # The cup's "+" arc (rectangle [1, 4], chart 0) leaves its rectangle at t ~ -0.18; its ellipse
    # goes on to a compressive maximum of the height at t ~ -0.305.  Run the arc on to t = -1/3
    # and the checker must find that maximum inside it; to t = -1/4 it is still clean.
    from exactgrasp.api import problem_of
    from exactgrasp.numbers import Rational
    from exactgrasp.verify._base import _ClaimFailed
    from exactgrasp.verify.trace import _rat_at

    s = problem_of(load_scene(str(ROOT / "examples" / "cup.json")))
    cert = json.loads(json.dumps(depth_certificate(s, _depth(s, fast=True))))
    ch = _trace_checker(cert)
    seg = next(sg for tr in cert["trace"] for sg in tr["segments"] if tr["direction"] == "+" and sg["kind"] == "arc")
    assert seg["rect"] == [1, 4] and seg["chart"] == 0
    C, S, m = [1, 0, -1], [0, 2, 0], [1, 0, 1]

    def end(t):
        return (None, None, _rat_at(C, m, t), _rat_at(S, m, t))

    ch.arc_interior(seg, "genuine", end(Rational(0)), end(Algebraic.from_text(seg["t"][1])))
    with pytest.raises(_ClaimFailed, match="strict minimum"):
        ch.arc_interior(dict(seg, t=["0", "-1/3"]), "forged", end(Rational(0)), end(Rational(-1, 3)))
    ch.arc_interior(dict(seg, t=["0", "-1/4"]), "short", end(Rational(0)), end(Rational(-1, 4)))


@pytest.mark.parametrize("name", ["cup", "notched-block"])
def test_the_arc_height_slope_is_the_symbolic_one(name):
    # verify.trace's height slope along an arc, Q / (det m^3), against the height built
    # symbolically (sympy) from the rotation, the contact equations and the centre of mass.
    import sympy as sp

    from exactgrasp.api import problem_of
    from exactgrasp.geometry.vector import cross, sub
    from exactgrasp.verify.trace import arc_height_slope

    s = problem_of(load_scene(str(ROOT / "examples" / f"{name}.json")))
    P1, P2 = s.polygons
    x, b = s.finger_points, s.center_of_mass
    t = sp.Symbol("t")
    R = lambda v: sp.Rational(int(v.numerator), int(v.denominator))  # noqa: E731
    checked = 0
    for j in range(P1.n):
        for k in range(P2.n):
            if cross(P1.edge_vector(j), P2.edge_vector(k)) == 0:
                continue
            q = (j + 2 * k) % 4
            cq, sq = ((1, 0), (0, 1), (-1, 0), (0, -1))[q]
            cph, sph = (1 - t ** 2) / (1 + t ** 2), 2 * t / (1 + t ** 2)
            c, sn = cq * cph - sq * sph, sq * cph + cq * sph
            Pj, Vj, Pk, Vk = P1.vertex(j), P1.edge_vector(j), P2.vertex(k), P2.edge_vector(k)
            w = sub(*x)
            # R^T (x1 - x2) = p1 - p2 with p1 = Pj + u1 Vj, p2 = Pk + u2 Vk: solve for u1.
            # u1 Vj - u2 Vk = rhs, by Cramer's rule.
            rhs = sp.Matrix([c * R(w[0]) + sn * R(w[1]) - R(Pj[0] - Pk[0]), -sn * R(w[0]) + c * R(w[1]) - R(Pj[1] - Pk[1])])
            M = sp.Matrix([[R(Vj[0]), -R(Vk[0])], [R(Vj[1]), -R(Vk[1])]])
            u1 = (rhs[0] * M[1, 1] - rhs[1] * M[0, 1]) / M.det()
            p1 = (R(Pj[0]) + u1 * R(Vj[0]), R(Pj[1]) + u1 * R(Vj[1]))
            # The centre of mass's height above finger 1 (world frame): the second row of R (b - p1).
            h = sn * (R(b[0]) - p1[0]) + c * (R(b[1]) - p1[1])
            C, S, m, Q, det = arc_height_slope(P1, P2, b, x, j, k, q)
            as_poly = lambda cs: sum(R(v) * t ** i for i, v in enumerate(cs))  # noqa: E731
            num, den = sp.fraction(sp.cancel(sp.together(sp.diff(h, t) * R(det) * (1 + t ** 2) ** 3)))
            assert sp.Poly(num, t) == sp.Poly(as_poly(Q), t) * sp.Poly(den, t), (j, k)
            assert sp.cancel(as_poly(C) / as_poly(m) - c) == 0 and sp.cancel(as_poly(S) / as_poly(m) - sn) == 0
            checked += 1
    assert checked >= 4


def test_the_tree_index_finds_exactly_the_touching_leaves():
    # verify.escape.Index.touching (an integer-interval descent) against the pairwise rule touch()
    # on every leaf of a real proof's tree: the sealed-region claim rests on it.
    from exactgrasp.verify.escape import Index, decode_tree, touch

    s = load_scene(str(ROOT / "examples" / "notched-block.json"))
    cert = json.loads(json.dumps(depth_certificate(s, _depth(s))))
    esc = cert["escape"]
    leaves, splits = decode_tree(esc["tree"], esc["nodes"], "escape.tree")
    index = Index(leaves, splits)
    assert len(leaves) > 200
    for key in leaves[:: max(1, len(leaves) // 120)]:
        assert sorted(index.touching(key)) == [i for i, other in enumerate(leaves) if touch(other, key)]


# ----------------------------------------------------------------------------- untrusted shapes
@pytest.mark.parametrize("where, value", [
    (("trace",), [1]),
    (("trace", 0, "exit"), []),
    (("trace", 0, "segments", 0, "t"), []),
    (("trace", 0, "segments", 0), "x"),
    (("stances", 0), 7),
])
def test_wrong_shapes_are_malformed_not_a_crash(example_certs, where, value):
    cert = copy.deepcopy(example_certs["cup"])
    node = cert
    for k in where[:-1]:
        node = node[k]
    node[where[-1]] = value
    with pytest.raises(InvalidCertificateError):
        verify(cert)


def test_an_entry_no_claim_reads_is_not_verified(example_certs):
    # A stated value the checker does not know (here the water filling's opening, which a
    # certificate does not carry) must not pass unnoticed: it is listed as not proved.
    cert = copy.deepcopy(example_certs["cup"])
    cert["paper_sigma1"] = "5"
    rep = verify(cert)
    assert rep.ok and rep.verdict == "partial"
    assert any("'paper_sigma1' is stated but not checked" in u for u in rep.unchecked), rep.unchecked
    cert = copy.deepcopy(example_certs["cup"])
    cert["escape"] = {"method": "boxes/1"}  # format /1 has no escape proof: it would be ignored
    rep = verify(cert)
    assert any("'escape' is stated but not checked" in u for u in rep.unchecked), rep.unchecked


def test_a_merge_level_stated_with_no_saddle_at_it_is_said_unchecked(example_certs):
    # Every saddle met after a merge (each states its own opening): sigma1_squared is at no
    # saddle, so the report must not say a saddle was checked at that opening.
    cert = copy.deepcopy(example_certs["cup"])
    d = cert["drop_off"]
    for sd in d["saddles"]:
        sd["sigma_squared"] = d["sigma1_squared"]
    d.pop("rotation", None)
    d["sigma1_squared"] = "10000"
    d["margin"] = (Algebraic.sqrt(10000) - Algebraic.sqrt(Algebraic.from_text(cert["sigma0_squared"]).as_rational())).to_text()
    rep = verify(cert)
    assert rep.ok and rep.verdict == "partial"
    assert any("the level itself is not checked" in u for u in rep.unchecked), rep.unchecked


def _paths(o, p=()):
    """Every path into a JSON value (into the first element of each list)."""
    yield p
    if isinstance(o, dict):
        for k, v in o.items():
            yield from _paths(v, p + (k,))
    elif isinstance(o, list) and o:
        yield from _paths(o[0], p + (0,))


def wrong_shapes_sweep(cert, prefix=()):
    """Put a value of each wrong shape at every path under ``prefix``: ``verify`` must answer (a
    report) or refuse it as malformed, never fail with another exception.  Returns the number of
    certificates tried."""
    node = cert
    for k in prefix:
        node = node[k]
    tried = 0
    for p in list(_paths(node, prefix))[len(prefix) == 0:]:
        for value in ([1], "x", {}):
            c = copy.deepcopy(cert)
            at = c
            for k in p[:-1]:
                at = at[k]
            at[p[-1]] = value
            try:
                verify(c)
            except InvalidCertificateError:
                pass
            tried += 1
    return tried


def test_every_entry_of_a_wrong_shape_is_malformed_not_a_crash(example_certs):
    assert wrong_shapes_sweep(example_certs["cup"]) > 200
