"""What the commands share: JSON printing, the mode options, the human summaries."""
from __future__ import annotations

import json
from typing import Any, Dict


def print_json(obj: Any) -> None:
    print(json.dumps(obj, indent=2))


def dec(x: Dict[str, Any]) -> str:
    return x["decimal"] if isinstance(x, dict) else str(x)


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
        lb = f"; depth >= {d['depth_lower_bound']['decimal'][:14]} (point fingers)" if "depth_lower_bound" in d else ""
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
    if out.get("sigma1") is None:
        print(f"  drop-off: {'; '.join(out.get('notes', []))}")
        return
    print(f"  drop-off opening sigma1 = {out['sigma1']['decimal']}")
    print(f"  safety margin sigma1 - sigma0 = {out['margin']['decimal']}")
    for sd in out["saddles"]:
        feats = " / ".join(f"{k} {i}" for k, i in sd["features"])
        print(f"  saddle: {sd['kind']} ({feats}) at {where(sd['finger1'])}, {where(sd['finger2'])}")


def add_snap_option(c) -> None:
    c.add_argument("--snap", metavar="TOL|boundary[:TOL]", default=None,
                   help="move approximate fingers (within TOL of each) to the simplest exact basket stance of the "
                        "layout, or with 'boundary' onto the boundary (default TOL 1e-6); the moves are reported")


def load_scene_for(args):
    """The command's scene; with ``--snap`` the fingers snapped first (:func:`exactgrasp.planning.snap`)."""
    from ..scene import load_scene

    if not getattr(args, "snap", None):
        return load_scene(args.scene)
    from ..io.planning import snap_json
    from ..planning import snap

    to, _, tol = args.snap.partition(":") if args.snap.startswith("boundary") else ("basket", "", args.snap)
    r = snap(args.scene, tolerance=tol or "0.000001", to=to, mode=getattr(args, "mode", "auto"))
    args.snap_report = snap_json(r)
    if not getattr(args, "json", False):
        for m in r.moves:
            print(f"snap: finger {m.finger} moved to edge {m.contact[0]}, u = {m.contact[1]} "
                  f"({m.point[0]}, {m.point[1]}) by {m.distance.to_decimal(6)}")
    return r.scene
