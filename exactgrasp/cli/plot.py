"""``exactgrasp plot``: figures like the paper's."""
from __future__ import annotations



NAME = "plot"
HELP = "draw contact space and the part like the paper's figures"


def add_arguments(c) -> None:
    c.add_argument("what", choices=["layout", "depth", "drop-off", "select"])
    c.add_argument("scene")
    c.add_argument("-o", "--output", required=True, metavar="FILE.png")


def cmd_plot(args) -> int:
    from ..plots import plot_depth, plot_drop_off, plot_layout
    from ..scene import load_scene

    scene = load_scene(args.scene)
    from ..plots.planning import plot_select

    fn = {"layout": plot_layout, "depth": plot_depth, "drop-off": plot_drop_off, "select": plot_select}[args.what]
    path = fn(scene, args.output)
    print(f"wrote {path}")
    return 0


run = cmd_plot
