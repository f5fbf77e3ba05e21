"""``exactgrasp check``: validate a scene and summarise it."""
from __future__ import annotations

from ._common import (add_json_option, add_scene_argument, add_snap_option, dec, load_scene_for,
                      print_json, reduction_human, with_header)

NAME = "check"
HELP = "validate a scene file and summarise it"
EXAMPLE = """examples:
  exactgrasp check examples/cup.json
  exactgrasp check part.dxf --finger 1,0 --finger 3,0 --json"""


def add_arguments(c) -> None:
    add_scene_argument(c)
    add_snap_option(c)
    add_json_option(c)


def cmd_check(args) -> int:
    from ..io.report import scene_summary

    scene = load_scene_for(args)
    out = scene_summary(scene)
    out.update({"snap": args.snap_report} if getattr(args, "snap_report", None) else {})
    if args.json:
        print_json(with_header(out))
        return 0
    print(f"scene: {args.scene}")
    print(f"  vertices: {out['vertices']} ({out['orientation']}, {'convex' if out['convex'] else 'non-convex'})")
    print(f"  area: {out['area']['exact']}   centroid: ({out['centroid'][0]['exact']}, {out['centroid'][1]['exact']})")
    print(f"  centre of mass: ({out['center_of_mass'][0]['exact']}, {out['center_of_mass'][1]['exact']})")
    print(f"  perimeter: {dec(out['perimeter'])}")
    for i, f in enumerate(out.get("fingers", [])):
        where = f"vertex {f['vertex']}" if "vertex" in f else f"edge {f['edge']}"
        print(f"  finger {i + 1}: {where}, u = {f['u']['exact']}, s = {dec(f['s'])}")
    if "sigma0" in out:
        print(f"  sigma0 = sqrt({out['sigma0_squared']['exact']}) = {out['sigma0']['decimal']}")
    reduction_human(out)
    for note in out["notes"]:
        print(f"  note: {note}")
    return 0


run = cmd_check
