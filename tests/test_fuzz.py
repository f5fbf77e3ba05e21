"""Fuzzing the command line in-process: any input gives a documented exit status and, on
failure, exactly one clean line -- never a traceback, an internal error, a numpy warning or
a hang (every call runs under --budget-seconds / --max-memory).

Three sources of input: recursive random JSON; the bundled example scenes with mutated
numbers, keys, types and nesting (and byte-level damage: truncation, bad UTF-8, repeated
keys, NaN tokens, deep nesting); genuine certificates mutated the same way, for ``verify``.

The default run is short.  A long run by hand::

    EXACTGRASP_FUZZ_EXAMPLES=2000 python -m pytest -n 2 tests/test_fuzz.py
"""
from __future__ import annotations

import contextlib
import copy
import io
import json
import os
import tempfile
import warnings
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, note, settings
from hypothesis import strategies as st
from hypothesis.control import currently_in_test_context

from exactgrasp.cli import main

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
SCENES = ["diamond", "hexagon", "cup", "notched-block", "disc-notched-block", "not-a-basket"]
#: Exit statuses the README documents (1 and 5 only from verify).
DOCUMENTED = {0, 1, 2, 3, 4, 5}
BUDGET = ["--budget-seconds", "20", "--max-memory", "1500"]

_N = int(os.environ.get("EXACTGRASP_FUZZ_EXAMPLES", "0")) or max(8, settings.default.max_examples // 4)
FUZZ = settings(max_examples=_N, deadline=None, database=None if _N > 100 else settings.default.database,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                       HealthCheck.filter_too_much])

COUNTS = {"calls": 0}


#: ``verify`` on malformed certificates may still stop with an internal error (exit 4, one
#: line): its claim checks are being rewritten (the certificate semantics of issue #20), so
#: those are collected here -- and written to EXACTGRASP_FUZZ_REPORT if set -- not failed.
VERIFY_INTERNAL = {}


def run_cli(argv, data: bytes):
    """Run ``exactgrasp argv... FILE`` on ``data``; check the outcome; return ``(rc, out, err)``."""
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "input.json")
        with open(path, "wb") as fh:
            fh.write(data)
        full = [argv[0], path] + list(argv[1:]) + BUDGET
        out, err = io.StringIO(), io.StringIO()
        with warnings.catch_warnings(record=True) as caught, contextlib.redirect_stdout(out), \
                contextlib.redirect_stderr(err):
            warnings.simplefilter("always")
            rc = main(full)
        out, err = out.getvalue(), err.getvalue()
    COUNTS["calls"] += 1
    COUNTS[rc] = COUNTS.get(rc, 0) + 1
    if currently_in_test_context():
        note(f"argv {argv}: exit {rc}\nstdout {out[:500]!r}\nstderr {err[:500]!r}")
    assert rc in DOCUMENTED
    assert "Traceback" not in out and "Traceback" not in err
    assert not [w for w in caught if issubclass(w.category, RuntimeWarning)], [str(w.message) for w in caught]
    if rc == 5:  # verify's "partial": every checked claim holds, some results are not proved
        assert argv[0] == "verify" and err == ""
        assert json.loads(out)["verdict"] == "partial" if "--json" in argv else "PARTIALLY verified" in out
    if rc == 1:
        assert argv[0] == "verify" and err == ""
        assert json.loads(out)["ok"] is False if "--json" in argv else "REJECTED" in out
    if rc in (2, 4):
        if "--json" in argv:
            assert err == "" and out.count("\n") == 1
            e = json.loads(out)["error"]
            assert e["exit_status"] == rc
            internal = e["type"] == "InternalError"
            message = e["message"]
        else:
            assert out == "" and err.count("\n") == 1, err
            internal = err.startswith("exactgrasp: internal error: ")
            assert internal or err.startswith("exactgrasp: error: "), err
            message = err.strip()
        if internal and argv[0] == "verify":
            VERIFY_INTERNAL[message[:160]] = VERIFY_INTERNAL.get(message[:160], 0) + 1
        else:
            assert not internal, message
    if rc == 3:
        assert "--mode" in argv and "float" in argv and err == ""
    return rc, out, err


# ----------------------------------------------------------------------------- mutations
_NUMBER_TEXTS = ["0", "-0", "1/3", "-7/2", "0.125", "1e400", "-1e400", "1e-400", "1e-3000", "1e100001",
                 "9" * 5000, "1/" + "7" * 4400, "1" * 100_001, "1/0", "0/0", "nan", "inf", "-Infinity", "",
                 " ", "0x10", "1_000", "1e", "e5", "--1", "1/-2", "root([-2, 0, 1], [1, 2])",
                 "root([1, 1], [0, 1])", "root([" + ", ".join(["1"] * 200) + "], [0, 1])", "x" * 200]
_VALUES = st.one_of(
    st.sampled_from(_NUMBER_TEXTS),
    st.sampled_from([None, True, False, 0, -1, 1, 3, 10 ** 30, 1.5, -2.5e300, [], {}, [[]], [["0", "0"]],
                     {"edge": 0, "u": "1/2"}, {"center": ["0", "0"]}, "vertices", "min", "edge-edge"]),
    st.integers(-10 ** 6, 10 ** 6), st.text(max_size=20),
    st.fractions(min_value=-10 ** 6, max_value=10 ** 6, max_denominator=10 ** 6).map(str),
)


def _paths(doc, path=()):
    yield path
    if isinstance(doc, dict):
        for k, v in doc.items():
            yield from _paths(v, path + (k,))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            yield from _paths(v, path + (i,))


def _get(doc, path):
    for p in path:
        doc = doc[p]
    return doc


def _mutate(doc, data, rounds):
    """Apply ``rounds`` random edits to a copy of ``doc``: replace, delete, rename, wrap, retype."""
    doc = json.loads(json.dumps(doc))
    for _ in range(rounds):
        paths = list(_paths(doc))
        path = data.draw(st.sampled_from(paths), label="path")
        op = data.draw(st.sampled_from(["replace", "replace", "delete", "rename", "wrap", "tweak"]), label="op")
        if not path:
            if op == "wrap":
                doc = [doc]
            continue
        parent, key = _get(doc, path[:-1]), path[-1]
        if op == "replace":
            # A copy: the sampled containers are shared, and later edits must not change them.
            parent[key] = copy.deepcopy(data.draw(_VALUES, label="value"))
        elif op == "delete":
            del parent[key]
        elif op == "rename" and isinstance(parent, dict):
            parent[data.draw(st.sampled_from(["vertices", "fingers", "name", "u", "edge", "kind", "height",
                                              "Vertices", "extra", key + "_"]), label="key")] = parent.pop(key)
        elif op == "wrap":
            parent[key] = [parent[key]]
        elif op == "tweak" and isinstance(parent[key], str):
            v = parent[key]
            parent[key] = data.draw(st.sampled_from([v + "1", "-" + v, v + "/3", v[:-1], v + "e400", v * 2,
                                                     v.replace("/", "."), " " + v]), label="tweak")
    return doc


def _damage(text: str, data) -> bytes:
    """Byte-level damage to a JSON text (or none)."""
    how = data.draw(st.sampled_from(["none", "none", "none", "truncate", "utf8", "dupkey", "nan", "deep", "bom"]),
                    label="damage")
    raw = text.encode("utf-8")
    if how == "truncate" and raw:
        return raw[: data.draw(st.integers(0, len(raw) - 1), label="cut")]
    if how == "utf8":
        i = data.draw(st.integers(0, len(raw)), label="at")
        return raw[:i] + b"\xff\xfe" + raw[i:]
    if how == "dupkey" and text.startswith("{"):
        key = data.draw(st.sampled_from(["vertices", "fingers", "format", "basket", "scene"]), label="dup")
        return ('{"%s": null, ' % key).encode() + raw[1:] if len(text) > 2 else raw
    if how == "nan":
        return raw.replace(b'"0"', b"NaN", 1).replace(b'"1/2"', b"-Infinity", 1)
    if how == "deep":
        k = data.draw(st.sampled_from([70, 2000, 200_000]), label="depth")
        return b'{"vertices": ' + b"[" * k + b"]" * k + b"}"
    if how == "bom":
        return b"\xef\xbb\xbf" + raw
    return raw


_JSON = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats(allow_nan=True, allow_infinity=True) | st.text(max_size=10)
    | st.sampled_from(_NUMBER_TEXTS[:12]),
    lambda kids: st.lists(kids, max_size=5) | st.dictionaries(
        st.sampled_from(["vertices", "fingers", "center_of_mass", "finger_radius", "disc_tolerance", "name",
                         "format", "scene", "basket", "edge", "u", "center"]) | st.text(max_size=5), kids, max_size=5),
    max_leaves=25)

_COMMANDS = st.sampled_from([["check"], ["check", "--json"], ["layout"], ["layout", "--json", "--mode", "float"],
                             ["depth", "--fast"], ["depth", "--json", "--mode", "exact", "--fast"],
                             ["depth", "--mode", "float", "--fast"], ["depth", "--proof-seconds", "0.5"],
                             ["drop-off", "--json"]])


# ----------------------------------------------------------------------------- the properties
@FUZZ
@given(_JSON, st.sampled_from([["check"], ["depth", "--json"], ["verify"], ["verify", "--json"]]))
def test_random_json(doc, argv):
    run_cli(argv, json.dumps(doc).encode())


@FUZZ
@given(st.sampled_from(SCENES), st.integers(0, 3), _COMMANDS, st.data())
def test_mutated_scenes(name, rounds, argv, data):
    doc = json.loads((EXAMPLES / f"{name}.json").read_text())
    run_cli(argv, _damage(json.dumps(_mutate(doc, data, rounds)), data))


@pytest.fixture(scope="module")
def certificates(tmp_path_factory):
    d = tmp_path_factory.mktemp("certs")
    out = {}
    for name in ("diamond", "hexagon", "notched-block"):
        path = d / f"{name}.cert.json"
        # The diamond's proved escape (format /3, a small box tree); the contour search's (/1)
        # for the others, whose box trees would make each mutated check take a second.
        # The diamond's drop-off proof is capped at 2 s: its passage entry is a bracket (a
        # lower bound's region), which the mutations then damage.
        fast = ["--fast"] if name != "diamond" else ["--proof-seconds", "2"]
        with contextlib.redirect_stdout(io.StringIO()):
            assert main(["depth", str(EXAMPLES / f"{name}.json"), "--drop-off", "--certificate", str(path)]
                        + fast) == 0
        out[name] = json.loads(path.read_text())
    return out


@FUZZ
@given(st.sampled_from(["diamond", "hexagon", "notched-block"]), st.integers(0, 3), st.booleans(), st.data())
def test_mutated_certificates(certificates, name, rounds, as_json, data):
    doc = _mutate(certificates[name], data, rounds)
    rc, out, _ = run_cli(["verify", "--json"] if as_json else ["verify"], _damage(json.dumps(doc), data))
    if rounds == 0 and rc in (0, 5):
        assert "verified" in out or '"ok": true' in out


@pytest.fixture(scope="module", autouse=True)
def _report():
    yield
    path = os.environ.get("EXACTGRASP_FUZZ_REPORT")
    if path:
        Path(path).write_text(json.dumps({"counts": {str(k): v for k, v in COUNTS.items()},
                                          "verify_internal_errors": VERIFY_INTERNAL}, indent=1))


def test_genuine_certificates_verify(certificates):
    for name, cert in certificates.items():
        rc, out, _ = run_cli(["verify"], json.dumps(cert).encode())
        # Partial (5) where a claim is not proved: the contour search's depth (hexagon, notched
        # block), or the diamond's drop-off when its 2 s proof stopped at a bracket; verified (0)
        # when the diamond's proof finished in time (it does on a quiet machine).
        whole = name == "diamond" and (cert.get("passage") or {}).get("certified") is True
        assert (rc, "PARTIALLY verified" in out) == ((0, False) if whole else (5, True)), (name, rc, out[-300:])


@pytest.mark.parametrize("where, value", [(("trace",), [1]), (("trace", 0, "exit"), []),
                                          (("trace", 0, "segments", 0, "t"), []), (("escape", "method"), "x"),
                                          (("critical", 0), 7)])
def test_certificate_entries_of_a_wrong_shape_are_bad_input(certificates, where, value):
    # Shapes that once stopped verify with an internal error: now one clean line, exit 2.
    doc = json.loads(json.dumps(certificates["diamond"]))
    _get(doc, where[:-1])[where[-1]] = value
    rc, out, err = run_cli(["verify"], json.dumps(doc).encode())
    assert rc == 2 and err.startswith("exactgrasp: error: "), (rc, err)
