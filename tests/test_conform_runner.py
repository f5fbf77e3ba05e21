"""exactgrasp conform: running other implementations, reporting crashes, hangs and bad output per scene."""
from __future__ import annotations

import json
import shlex
import sys
from dataclasses import replace
from pathlib import Path

import pytest

from exactgrasp.cli import main
from exactgrasp.conform import load_suite, run_conformance
from exactgrasp.conform.compare import Verdict
from exactgrasp.conform.generate import suite_path

HERE = Path(__file__).resolve().parent
PY = shlex.quote(sys.executable)
NAIVE = f"{PY} {shlex.quote(str(HERE / 'naive_planner.py'))} {{scene}}"


def _sub(suite, ids):
    s = load_suite(suite)
    return replace(s, cases=[c for c in s.cases if c.id in ids])


def _script(tmp_path, name, body):
    p = tmp_path / name
    p.write_text(body)
    return f"{PY} {shlex.quote(str(p))}"


def test_crash_hang_and_malformed_are_reported_per_scene(tmp_path):
    # One command that behaves differently per scene: crash, hang, garbage, no output file, a good answer.
    cmd = _script(tmp_path, "flaky.py", """
import json, sys, time
scene, out, cid = sys.argv[1:4]
if cid == "diamond": sys.exit("boom")
if cid == "hexagon": time.sleep(60)
if cid == "cup": open(out, "w").write("not json")
if cid == "notched-block": pass  # writes nothing
if cid == "not-a-basket": open(out, "w").write(json.dumps({"basket": False}))
""") + " {scene} {out} {id}"
    suite = _sub("basic", {"diamond", "hexagon", "cup", "notched-block", "not-a-basket"})
    rep = run_conformance(suite, cmd, timeout=3, jobs=2, worst_dir=str(tmp_path / "worst"))
    first = {r.case.id: str(r.outcomes[0].verdict) for r in rep.results}
    assert first == {"diamond": "crashed", "hexagon": "timed out", "cup": "malformed", "notched-block": "malformed",
                     "not-a-basket": "agree"}
    assert rep.disagreements == 4
    crashed = next(r for r in rep.results if r.case.id == "diamond")
    assert "boom" in crashed.outcomes[0].detail and crashed.run.returncode == 1
    hung = next(r for r in rep.results if r.case.id == "hexagon")
    assert hung.run.seconds < 30
    # the worst cases are written out for reproduction: the scene loads and is the suite's
    from exactgrasp import load_scene

    written = sorted(p.name for p in (tmp_path / "worst").iterdir())
    assert "diamond.json" in written and "diamond.result.json" in written
    load_scene(str(tmp_path / "worst" / "diamond.json"))


def test_naive_float_planner_is_caught_on_the_degenerate_suite(tmp_path):
    suite = load_suite("degenerate")
    rep = run_conformance(suite, NAIVE, jobs=2, timeout=30)
    v = {r.case.id: {o.quantity: o.verdict for o in r.outcomes} for r in rep.results}
    # the ties: a zero and a +1e-12 Lemma II.2 value are not baskets; a tolerance says they are
    assert v["lemma-zero"]["basket"] == Verdict.WRONG
    assert v["lemma-positive-1e-12"]["basket"] == Verdict.WRONG
    # not a basket: a moment off by 1e-12, and a non-equilibrium at scale 1e-9
    assert v["moment-1e-12"]["basket"] == Verdict.WRONG
    assert v["not-equilibrium-tiny"]["basket"] == Verdict.WRONG
    # fingers on a horizontal edge: degenerate, not a basket
    assert v["horizontal-both"]["basket"] == Verdict.WRONG
    # it does not compute the depth: skipped and counted, never failed
    assert v["kite"]["depth"] == Verdict.SKIPPED and v["kite"]["basket"] == Verdict.AGREE
    assert rep.counts()["skipped"] > 0
    assert rep.disagreements >= 5


def test_cli_exit_status_table_and_json(tmp_path, capsys):
    args = ["conform", "--run", NAIVE, "--suite", "basic/2", "--jobs", "2", "--out", str(tmp_path)]
    assert main(args + ["--json"]) == 1
    doc = json.loads(capsys.readouterr().out)
    assert doc["suite"] == "basic/2" and doc["disagreements"] >= 3
    assert doc["by_family"]["example"]["basket"]["wrong verdict"] >= 2      # the concave-vertex baskets
    assert doc["by_family"]["example"]["depth"]["skipped"] >= 4
    assert (tmp_path / "cup.json").exists() and (tmp_path / "cup.result.json").exists()
    # the table: one row per family and quantity, then the worst cases
    from exactgrasp.conform.runner import format_table

    rep = run_conformance(load_suite("basic"), NAIVE, jobs=2)
    text = format_table(rep)
    assert "exactgrasp conformance basic/2" in text and "worst cases" in text and "wrong verdict" in text
    assert "disc-notched-block" in text and "crashed" in text    # it cannot read disc-finger scenes
    # an implementation that agrees exits 0 (it echoes the cached verdict of the scene named by {id})
    echo = _script(tmp_path, "echo.py", """
import json, sys
doc = json.load(open(sys.argv[2]))
case = next(c for c in doc["cases"] if c["id"] == sys.argv[1])
print(json.dumps({"basket": case["exact"]["basket"]}))
""") + " {id} " + shlex.quote(str(suite_path("basic")))
    assert main(["conform", "--run", echo, "--suite", "basic", "--jobs", "2", "--out", str(tmp_path / "o")]) == 0
    assert "no disagreements" in capsys.readouterr().out
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("opts", [["--suite", "nope"], ["--tolerance", "abc"], ["--tolerance", "-1"],
                                  ["--field", "colour=x"], ["--timeout", "0"], ["--run", ""]])
def test_cli_bad_options_exit_2(opts, capsys):
    args = ["conform", "--run", "true"] + opts
    assert main(args) == 2
    assert capsys.readouterr().err.startswith("exactgrasp: error:")


def test_exactgrasp_as_the_other_implementation_agrees(capsys):
    # The quick cases of basic/2 with the contour search and the water filling (--fast: the
    # drop-off proof of the diamond alone takes 20 s); the full run over every suite, both
    # proofs included, is the slow test below.
    suite = _sub("basic", {"diamond", "not-a-basket"})
    cmd = f"{PY} -m exactgrasp depth --json --drop-off --fast {{scene}}"
    rep = run_conformance(suite, cmd, fields={"basket": "basket", "depth": "depth|escape",
                                              "depth_theorem1": "first_puncture", "sigma1": "drop_off.sigma1",
                                              "margin": "drop_off.margin", "caged": "caged",
                                              "limiting_kind": "escape.critical.*.kind"}, timeout=120)
    assert rep.disagreements == 0, [o for r in rep.results for o in r.outcomes if o.disagrees]
    agree = rep.counts()["agree"]
    assert agree >= 6


@pytest.mark.slow
@pytest.mark.parametrize("suite", ["basic", "degenerate", "non-convex"])
def test_exactgrasp_as_the_other_implementation_on_every_suite(suite, tmp_path):
    from exactgrasp.conform.schema import PRESETS

    cmd = f"{PY} -m exactgrasp depth --json --drop-off {{scene}}"
    rep = run_conformance(load_suite(suite), cmd, fields=PRESETS["exactgrasp"], timeout=900, jobs=2)
    assert rep.disagreements == 0, [(r.case.id, o) for r in rep.results for o in r.outcomes if o.disagrees]
