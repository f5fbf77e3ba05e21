"""``exactgrasp verify``: re-check a certificate exactly, without the engine."""
from __future__ import annotations

from ._common import add_json_option, print_json, with_header

NAME = "verify"
HELP = "re-check a depth/drop-off certificate exactly (exit 0 verified, 5 partial, 1 rejected)"
EXAMPLE = """examples:
  exactgrasp depth examples/diamond.json --drop-off --certificate diamond.cert.json
  exactgrasp verify diamond.cert.json
  exactgrasp drop-off examples/hexagon.json --certificate hexagon.dropoff.cert.json
  exactgrasp verify hexagon.dropoff.cert.json --json
  exactgrasp verify diamond.cert.json --scene examples/diamond.json   # and it is about this scene"""


def add_arguments(c) -> None:
    c.add_argument("certificate", help="a certificate written by 'exactgrasp depth --certificate FILE' or "
                                       "'exactgrasp drop-off --certificate FILE'")
    c.add_argument("--scene", metavar="SCENE",
                   help="also check that the certificate is about this scene (the same part, centre of mass and "
                        "fingers after the front door's reduction): a certificate of another scene is rejected")
    add_json_option(c)


def cmd_verify(args) -> int:
    from ..errors import InvalidCertificateError
    from ..numbers.reader import read_json
    from ..verify import verify

    # A certificate is untrusted input: the shared hardened reader (exactgrasp.numbers.limits)
    # with json's own number types (integers of any length through GMP).
    cert = read_json(args.certificate, error=InvalidCertificateError, numbers="python", what="certificate")
    problem = None
    if args.scene is not None:
        from ..api import problem_of
        from ..scene import load_scene

        problem = problem_of(load_scene(args.scene))
    rep = verify(cert, problem)
    # A disc scene is matched through the front door's reduction: the certificate's numbers are
    # those of the point-finger problem on the grown polygon(s), which this checker does not
    # relate to the discs (proofs/disc_bound.md bounds the difference).
    red = None if problem is None else problem.reduction
    note = None if red is None else (
        "the scene's disc fingers are matched through the polygonal reduction: the certified values are "
        f"those of point fingers on the grown polygon(s) (eta = {', '.join(str(e) for e in red.etas)}); how "
        "far the disc problem's lie from them is bounded in proofs/disc_bound.md, not checked here")
    if args.json:
        out = rep.to_json()
        if note is not None:
            out["note"] = note
        print_json(with_header(out))
    elif not rep.ok:
        print(f"certificate REJECTED: {rep.failure}")
    else:
        head = "certificate verified" if rep.verdict == "verified" else "certificate PARTIALLY verified"
        print(f"{head}: {len(rep.checked)} claims hold exactly")
        for claim in rep.proved:
            print(f"  proved: {claim}")
        for claim in rep.unchecked:
            print(f"  not proved: {claim}")
        if note is not None:
            print(f"  note: {note}")
    # 0 verified, 5 partial (what holds is listed, the rest is not proved), 1 rejected.
    return 1 if not rep.ok else (0 if rep.verdict == "verified" else 5)


run = cmd_verify
