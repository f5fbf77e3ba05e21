"""``exactgrasp layout``: every two-finger equilibrium stance at the scene's pose."""
from __future__ import annotations

from ._common import (add_json_option, add_mode_options, add_scene_argument, add_snap_option, load_scene_for,
                      mode_fields, print_json, print_notes, where, with_header)

NAME = "layout"
HELP = "every two-finger equilibrium stance at the scene's pose"
EXAMPLE = """examples:
  exactgrasp layout examples/diamond.json
  exactgrasp layout examples/cup.json --json > cup-layout.json"""


def add_arguments(c) -> None:
    add_scene_argument(c)
    add_snap_option(c)
    add_json_option(c)
    add_mode_options(c)


def cmd_layout(args) -> int:
    from ..api import grasp_status, layout, problem_of
    from ..io.jsonout import Encoder
    from ..io.report import grasp_json, layout_json

    loaded = load_scene_for(args)
    scene = problem_of(loaded)
    L = layout(scene, mode=args.mode)
    g = None
    if scene.fingers is not None:
        g = grasp_json(grasp_status(scene, mode=args.mode))
        g["pieces"] = L.pieces_holding(*scene.fingers)
    if args.json:
        enc = Encoder()
        out = layout_json(L, g, enc)  # the stances are made while they are written
        mode_fields(out, args, L)
        out["notes"] = list(loaded.notes)
        print_json(with_header(out), enc)
        return 0
    out = layout_json(L, g, lazy=True)
    mode_fields(out, args, L)
    print(f"layout of {args.scene}: {len(L.pieces)} stance pieces "
          + ", ".join(f"{v} {k}" for k, v in sorted(out["counts"].items())))
    for p in out["stances"]:
        a, b = p["from"], p["to"]
        feats = " / ".join(f"{k} {i}" for k, i in p["features"])
        span = f"{where(a['finger1'])} .. {where(b['finger1'])}  x  {where(a['finger2'])} .. {where(b['finger2'])}"
        print(f"  {p['kind']:<14} {feats:<22} {p['stability']:<10} {span}")
    if g is not None:
        held = f" (stance piece {', '.join(map(str, g['pieces']))})" if g["pieces"] else ""
        print(f"grasp: {g['reason']}{held}")
    print_notes(loaded.notes)
    return 0


run = cmd_layout
