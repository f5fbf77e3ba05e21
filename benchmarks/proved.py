"""The proved escape's cost: seconds, boxes and outcome per part, beside the contour search.

For the bundled examples and seeded parts of growing size (:mod:`scenes`, the ``convex`` and
``star`` families), one run measures in the same process the contour search
(``exactgrasp.depth(scene, fast=True)``, a lower bound) and the proof
(``exactgrasp.depth(scene)``, ``basket/proved.py``) and writes a table: certified / caged /
stopped, the ratio proof / contour search, the boxes, and the verification time of the
certificate (``exactgrasp.verify``, which never imports the search) -- with a progress bar.

    python benchmarks/proved.py --sizes 8 16 32 --budget 60 --out benchmarks/proved.json
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import exactgrasp  # noqa: E402
from exactgrasp.io.certificate import depth_certificate  # noqa: E402
from exactgrasp.verify import verify  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent


def _cases(sizes):
    import scenes

    for p in sorted((ROOT / "examples").glob("*.json")):
        yield p.stem, json.loads(p.read_text())
    for fam in ("convex", "star"):
        for n in sizes:
            yield f"{fam}-{n}", scenes.scene_input(scenes.make_scene(fam, n, 0))


def measure(name, data, budget):
    s = exactgrasp.problem_of(exactgrasp.load_scene(data))
    t0 = time.process_time()
    fast = exactgrasp.depth(s, fast=True)
    t1 = time.process_time()
    if not fast.basket:
        return {"name": name, "n": s.polygon.n, "basket": False}
    r = exactgrasp.depth(s, budget_seconds=budget)
    t2 = time.process_time()
    e = r.escape
    cert = json.loads(json.dumps(depth_certificate(s, r)))
    t3 = time.process_time()
    rep = verify(cert)
    t4 = time.process_time()
    return {"name": name, "n": s.polygon.n, "basket": True,
            "outcome": "caged" if e.caged else ("certified" if e.certified else f"stopped ({e.budget or 'search'})"),
            "fast_depth": float(fast.fast_depth) if fast.fast_depth is not None else None,
            "depth": float(r.depth) if r.depth is not None else None,
            "lower": float(e.lower - r.h0) if e.lower is not None else None,
            "upper": float(e.upper - r.h0) if e.upper is not None else None,
            "fast_cpu": t1 - t0, "proof_cpu": t2 - t1, "ratio": (t2 - t1) / max(t1 - t0, 1e-9),
            "boxes": e.boxes, "certificate_bytes": len(json.dumps(cert)), "verify_cpu": t4 - t3,
            "verdict": rep.verdict if rep.ok else "rejected"}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sizes", type=int, nargs="*", default=[8, 16, 32])
    ap.add_argument("--budget", type=float, default=60.0, help="the proof's wall-clock budget per part")
    ap.add_argument("--out", default=None)
    args = ap.parse_args(argv)
    from tqdm import tqdm

    cases = list(_cases(args.sizes))
    rows = []
    for name, data in tqdm(cases, desc="proved escape", unit="part"):
        rows.append(measure(name, data, args.budget))
    print("| part | n | outcome | fast_depth | depth | bracket | fast CPU s | proof CPU s | ratio | boxes | cert kB | verify CPU s | verdict |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        if not r["basket"]:
            print(f"| {r['name']} | {r['n']} | not a basket | | | | | | | | | | |")
            continue
        br = f"({r['lower']:.4g}, {r['upper']:.4g}]" if r["lower"] is not None and r["upper"] is not None else "—"
        fd = f"{r['fast_depth']:.6g}" if r["fast_depth"] is not None else "—"
        d = f"{r['depth']:.6g}" if r["depth"] is not None else "—"
        print(f"| {r['name']} | {r['n']} | {r['outcome']} | {fd} | {d} | {br} | {r['fast_cpu']:.3f} | "
              f"{r['proof_cpu']:.2f} | {r['ratio']:.0f}x | {r['boxes']} | {r['certificate_bytes'] / 1000:.1f} | "
              f"{r['verify_cpu']:.2f} | {r['verdict']} |")
    if args.out:
        Path(args.out).write_text(json.dumps(rows, indent=1) + "\n")


if __name__ == "__main__":
    main()
