"""Parameter studies on Dask: ``aajet sweep SWEEP.toml``.

A sweep file names a base case and the case-file keys to vary (a grid or zipped lists). Every
generated case is validated before any work, then run as an independent Dask task, into its own
folder ``<output>/cases/<case>``, by the case runner (``aajet.study:run_sweep_case`` unless the
sweep file names another, see :mod:`aajet.sweep.execute` for its contract). Cases that differ
only in particle settings share one gas steady state; failed cases are recorded and the others
go on; a re-run skips finished cases. The sweep ends with a comparison report (paper
Figs. 14-16).

Public API
----------
load_sweep : read, validate and expand a sweep file (or a bundled sweep by name).
sweep_from_dict : the same from parsed TOML data.
SweepSpec, SweepCase : the validated sweep and its cases.
gas_key : the hash of a case's mesh and gas settings that groups cases sharing a gas state.
run_sweep : run the cases on a local cluster or an existing Dask scheduler; returns a
    :class:`SweepResult` of :class:`CaseOutcome` s.
write_sweep_report : ``report.md``, ``comparison.csv`` and ``figures/*.png``.
resolve_runner, execute_case : the runner look-up and the task run on a worker.
bundled_sweep_names : the sweeps shipped in ``aajet/cases/sweeps``.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING

from aajet.sweep.execute import (
    FAILED_FILE,
    SUMMARY_FILE,
    RunnerContractError,
    execute_case,
    read_summary,
    resolve_runner,
    runner_problem,
)
from aajet.sweep.outcome import STATE_FILE, CaseOutcome, SweepResult, write_state
from aajet.sweep.runner import run_sweep
from aajet.sweep.spec import (
    DEFAULT_RUNNER,
    SweepCase,
    SweepSpec,
    bundled_sweep_names,
    case_fingerprint,
    case_slug,
    gas_key,
    load_sweep,
    sweep_from_dict,
)

if TYPE_CHECKING:
    from aajet.sweep.report import SweepReport


def write_sweep_report(spec: SweepSpec, outcomes: Mapping[str, CaseOutcome]) -> SweepReport:
    """Write ``report.md``, ``comparison.csv`` and ``figures/*.png`` of a sweep.

    See :func:`aajet.sweep.report.write_sweep_report`; imported on first use (matplotlib), so
    that loading and validating a sweep stays fast.
    """
    from aajet.sweep.report import write_sweep_report as write

    return write(spec, outcomes)


__all__ = [
    "DEFAULT_RUNNER",
    "FAILED_FILE",
    "STATE_FILE",
    "SUMMARY_FILE",
    "CaseOutcome",
    "RunnerContractError",
    "SweepCase",
    "SweepResult",
    "SweepSpec",
    "bundled_sweep_names",
    "case_fingerprint",
    "case_slug",
    "execute_case",
    "gas_key",
    "load_sweep",
    "read_summary",
    "resolve_runner",
    "run_sweep",
    "runner_problem",
    "sweep_from_dict",
    "write_state",
    "write_sweep_report",
]
