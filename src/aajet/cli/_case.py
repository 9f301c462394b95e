"""Case arguments shared by every command that takes a case: ``[CASE] [--set KEY=VALUE ...]``."""

from __future__ import annotations

import argparse
import sys
from typing import TextIO

from aajet.config import Case, ConfigError, load_case

CASE_HELP = (
    "case file (.toml) or name of a bundled case (e.g. quickstart); "
    "default: the built-in quickstart case"
)


def add_case_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the optional positional ``CASE`` and the repeatable ``--set KEY=VALUE`` option."""
    parser.add_argument("case", nargs="?", default=None, metavar="CASE", help=CASE_HELP)
    parser.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help='override one case value, e.g. --set gas.inlet_total_pressure="0.43 MPa" (repeatable)',
    )


def case_label(args: argparse.Namespace) -> str:
    """Return how to name the case given on the command line in messages."""
    return args.case if args.case is not None else "quickstart (built-in)"


def print_config_error(error: ConfigError, label: str, stream: TextIO | None = None) -> None:
    """Print every problem of ``error`` on its own line, under a header naming the case."""
    stream = stream if stream is not None else sys.stderr
    count = len(error.errors)
    print(f"{label}: invalid ({count} problem{'s' if count != 1 else ''})", file=stream)
    for line in error.lines:
        print(f"  {line}", file=stream)


def case_from_args(args: argparse.Namespace) -> Case:
    """Load the case named by ``args.case`` with ``args.overrides``.

    On invalid input, print every problem to stderr and exit with status 2
    (``raise SystemExit(2)``).
    """
    try:
        return load_case(args.case, getattr(args, "overrides", ()) or ())
    except ConfigError as error:
        print_config_error(error, case_label(args))
        raise SystemExit(2) from None
