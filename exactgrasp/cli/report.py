"""``exactgrasp report``: one self-contained HTML certification page for a part."""
from __future__ import annotations

import io
import shlex
import sys

from ._common import add_mode_options, add_scene_argument, load_input

NAME = "report"
HELP = "write a self-contained HTML certification page: verdict, depth, drop-off, escape proof, figures"
EXAMPLE = """examples:
  exactgrasp report examples/cup.json -o cup.html            # the proved depth (seconds)
  exactgrasp report examples/hexagon.json -o hexagon.html --fast --no-figures"""


def add_arguments(c) -> None:
    add_scene_argument(c)
    c.add_argument("-o", "--output", required=True, metavar="PART.html", help="the page to write")
    c.add_argument("--fast", action="store_true",
                   help="depth by the contour search alone (no proof of the escape; the page says so)")
    c.add_argument("--no-figures", dest="figures", action="store_false",
                   help="leave the figures out (they need matplotlib, the extra 'plot')")
    add_mode_options(c)


def _figures(problem, L, D, F):
    """The figures as PNG bytes (the contour picture needs only the fast search's result; the
    escape path is drawn when the depth carries a proof with a certified path)."""
    from ..plots import plot_depth, plot_drop_off, plot_escape, plot_layout

    esc = getattr(D, "escape", None) if D is not None else None
    E = D if esc is not None and esc.certified and not esc.caged and esc.chain else None

    out = []
    for name, fn, res, caption in (
            ("layout", plot_layout, L, "Contact space: every equilibrium stance (green basket, red unstable) "
                                       "and the part with its labelled features (paper Figs. 2, 3)."),
            ("depth", plot_depth, D, "The σ₀-contour from the basket, and the stances of Theorem 1 "
                                     "(paper Figs. 4-10)."),
            ("escape", plot_escape, E, "The certified escape path: the part at poses along it (each "
                                       "collision free: the lift's end and centres of the proved-free boxes), "
                                       "the limiting critical pose, and the height on the way."),
            ("drop-off", plot_drop_off, F, "The flooded basin up to the drop-off saddle, and the part there "
                                           "(paper Figs. 11, 12).")):
        if res is None:
            continue
        buf = io.BytesIO()
        fn(problem, buf, res)
        out.append((name, buf.getvalue(), caption))
    return out


def cmd_report(args) -> int:
    from ..api import depth, drop_off, layout, problem_of
    from ..io.page import report_page

    scene = load_input(args)
    problem = problem_of(scene)
    D = F = None
    if scene.fingers is not None:
        D = depth(problem, mode=args.mode, fast=args.fast)
        if D.basket:
            F = drop_off(problem, mode=args.mode, fast=args.fast)
    L = layout(problem, mode=args.mode) if args.figures else None
    figs = _figures(problem, L, D, F) if args.figures else []
    command = "exactgrasp " + " ".join(shlex.quote(a) for a in (getattr(args, "argv", None) or sys.argv[1:]))
    page = report_page(scene, D, F, figs, command=command, title=scene.name or str(args.scene))
    with open(args.output, "w", encoding="utf-8", newline="\n") as fh:
        fh.write(page)
    print(f"wrote {args.output} ({len(page.encode('utf-8')):,} bytes, {len(figs)} figures)")
    for note in scene.notes:
        print(f"note: {note}")
    return 0


run = cmd_report
