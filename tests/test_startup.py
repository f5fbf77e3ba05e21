"""Start-up: what the command line imports before and while it runs a small command.

Every command pays its imports once per process; on a small part they cost more than the
computation.  ``import exactgrasp.cli`` loads no number kernel; a depth, drop-off or check
of a small part loads neither numpy (its prefilters have Python-float twins below 64
vertices) nor sympy, matplotlib or hypothesis.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

ROOT = os.path.join(os.path.dirname(__file__), "..")
EX = os.path.join(ROOT, "examples")

_PROBE = """
import json, sys
{body}
heavy = ("numpy", "mpmath", "sympy", "matplotlib", "hypothesis", "scipy", "gmpy2", "flint")
print(json.dumps(sorted(m for m in heavy if m in sys.modules)))
"""


def _loaded(body: str):
    env = dict(os.environ, PYTHONPATH=os.path.abspath(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    out = subprocess.run([sys.executable, "-c", _PROBE.format(body=body)], capture_output=True, text=True,
                         env=env, check=True, cwd=ROOT).stdout
    return set(json.loads(out.strip().splitlines()[-1]))


def test_importing_the_command_line_loads_no_kernel():
    assert _loaded("import exactgrasp.cli; exactgrasp.cli.build_parser()") == set()


@pytest.mark.parametrize("argv", [["depth", "cup.json", "--fast"], ["drop-off", "diamond.json", "--mode", "float", "--fast"],
                                  ["check", "notched-block.json", "--json"], ["layout", "hexagon.json", "--json"]])
def test_small_commands_load_no_numpy_sympy_or_plotting(argv):
    argv = [a if not a.endswith(".json") else os.path.join(EX, a) for a in argv]
    body = ("import contextlib, io\nfrom exactgrasp.cli import main\n"
            f"with contextlib.redirect_stdout(io.StringIO()):\n    rc = main({argv!r})\nassert rc in (0, 3), rc")
    loaded = _loaded(body)
    assert not loaded & {"numpy", "sympy", "matplotlib", "hypothesis", "scipy"}, loaded
    assert {"gmpy2", "flint"} <= loaded


def test_the_parser_knows_every_part_format():
    from exactgrasp.cli._common import PART_FORMATS
    from exactgrasp.io.formats import FORMATS

    assert PART_FORMATS == FORMATS
