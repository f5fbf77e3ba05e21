"""``exactgrasp verify``: re-check a certificate exactly, without the engine."""
from __future__ import annotations

import json

from ._common import print_json

NAME = "verify"
HELP = "re-check a depth/drop-off certificate exactly (exit 1 if a claim fails)"


def add_arguments(c) -> None:
    c.add_argument("certificate")
    c.add_argument("--json", action="store_true")


def cmd_verify(args) -> int:
    from ..errors import InvalidCertificateError
    from ..verify import verify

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
        print_json(rep.to_json())
    elif rep.ok:
        print(f"certificate verified: {len(rep.checked)} claims hold exactly")
        for claim in rep.unchecked:
            print(f"  not checkable from the certificate alone: {claim}")
    else:
        print(f"certificate REJECTED: {rep.failure}")
    return 0 if rep.ok else 1


run = cmd_verify
