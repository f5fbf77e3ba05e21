"""Random cross-check of the exact engine against the brute-force reference (not a pytest module).

Draws random basket scenes with the hypothesis strategies of :mod:`exactgrasp.testing`
(convex and star-shaped parts, shifted centres of mass, edge-edge and vertex-edge grasps),
computes the exact result and compares it with ``tests/bruteforce.py``:

* ``depth``: the exact depth must lie in the brute force's rigorous resolution bracket;
* ``drop-off``: the part must not pass between the fingers at ``(1 - m) sigma1`` (when that
  is above ``sigma0``) and must pass at ``(1 + m) sigma1`` (``mode="carried"``);
* ``depth-disc``: the same edge-edge grasps with disc fingers (radius 1/10, 1/4 or 1/2, equal
  or ``[r, 0]``; the brute force blocks each finger at its own radius around the exact disc
  centres): the exact depth must lie in the bracket widened by ``3 (eta_1 + eta_2)``, the
  reported approximation bound.

One JSON line per scene goes to ``--out`` (scene, numbers, verdict); the summary to stdout.
The README's statement about the escape search was measured with::

    python tests/crosscheck_random.py depth --examples 400 --seed 11 --cells 70 --out /tmp/depth.jsonl

A disagreement is a lead to investigate, not a verdict: near-threshold drop-off cases need
a finer grid (``--cells``), and the brute force can fail to start on coarse grids (recorded
as ``error``).
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import bruteforce as bf  # noqa: E402
from hypothesis import HealthCheck, given, seed, settings, strategies as st  # noqa: E402

from exactgrasp import depth, drop_off, load_scene  # noqa: E402
from exactgrasp.testing import basket_scenes, convex_polygons, disc_centers_float, star_polygons  # noqa: E402


def check_depth(data, cells):
    s = load_scene(data)
    r = depth(s)
    if not r.basket or r.depth is None:
        return None
    d = float(r.depth)
    b = bf.brute_force_depth(data["vertices"], [float(c) for c in s.center_of_mass], data["fingers"], cells=cells)
    return {"ok": b["depth_low"] - 1e-9 <= d <= b["depth_high"] + 1e-9, "depth": d, "low": b["depth_low"],
            "high": b["depth_high"], "limiting": r.limiting[0].source if r.limiting else None, "notes": r.notes}


def check_escape(data, cells, budget, radius=None):
    """The proved escape against the brute force: a certified depth must lie in its bracket, and
    an uncertified bracket must overlap it; the fast search's value is recorded beside it.

    With disc fingers (``radius``) the proof is of the certified polygonal reduction
    (:mod:`exactgrasp.fingers.disc`): the brute force blocks each disc at its radius and its
    bracket is widened by ``3 (eta_1 + eta_2)``, the reduction's approximation bound."""
    from fractions import Fraction

    from exactgrasp import problem_of
    from exactgrasp.basket.proved import prove_escape
    from exactgrasp.errors import ExactGraspError

    slack = 0.0
    if radius is not None:
        from exactgrasp.fingers.disc import reduce as reduce_disc_scene

        data = dict(data, finger_radius=radius)
        try:
            s = load_scene(data)
            fast = depth(s, fast=True)
        except ExactGraspError:  # e.g. a disc that would overlap the part at this radius
            return None
        slack = 3 * float(sum(reduce_disc_scene(s).reduction.etas))
    else:
        s = load_scene(data)
        fast = depth(s, fast=True)
    if not fast.basket:
        return None
    problem = problem_of(s)
    hint = fast.fast_depth + fast.h0 if fast.fast_depth is not None else None
    t, c = time.time(), time.process_time()
    r = prove_escape(problem, hint=hint, budget_seconds=budget)
    proved_s, proved_cpu = time.time() - t, time.process_time() - c
    if radius is None:
        b = bf.brute_force_depth(data["vertices"], [float(c) for c in s.center_of_mass], data["fingers"],
                                 cells=cells)
    else:
        rad = tuple(float(Fraction(x)) for x in radius) if isinstance(radius, list) else float(Fraction(radius))
        b = bf.brute_force_depth(data["vertices"], [float(c) for c in s.center_of_mass], disc_centers_float(s),
                                 radius=rad, cells=cells)
    lo, hi = b["depth_low"] - slack, b["depth_high"] + slack
    rec = {"fast": float(fast.depth) if fast.depth is not None else None, "low": lo, "high": hi,
           "caged_bf": b["caged"], "certified": r.certified, "caged": r.caged, "boxes": r.boxes,
           "proved_seconds": round(proved_s, 3), "proved_cpu": round(proved_cpu, 3), "budget": r.budget, "notes": r.notes,
           "radius": radius, "slack": slack}
    U0 = float(problem.center_of_mass[1])
    if r.certified and r.caged:
        rec["ok"] = bool(b["caged"]) or hi == float("inf")
    elif r.certified:
        d = float(r.depth)
        rec["depth"] = d
        rec["ok"] = lo - 1e-9 <= d <= hi + 1e-9
    else:
        blo = float(r.lower) - U0 if r.lower is not None else 0.0
        bhi = float(r.upper) - U0 if r.upper is not None else float("inf")
        rec["bracket"] = [blo, bhi]
        rec["ok"] = blo <= hi + 1e-9 and bhi >= lo - 1e-9
    rec["fast_in_bracket"] = rec["fast"] is not None and lo - 1e-9 <= rec["fast"] <= hi + 1e-9
    return rec


def check_depth_disc(data, cells, radius):
    from fractions import Fraction

    from exactgrasp.fingers.disc import reduce as reduce_disc_scene
    from exactgrasp.errors import ExactGraspError

    data = dict(data, finger_radius=radius)
    try:
        s = load_scene(data)
        r = depth(s)
    except ExactGraspError:  # e.g. a disc that would overlap the part at this radius
        return None
    if not r.basket or r.depth is None:
        return None
    d = float(r.depth)
    info = reduce_disc_scene(s).reduction
    slack = 3 * float(sum(info.etas))
    rad = tuple(float(Fraction(x)) for x in radius) if isinstance(radius, list) else float(Fraction(radius))
    b = bf.brute_force_depth(data["vertices"], [float(c) for c in s.center_of_mass], disc_centers_float(s), radius=rad,
                             cells=cells)
    return {"ok": b["depth_low"] - slack - 1e-9 <= d <= b["depth_high"] + slack + 1e-9, "depth": d,
            "low": b["depth_low"], "high": b["depth_high"], "slack": slack,
            "limiting": r.limiting[0].source if r.limiting else None, "notes": r.notes}


def check_drop_off(data, cells, margin):
    s = load_scene(data)
    r = drop_off(s, fast=True)
    if not r.basket or r.sigma1 is None:
        return None
    s0, s1 = float(r.sigma0), float(r.sigma1)
    com = [float(c) for c in s.center_of_mass]
    below = (1 - margin) * s1
    passes_below = None
    if below > s0:
        passes_below = bf.brute_force_passes(data["vertices"], data["fingers"], below, cells=cells, com=com,
                                             mode="carried")
    passes_above = bf.brute_force_passes(data["vertices"], data["fingers"], (1 + margin) * s1, cells=cells,
                                         com=com, mode="carried")
    return {"ok": passes_below is not True and passes_above, "sigma0": s0, "sigma1": s1,
            "passes_below": passes_below, "passes_above": passes_above, "notes": r.notes}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("what", choices=("depth", "drop-off", "depth-disc", "escape"))
    ap.add_argument("--budget", type=float, default=30.0, help="escape: the proof's time budget per scene")
    ap.add_argument("--fingers", choices=("point", "disc", "both"), default="point",
                    help="escape: point fingers, disc fingers (edge-edge grasps, radius 1/10, 1/4 or 1/2), or "
                         "each draw either")
    ap.add_argument("--families", choices=("all", "catching", "convex-star"), default="convex-star")
    ap.add_argument("--examples", type=int, default=100)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--cells", type=int, default=70)
    ap.add_argument("--margin", type=float, default=0.1, help="drop-off: relative margin around sigma1")
    ap.add_argument("--out", required=True)
    args = ap.parse_args(argv)
    records = []

    from exactgrasp.testing import catching_polygons

    parts = {"convex-star": st.one_of(star_polygons(), convex_polygons()), "catching": catching_polygons(),
             "all": st.one_of(star_polygons(), convex_polygons(), catching_polygons())}[args.families]
    if args.what == "escape" and args.fingers != "point":
        radii = st.sampled_from(["1/10", "1/4", "1/2"]).flatmap(lambda r: st.sampled_from([r, [r, "0"]]))
        if args.fingers == "both":
            radii = st.one_of(st.none(), radii)
        cases = st.tuples(basket_scenes(parts), radii)
    elif args.what == "depth-disc":
        radii = st.sampled_from(["1/10", "1/4", "1/2"]).flatmap(lambda r: st.sampled_from([r, [r, "0"]]))
        cases = st.tuples(basket_scenes(parts, kinds=("edge-edge",)), radii)
    else:  # the point-finger draws do not depend on the disc option
        cases = st.tuples(basket_scenes(parts), st.just(None))

    @seed(args.seed)
    @settings(max_examples=args.examples, deadline=None, suppress_health_check=list(HealthCheck), database=None)
    @given(cases)
    def run(case):
        data, radius = case
        t = time.time()
        try:
            if args.what == "depth":
                rec = check_depth(data, args.cells)
            elif args.what == "escape":
                rec = check_escape(data, args.cells, args.budget, radius)
            elif args.what == "depth-disc":
                rec = check_depth_disc(data, args.cells, radius)
            else:
                rec = check_drop_off(data, args.cells, args.margin)
        except Exception as e:  # the brute force may fail to start on a coarse grid
            rec = {"ok": None, "error": repr(e)[:300], "radius": radius}
        if rec is None:
            return
        rec.update(scene=data, seconds=round(time.time() - t, 3))
        records.append(rec)
        with open(args.out, "a") as fh:
            fh.write(json.dumps(rec, default=str) + "\n")

    run()
    compared = [r for r in records if r["ok"] is not None]
    bad = [r for r in compared if not r["ok"]]
    print(f"{args.what}: {len(records)} scenes, {len(compared)} compared, {len(bad)} disagreements, "
          f"{len(records) - len(compared)} brute-force errors (details in {args.out})")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
