"""One sweep case on a worker: resolve the runner, run it, record success or failure on disk.

The runner contract
-------------------
A runner is a plain importable function, named by ``"package.module:function"`` (or
``"package.module.function"``)::

    run_case(case: aajet.config.Case, out_dir: pathlib.Path,
             gas_cache_dir: pathlib.Path | None) -> dict

It runs ``case`` into ``out_dir``, writes ``out_dir/statistics/summary.json`` (see
:data:`SUMMARY_KEYS` and :data:`PLANE_KEYS`) and returns that dict; it raises on failure. The gas
steady state is cached in ``gas_cache_dir``, keyed by the mesh and gas settings. The sweep calls
it in a Dask worker process, so it must be importable there (installed, or on the ``sys.path``
that a local cluster's spawned workers inherit from the calling process).

A case is *finished* when its ``statistics/summary.json`` exists, parses as a JSON object and
has status ``completed`` (or no status); a failed case has ``FAILED.json`` (error type,
message, traceback) instead, or a summary with status ``failed``.

Optionally, the runner's module also defines::

    gas_ready(case: aajet.config.Case, gas_cache_dir: pathlib.Path) -> bool

True once the gas steady state of ``case`` is in the cache. The sweep then starts the other
cases of a gas group as soon as the first one has cached its gas state, rather than when it has
finished (``aajet.study`` defines it).
"""

from __future__ import annotations

import importlib
import logging
import socket
import time
import traceback
from collections.abc import Callable, Mapping
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from aajet.config import Case
from aajet.io import read_json, write_json

logger = logging.getLogger(__name__)

SUMMARY_FILE = Path("statistics") / "summary.json"
FAILED_FILE = "FAILED.json"
#: Top-level summary keys the comparison report reads (also looked up under ``"run"``).
SUMMARY_KEYS = ("simulated_time_s", "wall_time_s", "particles_injected", "air_mass_flow_rate")
#: Keys of each of ``exit_plane`` and ``free_jet_plane``.
PLANE_KEYS = (
    "crossings",
    "mean_axial_velocity",
    "centerline_axial_velocity",
    "region_shares",
    "gstar_max",
)
PLANES = ("exit_plane", "free_jet_plane")

Runner = Callable[[Case, Path, "Path | None"], Mapping[str, Any]]


class RunnerContractError(RuntimeError):
    """The runner returned without doing what the contract asks (no summary.json, not a dict)."""


def _split_runner_path(path: str) -> tuple[str, str]:
    """``"package.module:function"`` or ``"package.module.function"`` → (module, function)."""
    module_name, sep, attr = path.partition(":")
    if not sep:
        module_name, _, attr = path.rpartition(".")
    return module_name, attr


def resolve_runner(path: str) -> Runner:
    """Import the runner named by ``"package.module:function"`` or ``"package.module.function"``.

    Raises
    ------
    ValueError : the name has no module part.
    ImportError, AttributeError : the module or the function does not exist.
    TypeError : the object named is not callable.
    """
    module_name, attr = _split_runner_path(path)
    if not module_name or not attr:
        raise ValueError(f"runner {path!r}: expected 'package.module:function'")
    obj: Any = importlib.import_module(module_name)
    for part in attr.split("."):
        obj = getattr(obj, part)
    if not callable(obj):
        raise TypeError(f"runner {path!r} is a {type(obj).__name__}, not a function")
    return obj


GasProbe = Callable[[Case, Path], bool]


def resolve_gas_probe(path: str) -> GasProbe | None:
    """The ``gas_ready`` function of the runner's module (see the contract), or None."""
    module_name, _ = _split_runner_path(path)
    try:
        probe = getattr(importlib.import_module(module_name), "gas_ready", None)
    except ImportError:
        return None
    return probe if callable(probe) else None


def runner_problem(path: str) -> str | None:
    """Return why the runner ``path`` cannot be imported here, or ``None`` if it can."""
    try:
        resolve_runner(path)
    except (ImportError, AttributeError, ValueError, TypeError) as exc:
        return f"{type(exc).__name__}: {exc}"
    return None


def read_summary(out_dir: Path) -> dict[str, Any] | None:
    """Return the parsed ``statistics/summary.json`` of a case folder, ``None`` if unfinished."""
    path = Path(out_dir) / SUMMARY_FILE
    if not path.is_file():
        return None
    try:
        summary = read_json(path)
    except (OSError, ValueError) as exc:
        logger.warning("%s does not parse (%s): the case counts as unfinished", path, exc)
        return None
    return summary if isinstance(summary, dict) else None


def missing_keys(summary: Mapping[str, Any]) -> list[str]:
    """Return the contract keys absent from a summary (``run.<key>`` counts as present)."""
    run = summary.get("run") if isinstance(summary.get("run"), Mapping) else {}
    missing = [k for k in SUMMARY_KEYS if k not in summary and k not in run]
    for plane in PLANES:
        sub = summary.get(plane)
        if not isinstance(sub, Mapping):
            missing.append(plane)
            continue
        missing += [f"{plane}.{k}" for k in PLANE_KEYS if k not in sub]
    return missing


def _now() -> str:
    return datetime.now(UTC).isoformat(timespec="seconds")


def error_record(case_name: str, exc: BaseException, wall_time_s: float | None) -> dict[str, Any]:
    """Return the ``FAILED.json`` content for an exception (type, message, traceback text)."""
    return {
        "case": case_name,
        "status": "failed",
        "type": type(exc).__name__,
        "message": str(exc),
        "traceback": "".join(traceback.format_exception(exc)),
        "host": socket.gethostname(),
        "wall_time_s": wall_time_s,
        "time": _now(),
    }


def write_failure(out_dir: Path, record: Mapping[str, Any]) -> Path:
    """Write ``FAILED.json`` into the case folder, atomically."""
    return write_json(Path(out_dir) / FAILED_FILE, record)


def execute_case(
    runner: str, case: Case, out_dir: Path, gas_cache_dir: Path | None
) -> dict[str, Any]:
    """Run one case with the runner named ``runner``; never raises for a failed case.

    Any ``statistics/summary.json`` and ``FAILED.json`` left in ``out_dir`` by an earlier try
    are removed first, so that only this try decides whether the case is finished.

    Parameters
    ----------
    runner : dotted name of the runner (see the module docstring).
    case : the validated case.
    out_dir : its results folder (created).
    gas_cache_dir : the shared gas steady-state cache folder, passed on to the runner.

    Returns
    -------
    ``{"case", "status": "finished", "wall_time_s", "summary_path", "summary", "missing_keys"}``
    or, when the runner raised or broke the contract, the :func:`error_record` (also written
    to ``out_dir/FAILED.json``).
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    for stale in (out_dir / SUMMARY_FILE, out_dir / FAILED_FILE):
        stale.unlink(missing_ok=True)
    start = time.perf_counter()
    logger.info("case %s: starting in %s", case.name, out_dir)
    try:
        function = resolve_runner(runner)
        returned = function(case, out_dir, gas_cache_dir)
        summary = read_summary(out_dir)
        if summary is None:
            raise RunnerContractError(
                f"runner {runner} returned without writing a valid {SUMMARY_FILE}"
            )
        if summary.get("status", "completed") != "completed":
            raise RunnerContractError(
                f"runner {runner} returned, but {SUMMARY_FILE} has status "
                f"{summary.get('status')!r}, not 'completed'"
            )
        if not isinstance(returned, Mapping):
            raise RunnerContractError(
                f"runner {runner} returned {type(returned).__name__}, not the summary dict"
            )
    except Exception as exc:
        wall = time.perf_counter() - start
        record = error_record(case.name, exc, wall)
        write_failure(out_dir, record)
        # INFO: the client reports failures; the traceback is in FAILED.json
        logger.info("case %s failed after %.1f s: %s: %s", case.name, wall, record["type"], exc)
        return record
    wall = time.perf_counter() - start
    missing = missing_keys(summary)
    if missing:
        logger.info("case %s: summary lacks %s", case.name, ", ".join(missing))
    logger.info("case %s: finished in %.1f s", case.name, wall)
    return {
        "case": case.name,
        "status": "finished",
        "wall_time_s": wall,
        "summary_path": str(out_dir / SUMMARY_FILE),
        "summary": summary,
        "missing_keys": missing,
        "time": _now(),
    }
