"""``exactgrasp place``: every basket grasp of the part at one exact finger opening."""
from __future__ import annotations

from ._common import add_json_option, add_mode_options, mode_fields, print_json, proof_options, with_header

NAME = "place"
HELP = "every basket grasp at finger distance exactly S (or the basket pieces with A <= sigma <= B)"
EXAMPLE = """examples:
  exactgrasp place examples/hexagon.json --opening 2 --fast
  exactgrasp place examples/cup.json --opening 5:7 --json"""


def add_arguments(c) -> None:
    c.add_argument("scene", help="scene JSON (with or without fingers)")
    c.add_argument("--opening", required=True, metavar="S|A:B", help="the finger distance S, or a range A:B")
    add_json_option(c)
    c.add_argument("--fast", action="store_true", help="skip the proofs: report the contour search's value of each depth (not a certified bound) "
                        "and its certified escape route (an upper bound)")
    c.add_argument("--proof-seconds", type=float, default=None, metavar="S", help="budget of each proof")
    c.add_argument("--max-boxes", type=int, default=None, metavar="N", help="box budget of each proof")
    c.add_argument("--seconds", type=float, default=None, metavar="S",
                   help="time box of the call: proofs run deepest first (by the contour search's value) until it is "
                        "spent, the rest report their certified bounds (default: none, every grasp proved)")
    c.add_argument("--progress", dest="progress", action="store_true", default=None,
                   help="show a progress bar of the grasps on stderr (default: when stderr is a terminal)")
    c.add_argument("--no-progress", dest="progress", action="store_false", help="never show the progress bar")
    add_mode_options(c)


def fmt_grasp(g) -> str:
    from ..planning._grasp import short

    feats = " / ".join(f"{k} {i}" for k, i in g.features)
    (e1, u1), (e2, u2) = g.contacts
    if g.depth is not None:
        d = f"depth {short(g.depth, 8)} (proved)"
    elif str(g.depth_status) == "caged":
        d = "caged (proved)"
    elif str(g.depth_status) == "bracket":
        d = f"depth in [{short(g.depth_bracket[0], 8)}, {short(g.depth_bracket[1], 8)}] (certified bounds, not proved)"
    elif str(g.depth_status) == "lower-bound":
        d = f"depth >= {short(g.certified_depth, 8)} (certified lower bound only)"
    elif str(g.depth_status) == "upper-bound":
        d = f"depth <= {short(g.depth_bracket[1], 8)} (certified upper bound only, not proved)"
    elif str(g.depth_status) == "not-proved":
        d = "depth not proved (no certified bound)"
    else:
        d = "depth not determined"
    m = f"sigma1 {short(g.sigma1, 8)}, margin {short(g.margin, 8)}" if g.sigma1 is not None else "no drop-off"
    rot = "" if g.rotation == 0 else f" [rotation t = {g.rotation}]"
    if not g.exact_rational and g.evaluated_distance is not None:
        rot += f" [numbers at the rational stance {short(g.evaluated_distance, 2)} away]"
    return (f"piece {g.piece:<4} {feats:<20} e{e1}@{short(u1, 8)} e{e2}@{short(u2, 8)}  sigma {short(g.sigma, 8)}  "
            f"{d}  (fast {short(g.fast_depth, 8)})  {m}{rot}")


def cmd_place(args) -> int:
    from ..io.planning import place_json
    from ..planning import place
    from ..planning._grasp import short

    import sys

    kw = proof_options(args, follow_command_budget=False)
    show = sys.stderr.isatty() if args.progress is None else args.progress
    bar = None

    def progress(done: int, total: int) -> None:
        nonlocal bar
        if bar is None:
            import tqdm

            bar = tqdm.tqdm(total=total, unit="grasp", file=sys.stderr, dynamic_ncols=True, desc="proving")
        bar.update(done - bar.n)

    try:
        r = place(args.scene, args.opening, mode=args.mode, prove=not args.fast, seconds=args.seconds,
                  progress=progress if show and not args.fast else None, **kw)
    finally:
        if bar is not None:
            bar.close()
    out = place_json(r)
    mode_fields(out, args)
    if args.json:
        print_json(with_header(out))
        return 0
    a, b = r.opening
    if a == b:
        print(f"place {args.scene} at opening {a}: {len(r.grasps)} basket grasps ({r.basket_pieces} basket pieces)")
        for g in r.grasps:
            print("  " + fmt_grasp(g))
            for n in g.notes:
                print(f"    note: {n}")
    else:
        print(f"place {args.scene} at openings [{a}, {b}]: {len(r.pieces)} basket piece parts")
        for p in r.pieces:
            feats = " / ".join(f"{k} {i}" for k, i in p.features)
            print(f"  piece {p.piece:<4} {feats:<20} t {short(p.t_from, 8)} .. {short(p.t_to, 8)}  "
                  f"sigma^2 {short(p.sigma2_from, 8)} .. {short(p.sigma2_to, 8)}")
    for n in r.notes:
        print(f"note: {n}")
    return 0


run = cmd_place
