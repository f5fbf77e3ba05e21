"""The ``--json`` reports do not change when their writer does (issue 19's faster reports).

Each stored report (``tests/data/reports/*.json.gz``) is the output of main before the
integer arclengths and the direct contact text (commit 1dd1182): the command is run again
in-process and must give the same bytes, the tool's version line aside.  The streamed
layout writer is also compared with the plain ``json.dumps`` of the report's dicts, in every
mode (a contact's text is formatted without its dict there).
"""
from __future__ import annotations

import gzip
import hashlib
import json
import re
from pathlib import Path

import pytest

from exactgrasp import layout, load_scene
from exactgrasp.cli import main
from exactgrasp.io.jsonout import Encoder, dumps
from exactgrasp.io.report import layout_json

DATA = Path(__file__).parent / "data" / "reports"
EX = Path(__file__).resolve().parent.parent / "examples"

#: stored report -> the command that made it (scene files: the examples, or the benchmark
#: scenes of benchmarks/scenes.py at 8 edges, stored beside the reports).
CASES = {
    "diamond-layout-auto": ["layout", EX / "diamond.json"],
    "hexagon-layout-auto": ["layout", EX / "hexagon.json"],
    "notched-block-layout-auto": ["layout", EX / "notched-block.json"],
    "cup-layout-float": ["layout", EX / "cup.json", "--mode", "float"],
    "cup-depth-auto": ["depth", EX / "cup.json", "--fast"],
    "hexagon-depth-float": ["depth", EX / "hexagon.json", "--fast", "--mode", "float"],
    "hexagon-dropoff-auto": ["drop-off", EX / "hexagon.json", "--fast"],
    "cup-check": ["check", EX / "cup.json"],
    "convex-generic-8-layout": ["layout", DATA / "convex-generic-8.json"],
    "star-generic-8-layout": ["layout", DATA / "star-generic-8.json"],
    "convex-generic-8-depth": ["depth", DATA / "convex-generic-8.json", "--fast"],
    "star-8-dropoff": ["drop-off", DATA / "star-8.json", "--fast"],
}

_VERSION = re.compile(r'^  "version": "[^"]*",$', re.MULTILINE)


def _unversioned(text: str) -> str:
    return _VERSION.sub('  "version": null,', text, count=1)


@pytest.mark.parametrize("name", sorted(CASES))
def test_report_is_byte_identical_to_the_stored_one(capsys, name):
    argv = [str(a) for a in CASES[name]] + ["--json"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    want = gzip.decompress((DATA / f"{name}.json.gz").read_bytes()).decode()
    assert _unversioned(out) == _unversioned(want)


@pytest.mark.parametrize("mode", ["auto", "exact", "float"])
@pytest.mark.parametrize("scene", [EX / "cup.json", EX / "disc-notched-block.json", DATA / "star-generic-8.json"])
def test_streamed_layout_text_is_the_plain_dumps(scene, mode):
    L = layout(load_scene(str(scene)), mode=mode)
    enc = Encoder()
    streamed = dumps(layout_json(L, encoder=enc), enc)
    assert streamed == json.dumps(layout_json(L), indent=2)


#: name -> {"bytes", "sha256"} of main's layout reports (4fa3292, before the batched writer):
#: every example and the 32-edge benchmark parts in three modes, the 128-edge ones in auto.
DIGESTS = json.loads((DATA / "layout-digests.json").read_text())["reports"]


def _layout_case(name):
    scene, mode = name.split("/")
    path = EX / f"{scene}.json" if (EX / f"{scene}.json").exists() else DATA / f"{scene}.json"
    marks = [pytest.mark.slow] if scene.endswith("-128") else []
    return pytest.param(name, path, mode, marks=marks, id=name)


@pytest.mark.parametrize("name,path,mode", [_layout_case(n) for n in sorted(DIGESTS)])
def test_layout_report_has_main_s_digest(capsys, name, path, mode):
    """The batched layout writer writes main's bytes, on parts with hundreds (32 edges) and, in the
    slow run, thousands of stances (128 edges: 1 200 - 11 328)."""
    assert main(["layout", str(path), "--mode", mode, "--json"]) == 0
    text = _unversioned(capsys.readouterr().out).encode()
    want = DIGESTS[name]
    assert (len(text), hashlib.sha256(text).hexdigest()) == (want["bytes"], want["sha256"])
