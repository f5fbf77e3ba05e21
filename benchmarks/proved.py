"""The proved escape's cost: seconds, boxes and outcome per part, beside the contour search.

For the bundled examples and seeded parts of growing size (:mod:`scenes`, the ``convex`` and
``star`` families), one run measures in the same process the contour search
(``exactgrasp.depth(scene, fast=True)``, a lower bound) and the proof
(``exactgrasp.depth(scene)``, ``basket/proved.py``) and writes a table: certified / caged /
stopped, the ratio proof / contour search, the boxes, and the verification time of the
certificate (``exactgrasp.verify``, which never imports the search) -- with a progress bar.

    python benchmarks/proved.py --sizes 8 16 32 --budget 60 --out benchmarks/proved.json

``--drop-off`` measures the proved drop-off opening instead (``exactgrasp.drop_off(scene)``,
``basket/proved_dropoff.py``) beside the paper's water filling (``drop_off(scene, fast=True)``):
outcome, seconds, boxes, and how the proved opening compares with the water filling's
(direction and relative difference).  Its certificate is not written yet (no size column).

    python benchmarks/proved.py --drop-off --sizes 8 32 --budget 60 --out benchmarks/proved-dropoff.json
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


def measure_drop_off(name, data, budget):
    s = exactgrasp.problem_of(exactgrasp.load_scene(data))
    t0 = time.process_time()
    fast = exactgrasp.drop_off(s, fast=True)
    t1 = time.process_time()
    if not fast.basket:
        return {"name": name, "n": s.polygon.n, "basket": False}
    w0 = time.monotonic()
    r = exactgrasp.drop_off(s, budget_seconds=budget)
    t2 = time.process_time()
    p = r.passage
    paper = float(r.paper_sigma1) if r.paper_sigma1 is not None else None
    proved = float(r.sigma1) if r.sigma1 is not None else None
    if proved is not None and paper is not None:
        from exactgrasp.numbers.kernel import compare

        c = compare(r.sigma1, r.paper_sigma1)
        direction = {0: "equal", -1: "below", 1: "above"}[c]
    else:
        direction = None
    return {"name": name, "n": s.polygon.n, "basket": True,
            "outcome": "certified" if p.certified else f"stopped ({p.budget or 'search'})",
            "sigma0": float(r.sigma0), "paper_sigma1": paper, "sigma1": proved,
            "lower": float(p.lower) if p.lower is not None else None,
            "upper": float(p.upper) if p.upper is not None else None,
            "direction": direction,
            "relative_difference": (proved - paper) / paper if proved is not None and paper else None,
            "fast_cpu": t1 - t0, "proof_cpu": t2 - t1, "proof_wall": time.monotonic() - w0,
            "boxes": p.boxes, "kind": [str(c.kind) for c in p.critical][:1]}


def main_drop_off(args):
    from tqdm import tqdm

    rows = [measure_drop_off(name, data, args.budget)
            for name, data in tqdm(list(_cases(args.sizes)), desc="proved drop-off", unit="part")]
    print("| part | n | outcome | sigma0 | water filling | proved sigma1 | bracket | vs water filling | "
          "fast CPU s | proof CPU s | boxes |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        if not r["basket"]:
            print(f"| {r['name']} | {r['n']} | not a basket | | | | | | | | |")
            continue
        f = (lambda x: "—" if x is None else f"{x:.6g}")  # noqa: E731
        br = f"({f(r['lower'])}, {f(r['upper'])}]"
        vs = "—" if r["direction"] is None else (
            r["direction"] + ("" if r["direction"] == "equal" else f" {100 * r['relative_difference']:+.1f}%"))
        print(f"| {r['name']} | {r['n']} | {r['outcome']} | {f(r['sigma0'])} | {f(r['paper_sigma1'])} | "
              f"{f(r['sigma1'])} | {br} | {vs} | {r['fast_cpu']:.3f} | {r['proof_cpu']:.2f} | {r['boxes']} |")
    if args.out:
        Path(args.out).write_text(json.dumps(rows, indent=1) + "\n")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sizes", type=int, nargs="*", default=[8, 16, 32])
    ap.add_argument("--budget", type=float, default=60.0, help="the proof's wall-clock budget per part")
    ap.add_argument("--out", default=None)
    ap.add_argument("--drop-off", action="store_true", help="measure the proved drop-off opening instead")
    args = ap.parse_args(argv)
    if args.drop_off:
        return main_drop_off(args)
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
