"""``exactgrasp drop-off``: the critical finger opening and the safety margin."""
from __future__ import annotations

from ._common import (add_json_option, add_mode_options, add_scene_argument, add_snap_option, dec, dropoff_human,
                      load_input, load_scene_for, mode_fields, print_json, print_notes, reduction_human,
                      with_header)

NAME = "drop-off"
HELP = "critical finger opening sigma1 and safety margin sigma1 - sigma0"
EXAMPLE = """examples:
  exactgrasp drop-off examples/hexagon.json
  exactgrasp drop-off examples/cup.json --json --stats"""


def add_arguments(c) -> None:
    add_scene_argument(c)
    add_snap_option(c)
    add_json_option(c)
    add_mode_options(c)


def cmd_drop_off(args) -> int:
    from ..api import drop_off, problem_of

    from ..io.report import dropoff_json

    scene = load_scene_for(args)
    res = drop_off(problem_of(scene), mode=args.mode)
    out = dropoff_json(res)
    mode_fields(out, args, res)
    notes = list(scene.notes) + [n for n in out.get("notes", []) if n not in scene.notes]
    if notes:
        out["notes"] = notes
    if args.json:
        print_json(with_header(out))
        return 0
    sigma0 = dec(out.get("sigma0"), "not a basket grasp")
    print(f"drop-off of {args.scene}: sigma0 = {sigma0}")
    dropoff_human(out)
    print_notes(notes)
    reduction_human(out)
    return 0


run = cmd_drop_off
