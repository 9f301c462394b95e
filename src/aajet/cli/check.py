"""``aajet check [CASE] [--set KEY=VALUE ...]``: validate a case without running it."""

from __future__ import annotations

import argparse

from aajet.cli import EXIT_INVALID_INPUT, EXIT_OK
from aajet.cli._case import add_case_arguments, case_label, print_config_error
from aajet.config import ConfigError, load_case


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``check`` sub-command."""
    parser = subparsers.add_parser(
        "check",
        help="validate a case file without running it",
        description="Validate a case (file, bundled name or the default) and its --set "
        "overrides; print a summary, or every problem found (exit status 2).",
    )
    add_case_arguments(parser)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Print ``CASE: valid`` and a one-line summary (0), or every problem (2)."""
    label = case_label(args)
    try:
        case = load_case(args.case, args.overrides)
    except ConfigError as error:
        print_config_error(error, label)
        return EXIT_INVALID_INPUT
    print(f"{label}: valid")
    print(f"  {case.name}: {case.summary()}")
    return EXIT_OK
