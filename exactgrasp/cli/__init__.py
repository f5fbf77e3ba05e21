"""The ``exactgrasp`` command line: one module per command, registered in :data:`COMMANDS`.

Every :class:`~exactgrasp.errors.ExactGraspError` becomes one line on stderr and its
exit status (:mod:`exactgrasp.errors`: 2 bad input, 3 float declined, 4 a limit of the
engine or an internal failure); any other exception is an internal failure (exit 4,
one line).  Under ``--json`` the line is a JSON object on stdout,
``{"error": {"type", "field", "message", "exit_status"[, "limit"]}}``, with the same exit
status.  Every command takes the run-time budgets ``--budget-seconds`` and
``--max-memory`` (:mod:`exactgrasp.cli._budget`).  ``--json`` output uses the tool-wide
number convention of :mod:`exactgrasp.io.report`.

A command module defines ``NAME``, ``HELP``, ``add_arguments(parser)`` and ``run(args)``
(returning the exit status); adding a command is adding its module to :data:`COMMANDS`.
"""
from __future__ import annotations

import argparse
import importlib
import sys
from typing import List, Optional

from .. import __version__
from ..errors import (BudgetInterrupt, DiscCertificateError, EngineLimitError, ExactGraspError, InternalError,
                      UncertainPredicateError)
from ._budget import add_budget_options, budgets

__all__ = ["main", "build_parser", "COMMANDS"]

#: The command modules, in the order ``exactgrasp --help`` lists them.
COMMANDS = ["check", "layout", "depth", "drop_off", "place", "select", "verify", "report", "vectors", "plot",
            "batch", "conform"]


class _Parser(argparse.ArgumentParser):
    """argparse with the tool's one-line errors (usage stays in ``--help``); exit status 2."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {' '.join(message.split())} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="exactgrasp", description=(
        "Exact certification of two-finger basket grasps of polygons: layout of equilibrium "
        "stances, basket depth and drop-off, computed in contact space."), epilog=(
        "example: exactgrasp depth examples/diamond.json   (exactgrasp COMMAND --help: each command's "
        "options and examples)\n"
        "exit status: 0 answer, 1 certificate rejected (verify), 2 bad input, 3 float mode declined, "
        "4 engine limit, budget or internal failure"), formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--version", action="version", version=f"exactgrasp {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:
        mod = importlib.import_module(f".{name}", __name__)
        # Every subcommand's help ends with examples (its module's EXAMPLE), kept as written.
        c = sub.add_parser(mod.NAME, help=mod.HELP, description=mod.HELP[:1].upper() + mod.HELP[1:] + ".",
                           epilog=getattr(mod, "EXAMPLE", None), formatter_class=argparse.RawDescriptionHelpFormatter)
        mod.add_arguments(c)
        add_budget_options(c)
        c.set_defaults(func=mod.run)
    return p


def main(argv: Optional[List[str]] = None) -> int:
    """Run one command; return its exit status (see :mod:`exactgrasp.errors`).

    Every failure is one line: on stderr, or under ``--json`` the object
    ``{"error": {"type", "field", "message", "exit_status", ...}}`` on stdout.
    """
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version (0) or a bad option (2, one line): a status, in-process too
        return exc.code if isinstance(exc.code, int) else 2
    args.argv = list(argv) if argv is not None else sys.argv[1:]  # what made the output (the report page says)
    if not getattr(args, "command", None):
        parser.print_help(sys.stderr)
        return 2
    try:
        with budgets(args.budget_seconds, args.max_memory):
            return args.func(args)
    except UncertainPredicateError as exc:
        if getattr(args, "mode", "") == "float":
            # Not an error of the input: the float path declines to guess (exit 3).
            from ..modes import uncertain_report
            from ._common import print_json

            if getattr(args, "json", False):
                from ._common import with_header

                print_json(with_header(uncertain_report(args.mode, exc)))
            else:
                print(f"uncertain: the float path could not certify this result ({_one_line(exc)}); "
                      "rerun with --mode auto or --mode exact")
            return 3
        return _report(args, exc)
    except ExactGraspError as exc:
        return _report(args, exc)
    except BudgetInterrupt as exc:
        return _report(args, exc.as_error())
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:
        # Output piped into a command that stopped reading (``| head``): not an error.
        sys.stderr.close()
        return 0
    except MemoryError:
        return _report(args, EngineLimitError("out of memory (raise --max-memory, or the system's limit)",
                                              limit="max_memory"))
    except RecursionError:
        return _report(args, EngineLimitError("recursion limit reached", limit="recursion"))
    except Exception as exc:  # noqa: BLE001 - an internal failure is reported, never a traceback
        return _report(args, exc)


def _one_line(text) -> str:
    return " ".join(str(text).splitlines())


def _report(args, exc: BaseException) -> int:
    """Report a failure as one line (stderr, or a JSON object on stdout under ``--json``)."""
    internal = not isinstance(exc, ExactGraspError)
    status = 4 if internal else exc.exit_status
    if internal:
        line = f"exactgrasp: internal error: {type(exc).__name__}: {_one_line(exc)}"
    elif isinstance(exc, (InternalError, DiscCertificateError)):
        # A failed invariant or self-check of the engine: a bug, said so (exit 4 like any engine failure).
        line = f"exactgrasp: internal error: {_one_line(exc)}"
    else:
        line = f"exactgrasp: error: {_one_line(exc)}"
    if getattr(args, "json", False):
        import json

        err = {"type": "InternalError" if internal else type(exc).__name__,
               "field": (getattr(exc, "field", None) or None),
               "message": _one_line(f"{type(exc).__name__}: {exc}" if internal else getattr(exc, "message", exc)),
               "exit_status": status}
        limit = getattr(exc, "limit", None)
        if isinstance(limit, str):
            err["limit"] = limit
        from ..io.jsonout import REPORT_FORMAT

        print(json.dumps({"format": REPORT_FORMAT, "version": __version__, "error": err}))
    else:
        print(line, file=sys.stderr)
    return status


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
