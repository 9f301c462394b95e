"""``aajet sweep SWEEP [--scheduler ADDRESS] [--workers N] [--no-resume] [--dry-run]``.

Runs a parameter study (a sweep file or a bundled sweep, see :mod:`aajet.sweep.spec`) on Dask and
writes its comparison report. Exit status: 0 every case finished, 1 some case failed (after the
report), 2 invalid sweep file, case values or runner.
"""

from __future__ import annotations

import argparse
import sys

from aajet.cli import EXIT_FAILURE, EXIT_INVALID_INPUT, EXIT_OK
from aajet.cli._case import folder_argument, print_config_error
from aajet.config import ConfigError


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {value}")
    return value


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``sweep`` sub-command."""
    parser = subparsers.add_parser(
        "sweep",
        help="run a parameter study on Dask and compare the cases",
        description="Run every case of a sweep file (a base case plus the parameters to vary) "
        "as independent Dask tasks, on a local cluster or an existing scheduler, then write "
        "report.md, comparison.csv and figures into the sweep's output folder. Finished cases "
        "are skipped on a re-run, failed ones are run again.",
    )
    parser.add_argument(
        "sweep",
        metavar="SWEEP",
        help="sweep file (.toml) or name of a bundled sweep (e.g. zhu2021_operating_grid)",
    )
    parser.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        default=None,
        help="address of a running Dask scheduler (e.g. tcp://host:8786, one started by "
        "dask-jobqueue); default: start a local cluster",
    )
    parser.add_argument(
        "--workers",
        type=_positive_int,
        default=None,
        metavar="N",
        help="worker processes of the local cluster (default: the CPU cores; never more than "
        "the cases to run)",
    )
    parser.add_argument(
        "--output",
        metavar="DIR",
        type=folder_argument,
        default=None,
        help="results folder of the sweep (default: sweep.output of the file)",
    )
    parser.add_argument(
        "--no-resume",
        dest="resume",
        action="store_false",
        help="run every case again, also those finished in an earlier run",
    )
    parser.add_argument(
        "--dry-run",
        action="store_true",
        help="validate the sweep and list its cases without running anything",
    )
    parser.set_defaults(func=run)


def _dry_run(spec) -> int:
    from aajet.sweep import runner_problem
    from aajet.sweep.outcome import earlier_status

    keys = ", ".join(spec.parameter_keys)
    print(f"{spec.name}: valid, {len(spec.cases)} cases ({spec.mode} over {keys})")
    print(f"  base case: {spec.base}; output: {spec.output}")
    problem = runner_problem(spec.runner)
    print(f"  runner: {spec.runner}" + (f" (not importable here: {problem})" if problem else ""))
    labels = {"completed": "finished", "none": "to run", "killed": "stopped, to resume"}
    for sc in spec.cases:
        status = earlier_status(sc)
        state = labels.get(status, status)
        if status in ("interrupted", "incomplete"):
            state += ", to resume"
        elif status == "failed":
            state += ", to run again"
        values = ", ".join(f"{k} = {v!r}" for k, v in sc.parameters)
        print(f"  {sc.name}: {values}; gas {sc.gas_key}; {state}")
    return EXIT_OK


def run(args: argparse.Namespace) -> int:
    """Validate, then dry-run (list the cases) or run the sweep; return the exit status."""
    import logging

    from tqdm import tqdm

    from aajet.sweep import load_sweep, run_sweep

    try:
        spec = load_sweep(args.sweep, output=args.output)
    except ConfigError as error:
        print_config_error(error, args.sweep)
        return EXIT_INVALID_INPUT
    if args.dry_run:
        return _dry_run(spec)
    if getattr(args, "verbose", 0) < 2:  # Dask's scheduler and nanny chatter only with -vv
        import distributed  # noqa: F401  (its import configures the "distributed" loggers)

        logging.getLogger("distributed").setLevel(logging.WARNING)
    bar = tqdm(total=len(spec.cases), desc=spec.name, unit="case", file=sys.stderr)

    def progress(outcome) -> None:
        bar.update(1)
        note = "skipped" if outcome.skipped else outcome.status
        bar.set_postfix_str(f"{outcome.name}: {note}")
        if outcome.status == "failed":
            error = outcome.error or {}
            bar.write(f"FAILED {outcome.name}: {error.get('type')}: {error.get('message')}")

    try:
        result = run_sweep(
            spec,
            scheduler_address=args.scheduler,
            n_workers=args.workers,
            resume=args.resume,
            progress=progress,
        )
    except ConfigError as error:
        bar.close()
        print_config_error(error, args.sweep)
        return EXIT_INVALID_INPUT
    except KeyboardInterrupt:
        bar.close()
        print(f"{spec.name}: interrupted; run the same command again to resume", file=sys.stderr)
        return EXIT_FAILURE
    bar.close()
    finished, skipped, failed = result.finished, result.skipped, result.failed
    print(
        f"{spec.name}: {len(finished)} of {len(spec.cases)} cases finished "
        f"({len(skipped)} skipped: finished earlier), {len(failed)} failed"
    )
    for name in failed:
        error = result.outcomes[name].error or {}
        print(f"  failed: {name}: {error.get('type')}: {error.get('message')}")
    print(f"  report: {result.report_path}")
    print(f"  table:  {result.comparison_path}")
    return EXIT_FAILURE if failed else EXIT_OK
