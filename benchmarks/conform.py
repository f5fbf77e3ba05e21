#!/usr/bin/env python
"""Benchmark of ``exactgrasp conform`` with exactgrasp itself as the other implementation.

Usage::

    python benchmarks/conform.py [--n 200] [--seed 0] [--jobs 2] [--proof-seconds S] [--out FILE]

1. draws the suite ``random-N`` (:func:`exactgrasp.conform.load_suite`);
2. **direct**: solves every scene in process (:func:`exactgrasp.conform.exact.exact_answers`:
   ``depth`` with the escape proof and ``drop_off``, ``auto`` mode), timing each call;
3. **conform**: runs ``python -m exactgrasp depth --json --drop-off {scene}`` on every scene
   through :func:`exactgrasp.conform.run_conformance` (process per run, per-run timeout, ``jobs``
   at a time) and compares with the answers of step 2, timing each run;
4. reports the time per scene of both, the overhead of a conform run over the direct engine
   call (process start, imports, scene and answer files, parsing and the exact comparison),
   the time of the comparison alone, and the number of disagreements (must be 0).

Both steps run ``jobs`` at a time, so the per-scene ratio compares like with like on a loaded
machine.  Writes a JSON summary to ``--out`` (default ``benchmarks/conform-results.json``).
"""
from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=200)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--proof-seconds", type=float, default=None)
    ap.add_argument("--timeout", type=float, default=600.0)
    ap.add_argument("--out", default=str(Path(__file__).resolve().parent / "conform-results.json"))
    a = ap.parse_args(argv)

    from exactgrasp.conform import load_suite, run_conformance, solve_missing
    from exactgrasp.conform.compare import compare_answer
    from exactgrasp.conform.schema import PRESETS, read_answer
    from exactgrasp.numbers import Rational

    t = time.perf_counter()
    suite = load_suite(f"random-{a.n}", seed=a.seed)
    t_draw = time.perf_counter() - t
    t = time.perf_counter()
    suite = solve_missing(suite, jobs=a.jobs, budget_seconds=a.proof_seconds)
    t_direct = time.perf_counter() - t
    direct = [c.exact.get("seconds", 0.0) for c in suite.cases]

    cmd = f"{sys.executable} -m exactgrasp depth --json --drop-off {{scene}}"
    if a.proof_seconds is not None:
        cmd += f" --proof-seconds {a.proof_seconds}"
    t = time.perf_counter()
    rep = run_conformance(suite, cmd, fields=PRESETS["exactgrasp"], timeout=a.timeout, jobs=a.jobs)
    t_conform = time.perf_counter() - t
    runs = [r.run.seconds for r in rep.results]

    # The comparison alone (parse the answer, compare exactly), on the outputs just produced.
    tol = Rational(1, 10**6)
    t = time.perf_counter()
    for r in rep.results:
        if r.run.status == "ok":
            compare_answer(r.case.exact, read_answer(r.run.output, PRESETS["exactgrasp"]), tol)
    t_compare = (time.perf_counter() - t) / max(1, len(rep.results))
    t = time.perf_counter()
    subprocess.run([sys.executable, "-m", "exactgrasp", "--version"], capture_output=True, check=True)
    t_start = time.perf_counter() - t

    over = [c - d for c, d in zip(runs, direct)]
    ratio = [c / d for c, d in zip(runs, direct) if d > 0]
    statuses = {}
    for c in suite.cases:
        s = (c.exact.get("depth") or {}).get("status", "not a basket") if c.exact.get("basket") else "not a basket"
        statuses[s] = statuses.get(s, 0) + 1
    out = {
        "n": len(suite.cases), "suite": suite.id, "jobs": a.jobs, "proof_seconds": a.proof_seconds,
        "draw_seconds": round(t_draw, 2),
        "direct_wall_seconds": round(t_direct, 2), "conform_wall_seconds": round(t_conform, 2),
        "direct_per_scene": {"median": statistics.median(direct), "mean": statistics.fmean(direct)},
        "conform_per_scene": {"median": statistics.median(runs), "mean": statistics.fmean(runs)},
        "overhead_per_scene": {"median": statistics.median(over), "mean": statistics.fmean(over)},
        "ratio_per_scene": {"median": statistics.median(ratio) if ratio else None},
        "compare_per_scene_seconds": t_compare, "python_start_and_import_seconds": round(t_start, 3),
        "exact_depth_status": statuses, "disagreements": rep.disagreements, "counts": rep.counts(),
        # every disagreeing scene, with its scene, so a crash or a difference can be reproduced
        "disagreeing": [dict(r.to_json(), scene=r.case.scene) for r in rep.results if r.disagrees],
    }
    Path(a.out).write_text(json.dumps(out, indent=1) + "\n", encoding="utf-8")
    print(json.dumps(out, indent=1))
    return 0 if rep.disagreements == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
