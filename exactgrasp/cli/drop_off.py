"""``exactgrasp drop-off``: the critical finger opening and the safety margin."""
from __future__ import annotations

from ._common import (add_mode_options, add_scene_argument, add_snap_option, dropoff_human, load_scene_for,
                      mode_fields, print_json, reduction_human)

NAME = "drop-off"
HELP = "critical finger opening sigma1 and safety margin sigma1 - sigma0"


def add_arguments(c) -> None:
    add_scene_argument(c)
    add_snap_option(c)
    c.add_argument("--json", action="store_true")
    add_mode_options(c)


def cmd_drop_off(args) -> int:
    from ..api import drop_off, problem_of
    from ..io.report import dropoff_json

    scene = problem_of(load_scene_for(args))
    res = drop_off(scene, mode=args.mode)
    out = dropoff_json(res)
    mode_fields(out, args, res)
    if args.json:
        print_json(out)
        return 0
    print(f"drop-off of {args.scene}: sigma0 = {out.get('sigma0', {}).get('decimal', '?')}")
    dropoff_human(out)
    reduction_human(out)
    return 0


run = cmd_drop_off
