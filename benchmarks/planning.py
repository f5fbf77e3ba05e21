#!/usr/bin/env python
"""Planning benchmarks and the depth-versus-opening measurement (issue 16).

Usage::

    python benchmarks/planning.py bench [--sizes 8 32 128] [--families convex-generic star-generic]
                                        [--top 5] [--workers 1] [--out benchmarks/planning.json]
    python benchmarks/planning.py sweep [--random 30] [--k 32] [--tol 32]
    python benchmarks/planning.py conjecture [--random 200] [--samples 8] [--out docs/planning-conjecture.json]
                                             [--figure docs/planning-conjecture.png]

``bench``: on the seeded families of :mod:`scenes`, ``place`` at the family grasp's opening
(rounded to a rational: its stances are then quadratic), with proofs, and ``select --top N``
(candidate search with fast depths, then proofs of the chosen); time (``perf_counter``, one
call, on whatever load the machine has), candidates evaluated, proofs certified.

``sweep``: ``select`` with every piece refined (tolerance ``1/tol``) against a dense exact
sweep of every basket piece at ``t = i / k`` (fast depths both): how far the sweep's best is
above select's.

``conjecture``: the paper (section VI) observes that depth seems to grow as the fingers open.
On the bundled examples and ``--random`` random parts drawn with
``exactgrasp.testing.scenes()`` (derandomized hypothesis: the same parts every run), each
basket piece (one of each mirror pair) is sampled at ``t = i / samples`` (exact rational
stances, strict baskets only) and the depth is the contour search's (``fast=True``: a
certified lower bound of the escape height, not the proved depth); a piece counts as
*growing* when, ordered by the opening, the depth never decreases, *shrinking* when it never
increases, *mixed* otherwise; the pairs of neighbouring samples are counted the same way.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent))

import scenes as bench_scenes  # noqa: E402

import exactgrasp  # noqa: E402
from exactgrasp import api  # noqa: E402
from exactgrasp.numbers import Rational  # noqa: E402
from exactgrasp.numbers.kernel import compare  # noqa: E402
from exactgrasp.planning._segments import basket_segments, stance_problem  # noqa: E402


def _rational_opening(scene):
    from fractions import Fraction

    f = Fraction(float(scene.sigma0_squared) ** 0.5).limit_denominator(1000)
    return f"{f.numerator}/{f.denominator}"


def bench(args):
    rows = []
    for fam in args.families:
        for n in args.sizes:
            s = exactgrasp.load_scene(bench_scenes.scene_input(bench_scenes.make_scene(fam, n)))
            S = _rational_opening(s)
            t = time.perf_counter()
            r = exactgrasp.place(s, S, budget_seconds=args.proof_seconds, seconds=args.place_seconds)
            dt = time.perf_counter() - t
            row = {"family": fam, "n": n, "op": f"place --opening {S}", "seconds": round(dt, 2),
                   "time_box": args.place_seconds, "grasps": len(r.grasps), "basket_pieces": r.basket_pieces,
                   "certified": sum(g.depth_status == "proved" for g in r.grasps),
                   "not_reached": sum(any("time box" in m for m in g.notes) for g in r.grasps)}
            rows.append(row)
            print(json.dumps(row), flush=True)
            if n > args.select_max:
                continue
            t = time.perf_counter()
            kw = {} if args.select_proof_seconds is None else {"budget_seconds": args.select_proof_seconds}
            r = exactgrasp.select(s, top=args.top, workers=args.workers, prove=not args.fast, **kw)
            dt = time.perf_counter() - t
            row = {"family": fam, "n": n, "op": f"select --top {args.top}", "seconds": round(dt, 2),
                   "load1": round(os.getloadavg()[0], 2), "proof_budget_seconds": round(r.proof_seconds, 2),
                   "candidates": len(r.candidates), "pieces": r.pieces, "dropoffs": r.dropoffs,
                   "certified": r.certified, "chosen": len(r.grasps),
                   "statuses": [str(g.depth_status) for g in r.grasps]}
            rows.append(row)
            print(json.dumps(row), flush=True)
    Path(args.out).write_text(json.dumps({"rows": rows, "note": "single calls on a shared, loaded 2-core machine"},
                                         indent=1))


def _piece_profile(problem, seg, k):
    pts = []
    for i in range(k + 1):
        t = Rational(i, k)
        sp = stance_problem(problem, seg, t)
        if not api.grasp_status(sp).basket:
            continue
        try:
            d = api.depth(sp, mode="auto", fast=True).depth
        except exactgrasp.ExactGraspError:
            continue  # a stance the contour search does not resolve: not sampled
        if d is not None:
            pts.append((seg.sigma2(t), d))
    return pts


def _classify(pts):
    pts = sorted(pts, key=lambda p: p[0])
    up = down = 0
    for (s1, d1), (s2, d2) in zip(pts, pts[1:]):
        if s1 == s2:
            continue
        c = compare(d2, d1)
        up += c > 0
        down += c < 0
    kind = "growing" if down == 0 and up > 0 else "shrinking" if up == 0 and down > 0 else \
        "flat" if up == down == 0 else "mixed"
    return kind, up, down


def conjecture(args):
    from hypothesis import given, settings, HealthCheck
    from exactgrasp.testing import scenes

    parts = [("example:" + p.stem, exactgrasp.load_scene(p)) for p in sorted((HERE.parent / "examples").glob("*.json"))]
    parts = [(n, s) for n, s in parts if all(r == 0 for r in s.finger_radius)]
    drawn = []

    @settings(max_examples=args.random, derandomize=True, database=None, deadline=None,
              suppress_health_check=list(HealthCheck))
    @given(scenes())
    def collect(data):
        drawn.append(data)

    collect()
    parts += [(f"random:{i}", exactgrasp.load_scene(d)) for i, d in enumerate(drawn[:args.random])]
    pieces = []
    t0 = time.perf_counter()
    for name, s in parts:
        problem = api.problem_of(s)
        for seg in basket_segments(api.layout(problem), problem.shared):
            if seg.is_point:
                continue
            pts = _piece_profile(problem, seg, args.samples)
            if len(pts) < 2:
                continue
            kind, up, down = _classify(pts)
            pieces.append({"part": name, "piece": seg.index, "kind": kind, "up": up, "down": down,
                           "sigma": [float(p[0]) ** 0.5 for p in sorted(pts, key=lambda p: p[0])],
                           "depth": [float(p[1]) for p in sorted(pts, key=lambda p: p[0])]})
    counts = {}
    for p in pieces:
        counts[p["kind"]] = counts.get(p["kind"], 0) + 1
    ex = [p for p in pieces if p["part"].startswith("example:")]
    summary = {"parts": len(parts), "parts_with_pieces": len({p["part"] for p in pieces}), "pieces": len(pieces),
               "kinds": counts, "pairs_up": sum(p["up"] for p in pieces), "pairs_down": sum(p["down"] for p in pieces),
               "examples": {k: sum(p["kind"] == k for p in ex) for k in ("growing", "shrinking", "mixed", "flat")},
               "samples_per_piece": args.samples + 1, "seconds": round(time.perf_counter() - t0, 1),
               "depth": "fast (the contour search's value; not a certified bound of the escape height)"}
    print(json.dumps(summary, indent=1))
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    if args.figure:
        _figure(pieces, summary, args.figure)
    compact = [{k: v for k, v in p.items() if k in ("part", "piece", "kind", "up", "down")} for p in pieces]
    Path(args.out).write_text(json.dumps({"summary": summary, "pieces": compact}, indent=0))


def _figure(pieces, summary, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2))
    colors = {"growing": "#1a9850", "shrinking": "#d73027", "mixed": "#fdae61", "flat": "#888888"}
    for p in pieces:
        s0, s1 = min(p["sigma"]), max(p["sigma"])
        dmax = max(p["depth"]) or 1.0
        xs = [(x - s0) / ((s1 - s0) or 1) for x in p["sigma"]]
        a1.plot(xs, [d / dmax for d in p["depth"]], color=colors[p["kind"]], lw=0.6, alpha=0.5)
    a1.set_xlabel("opening along the piece (0 = narrowest sample, 1 = widest)")
    a1.set_ylabel("fast depth / its maximum on the piece")
    a1.set_title("depth along each basket piece")
    kinds = ["growing", "shrinking", "mixed", "flat"]
    a2.bar(kinds, [summary["kinds"].get(k, 0) for k in kinds], color=[colors[k] for k in kinds])
    a2.set_title(f"{summary['pieces']} basket pieces of {summary['parts_with_pieces']} parts "
                 f"({summary['samples_per_piece']} samples each)")
    a2.set_ylabel("pieces")
    fig.suptitle("Does the depth grow as the fingers open? (fast depth: a certified lower bound)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def sweep(args):
    """select (every piece refined) against a dense exact sweep of every basket piece (fast depths)."""
    from hypothesis import given, settings, HealthCheck
    from exactgrasp.testing import convex_polygons, scenes

    drawn = []

    @settings(max_examples=args.random, derandomize=True, database=None, deadline=None,
              suppress_health_check=list(HealthCheck))
    @given(scenes(convex_polygons(min_vertices=3, max_vertices=6)))
    def collect(data):
        drawn.append(data)

    collect()
    parts = [("example:" + p.stem, exactgrasp.load_scene(p)) for p in sorted((HERE.parent / "examples").glob("*.json"))]
    parts = [(n, s) for n, s in parts if all(r == 0 for r in s.finger_radius)]
    parts += [(f"random:{i}", exactgrasp.load_scene(d)) for i, d in enumerate(drawn)]
    rows = []
    for name, s in parts:
        problem = api.problem_of(s)
        best = None
        for seg in basket_segments(api.layout(problem), problem.shared):
            for d in (d for _, d in _piece_profile(problem, seg, args.k)):
                if best is None or compare(d, best) > 0:
                    best = d
        if best is None:
            continue
        r = exactgrasp.select(s, top=1, prove=False, refine_pieces=10 ** 6, tolerance=Rational(1, args.tol))
        got = r.grasps[0].fast_depth if r.grasps else None
        gap = float(best) - (float(got) if got is not None else 0.0)
        rows.append({"part": name, "sweep": float(best), "select": None if got is None else float(got),
                     "gap": gap, "relative_gap": gap / float(best) if best else 0.0,
                     "candidates": len(r.candidates), "sweep_samples_per_piece": args.k + 1})
        print(json.dumps(rows[-1]), flush=True)
    worse = [r for r in rows if r["gap"] > 0]
    print(json.dumps({"parts": len(rows), "select_below_sweep": len(worse),
                      "max_relative_gap": max((r["relative_gap"] for r in rows), default=0.0)}))
    Path(args.out).write_text(json.dumps(rows, indent=1))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="cmd", required=True)
    b = sub.add_parser("bench")
    b.add_argument("--sizes", type=int, nargs="+", default=[8, 32, 128])
    b.add_argument("--families", nargs="+", default=["convex-generic", "star-generic"])
    b.add_argument("--top", type=int, default=5)
    b.add_argument("--workers", type=int, default=1)
    b.add_argument("--proof-seconds", type=float, default=5.0)
    b.add_argument("--place-seconds", type=float, default=None, help="time box of each place call (default none)")
    b.add_argument("--select-proof-seconds", type=float, default=None,
                   help="select's shared proof budget (default: what the search leaves of its 10 s)")
    b.add_argument("--select-max", type=int, default=128, help="largest n for select")
    b.add_argument("--fast", action="store_true", help="select without proofs")
    b.add_argument("--out", default=str(HERE / "planning.json"))
    c = sub.add_parser("conjecture")
    c.add_argument("--random", type=int, default=200)
    c.add_argument("--samples", type=int, default=8)
    c.add_argument("--out", default=str(HERE.parent / "docs" / "planning-conjecture.json"))
    c.add_argument("--figure", default=str(HERE.parent / "docs" / "planning-conjecture.png"))
    w = sub.add_parser("sweep")
    w.add_argument("--random", type=int, default=30)
    w.add_argument("--k", type=int, default=32)
    w.add_argument("--tol", type=int, default=32)
    w.add_argument("--out", default="/tmp/planning-sweep.json")
    args = p.parse_args(argv)
    {"bench": bench, "conjecture": conjecture, "sweep": sweep}[args.cmd](args)


if __name__ == "__main__":
    main()
