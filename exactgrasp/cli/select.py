"""``exactgrasp select``: the deepest basket grasps subject to a drop-off margin."""
from __future__ import annotations

from ._common import add_json_option, add_mode_options, mode_fields, print_json, proof_options, with_header

NAME = "select"
HELP = "the deepest basket grasps found (exact, certified) subject to sigma1 - sigma >= M"
EXAMPLE = """examples:
  exactgrasp select examples/hexagon.json --top 3 --fast
  exactgrasp select examples/cup.json --margin 1/2 --json"""


def add_arguments(c) -> None:
    c.add_argument("scene", help="scene JSON (with or without fingers)")
    c.add_argument("--opening", default=None, metavar="A:B", help="only stances with A <= sigma <= B")
    c.add_argument("--margin", default=None, metavar="M", help="required drop-off margin sigma1 - sigma")
    c.add_argument("--rotations", type=int, default=1, metavar="K",
                   help="also try K exact rational rotations of the part (t = tan(theta/2) rational)")
    c.add_argument("--top", type=int, default=5, metavar="N", help="how many grasps (distinct pieces) to certify")
    c.add_argument("--samples", type=int, default=4, help="grid intervals on each refined piece")
    c.add_argument("--tolerance", default="1/16", help="refinement spacing, a fraction of each piece")
    c.add_argument("--workers", type=int, default=None, metavar="N",
                   help="processes for the independent engine calls (search, drop-offs, and the proofs side by "
                        "side); default: one per CPU, at most --top (1 runs everything in this process)")
    add_json_option(c)
    c.add_argument("--fast", action="store_true", help="skip the proofs: report the contour search's values (not certified bounds)")
    c.add_argument("--proof-seconds", type=float, default=None, metavar="S",
                   help="budget of all the proofs of the call, shared in ranking order (default: what the "
                        "search leaves of --seconds)")
    c.add_argument("--seconds", type=float, default=None, metavar="T",
                   help="time box of the call: the proofs get what the search leaves of it (default 10)")
    c.add_argument("--max-boxes", type=int, default=None, metavar="N", help="box budget of each proof")
    add_mode_options(c)


def default_workers(top: int) -> int:
    """The command's default pool: one process per CPU, at most ``top``
    (the proofs run one per process; ``batch`` defaults to one per CPU the same way).  The
    API's default stays one process: a library call does not start processes unasked.

    Examples
    --------
    >>> 1 <= default_workers(5) <= 5, default_workers(1)
    (True, 1)
    """
    import os

    return max(1, min(os.cpu_count() or 1, top))


def cmd_select(args) -> int:
    from ..io.planning import select_json
    from ..planning import select
    from .place import fmt_grasp

    kw = proof_options(args, follow_command_budget=False)
    if args.seconds is not None:
        kw["seconds"] = args.seconds
    workers = args.workers if args.workers is not None else default_workers(args.top)
    r = select(args.scene, opening=args.opening, margin=args.margin, rotations=args.rotations, top=args.top,
               samples=args.samples, tolerance=args.tolerance, mode=args.mode, prove=not args.fast,
               workers=workers, **kw)
    out = select_json(r)
    mode_fields(out, args)
    if args.json:
        print_json(with_header(out))
        return 0
    print(f"select {args.scene}: {len(r.grasps)} grasps, {r.certified} with a proved depth "
          f"({len(r.candidates)} candidates, {r.seconds:.1f} s)")
    for i, g in enumerate(r.grasps, 1):
        print(f"  {i}. " + fmt_grasp(g))
    print(f"search: {r.search}")
    for n in r.notes:
        print(f"note: {n}")
    return 0


run = cmd_select
