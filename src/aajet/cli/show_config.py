"""``aajet show-config [CASE] [--set KEY=VALUE ...]``: print the fully resolved case as TOML."""

from __future__ import annotations

import argparse

from aajet.cli import EXIT_OK
from aajet.cli._case import add_case_arguments, case_from_args
from aajet.config import case_to_toml


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``show-config`` sub-command."""
    parser = subparsers.add_parser(
        "show-config",
        help="print the fully resolved case (every key, with units and help) as TOML",
        description="Print the case with every default filled in, as a TOML case file that "
        "loads back to the same case.",
    )
    add_case_arguments(parser)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Print the resolved TOML; invalid input exits with status 2."""
    case = case_from_args(args)
    print(case_to_toml(case), end="")
    return EXIT_OK
