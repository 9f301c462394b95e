"""``aajet list-models [--json]``: the registered model names of every model key.

Models (flux schemes, limiters, turbulence, boundary conditions, contact and rolling models,
kernels, drag laws, …) are registered by name: config value = registry key = module name.
This lists, for every case-file key that selects a model, the names it accepts and its default,
straight from the schema (the same lists that validate a case file).
"""

from __future__ import annotations

import argparse
import json

from aajet.cli import EXIT_OK
from aajet.config import Case
from aajet.config.sections import SECTION_TYPES


def model_keys() -> list[dict[str, object]]:
    """Every model-selecting key: ``key`` (section.key), ``choices``, ``default``, ``help``."""
    defaults = Case()
    rows: list[dict[str, object]] = []
    for name, section_type in SECTION_TYPES.items():
        section = getattr(defaults, name)
        for key, spec in section_type.specs().items():
            if spec.kind == "choice":
                rows.append({"key": f"{name}.{key}", "choices": list(spec.choices),
                             "default": getattr(section, key), "help": spec.help})  # fmt: skip
    return rows


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``list-models`` sub-command."""
    parser = subparsers.add_parser(
        "list-models",
        help="list the registered model names of every model key (fluxes, kernels, drag, ...)",
        description="List every case-file key that selects a model, the registered names it "
        "accepts and its default (marked *). Set one with --set KEY=NAME or in the case file.",
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Print the model keys; returns the exit code."""
    rows = model_keys()
    if args.json:
        print(json.dumps({"models": rows}, indent=2))
        return EXIT_OK
    width = max(len(str(r["key"])) for r in rows)
    for r in rows:
        names = ", ".join(f"{c}*" if c == r["default"] else str(c) for c in r["choices"])
        print(f"{r['key']:<{width}}  {names}")
        print(f"{'':<{width}}  {r['help']}")
    print("(* default)")
    return EXIT_OK
