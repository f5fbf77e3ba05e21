"""The command line: every command on the bundled examples, bad input as one line with exit 2."""
from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from exactgrasp.cli import main

EX = os.path.join(os.path.dirname(__file__), "..", "examples")


def run(capsys, *argv):
    rc = main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err


@pytest.mark.parametrize("name", ["diamond", "hexagon", "notched-block", "cup"])
def test_depth_json_on_examples(capsys, name):
    rc, out, err = run(capsys, "depth", os.path.join(EX, f"{name}.json"), "--json", "--drop-off")
    assert rc == 0 and err == ""
    d = json.loads(out)
    assert d["basket"] is True
    for key in ("exact", "decimal", "float"):
        assert key in d["depth"] and key in d["sigma0"]
    assert len(d["depth"]["decimal"].replace("-", "").replace(".", "").lstrip("0")) >= 30
    assert d["limiting"]["kind"]
    assert d["drop_off"]["basket"] is True and d["drop_off"]["sigma1"] is not None


def test_depth_human_and_certificate(capsys, tmp_path):
    cert = tmp_path / "c.json"
    rc, out, _ = run(capsys, "depth", os.path.join(EX, "diamond.json"), "--certificate", str(cert))
    assert rc == 0 and "depth = 0.41421356237309504880" in out
    c = json.loads(cert.read_text())
    assert c["format"] == "exactgrasp-certificate/1" and c["depth"].startswith("root(")


def test_not_a_basket_is_exit_0(capsys):
    rc, out, _ = run(capsys, "depth", os.path.join(EX, "not-a-basket.json"), "--json")
    d = json.loads(out)
    assert rc == 0 and d["basket"] is False and "equilibrium" in d["reason"]
    rc, out, _ = run(capsys, "drop-off", os.path.join(EX, "not-a-basket.json"), "--json")
    assert rc == 0 and json.loads(out)["basket"] is False


def test_check_and_layout(capsys):
    rc, out, _ = run(capsys, "check", os.path.join(EX, "cup.json"), "--json")
    d = json.loads(out)
    assert rc == 0 and d["vertices"] == 8 and d["convex"] is False and d["area"]["exact"] == "22"
    assert d["fingers"][0]["vertex"] == 2
    rc, out, _ = run(capsys, "layout", os.path.join(EX, "diamond.json"), "--json")
    d = json.loads(out)
    assert rc == 0 and d["grasp"]["basket"] is True
    assert {s["stability"] for s in d["stances"]} <= {"basket", "unstable", "degenerate"}
    rc, out, _ = run(capsys, "layout", os.path.join(EX, "diamond.json"))
    assert "basket" in out and "grasp: a basket grasp" in out


@pytest.mark.parametrize("what", ["layout", "depth", "drop-off"])
def test_plots_are_written(capsys, tmp_path, what):
    pytest.importorskip("matplotlib")
    out = tmp_path / f"{what}.png"
    rc, text, _ = run(capsys, "plot", what, os.path.join(EX, "hexagon.json"), "-o", str(out))
    assert rc == 0 and out.stat().st_size > 10000
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


BAD = [
    ('{"vertices": [[0, 0], [1, 0]', "not valid JSON"),
    ('{"vertices": [[0, 0], [1, 0], [0, 1]], "fingerz": []}', "did you mean 'fingers'"),
    ('{"vertices": [[0, 0], [1, 0], [0, 1]], "fingers": [[0.25, 0.25], [0, 0]]}', "not on the boundary"),
    ('{"vertices": [[0, 0], [2, 2], [2, 0], [0, 2]]}', "not simple"),
    ('{"vertices": [[0, 0], [1, 0], [0, 1]], "finger_radius": "-1"}', ">= 0"),
    ('{"vertices": [[0, 0], ["x", 0], [0, 1]]}', "vertices[1][0]"),
]


@pytest.mark.parametrize("text,needle", BAD)
def test_bad_input_is_one_line_exit_2(capsys, tmp_path, text, needle):
    p = tmp_path / "bad.json"
    p.write_text(text)
    rc, out, err = run(capsys, "depth", str(p))
    assert rc == 2 and out == ""
    assert err.count("\n") == 1 and needle in err and "Traceback" not in err


def test_depth_needs_fingers(capsys, tmp_path):
    p = tmp_path / "s.json"
    p.write_text('{"vertices": [[0, 0], [1, 0], [0, 1]]}')
    rc, _, err = run(capsys, "depth", str(p))
    assert rc == 2 and "fingers" in err


def test_version_and_help():
    r = subprocess.run([sys.executable, "-m", "exactgrasp", "--version"], capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout.startswith("exactgrasp ")
    r = subprocess.run([sys.executable, "-m", "exactgrasp", "--help"], capture_output=True, text=True)
    assert r.returncode == 0 and "depth" in r.stdout and "drop-off" in r.stdout


def test_verify_accepts_and_rejects(capsys, tmp_path):
    cert = tmp_path / "c.json"
    assert run(capsys, "depth", os.path.join(EX, "cup.json"), "--drop-off", "--certificate", str(cert))[0] == 0
    rc, out, _ = run(capsys, "verify", str(cert))
    assert rc == 0 and "certificate verified" in out
    c = json.loads(cert.read_text())
    c["depth"] = "1/3"
    cert.write_text(json.dumps(c))
    rc, out, _ = run(capsys, "verify", str(cert))
    assert rc == 1 and "REJECTED" in out and "depth" in out
    rc, _, err = run(capsys, "verify", str(tmp_path / "missing.json"))
    assert rc == 2 and "no such file" in err


def test_vectors_command(capsys, tmp_path):
    rc, out, _ = run(capsys, "vectors", str(tmp_path / "v"))
    assert rc == 0 and "wrote" in out
    index = json.loads((tmp_path / "v" / "index.json").read_text())
    assert index["vectors"] and all(v["verified"] for v in index["vectors"])
