"""``exactgrasp drop-off``: the critical finger opening and the safety margin."""
from __future__ import annotations

from ._common import (add_json_option, add_mode_options, add_scene_argument, add_snap_option, dec, dropoff_human,
                      load_scene_for, mode_fields, print_json, print_notes, proof_options, reduction_human,
                      with_header)

NAME = "drop-off"
HELP = "critical finger opening sigma1 and safety margin sigma1 - sigma0"
EXAMPLE = """examples:
  exactgrasp drop-off examples/hexagon.json
  exactgrasp drop-off examples/cup.json --json --stats
  exactgrasp drop-off examples/cup.json --fast          # the paper's water filling only (milliseconds)
  exactgrasp drop-off examples/hexagon.json --certificate hexagon.dropoff.cert.json   # then: exactgrasp verify"""


def add_arguments(c) -> None:
    add_scene_argument(c)
    add_snap_option(c)
    add_json_option(c)
    c.add_argument("--certificate", metavar="FILE",
                   help="write a checkable JSON certificate of the opening (the passage proof's boxes; with --fast "
                        "the water filling's saddle): 'exactgrasp verify FILE' re-checks it")
    c.add_argument("--fast", action="store_true",
                   help="skip the proof of the drop-off opening: report the paper's water filling (section V)")
    c.add_argument("--proof-seconds", type=float, default=None, metavar="S",
                   help="time the proof of the opening may take before the certified bracket is reported "
                        "(default: the library's)")
    c.add_argument("--max-boxes", type=int, default=None, metavar="N",
                   help="subdivision size at which the proof stops and reports the certified bracket")
    add_mode_options(c)


def cmd_drop_off(args) -> int:
    from ..api import drop_off, problem_of

    from ..io.report import dropoff_json

    scene = load_scene_for(args)
    kw = proof_options(args)
    if args.certificate and args.mode == "float":
        from ..errors import ExactGraspError

        raise ExactGraspError("a certificate holds exact numbers: use --mode auto or --mode exact with --certificate")
    res = drop_off(problem_of(scene), mode=args.mode, fast=args.fast, **kw)
    if args.certificate:
        import json

        from ..io.certificate import dropoff_certificate

        cres = res
        if args.mode == "auto":  # the certificate holds exact numbers: the balls' shadows
            from ..modes import exactify

            cres = exactify(res)
        with open(args.certificate, "w", encoding="utf-8") as fh:
            json.dump(dropoff_certificate(scene, cres), fh, indent=2)
    out = dropoff_json(res)
    mode_fields(out, args, res)
    notes = list(scene.notes) + [n for n in out.get("notes", []) if n not in scene.notes]
    if notes:
        out["notes"] = notes
    if args.json:
        print_json(with_header(out))
        return 0
    sigma0 = dec(out.get("sigma0"), "not a basket grasp")
    print(f"drop-off of {args.scene}: sigma0 = {sigma0}")
    dropoff_human(out)
    print_notes(notes)
    reduction_human(out)
    return 0


run = cmd_drop_off
