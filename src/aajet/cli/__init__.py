"""Command-line interface: ``aajet <command> ...``.

Each command lives in its own module of this package and exposes
``register(subparsers) -> None``, which adds its sub-parser and sets ``func`` (a callable taking
the parsed ``argparse.Namespace`` and returning the process exit code). Modules are discovered
automatically, so adding a command never edits this file.

Exit codes: 0 success, 1 run-time failure, 2 invalid input (case file, options).
"""

from __future__ import annotations

import argparse
import importlib
import logging
import os
import pkgutil
import shlex
import sys
from collections.abc import Sequence

from aajet import __version__

EXIT_OK = 0
EXIT_FAILURE = 1
EXIT_INVALID_INPUT = 2


def build_parser() -> argparse.ArgumentParser:
    """Return the top-level parser with every discovered sub-command registered."""
    parser = argparse.ArgumentParser(
        prog="aajet",
        description="Semi-resolved CFD-DEM simulator of micro-abrasive air jets (Zhu et al. 2021).",
    )
    parser.add_argument("--version", action="version", version=f"aajet {__version__}")
    parser.add_argument(
        "-v", "--verbose", action="count", default=0, help="more log output (-vv for debug)"
    )
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    package = sys.modules[__name__]
    for info in sorted(pkgutil.iter_modules(package.__path__), key=lambda m: m.name):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"{__name__}.{info.name}")
        register = getattr(module, "register", None)
        if register is not None:
            register(subparsers)
    for sub in subparsers.choices.values():  # -v also after the sub-command: aajet check -v
        sub.add_argument(
            "-v", "--verbose", action="count", default=argparse.SUPPRESS,
            help="more log output (-vv for debug)",
        )  # fmt: skip
    return parser


def _stray_arguments(parser: argparse.ArgumentParser, extra: list[str], args: argparse.Namespace):
    """Refuse arguments argparse did not take; a unit split off a ``--set`` value is named."""
    from aajet.cli._case import print_config_error, unquoted_value_hint

    overrides = list(getattr(args, "overrides", ()) or ())
    for token in extra:
        hint = unquoted_value_hint(token, overrides)
        if hint is not None:
            print_config_error(hint, f"aajet {args.command}")
            return EXIT_INVALID_INPUT
    parser.error(f"unrecognized arguments: {' '.join(extra)}")
    return EXIT_INVALID_INPUT  # pragma: no cover - parser.error exits


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``aajet`` console script; returns the exit code."""
    parser = build_parser()
    args, extra = parser.parse_known_args(argv)
    if extra:
        return _stray_arguments(parser, extra, args)
    #: the command line as given, recorded by the commands that write a run folder
    args.command_line = shlex.join(["aajet", *(sys.argv[1:] if argv is None else argv)])
    level = (logging.WARNING, logging.INFO, logging.DEBUG)[min(args.verbose, 2)]
    logging.basicConfig(level=level, format="%(levelname)s %(name)s: %(message)s")
    # the run log (log.txt) lowers the aajet logger to INFO; the terminal keeps its own level
    for handler in logging.getLogger().handlers:
        handler.setLevel(level)
    if not getattr(args, "func", None):
        parser.print_help()
        return EXIT_INVALID_INPUT
    try:
        return int(args.func(args))
    except BrokenPipeError:
        # the reader of stdout went away (``aajet ... | head``): not an error of the command.
        # Point stdout at /dev/null so that the interpreter's final flush does not fail again.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
        return EXIT_OK


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
