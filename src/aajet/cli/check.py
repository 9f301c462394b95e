"""``aajet check [CASE] [--set KEY=VALUE ...]``: validate a case without running it.

Two stages, both before any work: the case file's own rules (:func:`aajet.config.load_case`),
then the checks that need the mesher, the DEM, the gas and the 1-D theory
(:func:`aajet.study.preflight.preflight`: mesh size and memory, imported meshes, injection
patch, time steps, loading ratio, threads).
"""

from __future__ import annotations

import argparse

from aajet.cli import EXIT_INVALID_INPUT, EXIT_OK
from aajet.cli._case import (
    add_case_arguments,
    case_label,
    print_config_error,
    with_unquoted_hint,
)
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
        from aajet.study.preflight import preflight

        preflight(case)
    except ConfigError as error:
        shown = with_unquoted_hint(error, args)
        print_config_error(shown, label if shown is error else "aajet check")
        return EXIT_INVALID_INPUT
    print(f"{label}: valid")
    print(f"  {case.name}: {case.summary()}")
    return EXIT_OK
