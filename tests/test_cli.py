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
    # The contour search (--fast) on three, the proof on the diamond (0.3 s): the JSON is the same shape.
    # The drop-off proof (seconds) is capped: its answer is the proved value or a certified bracket.
    fast = ("--fast",) if name != "diamond" else ("--proof-seconds", "2")
    rc, out, err = run(capsys, "depth", os.path.join(EX, f"{name}.json"), "--json", "--drop-off", *fast)
    assert rc == 0 and err == ""
    d = json.loads(out)
    assert d["basket"] is True
    for key in ("exact", "decimal", "float"):
        assert key in d["depth"] and key in d["sigma0"]
    assert len(d["depth"]["decimal"].replace("-", "").replace(".", "").lstrip("0")) >= 30
    assert d["limiting"]["kind"]
    dd = d["drop_off"]
    assert dd["basket"] is True and dd["paper_sigma1"] is not None
    assert dd["sigma1"] is not None or (dd["passage"]["budget"] and dd["passage"]["lower"] is not None)
    if fast[0] == "--fast":
        assert d["escape"] is None and d["fast"]["depth"] == d["depth"]
    else:
        assert d["escape"]["certified"] is True and d["escape"]["lower"]["float"] < d["depth"]["float"]


def test_depth_human_and_certificate(capsys, tmp_path):
    cert = tmp_path / "c.json"
    rc, out, _ = run(capsys, "depth", os.path.join(EX, "diamond.json"), "--certificate", str(cert))
    assert rc == 0 and "depth = 0.41421356237309504880" in out
    c = json.loads(cert.read_text())
    assert c["format"] == "exactgrasp-certificate/3" and c["depth"].startswith("root(")
    assert c["escape"]["method"] == "boxes/1" and c["fast_depth"] == c["depth"]
    rc, out, _ = run(capsys, "depth", os.path.join(EX, "diamond.json"), "--fast", "--certificate", str(cert))
    assert rc == 0 and json.loads(cert.read_text())["format"] == "exactgrasp-certificate/1"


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
    assert run(capsys, "depth", os.path.join(EX, "cup.json"), "--certificate", str(cert))[0] == 0
    rc, out, _ = run(capsys, "verify", str(cert))
    # Verified (0) needs the checker's own enumeration of critical values; without it partial (5).
    assert rc in (0, 5) and "certificate" in out and "proved:" in out and "< depth <=" in out
    c = json.loads(cert.read_text())
    c["depth"] = "1/3"
    cert.write_text(json.dumps(c))
    rc, out, _ = run(capsys, "verify", str(cert))
    assert rc == 1 and "REJECTED" in out and "depth" in out
    rc, _, err = run(capsys, "verify", str(tmp_path / "missing.json"))
    assert rc == 2 and "no such file" in err


def test_verify_partial_is_exit_5_and_says_what_is_not_proved(capsys, tmp_path):
    """A contour-search certificate (format /1) and any drop-off claim are not proofs of the
    escape height / of sigma1: exit 5 with what holds and what is not proved, never 0."""
    cert = tmp_path / "c.json"
    assert run(capsys, "depth", os.path.join(EX, "hexagon.json"), "--fast", "--drop-off",
               "--certificate", str(cert))[0] == 0
    rc, out, _ = run(capsys, "verify", str(cert))
    assert rc == 5 and "PARTIALLY verified" in out and "not proved: that 'depth' is the part's escape height" in out
    assert "not proved: the drop-off block is the paper's water filling" in out
    rc, out, _ = run(capsys, "verify", str(cert), "--json")
    rep = json.loads(out)
    assert rc == 5 and rep["verdict"] == "partial" and rep["ok"] is True


def test_vectors_command(capsys, tmp_path):
    # The quick run of the vectors (tests/test_vectors.py has the slow ones): one generated
    # scene, its proved certificate verified again here and stating the index's depth.
    from exactgrasp.verify import verify

    # Seed 1: a part whose escape proof takes a fraction of a second (seed 0's takes ~10 s).
    rc, out, _ = run(capsys, "vectors", str(tmp_path / "v"), "--seeds", "1:2", "--no-examples")
    assert rc == 0 and "wrote" in out
    index = json.loads((tmp_path / "v" / "index.json").read_text())
    assert index["vectors"] and all(v["verified"] for v in index["vectors"])
    for entry in index["vectors"]:
        cert = json.loads((tmp_path / "v" / entry["file"]).read_text(encoding="utf-8"))["certificate"]
        assert verify(cert).ok
        assert cert["format"] == "exactgrasp-certificate/3" and entry["depth"] == cert.get("depth")
    assert [v["name"] for v in index["vectors"]] == ["generated-001"]


@pytest.mark.parametrize("bad", ["x", "3:1", "-1:2", "1:2:3"])
def test_vectors_seed_range_is_checked(capsys, tmp_path, bad):
    rc, out, err = run(capsys, "vectors", str(tmp_path / "v"), "--seeds", bad)
    assert rc == 2 and out == "" and "--seeds" in err and not (tmp_path / "v").exists()


# ----------------------------------------------------------------------------- errors, budgets
def test_bare_command_prints_help_on_stderr_exit_2(capsys):
    rc, out, err = run(capsys)
    assert rc == 2 and out == "" and "usage: exactgrasp" in err and "depth" in err


@pytest.mark.parametrize("command", ["check", "layout", "depth", "drop-off"])
def test_errors_under_json_are_one_json_object_on_stdout(capsys, tmp_path, command):
    p = tmp_path / "bad.json"
    p.write_text('{"vertices": [[0, 0], [1, 0], [0, NaN]]}')
    rc, out, err = run(capsys, command, str(p), "--json")
    assert rc == 2 and err == "" and out.count("\n") == 1
    e = json.loads(out)["error"]
    assert e == {"type": "InvalidSceneError", "field": "vertices[2][1]", "exit_status": 2,
                 "message": "NaN is not a finite number (JSON has no NaN or Infinity)"}


def test_verify_error_under_json(capsys, tmp_path):
    p = tmp_path / "c.json"
    p.write_bytes(b'{"format": "exactgrasp-certificate/1", "basket": true, "basket": false}')
    rc, out, err = run(capsys, "verify", str(p), "--json")
    e = json.loads(out)["error"]
    assert rc == 2 and err == "" and e["field"] == "basket" and "duplicate key" in e["message"]


def test_time_budget_is_exit_4_one_line(capsys, tmp_path, bench_scene):
    rc, out, err = run(capsys, "depth", os.path.join(EX, "hexagon.json"), "--budget-seconds", "0.01")
    assert rc == 4 and out == "" and err.count("\n") == 1
    assert "time budget of 0.01 s used up (--budget-seconds)" in err
    # A part whose drop-off takes longer than the budget even after the imports (the timer never
    # interrupts an import, cli/_budget.py).
    big = tmp_path / "star-128.json"
    big.write_text(json.dumps(bench_scene("star-128")))
    rc, out, _ = run(capsys, "drop-off", str(big), "--budget-seconds", "0.01", "--json")
    e = json.loads(out)["error"]
    assert rc == 4 and e["type"] == "EngineLimitError" and e["limit"] == "budget_seconds" and e["exit_status"] == 4


def test_a_swallowed_budget_interrupt_still_ends_the_block():
    # Python ignores an exception raised inside a gc callback (hypothesis installs one); a
    # command whose work then finished before the next tick exited 0 past its budget.
    import time

    from exactgrasp.cli._budget import budgets
    from exactgrasp.errors import BudgetInterrupt

    with pytest.raises(BudgetInterrupt, match="time budget"):
        with budgets(0.01, None):
            t = time.monotonic()
            while time.monotonic() - t < 5:
                try:
                    sum(range(1000))
                except BudgetInterrupt:
                    break  # swallowed, as the gc callback does


def test_memory_budget_is_exit_4_and_restored_afterwards(capsys):
    import resource

    before = resource.getrlimit(resource.RLIMIT_AS)
    rc, out, _ = run(capsys, "depth", os.path.join(EX, "hexagon.json"), "--max-memory", "1", "--json")
    e = json.loads(out)["error"]
    assert rc == 4 and e["limit"] == "max_memory" and "memory budget of 1 MiB exceeded" in e["message"]
    assert resource.getrlimit(resource.RLIMIT_AS) == before
    # No budget left running: the next command runs to its end.
    assert run(capsys, "depth", os.path.join(EX, "hexagon.json"), "--budget-seconds", "0", "--max-memory", "0")[0] == 0


def test_every_command_takes_the_budgets():
    from exactgrasp.cli import build_parser

    p = build_parser()
    for argv in (["check", "s"], ["layout", "s"], ["depth", "s"], ["drop-off", "s"], ["verify", "c"],
                 ["vectors", "d"], ["plot", "depth", "s", "-o", "f.png"]):
        args = p.parse_args(argv + ["--budget-seconds", "5", "--max-memory", "100"])
        assert args.budget_seconds == 5 and args.max_memory == 100


def test_internal_failure_is_exit_4_one_line(capsys, monkeypatch):
    from exactgrasp.cli import check

    def boom(args):
        raise ZeroDivisionError("a bug")

    monkeypatch.setattr(check, "run", boom)
    from exactgrasp.cli import main as cli_main

    rc = cli_main(["check", os.path.join(EX, "cup.json")])
    out, err = capsys.readouterr()
    assert rc == 4 and err == "exactgrasp: internal error: ZeroDivisionError: a bug\n"
    rc = cli_main(["check", os.path.join(EX, "cup.json"), "--json"])
    out, err = capsys.readouterr()
    assert rc == 4 and json.loads(out)["error"]["type"] == "InternalError" and err == ""


@pytest.mark.parametrize("k", [-2200, 400])
def test_extreme_scales_answer(capsys, tmp_path, k):
    """1e-2200 (outputs of thousands of digits) and 1e400 (beyond doubles): exact answers."""
    from exactgrasp import load_scene
    from exactgrasp.numbers import Rational

    f = Rational(10) ** k
    s = load_scene(os.path.join(EX, "hexagon.json")).transformed(lambda p: (p[0] * f, p[1] * f))
    p = tmp_path / "s.json"
    p.write_text(json.dumps(s.to_mapping()))
    # The contour search (--fast): the proof's own scale invariance is tests/test_proved.py's.
    for command in (["check"], ["depth", "--fast"]):
        rc, out, err = run(capsys, *command[:1], str(p), "--json", *command[1:])
        assert rc == 0 and err == "", err
    d = json.loads(out)
    assert d["depth"]["decimal"].startswith("2.0264458773255496431398370207") and d["depth"]["decimal"].endswith(
        f"e{k - 1:+d}")


def test_a_failed_self_check_is_an_internal_error_not_bad_input(capsys, monkeypatch, tmp_path):
    """A disc certificate check that fails is a bug of the engine: exit 4, said so."""
    from exactgrasp.errors import DiscCertificateError
    from exactgrasp.fingers import disc

    def failing(*args, **kwargs):
        raise DiscCertificateError("disc offset: a vertex of P is farther than r + delta from offset 3",
                                   check="reach")

    monkeypatch.setattr(disc, "_certify", failing)
    scene = json.loads(open(os.path.join(EX, "disc-notched-block.json")).read())
    scene["disc_tolerance"] = "1/499"  # a scene no earlier test reduced (reductions are cached per scene)
    p = tmp_path / "s.json"
    p.write_text(json.dumps(scene))
    rc, out, err = run(capsys, "depth", str(p))
    assert rc == 4 and out == "" and err.startswith("exactgrasp: internal error: disc offset") and err.count("\n") == 1


def test_plots_of_parts_beyond_the_doubles(capsys, tmp_path):
    pytest.importorskip("matplotlib")
    from exactgrasp import load_scene
    from exactgrasp.numbers import Rational

    f = Rational(10) ** 400
    s = load_scene(os.path.join(EX, "hexagon.json")).transformed(lambda p: (p[0] * f, p[1] * f))
    p = tmp_path / "s.json"
    p.write_text(json.dumps(s.to_mapping()))
    rc, out, err = run(capsys, "plot", "depth", str(p), "-o", str(tmp_path / "d.png"))
    assert rc == 0 and err == "" and "drawn scaled by 2**-1332" in out
    assert (tmp_path / "d.png").stat().st_size > 10000


@pytest.mark.parametrize("argv", [["check"], ["frob"], ["depth", "s.json", "--budget-seconds", "-1"],
                                  ["layout", "s.json", "--mode", "fast"], ["check", "s.json", "--max-memory", "x"]])
def test_bad_options_are_one_line_exit_2(capsys, argv):
    rc, out, err = run(capsys, *argv)
    assert rc == 2 and out == "" and err.count("\n") == 1 and "error:" in err and "--help" in err


@pytest.mark.parametrize("argv, field", [
    (["drop-off", "cup.json", "--max-boxes", "-5"], "max_boxes"),
    (["depth", "cup.json", "--max-boxes", "0"], "max_boxes"),
    (["depth", "cup.json", "--proof-seconds", "-1"], "budget_seconds"),
    (["place", "hexagon.json", "--opening", "7", "--proof-seconds", "nan"], "budget_seconds"),
    (["select", "hexagon.json", "--seconds", "0"], "seconds")])
def test_proof_budgets_no_proof_can_run_under_are_exit_2(capsys, argv, field):
    argv = [argv[0], os.path.join(EX, argv[1])] + argv[2:]
    rc, out, err = run(capsys, *argv)
    assert rc == 2 and out == "" and err.count("\n") == 1 and f"error: {field}:" in err
    rc, out, err = run(capsys, *argv, "--json")
    error = json.loads(out)["error"]
    assert rc == 2 and err == "" and error["exit_status"] == 2 and error["message"].startswith(f"{field}:")


def test_verify_with_a_disc_scene_says_what_its_values_are_about(capsys, tmp_path):
    # The certificate of a disc scene is of the reduced point-finger problem: verify --scene says so.
    cert = tmp_path / "c.json"
    scene = os.path.join(EX, "disc-notched-block.json")
    rc, out, _ = run(capsys, "drop-off", scene, "--certificate", str(cert))
    assert rc == 0
    rc, out, _ = run(capsys, "verify", str(cert), "--scene", scene)
    assert rc == 0 and "note: the scene's disc fingers are matched through the polygonal reduction" in out
    rc, out, _ = run(capsys, "verify", str(cert), "--scene", scene, "--json")
    assert rc == 0 and "eta = 3/2000" in json.loads(out)["note"]
    rc, out, _ = run(capsys, "verify", str(cert))
    assert rc == 0 and "note:" not in out
