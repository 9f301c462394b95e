"""``aajet report RUN_DIR [RUN_DIR ...] [--out DIR] [--json]``: finished runs against the theory.

Reads the run folders written by ``aajet run`` (their resolved case, ``statistics/summary.json``
and ``statistics/axial.csv``) and writes a comparison of their centreline particle velocity
with each other and with the 1-D theory (paper Fig. 5: semi-resolved against unresolved
CFD-DEM): ``comparison.md``, ``comparison.csv``, ``comparison.json`` and
``figures/centreline_comparison.png`` (:mod:`aajet.study.comparison`). Nothing is simulated.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

from aajet.cli import EXIT_FAILURE, EXIT_INVALID_INPUT, EXIT_OK
from aajet.cli._case import folder_argument
from aajet.config import ConfigError


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``report`` sub-command."""
    parser = subparsers.add_parser(
        "report",
        help="compare finished runs with each other and with the 1-D theory (paper Fig. 5)",
        description="Compare the centreline particle velocity of finished runs (folders "
        "written by `aajet run`) at the nozzle exit and the free-jet plane with each other "
        "and with the 1-D theory of each run's case, e.g. zhu2021_baseline against "
        "zhu2021_baseline_unresolved. Writes comparison.md, comparison.csv, comparison.json "
        "and figures/centreline_comparison.png.",
    )
    parser.add_argument("runs", nargs="+", metavar="RUN_DIR", help="run folders of `aajet run`")
    parser.add_argument(
        "--out", metavar="DIR", type=folder_argument, default=None,
        help="output folder (default: <parent of the first RUN_DIR>/comparison)",
    )  # fmt: skip
    parser.add_argument(
        "--json", action="store_true", help="print the comparison rows as one JSON object"
    )
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Write the comparison; 0 done, 2 a folder is not a finished run, 1 writing failed."""
    from aajet.io.json_file import to_json_value
    from aajet.study.comparison import read_run, write_comparison

    try:
        runs = [read_run(path) for path in args.runs]
    except (FileNotFoundError, ValueError, ConfigError) as error:
        print(f"aajet report: {error}", file=sys.stderr)
        return EXIT_INVALID_INPUT
    for record in runs:  # a stopped run is reported, but never as if it had finished
        status = record.summary.get("status", "completed")
        if status != "completed":
            print(f"aajet report: note: {record.path} has status {status!r}: its statistics "
                  f"cover {record.summary.get('simulated_time_s', 0.0) * 1e3:.4g} ms "
                  "simulated", file=sys.stderr)  # fmt: skip
    out = Path(args.out) if args.out else Path(args.runs[0]).resolve().parent / "comparison"
    try:
        result = write_comparison(runs, out)
    except (OSError, ValueError) as error:
        print(f"aajet report: {error}", file=sys.stderr)
        return EXIT_FAILURE
    if args.json:
        print(json.dumps(to_json_value(result), indent=2))
        return EXIT_OK
    from aajet.post.precision import with_error

    for row in result["rows"]:
        dev = row["exit_deviation_from_theory"]
        ref = row["exit_theory_velocity_m_per_s"]
        theory = f"theory {ref:.1f} m/s"
        if math.isfinite(dev):
            sem = row["exit_centerline_velocity_sem_m_per_s"]
            u_c = with_error(row["exit_centerline_velocity_m_per_s"], sem, "m/s")
            deviation = with_error(100 * dev, 100 * sem / ref if ref else None, "%", signed=True)
            print(f"{row['run']}: exit centreline (r′ < R/4) {u_c}, {theory}, deviation "
                  f"{deviation}")  # fmt: skip
        else:
            print(f"{row['run']}: no centreline crossings of the exit plane; {theory}")
    if result["closest_at_exit"]:
        print(f"closest to the theory at the exit: {result['closest_at_exit']}")
    print(f"written to {out} (comparison.md)")
    return EXIT_OK
