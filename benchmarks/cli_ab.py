"""The command line against the API, main beside a branch (issue 19): process CPU time, interleaved.

For each cell ``COMMAND:FAMILY:N`` (``layout``, ``depth``, ``drop-off``; a scene dumped by
``python benchmarks/run.py --dump-scenes DIR``) and each side (``--base`` and ``--branch``, two
exactgrasp source trees), alternating:

* API: in a child process, a warm-up call on the family's 8-edge scene (lazy imports out of the
  timing, as ``run.py``'s warm-up), then the call on a fresh scene with every ``lru_cache`` of
  exactgrasp cleared (``auto`` mode; ``depth`` and ``drop-off`` with ``fast=True``, the contour
  search and the water filling, as the suite's rows): ``time.process_time()`` around the call;
* CLI: ``exactgrasp COMMAND SCENE --json --mode auto`` (``--fast`` for depth and drop-off),
  stdout to ``/dev/null``: the whole process's CPU time, read at exit from ``time.process_time()``
  (which counts from the process's creation: start-up, imports and output included).

Process CPU time rather than wall time because the machine is shared: on a loaded machine wall
times are several times the CPU times and swing between runs.  The best over ``--rounds`` is
kept per side; the ratio CLI/API is formed per side.  Example::

    python benchmarks/run.py --sizes 8 128 512 --dump-scenes /tmp/scenes   # (then stop it)
    python benchmarks/cli_ab.py --base /path/to/main --branch . --scenes /tmp/scenes \\
        --rounds 2 layout:star:128 depth:convex:512 drop-off:convex:512
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time

API = r'''
import functools, gc, json, sys, time
import exactgrasp
cmd, path, warm, reps = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
def call(s):
    if cmd == "layout": return exactgrasp.layout(s, mode="auto")
    if cmd == "depth": return exactgrasp.depth(s, mode="auto", fast=True)
    return exactgrasp.drop_off(s, mode="auto", fast=True)
call(exactgrasp.load_scene(warm))
ts = []
for _ in range(reps):
    for m in list(sys.modules.values()):
        if m is not None and (getattr(m, "__name__", "") or "").startswith("exactgrasp"):
            for v in list(vars(m).values()):
                if isinstance(v, functools._lru_cache_wrapper):
                    v.cache_clear()
    gc.collect()
    s = exactgrasp.load_scene(path)
    t0, c0 = time.perf_counter(), time.process_time()
    r = call(s)
    ts.append((time.perf_counter() - t0, time.process_time() - c0))
    del r
print(json.dumps(ts))
'''

CLI = r'''
import atexit, os, sys, time
atexit.register(lambda: os.write(2, ("cpu %.6f\n" % time.process_time()).encode()))
sys.argv = ["exactgrasp"] + sys.argv[1:]
from exactgrasp.cli import main
rc = main()
sys.stdout.flush()
sys.exit(rc)
'''


def _env(src: str):
    # The children run with -P: python -c would put the working directory first on sys.path,
    # and from a checkout that would import its exactgrasp instead of src's.
    env = dict(os.environ)
    env["PYTHONPATH"] = os.path.abspath(src)
    return env


def api(src: str, scenes: str, cmd: str, fam: str, n: str):
    out = subprocess.run([sys.executable, "-P", "-c", API, cmd, f"{scenes}/{fam}-{n}.json", f"{scenes}/{fam}-8.json", "1"],
                         env=_env(src), capture_output=True, text=True, check=True).stdout
    return json.loads(out)[0]


def cli(src: str, scenes: str, cmd: str, fam: str, n: str):
    argv = [sys.executable, "-P", "-c", CLI, cmd, f"{scenes}/{fam}-{n}.json", "--json", "--mode", "auto"]
    if cmd != "layout":
        argv.append("--fast")
    t0 = time.perf_counter()
    p = subprocess.run(argv, env=_env(src), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, check=True)
    wall = time.perf_counter() - t0
    return wall, float([ln for ln in p.stderr.splitlines() if ln.startswith("cpu ")][-1].split()[1])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("cells", nargs="+", metavar="COMMAND:FAMILY:N")
    ap.add_argument("--base", required=True, help="exactgrasp source tree of main (the directory holding exactgrasp/)")
    ap.add_argument("--branch", required=True, help="exactgrasp source tree of the branch")
    ap.add_argument("--scenes", required=True, help="directory of FAMILY-N.json scenes (run.py --dump-scenes)")
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--out", default=None, help="JSON of every call")
    args = ap.parse_args(argv)
    rows = []
    for cell in args.cells:
        cmd, fam, n = cell.split(":")
        row = {"cell": cell, "api_base": [], "api_branch": [], "cli_base": [], "cli_branch": [], "load": []}
        for _ in range(args.rounds):
            row["load"].append(os.getloadavg()[0])
            for side, src in (("base", args.base), ("branch", args.branch)):
                row[f"api_{side}"].append(api(src, args.scenes, cmd, fam, n))
                row[f"cli_{side}"].append(cli(src, args.scenes, cmd, fam, n))
        b = {k: min(c for _, c in v) for k, v in row.items() if k.startswith(("api", "cli"))}
        row["best_cpu"] = b
        print(f"{cell:28s} load {min(row['load']):.1f}-{max(row['load']):.1f}  CPU s: API {b['api_base']:.3f} / "
              f"{b['api_branch']:.3f}, CLI {b['cli_base']:.3f} / {b['cli_branch']:.3f}; CLI/API "
              f"{b['cli_base'] / b['api_base']:.2f}x / {b['cli_branch'] / b['api_branch']:.2f}x (base / branch)",
              flush=True)
        rows.append(row)
        if args.out:
            with open(args.out, "w") as fh:
                json.dump(rows, fh, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
