"""The ``exactgrasp`` command line.

Every :class:`~exactgrasp.errors.ExactGraspError` becomes one line on stderr and its
exit status (:mod:`exactgrasp.errors`: 2 bad input, 3 float declined, 4 a limit of the
engine or an internal failure); any other exception is an internal failure (exit 4,
one line).  ``--json`` output uses the tool-wide number convention of
:mod:`exactgrasp.io.report`.
"""
from __future__ import annotations

import argparse
import json
import sys
from typing import Any, Dict, List, Optional

from . import __version__
from .errors import ExactGraspError, UncertainPredicateError


def _print_json(obj: Any) -> None:
    print(json.dumps(obj, indent=2))


def _dec(x: Dict[str, Any]) -> str:
    return x["decimal"] if isinstance(x, dict) else str(x)


def cmd_check(args) -> int:
    from .io.report import scene_summary
    from .scene import load_scene

    scene = load_scene(args.scene)
    out = scene_summary(scene)
    if args.json:
        _print_json(out)
        return 0
    print(f"scene: {args.scene}")
    print(f"  vertices: {out['vertices']} ({out['orientation']}, {'convex' if out['convex'] else 'non-convex'})")
    print(f"  area: {out['area']['exact']}   centroid: ({out['centroid'][0]['exact']}, {out['centroid'][1]['exact']})")
    print(f"  centre of mass: ({out['center_of_mass'][0]['exact']}, {out['center_of_mass'][1]['exact']})")
    print(f"  perimeter: {out['perimeter']}")
    for i, f in enumerate(out.get("fingers", [])):
        where = f"vertex {f['vertex']}" if "vertex" in f else f"edge {f['edge']}"
        print(f"  finger {i + 1}: {where}, u = {f['u']['exact']}, s = {f['s']}")
    if "sigma0" in out:
        print(f"  sigma0 = sqrt({out['sigma0_squared']['exact']}) = {out['sigma0']['decimal']}")
    _disc_human(out)
    for note in out["notes"]:
        print(f"  note: {note}")
    return 0


def cmd_layout(args) -> int:
    from .api import grasp_status, layout, problem_of
    from .io.report import grasp_json, layout_json
    from .scene import load_scene

    scene = problem_of(load_scene(args.scene))
    L = layout(scene, mode=args.mode)
    g = None
    if scene.fingers is not None:
        g = grasp_json(grasp_status(scene, mode=args.mode))
        g["pieces"] = L.pieces_holding(*scene.fingers)
    out = layout_json(L, g)
    _mode_fields(out, args, L)
    if args.json:
        _print_json(out)
        return 0
    print(f"layout of {args.scene}: {len(L.pieces)} stance pieces "
          + ", ".join(f"{v} {k}" for k, v in sorted(out["counts"].items())))
    for p in out["stances"]:
        a, b = p["from"], p["to"]
        feats = " / ".join(f"{k} {i}" for k, i in p["features"])
        span = f"{_where(a['finger1'])} .. {_where(b['finger1'])}  x  {_where(a['finger2'])} .. {_where(b['finger2'])}"
        print(f"  {p['kind']:<14} {feats:<22} {p['stability']:<10} {span}")
    if g is not None:
        held = f" (stance piece {', '.join(map(str, g['pieces']))})" if g["pieces"] else ""
        print(f"grasp: {g['reason']}{held}")
    return 0


def _mode_fields(out: Dict[str, Any], args, *results) -> None:
    """Record the number mode (and with ``--stats`` the filter counts) in a JSON report."""
    out["mode"] = args.mode
    out["certain"] = True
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


def _add_mode_options(c) -> None:
    c.add_argument("--mode", choices=["auto", "exact", "float"], default="auto",
                   help="number field: auto (filtered intervals, exact fallback; default), exact, "
                        "or float (intervals only: an undecidable sign reports the result as uncertain)")
    c.add_argument("--stats", action="store_true", help="report how the interval filters decided")


def _disc_human(out: Dict[str, Any]) -> None:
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


def _where(c: Dict[str, Any]) -> str:
    return f"v{c['vertex']}" if "vertex" in c else f"e{c['edge']}@{c['u']['exact']}"


def _dropoff_human(out: Dict[str, Any]) -> None:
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
        print(f"  saddle: {sd['kind']} ({feats}) at {_where(sd['finger1'])}, {_where(sd['finger2'])}")


def cmd_drop_off(args) -> int:
    from .api import drop_off, problem_of
    from .io.report import dropoff_json
    from .scene import load_scene

    scene = problem_of(load_scene(args.scene))
    res = drop_off(scene, mode=args.mode)
    out = dropoff_json(res)
    _mode_fields(out, args, res)
    if args.json:
        _print_json(out)
        return 0
    print(f"drop-off of {args.scene}: sigma0 = {out.get('sigma0', {}).get('decimal', '?')}")
    _dropoff_human(out)
    _disc_human(out)
    return 0


def cmd_plot(args) -> int:
    from .plots import plot_depth, plot_drop_off, plot_layout
    from .scene import load_scene

    scene = load_scene(args.scene)
    fn = {"layout": plot_layout, "depth": plot_depth, "drop-off": plot_drop_off}[args.what]
    path = fn(scene, args.output)
    print(f"wrote {path}")
    return 0


def cmd_verify(args) -> int:
    from .errors import InvalidCertificateError
    from .verify import verify

    try:
        with open(args.certificate, encoding="utf-8") as fh:
            cert = json.load(fh)
    except FileNotFoundError:
        raise InvalidCertificateError(f"no such file: {args.certificate}", field="") from None
    except json.JSONDecodeError as exc:
        raise InvalidCertificateError(f"not valid JSON: {exc.msg} at line {exc.lineno} column {exc.colno}",
                                      field="") from None
    rep = verify(cert)
    if args.json:
        _print_json(rep.to_json())
    elif rep.ok:
        print(f"certificate verified: {len(rep.checked)} claims hold exactly")
        for claim in rep.unchecked:
            print(f"  not checkable from the certificate alone: {claim}")
    else:
        print(f"certificate REJECTED: {rep.failure}")
    return 0 if rep.ok else 1


def cmd_vectors(args) -> int:
    from .io.vectors import write_vectors

    paths = write_vectors(args.out_dir)
    print(f"wrote {len(paths)} files to {args.out_dir}")
    return 0


def cmd_depth(args) -> int:
    from .api import depth, problem_of
    from .io.report import depth_json
    from .scene import load_scene

    scene = problem_of(load_scene(args.scene))
    if args.certificate and args.mode == "float":
        raise ExactGraspError("a certificate holds exact numbers: use --mode auto or --mode exact with --certificate")
    res = depth(scene, mode=args.mode)
    out = depth_json(res)
    dres = None
    if args.drop_off:
        from .api import drop_off
        from .io.report import dropoff_json

        dres = drop_off(scene, mode=args.mode)
        out["drop_off"] = dropoff_json(dres)
    _mode_fields(out, args, res, dres)
    if args.certificate:
        if args.mode == "auto":  # the certificate holds exact numbers: the balls' shadows
            from .modes import exactify

            res = exactify(res)
            dres = exactify(dres) if dres is not None else None
        from .io.certificate import depth_certificate

        with open(args.certificate, "w", encoding="utf-8") as fh:
            json.dump(depth_certificate(scene, res, dres), fh, indent=2)
    if args.json:
        _print_json(out)
        return 0
    if not out["basket"]:
        print(f"not a basket grasp: {out['reason']}")
        return 0
    print(f"basket grasp of {args.scene}")
    print(f"  sigma0 = {out['sigma0']['decimal'][:20]}   h0 = {out['h0']['exact']}")
    if out["depth"] is None:
        print("  depth: not determined (the sigma0-contour closes without a barrier and no free "
              "single-finger saddle lies above the grasp); see the notes")
    else:
        print(f"  depth = {out['depth']['decimal']}")
        print(f"        = {out['depth']['exact']}")
    print("  candidates (relative height, kind, features):")
    for c in sorted(out["stances"], key=lambda c: c["relative_height"]["float"]):
        feats = " / ".join(f"{k} {i}" for k, i in c["features"])
        mark = "  <- limiting" if c["relative_height"] == out["depth"] else ""
        print(f"    {c['relative_height']['decimal'][:14]:>14}  {c['kind']:<22} {feats}{mark}")
    esc = out.get("escape") or {}
    if out["depth"] is not None and esc.get("certified") is True:
        print("  escape certified: past the limiting exit the part slides off both fingers level and falls")
    elif out["depth"] is not None and esc.get("certified") is False:
        ub = esc.get("depth_upper_bound")
        print("  escape not certified: the depth is a lower bound"
              + (f" (a certified escape route lies {ub['decimal'][:14]} above the grasp)" if ub else ""))
    if out.get("first_puncture") is not None and out["first_puncture"] != out["depth"]:
        print(f"  first puncture (Theorem 1) = {out['first_puncture']['decimal']}: it opens into another "
              "basket, so the part has not escaped there")
    for note in out["notes"]:
        print(f"  note: {note}")
    _disc_human(out)
    if args.drop_off:
        _dropoff_human(out["drop_off"])
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="exactgrasp", description=(
        "Exact certification of two-finger basket grasps of polygons: layout of equilibrium "
        "stances, basket depth and drop-off, computed in contact space."))
    p.add_argument("--version", action="version", version=f"exactgrasp {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    c = sub.add_parser("check", help="validate a scene file and summarise it")
    c.add_argument("scene")
    c.add_argument("--json", action="store_true", help="machine-readable output")
    c.set_defaults(func=cmd_check)
    c = sub.add_parser("layout", help="every two-finger equilibrium stance at the scene's pose")
    c.add_argument("scene")
    c.add_argument("--json", action="store_true")
    _add_mode_options(c)
    c.set_defaults(func=cmd_layout)
    c = sub.add_parser("depth", help="exact depth of the basket grasp formed by the scene's fingers")
    c.add_argument("scene")
    c.add_argument("--json", action="store_true")
    c.add_argument("--certificate", metavar="FILE", help="write a checkable JSON certificate")
    c.add_argument("--drop-off", action="store_true", help="also compute the drop-off opening (one certificate)")
    _add_mode_options(c)
    c.set_defaults(func=cmd_depth)
    c = sub.add_parser("drop-off", help="critical finger opening sigma1 and safety margin sigma1 - sigma0")
    c.add_argument("scene")
    c.add_argument("--json", action="store_true")
    _add_mode_options(c)
    c.set_defaults(func=cmd_drop_off)
    c = sub.add_parser("verify", help="re-check a depth/drop-off certificate exactly (exit 1 if a claim fails)")
    c.add_argument("certificate")
    c.add_argument("--json", action="store_true")
    c.set_defaults(func=cmd_verify)
    c = sub.add_parser("vectors", help="write exact test vectors (scenes with layout, depth, drop-off)")
    c.add_argument("out_dir")
    c.set_defaults(func=cmd_vectors)
    c = sub.add_parser("plot", help="draw contact space and the part like the paper's figures")
    c.add_argument("what", choices=["layout", "depth", "drop-off"])
    c.add_argument("scene")
    c.add_argument("-o", "--output", required=True, metavar="FILE.png")
    c.set_defaults(func=cmd_plot)
    return p


def main(argv: Optional[List[str]] = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "command", None):
        parser.print_help()
        return 2
    try:
        return args.func(args)
    except UncertainPredicateError as exc:
        if getattr(args, "mode", "") == "float":
            # Not an error of the input: the float path declines to guess (exit 3).
            from .modes import uncertain_report

            if getattr(args, "json", False):
                _print_json(uncertain_report(args.mode, exc))
            else:
                print(f"uncertain: the float path could not certify this result ({exc}); "
                      "rerun with --mode auto or --mode exact")
            return 3
        print(f"exactgrasp: error: {exc}", file=sys.stderr)
        return exc.exit_status
    except ExactGraspError as exc:
        print(f"exactgrasp: error: {exc}", file=sys.stderr)
        return exc.exit_status
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:
        # Output piped into a command that stopped reading (``| head``): not an error.
        sys.stderr.close()
        return 0
    except (RecursionError, MemoryError) as exc:
        print(f"exactgrasp: error: engine limit: {type(exc).__name__}", file=sys.stderr)
        return 4
    except Exception as exc:  # noqa: BLE001 - an internal failure is reported, never a traceback
        print(f"exactgrasp: internal error: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 4


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
