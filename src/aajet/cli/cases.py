"""``aajet cases``: list the case files bundled with aajet."""

from __future__ import annotations

import argparse
import json

from aajet.cli import EXIT_OK
from aajet.config import load_case
from aajet.config.loader import bundled_case_names, bundled_case_path


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``cases`` sub-command."""
    parser = subparsers.add_parser(
        "cases",
        help="list the bundled cases (use a name wherever a CASE is expected)",
        description="List the case files shipped with aajet, with their descriptions. "
        "Any command that takes a CASE accepts these names; `aajet show-config NAME` prints "
        "a case in full, `--path` prints where its file is so you can copy and edit it.",
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--path", action="store_true", help="also print each case file's path")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """List the bundled cases; returns the exit code."""
    rows = []
    for name in bundled_case_names():
        case = load_case(name)
        rows.append(
            {
                "name": name,
                "description": case.case.description,
                "path": str(bundled_case_path(name)),
            }
        )
    if args.json:
        print(json.dumps({"cases": rows}, indent=2))
        return EXIT_OK
    width = max((len(r["name"]) for r in rows), default=4)
    for r in rows:
        print(f"{r['name']:<{width}}  {r['description']}")
        if args.path:
            print(f"{'':<{width}}  {r['path']}")
    return EXIT_OK
