"""Stand-in case runner for the sweep tests (the real one will be ``aajet.study.run_case``).

It follows the runner contract of :mod:`aajet.sweep.execute` with synthetic numbers derived from
the case's inlet pressure and abrasive mass flow rate, and imitates the run driver's gas cache:
``<gas_cache_dir>/<gas key>.json`` is "computed" (with a short sleep, so that two workers doing
the same computation at once would both log it) only when it is missing. Two logs in
``gas_cache_dir`` let the tests count: ``stand_in_calls.log`` (one line per call, the case
name) and ``stand_in_gas.log`` (one line per gas computation, the gas key).

With the environment variable ``AAJET_SWEEP_STAND_IN_CASE_SECONDS`` set, each case sleeps that
long after its gas state (the coupled run), and ``stand_in_times.log`` gets one line
``name,start,end`` (``time.time()``) per call. :func:`gas_ready` is the runner module's gas probe.

A case whose name contains one of the comma-separated texts of the environment variable
``AAJET_SWEEP_STAND_IN_REJECT`` fails (after its gas state is cached). Workers of a local Dask
cluster inherit the environment and ``sys.path`` of the process that spawns them, so a test sets
the variable before :func:`aajet.sweep.run_sweep` starts its cluster; ``conftest.py`` puts this
folder on ``sys.path`` so that workers can import this module as ``sweep_stand_in``.
"""

from __future__ import annotations

import os
import time
from pathlib import Path
from typing import Any

from aajet.config import Case
from aajet.io import write_json
from aajet.sweep import gas_key

REJECT_ENV = "AAJET_SWEEP_STAND_IN_REJECT"
CASE_SECONDS_ENV = "AAJET_SWEEP_STAND_IN_CASE_SECONDS"
CALLS_LOG = "stand_in_calls.log"
GAS_LOG = "stand_in_gas.log"
TIMES_LOG = "stand_in_times.log"
GAS_SECONDS = 0.3


def _append(path: Path, line: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "a", encoding="utf-8") as fh:  # O_APPEND: one short write per line
        fh.write(line + "\n")


def read_log(path: Path) -> list[str]:
    """Lines of a stand-in log ([] if it does not exist)."""
    return path.read_text(encoding="utf-8").split() if path.is_file() else []


def synthetic_summary(case: Case) -> dict[str, Any]:
    """Plane statistics as smooth functions of p0 (gauge, Pa) and the mass flow rate (kg/s)."""
    p0 = case.gas.inlet_total_pressure
    mdot = case.particles.mass_flow_rate
    mean = 250.0 + 2.0e-4 * p0 - 1.0e5 * mdot  # m/s: rises with pressure, falls with loading
    share_1 = 0.3 + 1.0e3 * mdot
    planes = {}
    for plane, gain in (("exit_plane", 1.0), ("free_jet_plane", 1.3)):
        planes[plane] = {
            "crossings": int(round(1.0e8 * mdot)),
            "mean_axial_velocity": gain * mean,
            "centerline_axial_velocity": 1.15 * gain * mean,
            "region_shares": [share_1, 0.4, 1.0 - share_1 - 0.4],
            "gstar_max": 1.0e3 * gain * (1.0 + p0 / 1.0e6),
        }
    return {
        "schema_version": 1,
        "simulated_time_s": case.run.end_time,
        "particles_injected": int(round(1.0e9 * mdot)),
        "air_mass_flow_rate": 1.0e-10 * p0,
        **planes,
    }


def gas_ready(case: Case, gas_cache_dir: Path) -> bool:
    """The gas probe of the runner contract: the synthetic gas state file exists."""
    return (Path(gas_cache_dir) / f"{gas_key(case)}.json").is_file()


def run_case(case: Case, out_dir: Path, gas_cache_dir: Path | None) -> dict[str, Any]:
    """The stand-in runner: cached synthetic gas state, synthetic summary.json."""
    start = time.perf_counter()
    wall_start = time.time()
    cache = Path(gas_cache_dir)
    _append(cache / CALLS_LOG, case.name)
    key = gas_key(case)
    state = cache / f"{key}.json"
    if not state.is_file():
        _append(cache / GAS_LOG, key)
        time.sleep(GAS_SECONDS)
        write_json(state, {"gas_key": key, "inlet_total_pressure": case.gas.inlet_total_pressure})
    case_seconds = float(os.environ.get(CASE_SECONDS_ENV, "0"))
    if case_seconds > 0.0:
        time.sleep(case_seconds)
        _append(cache / TIMES_LOG, f"{case.name},{wall_start!r},{time.time()!r}")
    rejected = [t for t in os.environ.get(REJECT_ENV, "").split(",") if t]
    if any(text in case.name for text in rejected):
        raise ValueError(f"the stand-in runner rejects {case.name}")
    summary = synthetic_summary(case)
    summary["wall_time_s"] = time.perf_counter() - start
    write_json(Path(out_dir) / "statistics" / "summary.json", summary)
    return summary


def forgetful_run_case(case: Case, out_dir: Path, gas_cache_dir: Path | None) -> dict[str, Any]:
    """Breaks the contract: returns a summary without writing ``statistics/summary.json``."""
    return synthetic_summary(case)
