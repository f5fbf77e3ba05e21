"""``exactgrasp.verify`` against the proof it checks: CPU of the proof and of the check, per part.

One fresh process per cell (part x proof): a warm-up on the family's 8-edge part (imports and
first-call caches outside the timing), then the proof (``exactgrasp.depth(scene)`` or
``exactgrasp.drop_off(scene)``, auto mode, the default budget unless ``--budget``), the
result made exact (``exactify``, timed with the proof as the command line does), its certificate written and read back as JSON, and ``exactgrasp.verify`` of it; process CPU time
(``time.process_time()``) around the proof and around the check.  A proof stopped by its budget
writes a partial certificate, which is checked too.

    python benchmarks/verify_ratio.py --families convex-generic star-generic --sizes 32 128 \
        --base /tmp/main-tree --out benchmarks/verify-ratio.json

``--base ROOT`` runs every cell first on ``ROOT``'s code (``PYTHONPATH=ROOT``, e.g. an export
of main) and then on this checkout's, one after the other, so that both see the same load.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))


def one(fam: str, n: int, what: str, budget: float) -> dict:
    import exactgrasp
    import scenes
    from exactgrasp.io.certificate import depth_certificate, dropoff_certificate
    from exactgrasp.modes import exactify
    from exactgrasp.verify import verify

    def run(size):
        s = exactgrasp.problem_of(exactgrasp.load_scene(scenes.scene_input(scenes.make_scene(fam, size, 0))))
        t0 = time.process_time()
        if what == "depth":
            r = exactgrasp.depth(s, mode="auto", budget_seconds=budget)
            proof = r.escape
            cert = depth_certificate(s, exactify(r))
        else:
            r = exactgrasp.drop_off(s, mode="auto", budget_seconds=budget)
            proof = r.passage
            cert = dropoff_certificate(s, exactify(r))
        t1 = time.process_time()
        cert = json.loads(json.dumps(cert))
        t2 = time.process_time()
        rep = verify(cert)
        t3 = time.process_time()
        return {"proof_cpu": t1 - t0, "verify_cpu": t3 - t2, "ok": rep.ok,
                "verdict": rep.verdict, "certified": getattr(proof, "certified", None),
                "budget": str(getattr(proof, "budget", None)), "bytes": len(json.dumps(cert))}

    run(8)
    row = run(n)
    row.update(family=fam, n=n, what=what, ratio=row["verify_cpu"] / max(row["proof_cpu"], 1e-9))
    return row


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--families", nargs="*", default=["convex-generic", "star-generic"])
    ap.add_argument("--sizes", type=int, nargs="*", default=[32, 128])
    ap.add_argument("--what", nargs="*", default=["depth", "drop-off"])
    ap.add_argument("--budget", type=float, default=30.0)
    ap.add_argument("--one", nargs=3, help=argparse.SUPPRESS)
    ap.add_argument("--base", help="another checkout, measured before this one in every cell")
    ap.add_argument("--out")
    args = ap.parse_args(argv)
    if args.one:
        fam, n, what = args.one
        print(json.dumps(one(fam, int(n), what, args.budget)))
        return
    rows = []
    here = str(Path(__file__).resolve().parent.parent)
    sides = ([("base", args.base)] if args.base else []) + [("this", here)]
    for n in args.sizes:
        for fam in args.families:
            for what in args.what:
                for side, root in sides:
                    cmd = [sys.executable, os.path.abspath(__file__), "--one", fam, str(n), what,
                           "--budget", str(args.budget)]
                    env = dict(os.environ, PYTHONPATH=root)
                    p = subprocess.run(cmd, capture_output=True, text=True, env=env)
                    lines = p.stdout.strip().splitlines()
                    row = json.loads(lines[-1]) if p.returncode == 0 and lines else {
                        "family": fam, "n": n, "what": what, "error": p.stderr[-400:]}
                    row["load"] = os.getloadavg()[0]
                    row["side"] = side
                    rows.append(row)
                    print(json.dumps(row), flush=True)
    print("| part | proof | side | proof CPU s | verify CPU s | ratio | outcome |")
    print("|---|---|---|---:|---:|---:|---|")
    for r in rows:
        if "error" in r:
            print(f"| {r['family']}-{r['n']} | {r['what']} | {r['side']} | error | | | {r['error'][-60:]!r} |")
            continue
        out = "certified" if r["certified"] else f"stopped ({r['budget']})"
        out += f", {r['verdict'] if r['ok'] else 'REJECTED'}"
        print(f"| {r['family']}-{r['n']} | {r['what']} | {r['side']} | {r['proof_cpu']:.2f} | "
              f"{r['verify_cpu']:.2f} | {r['ratio']:.2f} | {out} |")
    if args.out:
        Path(args.out).write_text(json.dumps(rows, indent=1) + "\n")


if __name__ == "__main__":
    main()
