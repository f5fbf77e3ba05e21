"""``exactgrasp verify``: re-check a certificate exactly, without the engine."""
from __future__ import annotations

from ._common import add_json_option, print_json, with_header

NAME = "verify"
HELP = "re-check a depth/drop-off certificate exactly (exit 1 if a claim fails)"
EXAMPLE = """examples:
  exactgrasp depth examples/diamond.json --drop-off --certificate diamond.cert.json
  exactgrasp verify diamond.cert.json"""


def add_arguments(c) -> None:
    c.add_argument("certificate", help="a certificate written by 'exactgrasp depth --certificate FILE'")
    add_json_option(c)


def cmd_verify(args) -> int:
    from ..errors import InvalidCertificateError
    from ..numbers.reader import read_json
    from ..verify import verify

    # A certificate is untrusted input: the shared hardened reader (exactgrasp.numbers.limits)
    # with json's own number types (integers of any length through GMP).
    cert = read_json(args.certificate, error=InvalidCertificateError, numbers="python", what="certificate")
    rep = verify(cert)
    if args.json:
        print_json(with_header(rep.to_json()))
    elif rep.ok:
        print(f"certificate verified: {len(rep.checked)} claims hold exactly")
        for claim in rep.unchecked:
            print(f"  not checkable from the certificate alone: {claim}")
    else:
        print(f"certificate REJECTED: {rep.failure}")
    return 0 if rep.ok else 1


run = cmd_verify
