"""The proved drop-off opening's cost: seconds, boxes, memory and outcome per part, beside the water filling.

For the bundled examples and seeded parts of 8, 32 and 128 edges in three families -- the
``convex`` and ``star`` families of :mod:`scenes` and ``cup``, U-shaped parts (a cavity between
two walls, the centre of mass in the bottom wall) with a basket grasp under the bottom (10, 32,
128 edges: ``2 (m + 1) + 4`` for ``m`` arc steps) -- one run measures, each part in a fresh
process, the paper's water filling (``exactgrasp.drop_off(scene, fast=True)``) and the proof
(``exactgrasp.drop_off(scene)``, ``basket/proved_dropoff.py``, ``proofs/passage.md``): outcome,
CPU and wall seconds, boxes, the process's peak resident memory, the proved ``sigma1`` against
the water filling, and how the search went (the hinted candidate, the tests it ran).

    python benchmarks/passage.py --sizes 8 32 128 --budget 60 --out benchmarks/passage.json

Timings on a shared machine are noisy: compare CPU seconds and the ratio proof / water filling
measured in the same process.
"""
from __future__ import annotations

import argparse
import json
import math
import multiprocessing as mp
import os
import resource
import sys
import time
from fractions import Fraction
from pathlib import Path

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

ROOT = Path(__file__).resolve().parent.parent


def _q(x: float, den: int = 1000) -> str:
    return str(Fraction(round(x * den), den))


def cup_scene(n: int):
    """A U-shaped part of ``n = 2 (m + 1) + 4`` edges with a basket grasp under its bottom (the
    middle of a basket piece of the exact layout), centre of mass in the bottom wall."""
    from exactgrasp import layout, load_scene
    from exactgrasp.testing import rational_to_text

    m = (n - 4) // 2 - 1
    if 2 * (m + 1) + 4 != n or m < 2:
        raise ValueError(f"a cup has 2 (m + 1) + 4 edges with m >= 2, not {n}")
    R, r, H, lift = 3.0, 2.0, 2.5, 0.5
    outer = [(R * math.cos(math.pi + math.pi * k / m), R * math.sin(math.pi + math.pi * k / m)) for k in range(m + 1)]
    inner = [(r * math.cos(-math.pi * k / m), r * math.sin(-math.pi * k / m) + lift) for k in range(m + 1)]
    pts = outer + [(R, H), (r, H)] + inner + [(-r, H), (-R, H)]
    data = {"vertices": [[_q(x), _q(y)] for x, y in pts], "center_of_mass": ["1/10", _q(-(R + r) / 2 + lift / 2)]}
    s = load_scene(data)
    pieces = [p for p in layout(s).pieces if p.stability == "basket" and p.kind == "edge-edge" and p.start != p.end]
    if not pieces:
        raise RuntimeError(f"no basket piece on cup-{n}")
    P = s.polygon
    f = Fraction(1, 2)

    def contacts(piece):
        (e1, a1), (e2, a2) = piece.start
        (_, b1), (_, b2) = piece.end
        return [P.point(e1, a1 + f * (b1 - a1)), P.point(e2, a2 + f * (b2 - a2))]

    # Under the bottom, on both sides of its lowest point: the grasp a cup is carried by.
    under = [c for c in map(contacts, pieces) if c[0][1] < 0 and c[1][1] < 0 and c[0][0] * c[1][0] < 0]
    if not under:
        raise RuntimeError(f"no basket under the bottom of cup-{n}")
    pts = min(under, key=lambda c: c[0][1] + c[1][1])
    data["fingers"] = [[rational_to_text(p[0]), rational_to_text(p[1])] for p in pts]
    return data


def cases(sizes):
    import scenes

    for p in sorted((ROOT / "exactgrasp" / "examples").glob("*.json")):
        d = json.loads(p.read_text())
        yield p.stem, "example", {k: v for k, v in d.items() if k != "description"}
    for fam in ("convex", "star"):
        for n in sizes:
            yield f"{fam}-{n}", fam, scenes.scene_input(scenes.make_scene(fam, n, 0))
    for n in sizes:
        k = max(10, n if (n - 4) % 2 == 0 else n + 1)
        yield f"cup-{k}", "cup", cup_scene(k)


def _measure(name, family, data, budget, q):
    import exactgrasp
    from exactgrasp.numbers.kernel import compare

    s = exactgrasp.problem_of(exactgrasp.load_scene(data))
    c0 = time.process_time()
    fast = exactgrasp.drop_off(s, fast=True)
    c1 = time.process_time()
    if not fast.basket:
        q.put({"name": name, "family": family, "n": s.polygon.n, "basket": False})
        return
    w0 = time.monotonic()
    r = exactgrasp.drop_off(s, budget_seconds=budget)
    w1 = time.monotonic()
    c2 = time.process_time()
    p = r.passage
    paper = r.paper_sigma1
    direction = None
    if r.sigma1 is not None and paper is not None:
        direction = {0: "equal", -1: "below", 1: "above"}[compare(r.sigma1, paper)]
    q.put({"name": name, "family": family, "n": s.polygon.n, "basket": True,
           "outcome": "certified" if p.certified else f"stopped ({p.budget or 'search'})",
           "sigma0": float(r.sigma0), "paper_sigma1": None if paper is None else float(paper),
           "sigma1": None if r.sigma1 is None else float(r.sigma1),
           "lower": None if p.lower is None else float(p.lower), "upper": None if p.upper is None else float(p.upper),
           "direction": direction, "candidates": p.candidates, "hint_index": getattr(p, "hint_index", None),
           "steps": ["%s@%d%s" % (k, i, "+" if ok else "-") for k, i, ok in getattr(p, "steps", [])],
           "fast_cpu": c1 - c0, "proof_cpu": c2 - c1, "proof_wall": w1 - w0, "ratio": (c2 - c1) / max(c1 - c0, 1e-9),
           "boxes": p.boxes, "peak_rss_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0})


def measure(name, family, data, budget):
    ctx = mp.get_context("spawn")
    q = ctx.Queue()
    pr = ctx.Process(target=_measure, args=(name, family, data, budget, q))
    pr.start()
    try:
        out = q.get(timeout=budget * 3 + 300)
    finally:
        pr.join()
    return out


def table(rows):
    f = (lambda x: "—" if x is None else f"{x:.6g}")  # noqa: E731
    lines = ["| part | n | outcome | sigma0 | water filling | proved sigma1 | bracket | vs water filling | "
             "water filling CPU s | proof CPU s | proof wall s | boxes | peak MiB | tests |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if not r["basket"]:
            lines.append(f"| {r['name']} | {r['n']} | not a basket | | | | | | | | | | | |")
            continue
        br = f"({f(r['lower'])}, {f(r['upper'])}]"
        lines.append(f"| {r['name']} | {r['n']} | {r['outcome']} | {f(r['sigma0'])} | {f(r['paper_sigma1'])} | "
                     f"{f(r['sigma1'])} | {br} | {r['direction'] or '—'} | {r['fast_cpu']:.3f} | {r['proof_cpu']:.2f} | "
                     f"{r['proof_wall']:.2f} | {r['boxes']} | {r['peak_rss_mib']:.0f} | {' '.join(r['steps'])} |")
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sizes", type=int, nargs="*", default=[8, 32, 128])
    ap.add_argument("--budget", type=float, default=60.0, help="the proof's wall-clock budget per part")
    ap.add_argument("--only", nargs="*", default=None, help="part names to run (default: all)")
    ap.add_argument("--out", default=None)
    args = ap.parse_args(argv)
    from tqdm import tqdm

    todo = [c for c in cases(args.sizes) if not args.only or c[0] in args.only]
    rows = [measure(name, fam, data, args.budget) for name, fam, data in tqdm(todo, desc="proved drop-off", unit="part")]
    print(table(rows))
    if args.out:
        Path(args.out).write_text(json.dumps(rows, indent=1) + "\n")


if __name__ == "__main__":
    main()
