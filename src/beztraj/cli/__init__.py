"""The ``beztraj`` command line: one sub-command per module in this package.

Exit codes: 0 success, 2 bad input (one line on stderr naming the field),
1 internal error (a message and a hint; the traceback only with ``--debug``).
Each command module defines ``register(subparsers)``, which adds its parser and
sets ``run=callable(args) -> int``.
"""

from __future__ import annotations

import argparse
import importlib
import sys
import traceback
from collections.abc import Sequence

from beztraj import __version__
from beztraj.errors import InputError

__all__ = ["main"]

#: Sub-command modules, in the order ``beztraj --help`` lists them.
_COMMANDS = ("plan", "paper", "plot", "vibration")

EXIT_OK = 0
EXIT_INTERNAL = 1
EXIT_INPUT = 2


class _Parser(argparse.ArgumentParser):
    """An argparse parser whose usage errors are one line and exit with code 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        sys.stderr.write(f"beztraj: error: {message}\n")
        raise SystemExit(EXIT_INPUT)


def build_parser() -> argparse.ArgumentParser:
    """Build the top-level parser with every sub-command registered."""
    parser = _Parser(
        prog="beztraj",
        description="Smooth, time-optimal, jerk-limited point-to-point trajectories.",
    )
    parser.add_argument("--version", action="version", version=f"beztraj {__version__}")
    parser.add_argument(
        "--debug", action="store_true", help="show the traceback of an internal error"
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for name in _COMMANDS:
        importlib.import_module(f"beztraj.cli.{name}").register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the process exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        code: int = args.run(args)
    except InputError as err:
        sys.stderr.write(f"beztraj: error: {err}\n")
        return EXIT_INPUT
    except KeyboardInterrupt:
        sys.stderr.write("beztraj: interrupted\n")
        return 130
    except Exception as err:  # the last line of defence of the CLI
        if args.debug:
            traceback.print_exc()
        sys.stderr.write(
            f"beztraj: internal error: {type(err).__name__}: {err}\n"
            "beztraj: this is a bug; please report it with the command and input "
            "(rerun with --debug for the traceback)\n"
        )
        return EXIT_INTERNAL
    return code


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
