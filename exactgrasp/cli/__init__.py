"""The ``exactgrasp`` command line: one module per command, registered in :data:`COMMANDS`.

Every :class:`~exactgrasp.errors.ExactGraspError` becomes one line on stderr and its
exit status (:mod:`exactgrasp.errors`: 2 bad input, 3 float declined, 4 a limit of the
engine or an internal failure); any other exception is an internal failure (exit 4,
one line).  ``--json`` output uses the tool-wide number convention of
:mod:`exactgrasp.io.report`.

A command module defines ``NAME``, ``HELP``, ``add_arguments(parser)`` and ``run(args)``
(returning the exit status); adding a command is adding its module to :data:`COMMANDS`.
"""
from __future__ import annotations

import argparse
import importlib
import sys
from typing import List, Optional

from .. import __version__
from ..errors import ExactGraspError, UncertainPredicateError

__all__ = ["main", "build_parser", "COMMANDS"]

#: The command modules, in the order ``exactgrasp --help`` lists them.
COMMANDS = ["check", "layout", "depth", "drop_off", "place", "select", "verify", "vectors", "plot"]


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="exactgrasp", description=(
        "Exact certification of two-finger basket grasps of polygons: layout of equilibrium "
        "stances, basket depth and drop-off, computed in contact space."))
    p.add_argument("--version", action="version", version=f"exactgrasp {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:
        mod = importlib.import_module(f".{name}", __name__)
        c = sub.add_parser(mod.NAME, help=mod.HELP)
        mod.add_arguments(c)
        c.set_defaults(func=mod.run)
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
            from ..modes import uncertain_report
            from ._common import print_json

            if getattr(args, "json", False):
                print_json(uncertain_report(args.mode, exc))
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
