"""``exactgrasp depth``: the depth of the basket grasp formed by the scene's fingers."""
from __future__ import annotations

import json
from decimal import Decimal, InvalidOperation

from ..errors import ExactGraspError
from ._common import add_mode_options, dropoff_human, mode_fields, print_json, reduction_human, short

NAME = "depth"
HELP = "exact depth of the basket grasp formed by the scene's fingers"


def add_arguments(c) -> None:
    c.add_argument("scene")
    c.add_argument("--json", action="store_true")
    c.add_argument("--certificate", metavar="FILE", help="write a checkable JSON certificate")
    c.add_argument("--drop-off", action="store_true", help="also compute the drop-off opening (one certificate)")
    add_mode_options(c)


def cmd_depth(args) -> int:
    from ..api import depth, problem_of
    from ..io.report import depth_json
    from ..scene import load_scene

    scene = problem_of(load_scene(args.scene))
    if args.certificate and args.mode == "float":
        raise ExactGraspError("a certificate holds exact numbers: use --mode auto or --mode exact with --certificate")
    res = depth(scene, mode=args.mode)
    out = depth_json(res)
    dres = None
    if args.drop_off:
        from ..api import drop_off
        from ..io.report import dropoff_json

        dres = drop_off(scene, mode=args.mode)
        out["drop_off"] = dropoff_json(dres)
    mode_fields(out, args, res, dres)
    if args.certificate:
        if args.mode == "auto":  # the certificate holds exact numbers: the balls' shadows
            from ..modes import exactify

            res = exactify(res)
            dres = exactify(dres) if dres is not None else None
        from ..io.certificate import depth_certificate

        with open(args.certificate, "w", encoding="utf-8") as fh:
            json.dump(depth_certificate(scene, res, dres), fh, indent=2)
    if args.json:
        print_json(out)
        return 0
    if not out["basket"]:
        print(f"not a basket grasp: {out['reason']}")
        return 0
    print(f"basket grasp of {args.scene}")
    print(f"  sigma0 = {short(out['sigma0']['decimal'], 20)}   h0 = {out['h0']['exact']}")
    if out["depth"] is None:
        print("  depth: not determined (the sigma0-contour closes without a barrier and no free "
              "single-finger saddle lies above the grasp); see the notes")
    else:
        print(f"  depth = {out['depth']['decimal']}")
        print(f"        = {out['depth']['exact']}")
    print("  candidates (relative height, kind, features):")
    # Sorted by the decimal, which keeps its exponent where doubles under- or overflow.
    for c in sorted(out["stances"], key=lambda c: _decimal_key(c["relative_height"]["decimal"])):
        feats = " / ".join(f"{k} {i}" for k, i in c["features"])
        mark = "  <- limiting" if c["relative_height"] == out["depth"] else ""
        print(f"    {short(c['relative_height']['decimal'], 14):>14}  {c['kind']:<22} {feats}{mark}")
    esc = out.get("escape") or {}
    if out["depth"] is not None and esc.get("certified") is True:
        print("  escape certified: past the limiting exit the part slides off both fingers level and falls")
    elif out["depth"] is not None and esc.get("certified") is False:
        ub = esc.get("depth_upper_bound")
        print("  escape not certified: the depth is a lower bound"
              + (f" (a certified escape route lies {short(ub['decimal'], 14)} above the grasp)" if ub else ""))
    if out.get("first_puncture") is not None and out["first_puncture"] != out["depth"]:
        print(f"  first puncture (Theorem 1) = {out['first_puncture']['decimal']}: it opens into another "
              "basket, so the part has not escaped there")
    for note in out["notes"]:
        print(f"  note: {note}")
    reduction_human(out)
    if args.drop_off:
        dropoff_human(out["drop_off"])
    return 0


def _decimal_key(text: str) -> Decimal:
    try:
        return Decimal(text)
    except InvalidOperation:  # a display value without digits: listed first
        return Decimal("-Infinity")


run = cmd_depth
