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

``--against ROOT`` compares two checkouts in one run: per part, alternately, a fresh process
on ``ROOT``'s code (``PYTHONPATH=ROOT``, e.g. main) and one on this checkout's proves the depth
and the drop-off opening (CPU of each proof after a warm-up call, boxes, exact values); this
checkout's depth certificate is verified.  The same scenes (this checkout's generator and
examples) on both sides; the exact values must agree wherever both certify.

    python benchmarks/proved.py --against /work/main --families convex convex-generic star star-generic \
        --sizes 8 32 128 --budget 30 --out benchmarks/proved-against.json

``--depth-only`` leaves the drop-off out of ``--against``; ``--scene FILE ...`` adds scene files
(``--no-examples`` leaves the bundled ones out), ``--max-boxes`` sets the depth's box budget:

    python benchmarks/proved.py --against BASE --depth-only --no-examples --sizes --scene top.json \
        --budget 60 --max-boxes 400000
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


def _cases(sizes, families=("convex", "star"), extra=(), examples=True):
    import scenes

    for p in sorted((ROOT / "examples").glob("*.json")) if examples else ():
        yield p.stem, json.loads(p.read_text())
    for p in extra:
        yield Path(p).stem, json.loads(Path(p).read_text())
    for n in sizes:
        for fam in families:
            yield f"{fam}-{n}", scenes.scene_input(scenes.make_scene(fam, n, 0))


def _text(x):
    if x is None:
        return None
    return x.to_text() if hasattr(x, "to_text") else str(x)


def measure_both(data, budget, verify_certificate, depth_only=False, max_boxes=None):
    """One process's row of ``--against``: the proved depth and drop-off of one part (exact text)."""
    import exactgrasp.basket.proved  # noqa: F401  (imports outside the timed calls)
    import exactgrasp.basket.proved_dropoff  # noqa: F401
    import scipy.sparse.csgraph  # noqa: F401

    s = exactgrasp.problem_of(exactgrasp.load_scene(data))
    out = {}
    if not exactgrasp.depth(s, fast=True).basket:
        return {"basket": False}
    t0 = time.process_time()
    r = exactgrasp.depth(s, budget_seconds=budget, **({} if max_boxes is None else {"max_boxes": max_boxes}))
    e = r.escape
    out["depth"] = {"cpu": time.process_time() - t0, "certified": e.certified, "caged": e.caged, "boxes": e.boxes,
                    "value": _text(r.depth), "lower": _text(e.lower), "upper": _text(e.upper), "budget": e.budget}
    if verify_certificate:
        rep = verify(json.loads(json.dumps(depth_certificate(s, r))))
        out["depth"]["verdict"] = rep.verdict if rep.ok else "rejected"
    if depth_only:
        return out
    exactgrasp.drop_off(s, fast=True)
    t0 = time.process_time()
    r = exactgrasp.drop_off(s, budget_seconds=budget)
    p = r.passage
    out["sigma1"] = {"cpu": time.process_time() - t0, "certified": p.certified, "boxes": p.boxes,
                     "value": _text(p.sigma1), "lower": _text(p.lower), "upper": _text(p.upper), "budget": p.budget}
    return out


def main_against(args):
    import subprocess

    rows = []
    for name, data in _cases(args.sizes, args.families, args.scene, not args.no_examples):
        row = {"name": name}
        for side, root in (("other", args.against), ("this", str(ROOT))):
            env = dict(os.environ, PYTHONPATH=root)
            cmd = [sys.executable, os.path.abspath(__file__), "--one", json.dumps(data), "--budget", str(args.budget)]
            if args.max_boxes is not None:
                cmd += ["--max-boxes", str(args.max_boxes)]
            if args.depth_only:
                cmd.append("--depth-only")
            if side == "this":
                cmd.append("--verify")
            proc = subprocess.run(cmd, env=env, capture_output=True, text=True)
            lines = proc.stdout.strip().splitlines()
            row[side] = json.loads(lines[-1]) if proc.returncode == 0 and lines else {"error": proc.stderr[-400:]}
            row[side]["load"] = os.getloadavg()[0]
        rows.append(row)
        print(json.dumps(row), flush=True)
    print("| part | proof | other: CPU s / boxes | this: CPU s / boxes | outcome |")
    print("|---|---|---|---|---|")
    for row in rows:
        for what in ("depth",) if args.depth_only else ("depth", "sigma1"):
            a, b = row["other"].get(what), row["this"].get(what)
            if a is None or b is None:
                print(f"| {row['name']} | {what} | {row['other'].get('error', 'not a basket')[:40]} | "
                      f"{row['this'].get('error', 'not a basket')[:40]} | |")
                continue
            if a["certified"] and b["certified"]:
                outcome = "same, certified" if a["value"] == b["value"] else "DIFFERENT"
            elif b["certified"]:
                outcome = "this certifies, other stopped"
            elif a["certified"]:
                outcome = "other certifies, this stopped"
            else:
                outcome = f"both stopped ({a['budget']} / {b['budget']})"
            if what == "depth" and b.get("verdict"):
                outcome += f"; certificate {b['verdict']}"
            print(f"| {row['name']} | {what} | {a['cpu']:.2f} / {a['boxes']} | {b['cpu']:.2f} / {b['boxes']} | {outcome} |")
    if args.out:
        Path(args.out).write_text(json.dumps(rows, indent=1) + "\n")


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
            for name, data in tqdm(list(_cases(args.sizes, args.families, args.scene, not args.no_examples)),
                           desc="proved drop-off", unit="part")]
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
    ap.add_argument("--families", nargs="*", default=["convex", "star"], help="scenes.py families")
    ap.add_argument("--against", default=None, metavar="ROOT",
                    help="compare with the checkout at ROOT (depth and drop-off, fresh processes, alternately)")
    ap.add_argument("--scene", nargs="*", default=[], metavar="FILE", help="scene files measured besides the families")
    ap.add_argument("--no-examples", action="store_true", help="leave out the bundled examples")
    ap.add_argument("--depth-only", action="store_true", help="with --against: the proved depth only (no drop-off)")
    ap.add_argument("--max-boxes", type=int, default=None, help="with --against: the depth proof's box budget")
    ap.add_argument("--one", default=None, help=argparse.SUPPRESS)
    ap.add_argument("--verify", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.one is not None:
        print(json.dumps(measure_both(json.loads(args.one), args.budget, args.verify, args.depth_only,
                                      args.max_boxes)))
        return None
    if args.against:
        return main_against(args)
    if args.drop_off:
        return main_drop_off(args)
    from tqdm import tqdm

    cases = list(_cases(args.sizes, args.families, args.scene, not args.no_examples))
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
