"""What every command prints is consistent: one digit count, "—" with a reason for a missing
number, numbers (angles, arclengths, perimeter too) in the {exact, decimal, float} convention,
a format and version on every JSON report, the clockwise note on every command with the input's
own numbering, help text and examples for every subcommand; and the package around it."""
from __future__ import annotations

import argparse
import json
import re
import sys
import tomllib
from pathlib import Path

import pytest

from exactgrasp import load_scene
from exactgrasp.cli import COMMANDS, build_parser, main

ROOT = Path(__file__).resolve().parent.parent
EX = ROOT / "examples"
DIAMOND = str(EX / "diamond.json")
NOT_A_BASKET = str(EX / "not-a-basket.json")
DIGITS = re.compile(r"-?(\d+)\.(\d+)")


def run(capsys, *argv):
    rc = main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err


def _significant(text: str) -> int:
    m = DIGITS.fullmatch(text)
    assert m, text
    return len((m.group(1) + m.group(2)).lstrip("0"))


@pytest.mark.parametrize("argv", [["check", DIAMOND], ["layout", DIAMOND], ["depth", DIAMOND, "--fast"],
                                  ["drop-off", DIAMOND, "--fast"], ["depth", NOT_A_BASKET, "--fast"],
                                  ["check", "/no/such/file.json"]])
def test_every_json_report_has_format_and_version(capsys, argv):
    from exactgrasp import __version__

    rc, out, _ = run(capsys, *argv, "--json")
    d = json.loads(out)
    assert d["format"] == "exactgrasp-report/1" and d["version"] == __version__
    assert list(d)[:2] == ["format", "version"]
    assert (rc == 0) == ("error" not in d)


def test_verify_json_has_format_and_version(capsys, tmp_path):
    cert = tmp_path / "c.json"
    assert run(capsys, "depth", DIAMOND, "--fast", "--certificate", str(cert))[0] == 0
    rc, out, _ = run(capsys, "verify", str(cert), "--json")  # a --fast certificate verifies partially (5)
    assert rc in (0, 5) and json.loads(out)["format"] == "exactgrasp-report/1"


def _numbers(obj, path=""):
    """Every {exact, decimal, float} object and every bare float in a report."""
    if isinstance(obj, dict):
        if "decimal" in obj and "float" in obj:
            yield path, obj
            return
        for k, v in obj.items():
            yield from _numbers(v, f"{path}.{k}")
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            yield from _numbers(v, f"{path}[{i}]")
    elif isinstance(obj, float):
        yield path, obj


def test_every_number_is_in_the_convention_angles_and_arclengths_too(capsys):
    rc, out, _ = run(capsys, "depth", str(EX / "cup.json"), "--fast", "--json", "--drop-off")
    d = json.loads(out)
    found = list(_numbers(d))
    assert not [p for p, v in found if isinstance(v, float)], "bare floats in the report"
    nums = dict(found)
    deg = d["limiting"]["rotation"]["degrees"]
    assert deg["exact"] is None and "transcendental" in deg["reason"] and _significant(deg["decimal"]) == 30
    s = d["limiting"]["finger2"]["s"]
    assert s["exact"] is None and "square roots" in s["reason"] and _significant(s["decimal"]) == 30
    for p, v in nums.items():
        assert v["exact"] is not None or v.get("reason"), f"{p}: null exact without a reason"
    rc, out, _ = run(capsys, "check", DIAMOND, "--json")
    per = json.loads(out)["perimeter"]
    assert per["exact"] is None and per["decimal"].startswith("11.3137084989847603904135097") and per["float"]


def test_one_digit_count_in_text(capsys):
    _, depth_text, _ = run(capsys, "depth", DIAMOND, "--fast")
    _, drop_text, _ = run(capsys, "drop-off", DIAMOND, "--fast")
    s_depth = re.search(r"sigma0 = (\S+)", depth_text).group(1)
    s_drop = re.search(r"sigma0 = (\S+)", drop_text).group(1)
    assert s_depth == s_drop and _significant(s_depth) == 30
    for line in depth_text.splitlines() + drop_text.splitlines():
        for m in DIGITS.finditer(line):
            if len(m.group(2)) > 3:  # a decimal of a computed value, not a version or an index
                assert _significant(m.group(0)) == 30, line


def test_missing_numbers_are_a_dash_with_the_reason(capsys):
    rc, out, _ = run(capsys, "drop-off", NOT_A_BASKET)
    assert rc == 0 and "sigma0 = — (not a basket grasp)" in out and "?" not in out
    rc, out, _ = run(capsys, "depth", DIAMOND, "--fast", "--mode", "float")
    assert rc in (0, 3) and "None" not in out
    if rc == 0:
        assert "certified enclosure" in out and "— (float mode writes certified enclosures" in out


CLOCKWISE = {"vertices": [["2", "2"], ["4", "0"], ["2", "-2"], ["0", "0"], ["1", "1"]],
             "fingers": [{"edge": 1, "u": "1/2"}, {"edge": 2, "u": "1/2"}]}


@pytest.mark.parametrize("command", ["check", "layout", "depth", "drop-off"])
def test_clockwise_note_on_every_command(capsys, tmp_path, command):
    p = tmp_path / "cw.json"
    p.write_text(json.dumps(CLOCKWISE))
    extra = ["--fast"] if command in ("depth", "drop-off") else []
    rc, out, _ = run(capsys, command, str(p), *extra)
    assert rc == 0 and "note: vertices were clockwise" in out, out
    rc, out, _ = run(capsys, command, str(p), *extra, "--json")
    assert any(n.startswith("vertices were clockwise") for n in json.loads(out)["notes"])


def test_contact_form_fingers_are_the_inputs_numbering_and_the_note_maps_back():
    s = load_scene(CLOCKWISE)
    V_in = [tuple(map(int, v)) for v in CLOCKWISE["vertices"][:-1]]  # (1, 1) is collinear: merged
    note = next(n for n in s.notes if n.startswith("vertices were clockwise"))
    n = s.polygon.n
    assert n == 4 and f"input vertex {n - 1} - i" in note and f"({n - 2} - j) mod {n}" in note
    # Finger 1 is input edge 1 at u = 1/2: the point (3, -1), whatever the reversal renumbered it to.
    assert tuple(s.finger_points[0]) == (3, -1)
    for c, (fx, fy) in zip(s.fingers, s.finger_points):
        j_in = (n - 2 - c.edge) % n  # the note's rule, read back
        a, b = V_in[j_in], V_in[(j_in + 1) % n]
        u_in = 1 - c.u
        assert (a[0] + u_in * (b[0] - a[0]), a[1] + u_in * (b[1] - a[1])) == (fx, fy)
    for i, v in enumerate(s.polygon.vertices):
        assert tuple(v) == V_in[n - 1 - i]


def _subparsers(parser):
    for a in parser._actions:
        if isinstance(a, argparse._SubParsersAction):
            return a.choices
    raise AssertionError("no subcommands")


def test_every_subcommand_has_help_for_every_argument_and_examples():
    subs = _subparsers(build_parser())
    assert set(subs) >= {"check", "layout", "depth", "drop-off", "verify", "report", "vectors", "plot", "batch"}
    assert len(subs) == len(COMMANDS)
    for name, sp in subs.items():
        assert sp.epilog and "examples:" in sp.epilog and f"exactgrasp {name}" in sp.epilog, name
        for a in sp._actions:
            assert a.help, f"{name}: {a.dest} has no help text"
        assert "examples:" in sp.format_help()


def test_bare_command_prints_help_on_stderr(capsys):
    rc, out, err = run(capsys)
    assert rc == 2 and out == "" and "usage: exactgrasp" in err and "example:" in err


def test_vectors_without_hypothesis_is_one_line(capsys, monkeypatch, tmp_path):
    monkeypatch.setitem(sys.modules, "hypothesis", None)  # import hypothesis -> ImportError
    rc, out, err = run(capsys, "vectors", str(tmp_path / "v"))
    assert rc == 2 and out == "" and len(err.strip().splitlines()) == 1
    assert "hypothesis" in err and "--seeds 0" in err and "exactgrasp[vectors]" in err
    assert not (tmp_path / "v").exists()


def test_examples_are_package_data_used_by_vectors():
    from exactgrasp.io.vectors import _sources, bundled_examples

    shipped = bundled_examples()
    assert {p.name for p in shipped} >= {"diamond.json", "cup.json", "hexagon.json", "notched-block.json"}
    assert all(p.parent.parent.name == "exactgrasp" for p in shipped)  # inside the package
    names = [name for name, _, _ in _sources([])]
    assert names == [f"example-{p.stem}" for p in shipped]
    conf = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert "examples/*.json" in conf["tool"]["setuptools"]["package-data"]["exactgrasp"]


def test_package_metadata():
    conf = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert "MIT" in (ROOT / "LICENSE").read_text().splitlines()[0]
    assert "License :: OSI Approved :: MIT License" in conf["classifiers"]
    assert conf["authors"] and conf["optional-dependencies"]["vectors"]
