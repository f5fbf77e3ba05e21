"""What the commands share: JSON printing, the mode options, the human summaries."""
from __future__ import annotations

import sys
from typing import Any, Dict


def print_json(obj: Any, encoder=None) -> None:
    """``print(json.dumps(obj, indent=2))``, written in chunks (streamed arrays item by item)."""
    from ..io.jsonout import write_json

    write_json(obj, sys.stdout, encoder)


def short(text: str, width: int) -> str:
    """A decimal cut to about ``width`` characters, keeping its exponent (``1.23e-2201``)."""
    if len(text) <= width:
        return text
    mant, sep, exp = text.partition("e")
    return mant[: max(3, width - len(sep + exp))] + sep + exp


def dec(x: Any, why: str = "not determined") -> str:
    """A number of a JSON report as text: its 30-digit decimal; ``—`` and the reason for null.

    A float-mode enclosure (``"exact": null`` with an ``interval``) says so.

    Examples
    --------
    >>> dec({"exact": "1/3", "decimal": "0.333333333333333333333333333333", "float": 0.3333333333333333})
    '0.333333333333333333333333333333'
    >>> dec(None, "not a basket grasp")
    '— (not a basket grasp)'
    """
    if x is None:
        return f"— ({why})"
    if not isinstance(x, dict):
        return str(x)
    if x.get("exact") is None and "interval" in x:
        lo, hi = x["interval"]
        return f"{x['decimal']} (float mode: certified enclosure [{lo}, {hi}])"
    return str(x["decimal"])


def exact_line(x: Any) -> str:
    """The exact text of a report number, or ``—`` with the reason it has none."""
    if x is None:
        return "— (not determined)"
    if x.get("exact") is not None:
        return str(x["exact"])
    if "interval" in x:
        return "— (float mode writes certified enclosures, not exact values: rerun with --mode auto)"
    return f"— ({x.get('reason', 'not exact')})"


def with_header(out: Dict[str, Any]) -> Dict[str, Any]:
    """``out`` behind the keys every ``--json`` report starts with (``format``, ``version``)."""
    from .. import __version__
    from ..io.jsonout import REPORT_FORMAT

    return {"format": REPORT_FORMAT, "version": __version__, **out}


def print_notes(notes, indent: str = "  ") -> None:
    for note in notes:
        print(f"{indent}note: {note}")


def mode_fields(out: Dict[str, Any], args, *results) -> None:
    """Record the number mode (and with ``--stats`` the filter counts) in a JSON report."""
    out["mode"] = args.mode
    out["certain"] = True
    if getattr(args, "snap_report", None):
        out["snap"] = args.snap_report
    stats: Dict[str, int] = {}
    for r in results:
        for k, v in (getattr(r, "filter", None) or {}).items():
            stats[k] = stats.get(k, 0) + v
    out["fell_back"] = stats.get("fallback", 0) > 0
    if getattr(args, "stats", False):
        out["filter"] = stats
        if not args.json:
            kinds = ", ".join(f"{k[len('fallback_'):]} {v}" for k, v in stats.items()
                              if k.startswith("fallback_") and v)
            print(f"mode {args.mode}: {stats.get('certified', 0)} predicates certified by intervals, "
                  f"{stats.get('fallback', 0)} re-decided exactly{f' ({kinds})' if kinds else ''}, "
                  f"{stats.get('uncertain', 0)} uncertain")


def add_mode_options(c) -> None:
    c.add_argument("--mode", choices=["auto", "exact", "float"], default="auto",
                   help="number field: auto (filtered intervals, exact fallback; default), exact, "
                        "or float (intervals only: an undecidable sign reports the result as uncertain)")
    c.add_argument("--stats", action="store_true", help="report how the interval filters decided")


def reduction_human(out: Dict[str, Any]) -> None:
    d = out.get("disc")
    if d:
        lb = f"; depth >= {dec(d['depth_lower_bound'])} (point fingers)" if "depth_lower_bound" in d else ""
        if isinstance(d["radius"], list):  # unequal radii: one polygon per finger
            (r1, r2), (n1, n2), (e1, e2) = d["radius"], d["polygon_vertices"], d["etas"]
            print(f"  disc fingers r1 = {r1}, r2 = {r2}: point fingers on a {n1}-gon and a {n2}-gon approximating "
                  f"B + D_r1 and B + D_r2, eta = {e1}, {e2} (see 'disc' in --json){lb}")
        else:
            print(f"  disc fingers r = {d['radius']}: point fingers on a {d['polygon_vertices']}-gon approximating "
                  f"B + D_r, eta = {d['eta']} (see 'disc' in --json){lb}")


def where(c: Dict[str, Any]) -> str:
    return f"v{c['vertex']}" if "vertex" in c else f"e{c['edge']}@{c['u']['exact']}"


def dropoff_human(out: Dict[str, Any]) -> None:
    if not out["basket"]:
        print(f"not a basket grasp: {out['reason']}")
        return
    pas = out.get("passage")
    if out.get("sigma1") is None:
        if pas is not None:
            up = dec(pas["upper"]) if pas.get("upper") is not None else "none proved"
            print(f"  drop-off opening sigma1 = not proved ({pas.get('budget') or 'see the notes'}): "
                  f"certified bracket ({dec(pas['lower'])}, {up}]")
        else:
            why = "; ".join(out.get("notes", [])) or "no drop-off opening"
            print(f"  drop-off opening sigma1 = {dec(None, why)}")
    else:
        lemma = pas is not None and pas.get("method") == "convex-lemma"
        how = (" (proved by the convex lemma: sigma1 = max(sigma0, minimum width), with disc fingers of unequal radii "
               "the fingers' grown polygons' mixed width, proofs/passage.md sections 9 and 9.1; "
               "--certificate writes it for verify)" if lemma else
               " (proved by the passage search; --certificate writes its evidence for verify)" if pas is not None
               else " (water filling)")
        print(f"  drop-off opening sigma1 = {dec(out['sigma1'])}{how}")
        print(f"  safety margin sigma1 - sigma0 = {dec(out['margin'])}")
    if pas is not None:
        if pas.get("method") == "convex-lemma":
            print(f"  passage proof: certified {pas['certified']} by the convex lemma (no boxes), {pas['seconds']} s")
        else:
            print(f"  passage proof: certified {pas['certified']}, {pas['boxes']} boxes, {pas['seconds']} s")
        if out.get("paper_sigma1") is not None:
            print(f"  water filling (paper section V) = {dec(out['paper_sigma1'])}")
    if out.get("sigma1") is None and pas is None:
        return
    for sd in out["saddles"]:
        feats = " / ".join(f"{k} {i}" for k, i in sd["features"])
        print(f"  saddle: {sd['kind']} ({feats}) at {where(sd['finger1'])}, {where(sd['finger2'])}")


def proof_options(args, follow_command_budget: bool = True) -> Dict[str, Any]:
    """The proof budget keywords from ``--proof-seconds`` and ``--max-boxes``.

    With ``follow_command_budget`` and no ``--proof-seconds``, a ``--budget-seconds`` shorter
    than the proof's default caps the proof at 0.6 of it: the proof then stops first and reports
    its certified bracket, rather than the whole command failing at the budget.
    """
    kw: Dict[str, Any] = {}
    if args.proof_seconds is not None:
        kw["budget_seconds"] = args.proof_seconds
    elif follow_command_budget and getattr(args, "budget_seconds", None):
        from ..basket.proof_budget import DEFAULT_BUDGET_SECONDS

        kw["budget_seconds"] = min(DEFAULT_BUDGET_SECONDS, 0.6 * args.budget_seconds)
    if args.max_boxes is not None:
        kw["max_boxes"] = args.max_boxes
    return kw


def add_json_option(c) -> None:
    c.add_argument("--json", action="store_true",
                   help='machine-readable report on stdout ("format": "exactgrasp-report/1"; every number as '
                        '{"exact", "decimal", "float"}); errors as {"error": {...}} with the same exit status')


def add_scene_argument(c) -> None:
    """The ``scene`` argument: a scene JSON or a part file (:mod:`exactgrasp.io.formats`), and its options."""
    c.add_argument("scene", help="scene JSON, or a part file (.wkt .geojson .dxf .svg); '-' reads standard input")
    g = c.add_argument_group("part files (exactgrasp.io.formats)")
    add_part_options(g)
    g.add_argument("--sidecar", metavar="FILE", help="fingers / centre of mass / radius from this JSON "
                                                     "(default: PART.json beside PART.dxf when it exists)")
    g.add_argument("--finger", action="append", metavar="X,Y", help="a finger contact point (give it twice)")
    g.add_argument("--center-of-mass", metavar="X,Y", help="the centre of mass (default: the area centroid)")
    g.add_argument("--finger-radius", metavar="R[,R2]", help="disc finger radius (or one per finger)")


#: The part formats of :data:`exactgrasp.io.formats.FORMATS` (a test keeps the two equal): the
#: parser is built without importing the readers, which load the number kernel.
PART_FORMATS = ("json", "geojson", "wkt", "dxf", "svg")


def add_part_options(g, with_format: bool = True) -> None:
    FORMATS = PART_FORMATS
    if with_format:
        g.add_argument("--format", choices=FORMATS,
                       help="the part file's format (default: from the extension or content)")
    g.add_argument("--round", type=int, metavar="DIGITS",
                   help="round binary floats (DXF, SVG) to DIGITS decimal places (default: their shortest repr)")
    g.add_argument("--flatten", metavar="TOL",
                   help="replace arcs and curves by chords within TOL (exact points on the curve); default: refuse them")


def _pair_option(text: str, what: str):
    from ..errors import InvalidSceneError

    parts = [p.strip() for p in str(text).split(",")]
    if len(parts) != 2 or not all(parts):
        raise InvalidSceneError(f"--{what} takes X,Y (two numbers separated by a comma), got {text!r}", field=what)
    return parts


def _scene_json(path: str) -> bool:
    """Whether a ``.json`` file is a scene (not GeoJSON): its first bytes tell."""
    from ..io.formats import detect_format

    try:
        with open(path, "rb") as fh:
            head = fh.read(4096)
    except OSError:
        return True  # load_scene says what is wrong with the path
    return detect_format(path, head) == "json"


def load_input(args):
    """The scene of ``args.scene``: a scene JSON as ``load_scene`` reads it, any other input through the readers."""
    from ..scene import load_scene

    fingers = getattr(args, "finger", None)
    com = getattr(args, "center_of_mass", None)
    radius = getattr(args, "finger_radius", None)
    options = (getattr(args, "format", None), getattr(args, "round", None), getattr(args, "flatten", None),
               getattr(args, "sidecar", None), fingers, com, radius)
    from ..io.formats import read_scene

    if str(args.scene).lower().endswith(".json") and all(o is None for o in options) and _scene_json(args.scene):
        return load_scene(args.scene)
    from ..errors import InvalidSceneError

    if fingers is not None and len(fingers) != 2:
        raise InvalidSceneError(f"--finger must be given twice (finger 1, finger 2), got {len(fingers)}",
                                field="fingers")
    if radius is not None and "," in radius:
        radius = _pair_option(radius, "finger-radius")
    return read_scene(args.scene, format=args.format, floats=args.round, flatten=args.flatten, sidecar=args.sidecar,
                      fingers=[_pair_option(f, "finger") for f in fingers] if fingers else None,
                      center_of_mass=_pair_option(com, "center-of-mass") if com else None, finger_radius=radius)


def add_snap_option(c) -> None:
    c.add_argument("--snap", metavar="TOL|boundary[:TOL]", default=None,
                   help="move approximate fingers (within TOL of each) to the simplest exact basket stance of the "
                        "layout, or with 'boundary' onto the boundary (default TOL 1e-6); the moves are reported")


def load_scene_for(args):
    """The command's scene; with ``--snap`` the fingers snapped first (:func:`exactgrasp.planning.snap`)."""
    if not getattr(args, "snap", None):
        return load_input(args)
    # Snapping reads the fingers itself (they may lie off the boundary): a scene JSON goes to it
    # as it is, a part file through the readers first.
    plain = str(args.scene).lower().endswith(".json") and _scene_json(args.scene) and not any(
        getattr(args, k, None) for k in ("format", "round", "flatten", "sidecar", "finger", "center_of_mass",
                                         "finger_radius"))
    scene = args.scene if plain else load_input(args)
    from ..io.planning import snap_json
    from ..planning import snap

    to, _, tol = args.snap.partition(":") if args.snap.startswith("boundary") else ("basket", "", args.snap)
    r = snap(scene, tolerance=tol or "0.000001", to=to, mode=getattr(args, "mode", "auto"))
    args.snap_report = snap_json(r)
    if not getattr(args, "json", False):
        for m in r.moves:
            print(f"snap: finger {m.finger} moved to edge {m.contact[0]}, u = {m.contact[1]} "
                  f"({m.point[0]}, {m.point[1]}) by {m.distance.to_decimal(6)}")
    return r.scene
