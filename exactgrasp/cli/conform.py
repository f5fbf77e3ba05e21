"""``exactgrasp conform``: run another implementation on a suite and compare with the exact answers."""
from __future__ import annotations

NAME = "conform"
HELP = "check another grasp planner against exactgrasp's exact answers on a conformance suite"
EXAMPLE = """examples:
  exactgrasp conform --run "python my_planner.py" --suite basic"""


def add_arguments(c) -> None:
    c.add_argument("--run", required=True, metavar="CMD",
                   help="the other implementation's command: {scene} is the scene file, {out} the file it writes "
                        "its JSON answer to (without {out}: standard output), {id} the scene's id")
    c.add_argument("--suite", default="basic", metavar="NAME|DIR",
                   help="basic, degenerate, non-convex (bundled, versioned: NAME/VERSION pins one), random-N, "
                        "or a directory of scene files (default %(default)s)")
    c.add_argument("--seed", type=int, default=0, help="first hypothesis seed of random-N (default %(default)s)")
    c.add_argument("--tolerance", default="1e-6", metavar="T",
                   help="a number is right within T (absolute below 1, relative above) or when its stated "
                        "interval holds the exact value (default %(default)s)")
    c.add_argument("--field", action="append", default=[], metavar="NAME=PATH",
                   help="where a quantity is in the command's output (dotted path, * over a list, a|b "
                        "alternatives); or a preset: 'exactgrasp' (depth --json --drop-off). Repeatable")
    c.add_argument("--timeout", type=float, default=60.0, metavar="S", help="seconds per run (default %(default)s)")
    c.add_argument("--jobs", "-j", type=int, default=1, metavar="N", help="runs at a time (default %(default)s)")
    c.add_argument("--exact-seconds", type=float, default=None, metavar="S",
                   help="proof budget of the exact side for suites without cached answers (random-N, a directory)")
    c.add_argument("--out", default=None, metavar="DIR",
                   help="write the worst cases (scene, output, comparison) here for reproduction "
                        "(default: a new directory under the system's temporary directory)")
    c.add_argument("--worst", type=int, default=5, metavar="K", help="how many worst cases to show and write")
    c.add_argument("--json", action="store_true", help="the full report as JSON")


def cmd_conform(args) -> int:
    from ..conform.runner import format_table, run_conformance, write_worst
    from ..conform.schema import parse_fields
    from ..conform.suites import load_suite, solve_missing
    from ..errors import InvalidOptionError
    from ..numbers import parse_rational
    from ._common import print_json

    try:
        tol = parse_rational(args.tolerance)
    except ValueError as exc:
        raise InvalidOptionError(f"--tolerance: {exc}", field="--tolerance") from None
    if tol < 0:
        raise InvalidOptionError("--tolerance must be >= 0", field="--tolerance")
    if args.timeout <= 0 or args.jobs < 1:
        raise InvalidOptionError("--timeout must be > 0 and --jobs >= 1", field="--timeout")
    fields = parse_fields(args.field)
    suite = solve_missing(load_suite(args.suite, seed=args.seed), jobs=args.jobs, budget_seconds=args.exact_seconds)
    rep = run_conformance(suite, args.run, tolerance=tol, fields=fields, timeout=args.timeout, jobs=args.jobs)
    # the worst cases go to --out, or to a new temporary directory when something disagrees
    write_worst(rep, args.out, args.worst)
    if args.json:
        print_json(rep.to_json(args.worst))
    else:
        print(format_table(rep, args.worst))
    return 1 if rep.disagreements else 0


run = cmd_conform
