"""A/B of the proved drop-off on scenes whose seal just below the answer is narrow (issue 14).

Two source trees (A: ``--base DIR``, B: this file's parent folder) run the same scenes at the
same time, one child process each, every proof with its clock patched to the process's CPU time
(``time.monotonic`` of ``proved_dropoff`` and ``proof_budget``), so the 30 s budget means 30 s of
CPU whatever the load.  Scenes: one JSON object a line with ``scene`` (and ``radius``, the disc
fingers' radius, when the scene lacks ``finger_radius``); ``seal-ab-scenes.jsonl`` holds the 16
of the issue-14 measurement (8 that stopped at the budget on the base tree, 8 that certified).

    python benchmarks/seal_ab.py --base /path/to/base/checkout --out /tmp/seal-ab
    python benchmarks/seal_ab.py --base ../main --scenes my.jsonl --budget 10

Prints, per scene, certified or not, CPU seconds, boxes and the search's steps for A and B, then
the certified counts and the CPU totals; ``--out`` keeps each side's JSON lines.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
TREE = HERE.parent

CHILD = r"""
import json, sys, time, types
import exactgrasp
import exactgrasp.basket.proved_dropoff as PD
import exactgrasp.basket.proof_budget as PB
clock = types.SimpleNamespace(monotonic=time.process_time, perf_counter=time.perf_counter, time=time.time)
PD.time = clock
PB.time = clock
src, budget, out = sys.argv[1], float(sys.argv[2]), sys.argv[3]
rows = [json.loads(line) for line in open(src)]
with open(out, "w") as fo:
    for k, r in enumerate(rows):
        data = dict(r["scene"])
        if r.get("radius") is not None and "finger_radius" not in data:
            data["finger_radius"] = r["radius"]
        t = time.process_time()
        p = exactgrasp.drop_off(exactgrasp.load_scene(data), budget_seconds=budget).passage
        steps = " ".join(("C" if s[0] == "chain" else "S") + str(s[1]) + ("+" if s[2] else "-") for s in p.steps)
        rec = dict(k=k, name=r.get("family", ""), cert=p.certified, budget=p.budget,
                   cpu=round(time.process_time() - t, 1), boxes=p.boxes, steps=steps)
        fo.write(json.dumps(rec) + "\n")
        fo.flush()
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--base", required=True, help="the A source tree (a checkout of the base commit)")
    ap.add_argument("--scenes", default=str(HERE / "seal-ab-scenes.jsonl"))
    ap.add_argument("--budget", type=float, default=30.0, help="CPU seconds per proof")
    ap.add_argument("--out", help="folder for A.jsonl and B.jsonl")
    a = ap.parse_args()
    scenes = str(Path(a.scenes).resolve())
    out = Path(a.out or tempfile.mkdtemp(prefix="seal-ab-")).resolve()
    out.mkdir(parents=True, exist_ok=True)
    procs = []
    for side, tree in (("A", Path(a.base).resolve()), ("B", TREE)):
        env = dict(os.environ, PYTHONPATH=str(tree))
        procs.append(subprocess.Popen([sys.executable, "-c", CHILD, scenes, str(a.budget), str(out / f"{side}.jsonl")],
                                      env=env, cwd=tempfile.gettempdir()))
    for p in procs:
        if p.wait() != 0:
            raise SystemExit(f"a child failed (exit {p.returncode})")
    A, B = ([json.loads(line) for line in open(out / f"{s}.jsonl")] for s in "AB")

    def cell(r):
        return f"{'cert' if r['cert'] else '-':4s} {r['cpu']:5.1f} s {r['boxes']:7d}  {r['steps'][:44]:44s}"

    for ra, rb in zip(A, B):
        print(f"{ra['k']:2d} {ra['name'][:18]:18s} | A {cell(ra)} | B {cell(rb)}")
    for side, rs in (("A", A), ("B", B)):
        print(f"{side}: {sum(r['cert'] for r in rs)} of {len(rs)} certified, {sum(r['cpu'] for r in rs):.1f} s CPU")
    print(f"results in {out}")


if __name__ == "__main__":
    main()
