"""Interleaved A/B of the depth walk and the drop-off: two source trees, process CPU time.

On a shared machine wall times swing with the other sessions' load; alternating two trees (A, B)
call by call in fresh child processes and keeping each side's best process CPU time gives a
ratio B/A that both sides measured under the same load.  Each child imports the tree given by
its ``PYTHONPATH``, builds the seeded scene (:mod:`scenes`), makes one untimed call, then times
``calls`` calls on fresh scenes with ``time.process_time()`` (auto mode), every ``lru_cache`` of
exactgrasp cleared before each call as in the suite's cells (``--warm`` keeps them: the same
scene again profits from cached exact root isolations):

* ``depth`` cells: ``exactgrasp.depth(scene, mode="auto", fast=True)``;
* ``drop-off`` cells: ``exactgrasp.drop_off(scene, mode="auto")``.

    python benchmarks/walk_ab.py --base /path/to/main/checkout --rounds 5          # the defaults below
    python benchmarks/walk_ab.py --base ../main --cells depth:crown drop-off:convex:512 --rounds 2

Prints one line per cell (A best, B best, B/A) and the load average before and after; ``--out``
also writes them as JSON.  The branch's own tree is B (this file's parent folder).
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
TREE = HERE.parent

CHILD = r"""
import sys, time
sys.path.insert(0, {bench!r})
import scenes, exactgrasp
what, name, calls = {what!r}, {name!r}, {calls!r}
if name == "crown":
    d = scenes.scene_input(scenes.crown_scene())
else:
    fam, n = name.rsplit("-", 1)
    d = scenes.scene_input(scenes.make_scene(fam, int(n), 0))
fn = (lambda s: exactgrasp.depth(s, mode="auto", fast=True)) if what == "depth" else \
    (lambda s: exactgrasp.drop_off(s, mode="auto"))
import gc


def clear():
    # Cold calls, as the suite's cells (run.py clear_caches): every lru_cache of exactgrasp.
    if not {cold!r}:
        return
    for mod in list(sys.modules.values()):
        if getattr(mod, "__name__", "").startswith("exactgrasp"):
            for obj in list(vars(mod).values()):
                if callable(getattr(obj, "cache_clear", None)) and callable(getattr(obj, "cache_info", None)):
                    obj.cache_clear()
    gc.collect()


assert exactgrasp.__file__.startswith({tree!r}), exactgrasp.__file__
fn(exactgrasp.load_scene(d))
best = float("inf")
for _ in range(calls):
    s = exactgrasp.load_scene(d)
    clear()
    t = time.process_time()
    fn(s)
    best = min(best, time.process_time() - t)
print(best)
"""

DEFAULT_CELLS = ["depth:crown", "depth:convex:128", "depth:convex-generic:128", "depth:star:128",
                 "depth:star-generic:128", "drop-off:convex:512", "drop-off:convex-generic:512",
                 "drop-off:star:512", "drop-off:star-generic:512"]


def _cell(spec: str):
    parts = spec.split(":")
    what = parts[0]
    name = "crown" if parts[1] == "crown" else f"{parts[1]}-{parts[2]}"
    return what, name


def _run(tree: Path, what: str, name: str, calls: int, cold: bool = True) -> float:
    code = CHILD.format(bench=str(HERE), what=what, name=name, calls=calls, cold=cold, tree=str(tree))
    env = dict(os.environ, PYTHONPATH=str(tree))
    # cwd = the tree: ``python -c`` puts the working directory first on sys.path.
    out = subprocess.run([sys.executable, "-c", code], env=env, cwd=str(tree), capture_output=True, text=True,
                         check=True)
    return float(out.stdout.strip().splitlines()[-1])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--base", type=Path, required=True, help="tree A (a checkout of main, say)")
    ap.add_argument("--cells", nargs="+", default=DEFAULT_CELLS, help="WORKLOAD:FAMILY:N or depth:crown")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--warm", action="store_true",
                    help="keep the lru_caches between calls (the same scene again: cached exact isolations)")
    ap.add_argument("--out", type=Path, default=None)
    args = ap.parse_args(argv)
    load0 = os.getloadavg()
    rows = []
    for spec in args.cells:
        what, name = _cell(spec)
        calls = 20 if name == "crown" else (7 if what == "depth" else 1)
        best = {"A": float("inf"), "B": float("inf")}
        for _ in range(args.rounds):
            for side, tree in (("A", args.base), ("B", TREE)):
                best[side] = min(best[side], _run(tree, what, name, calls, not args.warm))
        rows.append({"cell": spec, "A": best["A"], "B": best["B"], "ratio": best["B"] / best["A"]})
        print(f"{spec:32s} A {best['A'] * 1e3:9.1f} ms   B {best['B'] * 1e3:9.1f} ms   B/A {best['B'] / best['A']:.2f}",
              flush=True)
    load1 = os.getloadavg()
    print(f"load average before {load0[0]:.2f} {load0[1]:.2f} {load0[2]:.2f}, after {load1[0]:.2f} {load1[1]:.2f} "
          f"{load1[2]:.2f}; {time.strftime('%Y-%m-%d %H:%M:%S UTC', time.gmtime())}")
    if args.out:
        args.out.write_text(json.dumps({"rows": rows, "load_before": load0, "load_after": load1,
                                        "rounds": args.rounds}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
