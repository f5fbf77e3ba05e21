"""``exactgrasp depth``: the depth of the basket grasp formed by the scene's fingers."""
from __future__ import annotations

import json
from decimal import Decimal, InvalidOperation

from ..errors import ExactGraspError
from ._common import (add_json_option, add_mode_options, add_scene_argument, add_snap_option, dec, dropoff_human,
                      exact_line, load_scene_for, mode_fields, print_json, print_notes, proof_options,
                      reduction_human, with_header)

NAME = "depth"
HELP = "exact depth of the basket grasp formed by the scene's fingers"
EXAMPLE = """examples:
  exactgrasp depth examples/diamond.json                 # the proved depth (seconds)
  exactgrasp depth examples/cup.json --fast --json       # the contour search only (milliseconds)
  exactgrasp depth examples/hexagon.json --drop-off --certificate hexagon.cert.json"""


def add_arguments(c) -> None:
    add_scene_argument(c)
    add_snap_option(c)
    add_json_option(c)
    c.add_argument("--certificate", metavar="FILE", help="write a checkable JSON certificate")
    c.add_argument("--drop-off", action="store_true", help="also compute the drop-off opening (one certificate)")
    c.add_argument("--fast", action="store_true",
                   help="skip the proof of the escape: report the contour search's depth (Theorem 1 extended), "
                        "not a certified bound (an upper bound when its escape is certified)")
    c.add_argument("--proof-seconds", type=float, default=None, metavar="S",
                   help="time the proof of the escape may take before the certified bracket is reported "
                        "(default %(default)s: the library's)")
    c.add_argument("--max-boxes", type=int, default=None, metavar="N",
                   help="subdivision size at which the proof stops and reports the certified bracket")
    add_mode_options(c)


def cmd_depth(args) -> int:
    from ..api import depth, problem_of
    from ..io.report import depth_json

    scene = problem_of(load_scene_for(args))
    if args.certificate and args.mode == "float":
        raise ExactGraspError("a certificate holds exact numbers: use --mode auto or --mode exact with --certificate")
    kw = proof_options(args)
    res = depth(scene, mode=args.mode, fast=args.fast, **kw)
    out = depth_json(res)
    dres = None
    if args.drop_off:
        from ..api import drop_off
        from ..io.report import dropoff_json

        dres = drop_off(scene, mode=args.mode, fast=args.fast, **kw)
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
    notes = list(scene.notes) + [n for n in out.get("notes", []) if n not in scene.notes]
    if notes:
        out["notes"] = notes
    if args.json:
        print_json(with_header(out))
        return 0
    if not out["basket"]:
        print(f"not a basket grasp: {out['reason']}")
        print_notes(notes)
        return 0
    print(f"basket grasp of {args.scene}")
    print(f"  sigma0 = {dec(out['sigma0'])}   h0 = {exact_line(out['h0'])}")
    esc = out.get("escape")
    fast = out["fast"]
    if out.get("caged"):
        print("  caged: no collision-free motion frees the part (proved); depth is infinite")
    elif out["depth"] is not None:
        print(f"  depth = {dec(out['depth'])}")
        print(f"        = {exact_line(out['depth'])}")
        if esc is not None:
            crit = esc["critical"][0] if esc["critical"] else None
            what = f" at a {crit['kind']} critical point" if crit else ""
            print(f"  proved{what}: no escape below {dec(esc['lower'])}, an escape route within "
                  f"{dec(esc['upper'], 'none certified')}, and it is the only candidate between "
                  f"({esc['candidates']} candidates, {esc['boxes']} boxes, {esc['seconds']} s)")
        elif fast["escape_certified"] is True:
            print("  (fast) escape route certified: past the limiting exit the part slides off both fingers level and "
                  "falls, so depth <= this value; the lower side is not proved (run without --fast)")
        elif fast["escape_certified"] is False:
            ub = fast.get("depth_upper_bound")
            print("  (fast) escape not certified: not a certified bound"
                  + (f" (a certified escape route lies {dec(ub)} above the grasp)" if ub else ""))
    elif esc is not None:
        lo = dec(esc["lower"]) if esc["lower"] else "0"
        hi = dec(esc["upper"]) if esc["upper"] else "unbounded"
        print(f"  depth = {dec(None, 'not proved: ' + (esc['budget'] or 'see the notes') + ' budget reached')}; "
              f"certified bracket {lo} < depth <= {hi}")
    else:
        print("  depth = " + dec(None, "not determined: the sigma0-contour closes without a barrier and no free "
                                       "single-finger saddle lies above the grasp; see the notes"))
    if esc is not None and fast["depth"] is not None and fast["depth"] != out["depth"]:
        print(f"  contour search (fast) = {dec(fast['depth'])}: the part is caught again past it")
    if out.get("first_puncture") is not None and out["first_puncture"] != out["depth"]:
        print(f"  first puncture (Theorem 1, the paper's value) = {dec(out['first_puncture'])}")
    print("  contour-search candidates (relative height, kind, features):")
    # Sorted by the decimal, which keeps its exponent where doubles under- or overflow.
    rows = sorted(out["stances"], key=lambda c: _decimal_key(c["relative_height"]["decimal"]))
    width = max([len(dec(c["relative_height"])) for c in rows] + [1])
    for c in rows:
        feats = " / ".join(f"{k} {i}" for k, i in c["features"])
        mark = "  <- limiting" if c["relative_height"] == fast["depth"] else ""
        print(f"    {dec(c['relative_height']):>{width}}  {c['kind']:<22} {feats}{mark}")
    print_notes(notes)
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
