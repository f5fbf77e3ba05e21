"""``exactgrasp plot``: figures like the paper's."""
from __future__ import annotations

from ._common import add_scene_argument, load_input


NAME = "plot"
HELP = "draw contact space and the part like the paper's figures"

#: Figures are drawn in doubles: a part whose coordinates lie beyond 2**+-PLOT_EXPONENT is
#: drawn scaled exactly by a power of two (a similarity: the same picture, other axis units).
PLOT_EXPONENT = 300


EXAMPLE = """examples:
  exactgrasp plot layout examples/cup.json -o cup-layout.png
  exactgrasp plot depth examples/cup.json -o cup-depth.png --proved
  exactgrasp plot drop-off examples/hexagon.json -o hexagon-drop-off.png
  exactgrasp plot escape examples/cup.json -o cup-escape.png"""


def add_arguments(c) -> None:
    c.add_argument("what", choices=["layout", "depth", "drop-off", "select", "escape"],
                   help="layout: every equilibrium stance (Figs. 2, 3); depth: the sigma0-contour and the "
                        "stances of Theorem 1 (Figs. 4-10); drop-off: the flooded region and the saddle (Figs. 11, 12); "
                        "select: the grasp selection (exactgrasp select); escape: the part along the certified escape "
                        "path with the height on the way (runs the proof)")
    add_scene_argument(c)
    c.add_argument("-o", "--output", required=True, metavar="FILE.png",
                   help="the image to write (PNG; .svg and .pdf by their extension)")
    c.add_argument("--proved", action="store_true",
                   help="depth: also run the proof of the escape and mark its critical point and bracket "
                        "(seconds per part; the contour picture itself needs only the fast search)")


def cmd_plot(args) -> int:
    from ..plots import plot_depth, plot_drop_off, plot_layout

    scene = load_input(args)
    scene, k = _drawable(scene)
    from ..plots.escape import plot_escape
    from ..plots.planning import plot_select

    fn = {"layout": plot_layout, "depth": plot_depth, "drop-off": plot_drop_off, "select": plot_select,
          "escape": plot_escape}[args.what]
    result = None
    if args.what in ("depth", "escape") and (args.proved or args.what == "escape"):
        from ..api import depth

        result = depth(scene)
    path = fn(scene, args.output) if args.what == "select" else fn(scene, args.output, result)
    print(f"wrote {path}")
    if args.what != "layout" and scene.fingers is not None:
        from ..api import grasp_status

        g = grasp_status(scene)
        if not g.basket:
            print(f"note: not a basket grasp ({g.reason}): the figure shows the part, its fingers and the reason")
    for note in scene.notes:
        print(f"note: {note}")
    if k:
        print(f"note: the part is drawn scaled by 2**{-k} (its coordinates are beyond what doubles can draw)")
    return 0


def _drawable(scene):
    """``(scene, k)``: the scene scaled exactly by ``2**-k`` into the range of doubles (``k = 0``:
    unchanged).  Radii and the disc tolerance scale with it; edge parameters do not change."""
    from ..numbers import Rational, parse_rational, rational_to_text
    from ..numbers.doubles import scale_exponent
    from ..scene import load_scene

    k = scale_exponent(c for p in scene.polygon.vertices for c in p)
    if -PLOT_EXPONENT <= k <= PLOT_EXPONENT:
        return scene, 0
    f = Rational(1, 1 << k) if k > 0 else Rational(1 << -k)

    def sc(text):
        return rational_to_text(parse_rational(text) * f)

    m = scene.to_mapping()
    m["vertices"] = [[sc(x), sc(y)] for x, y in m["vertices"]]
    m["center_of_mass"] = [sc(v) for v in m["center_of_mass"]]
    for fin in m.get("fingers", []):
        if "center" in fin:
            fin["center"] = [sc(v) for v in fin["center"]]
    if "finger_radius" in m:
        r = m["finger_radius"]
        m["finger_radius"] = [sc(v) for v in r] if isinstance(r, list) else sc(r)
    if "disc_tolerance" in m:
        m["disc_tolerance"] = sc(m["disc_tolerance"])
    return load_scene(m), k


run = cmd_plot
