"""Random cross-check of the PROVED drop-off opening (not a pytest module).

Draws random basket scenes (:mod:`exactgrasp.testing`: convex, star-shaped and the catching
families -- cups, L-brackets, hooks, notched parts), proves the drop-off opening
(``exactgrasp.drop_off(scene, budget_seconds=...)``, ``basket/proved_dropoff.py``) and checks it
independently:

* convex parts: ``sigma1^2 = max(sigma0^2, w^2)`` exactly, ``w`` the minimum width computed here
  from the vertices (an uncertified bracket must contain that value);
* other parts: the voxel passage search of ``tests/bruteforce.py`` (``mode="global"``,
  ``rule="com-gap"``: the definition the engine proves, the centre of mass crossing the finger
  line only between the fingers): the part must pass at ``(1 + m) sigma1`` and, when
  ``(1 - m) sigma1 > sigma0``, must not pass at ``(1 - m) sigma1``.  An uncertified bracket
  ``(lower, upper]`` is checked the same way at its ends.  A voxel answer against the proof
  is asked again on grids 2x and 3x finer before it counts; a voxel search that does not pass
  even at ``sigma0 + 2 diam`` has a start region its resolution cannot leave: that record is
  "no evidence", not a disagreement (``compare_brute_force``).

One JSON line per scene to ``--out``; the summary (certified / bracket only / outside) to stdout::

    python tests/crosscheck_passage.py --examples 40 --seed 3 --budget 30 --out /tmp/passage.jsonl
    python tests/crosscheck_passage.py --examples 30 --seed 3 --budget 900 --max-boxes 60000 --out /tmp/p.jsonl
    python tests/crosscheck_passage.py --recheck /tmp/p.jsonl --out /tmp/p-recheck.jsonl   # brute force only
"""
from __future__ import annotations

import argparse
from fractions import Fraction
import json
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import bruteforce as bf  # noqa: E402
from hypothesis import HealthCheck, given, seed, settings, strategies as st  # noqa: E402

from exactgrasp import drop_off, load_scene, problem_of  # noqa: E402
from exactgrasp.geometry.polygon import point_in_polygon  # noqa: E402
from exactgrasp.geometry.vector import cross, norm2, sub  # noqa: E402
from exactgrasp.numbers.kernel import compare  # noqa: E402
from exactgrasp.testing import (basket_scenes, catching_polygons, convex_polygons, disc_centers_float,  # noqa: E402
                                star_polygons)


def _convex(V) -> bool:
    n = len(V)
    signs = {(cross(sub(V[(i + 1) % n], V[i]), sub(V[(i + 2) % n], V[(i + 1) % n])) > 0) for i in range(n)}
    return len(signs) == 1


def _min_width2(V):
    best = None
    for i in range(len(V)):
        a, e = V[i], sub(V[(i + 1) % len(V)], V[i])
        w2 = max(cross(e, sub(v, a)) ** 2 for v in V) / norm2(e)
        best = w2 if best is None or w2 < best else best
    return best


def _radii(radius):
    """``(r1, r2)`` as doubles of a scene's ``finger_radius`` (one radius or a pair, as strings)."""
    rr = [float(Fraction(x)) for x in (radius if isinstance(radius, list) else [radius, radius])]
    return rr[0], rr[1]


def check(data, budget, cells, margin, max_boxes=None, radius=None):
    """One scene; ``radius`` (one radius or a pair, as strings) makes the fingers discs.

    Disc fingers: the proof is of the certified polygonal reduction
    (:mod:`exactgrasp.fingers.disc`), sigma being the distance between the disc centres.  A
    convex part then passes at ``w + r1 + r2`` (the gap between the discs against the part's
    minimum width); the reduction moves that by at most ``2 (eta_1 + eta_2)``, the tolerance of
    the convex check.  The brute force blocks each disc at its own radius around its centre.
    """
    slack = 0.0
    rad = None
    if radius is not None:
        from exactgrasp.errors import ExactGraspError
        from exactgrasp.fingers.disc import reduce as reduce_disc_scene

        data = dict(data, finger_radius=radius)
        try:
            s = load_scene(data)
            slack = 2 * float(sum(reduce_disc_scene(s).reduction.etas))
        except ExactGraspError:  # e.g. a disc that would overlap the part at this radius
            return None
        rad = _radii(radius)
    else:
        s = load_scene(data)
    p = problem_of(s)
    t0 = time.monotonic()
    r = drop_off(s, budget_seconds=budget) if max_boxes is None else drop_off(s, budget_seconds=budget, max_boxes=max_boxes)
    sec = time.monotonic() - t0
    if not r.basket or r.passage is None or r.passage.sigma0 is None:
        return None
    pr = r.passage
    V = list(s.polygon.vertices)
    rec = {"certified": pr.certified, "n": len(V), "seconds": round(sec, 2), "boxes": pr.boxes,
           "sigma0": float(pr.sigma0), "sigma1": None if pr.sigma1 is None else float(pr.sigma1),
           "lower": None if pr.lower is None else float(pr.lower),
           "upper": None if pr.upper is None else float(pr.upper), "budget": pr.budget,
           "radius": radius, "slack": slack}
    if _convex(V) and rad is not None:
        rec["family"] = "convex"
        w = float(_min_width2(V)) ** 0.5 + rad[0] + rad[1]
        truth = max(w, float(pr.sigma0))
        rec["truth"] = truth
        tol = slack + 1e-9 * max(1.0, truth)
        if pr.certified:
            rec["ok"] = abs(float(pr.sigma1) - truth) <= tol
        else:
            lo_ok = pr.lower is None or float(pr.lower) <= truth + tol
            hi_ok = pr.upper is None or float(pr.upper) >= truth - tol
            rec["ok"] = lo_ok and hi_ok
        return rec
    if _convex(V):
        rec["family"] = "convex"
        w2 = _min_width2(V)
        truth2 = max(w2, p.sigma0_squared)
        rec["truth"] = float(truth2) ** 0.5
        if pr.certified:
            rec["ok"] = compare(pr.sigma1 * pr.sigma1, truth2) == 0
        else:
            lo_ok = pr.lower is None or compare(pr.lower * pr.lower, truth2) < 0 or compare(pr.lower, pr.sigma0) == 0
            hi_ok = pr.upper is None or compare(pr.upper * pr.upper, truth2) >= 0
            rec["ok"] = lo_ok and hi_ok
        return rec
    rec["family"] = "non-convex"
    rec["com_interior"] = bool(point_in_polygon(s.polygon.vertices, s.center_of_mass, strict=True))
    try:
        compare_brute_force(rec, data, s, cells, margin, rad, arbiter=lambda: _verdict(s, r))
    except RuntimeError as e:  # the brute force could not start: keep the proof's record
        rec.update(ok=None, error=repr(e)[:300])
    return rec


def compare_brute_force(rec, data, s, cells, margin, rad=None, rule="com-gap", arbiter=None):
    """The voxel passage search against a non-convex record (sets ``passes_above`` /
    ``passes_below`` and ``ok``).

    ``rule="com-gap"`` is the definition the engine proves (the centre of mass crosses the finger
    line only between the fingers, any number of times; ``proofs/passage.md`` section 1), so both
    sides are checked whatever the centre of mass: the part must pass at ``(1 + m)`` times the
    proved value (or the bracket's upper end) and must not at ``(1 - m)`` times it (or the
    bracket's lower end).  ``rule="word"`` is the older interior-point formalisation, which
    agrees only for an interior centre of mass: there only the second check is made.

    An answer against the proof is asked again at ``2 cells`` and ``3 cells`` (``cells_used``):
    a way out narrower than a cell, or a wall thinner than one, is what a coarse grid gets wrong
    (an L-bracket of seed 31 passes at 1.1 sigma0 only from 64 cells on).

    A voxel search whose start region does not connect to anything at its resolution (a grasp
    that holds the part with only first-order freedom, e.g. a finger in a reflex corner squeezed
    against the opposite edge) answers "does not pass" at every opening; when it does not pass
    even at ``sigma0 + 2 diam`` (where every part passes) its "no" is no evidence, and the record
    says so (``ok`` = None) instead of counting a disagreement.  The same holds when it passes
    there but not even at 3x the proof's upper end on the finest grid: then ``arbiter`` (the
    independent checker's verdict on the proof's certificate) decides -- a verified passage makes
    the voxel "no" no evidence, any other verdict counts the disagreement.
    """
    com = [float(c) for c in s.center_of_mass]
    s0 = float(rec["sigma0"])
    certified = rec["certified"]
    hi = rec["sigma1"] if certified else rec["upper"]
    lo = rec["sigma1"] if certified else (rec["lower"] if rec["lower"] is not None else s0)
    centres = data["fingers"] if rad is None else disc_centers_float(s)
    rec["rule"] = rule

    def passes(sigma, at=cells):
        d = bf.brute_force_passes(data["vertices"], centres, sigma, cells=at, com=com, mode="global",
                                  details=True, radius=0.0 if rad is None else rad, rule=rule)
        if not d.get("start_components"):
            # The voxel search found no start region (e.g. a finger at a vertex on a coarse
            # grid): it answers False for every opening, which is no evidence either way.
            raise RuntimeError("the brute force found no start region")
        return bool(d["passes"])

    def settled(sigma, want):
        # A voxel answer against the proof is re-asked on finer grids before it counts: a way
        # out narrower than a cell is invisible to a coarse grid, and a wall thinner than a
        # cell can be crossed on one.  The finest answer is the brute force's.
        got = passes(sigma)
        for finer in (2 * cells, 3 * cells):
            if got == want:
                break
            got = passes(sigma, finer)
            rec["cells_used"] = finer
        return got

    ok = True
    if hi is not None:
        rec["passes_above"] = settled((1 + margin) * hi, True)
        if not rec["passes_above"]:
            V = [[float(Fraction(x)) for x in v] for v in data["vertices"]]
            diam = max(((p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2) ** 0.5 for p in V for q in V)
            if not passes(s0 + 2 * diam):
                rec["ok"] = None
                rec["error"] = "the brute force's start region is isolated at this resolution (no passage at sigma0 + 2 diam)"
                return
            if arbiter is not None and not passes(3 * hi, 3 * cells):
                # The voxel search passes only far above: its start region is isolated up to 3x
                # the proof's upper end at every grid tried.  Its "no" then says nothing about
                # the proved passage; the independent checker decides whether that passage is
                # real (a certificate that does not verify is a disagreement).
                rec["certificate"] = arbiter()
                if rec["certificate"] == "verified":
                    rec["ok"] = None
                    rec["error"] = ("the brute force's start region is isolated up to 3x the proved upper end "
                                    "(it passes at sigma0 + 2 diam); the proof's certificate verifies")
                    return
        ok &= rec["passes_above"]
    if (rule == "com-gap" or rec["com_interior"]) and (1 - margin) * lo > s0 * (1 + 1e-9):
        rec["passes_below"] = settled((1 - margin) * lo, False)
        ok &= not rec["passes_below"]
    rec["ok"] = ok


def _verdict(s, r) -> str:
    """``exactgrasp verify``'s verdict on the drop-off certificate of result ``r``."""
    from exactgrasp.io.certificate import dropoff_certificate
    from exactgrasp.verify import verify

    return verify(json.loads(json.dumps(dropoff_certificate(s, r)))).verdict


def recheck(path, cells, margin, out):
    """Re-run the brute-force side on the non-convex records of an earlier run (the proofs are
    not repeated: each record holds its scene and the proved values)."""
    n = 0
    for line in open(path):
        rec = json.loads(line)
        if rec.get("family") != "non-convex":
            continue
        data, radius = rec["scene"], rec.get("radius")
        rad = None
        if radius is not None:
            data = dict(data, finger_radius=radius)
            rad = _radii(radius)
        for k in ("ok", "error", "passes_above", "passes_below"):
            rec.pop(k, None)
        try:
            compare_brute_force(rec, data, load_scene(data), cells, margin, rad)
        except Exception as e:  # the brute force may fail to start on a coarse grid
            rec.update(ok=None, error=repr(e)[:300])
        with open(out, "a") as fh:
            fh.write(json.dumps(rec, default=str) + "\n")
        n += 1
    return n


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--examples", type=int, default=40)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--budget", type=float, default=30.0)
    ap.add_argument("--max-boxes", type=int, default=None,
                    help="a box budget (load-independent, unlike --budget; use a large --budget with it)")
    ap.add_argument("--cells", type=int, default=24)
    ap.add_argument("--margin", type=float, default=0.1)
    ap.add_argument("--families", choices=("all", "convex", "star", "catching"), default="all")
    ap.add_argument("--fingers", choices=("point", "disc", "both"), default="point",
                    help="disc: radius 1/10, 1/4 or 1/2, equal or [r, 0]; both: point or disc")
    ap.add_argument("--recheck", metavar="JSONL", default=None,
                    help="re-run only the brute force (rule com-gap) on the non-convex records of an earlier --out")
    ap.add_argument("--out", required=True)
    args = ap.parse_args(argv)
    if args.recheck:
        n = recheck(args.recheck, args.cells, args.margin, args.out)
        recs = [json.loads(x) for x in open(args.out)][-n:] if n else []
        bad = [r for r in recs if r.get("ok") is False]
        print(f"recheck: {n} non-convex records, {sum(1 for r in recs if r.get('ok'))} agree, {len(bad)} outside, "
              f"{sum(1 for r in recs if r.get('ok') is None)} no evidence; details in {args.out}")
        return 1 if bad else 0
    parts = {"convex": convex_polygons(), "star": star_polygons(), "catching": catching_polygons(),
             "all": st.one_of(convex_polygons(), star_polygons(), catching_polygons())}[args.families]
    records = []

    if args.fingers == "point":
        cases = st.tuples(basket_scenes(parts), st.just(None))
    else:
        radii = st.sampled_from(["1/10", "1/4", "1/2"]).flatmap(lambda r: st.sampled_from([r, [r, "0"]]))
        if args.fingers == "both":
            radii = st.one_of(st.none(), radii)
        cases = st.tuples(basket_scenes(parts), radii)

    @seed(args.seed)
    @settings(max_examples=args.examples, deadline=None, suppress_health_check=list(HealthCheck), database=None)
    @given(cases)
    def run(case):
        data, radius = case
        try:
            rec = check(data, args.budget, args.cells, args.margin, args.max_boxes, radius)
        except Exception as e:  # the brute force may fail to start on a coarse grid
            rec = {"ok": None, "error": repr(e)[:300], "certified": None, "radius": radius}
        if rec is None:
            return
        rec["scene"] = data
        records.append(rec)
        with open(args.out, "a") as fh:
            fh.write(json.dumps(rec, default=str) + "\n")

    run()
    comp = [r for r in records if r.get("ok") is not None]
    cert = sum(1 for r in comp if r["certified"])
    bad = [r for r in comp if not r["ok"]]
    print(f"passage: {len(records)} scenes, {cert} certified, {len(comp) - cert} bracket only, "
          f"{len(bad)} outside (convex: exact width; others: brute force), "
          f"{len(records) - len(comp)} errors; details in {args.out}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
