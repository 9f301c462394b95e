"""``aajet cases``: list the case files and the sweep files bundled with aajet."""

from __future__ import annotations

import argparse
import json
from typing import Any

from aajet.cli import EXIT_OK
from aajet.config import load_case
from aajet.config.loader import bundled_case_names, bundled_case_path


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``cases`` sub-command."""
    parser = subparsers.add_parser(
        "cases",
        help="list the bundled cases and sweeps (use a name wherever a CASE or SWEEP is expected)",
        description="List the case files and the sweep files shipped with aajet, with their "
        "descriptions. Any command that takes a CASE accepts a case name, `aajet sweep` a "
        "sweep name; `aajet show-config NAME` prints a case in full, `aajet sweep NAME "
        "--dry-run` the cases of a sweep, and `--path` prints where each file is so you can "
        "copy and edit it.",
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--path", action="store_true", help="also print each file's path")
    parser.set_defaults(func=run)


def case_rows() -> list[dict[str, Any]]:
    """One row per bundled case: ``name``, ``description``, ``path``."""
    rows = []
    for name in bundled_case_names():
        case = load_case(name)
        rows.append(
            {"name": name, "description": case.case.description,
             "path": str(bundled_case_path(name))}
        )  # fmt: skip
    return rows


def sweep_rows() -> list[dict[str, Any]]:
    """One row per bundled sweep: ``name``, ``description``, ``base``, ``cases``, ``path``."""
    from aajet.sweep.spec import bundled_sweep_names, load_sweep, resolve_sweep_source

    rows = []
    for name in bundled_sweep_names():
        spec = load_sweep(name)
        rows.append(
            {"name": name, "description": spec.description, "base": spec.base,
             "cases": len(spec.cases), "path": str(resolve_sweep_source(name))}
        )  # fmt: skip
    return rows


def run(args: argparse.Namespace) -> int:
    """List the bundled cases and sweeps; returns the exit code."""
    cases, sweeps = case_rows(), sweep_rows()
    if args.json:
        print(json.dumps({"cases": cases, "sweeps": sweeps}, indent=2))
        return EXIT_OK
    width = max((len(r["name"]) for r in cases + sweeps), default=4)
    print("Cases (aajet run NAME, aajet check NAME, aajet show-config NAME):")
    for r in cases:
        print(f"  {r['name']:<{width}}  {r['description']}")
        if args.path:
            print(f"  {'':<{width}}  {r['path']}")
    print()
    print("Sweeps (aajet sweep NAME; aajet sweep NAME --dry-run lists their cases):")
    for r in sweeps:
        count = f"{r['cases']} case{'s' if r['cases'] != 1 else ''}"
        print(f"  {r['name']:<{width}}  {r['description']} ({count}, base {r['base']})")
        if args.path:
            print(f"  {'':<{width}}  {r['path']}")
    return EXIT_OK
