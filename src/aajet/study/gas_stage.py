"""The gas stage of a study: the steady gas flow that starts every coupled run, cached on disk.

The steady state depends only on the mesh and the gas settings, so it is stored under a key
made from those two sections of the resolved case (:func:`gas_cache_key`) and reused by every
later run, and by every case of a sweep that differs only in particle or coupling settings.
The cache entry is a one-file HDF5 checkpoint (:class:`aajet.io.CheckpointManager`): written
atomically and checksummed, so a crash during the write never leaves a corrupt cache.
"""

from __future__ import annotations

import logging
import math
import time
from pathlib import Path
from typing import Any

import numpy as np

from aajet import __version__
from aajet.config import Case
from aajet.config.identity import gas_state_key
from aajet.gas import GasModel, GasParams
from aajet.gas.diagnostics import centerline, exit_plane, first_shock_cell, inflow_outflow
from aajet.gas.initial import nozzle_initial_guess
from aajet.io import CheckpointManager
from aajet.mesh import Mesh
from aajet.study.progress import GasProgress

logger = logging.getLogger(__name__)

#: The cache key of a case's steady gas state (:func:`aajet.config.identity.gas_state_key`,
#: shared with the sweeps' gas groups).
gas_cache_key = gas_state_key


def centerline_positions(model: GasModel) -> np.ndarray:
    """Sample points z [m] along the jet axis, two per median cell size."""
    z = model.stencil.cell_centre[:, 2]
    n = max(2, int(round((z.max() - z.min()) / float(np.median(model.stencil.h)))) * 2)
    return np.linspace(z.min(), z.max(), n)


def gas_summary(
    model: GasModel, result: Any, nozzle_length: float, exit_radius: float
) -> dict[str, Any]:
    """The numbers of ``statistics/gas_summary.json`` (SI units, pressures absolute)."""
    inflow, outflow = inflow_outflow(model)
    plane = exit_plane(model, nozzle_length, exit_radius)
    prof = plane["profile"]
    axis = prof["r"] <= prof["r"][0] * (1.0 + 1e-6) + 1e-12  # the exit faces nearest the axis
    cl = centerline(model, centerline_positions(model))
    shock = first_shock_cell(cl, nozzle_length)
    p = model.params
    diameter = 2.0 * exit_radius
    # Crist, Sherman & Glass (AIAA J. 4 (1966) 68) Mach-disk distance from the exit total
    # pressure p₀e (physics.md §6): x_M ≈ 0.67 d_n √(p₀e/p_amb)
    p0_exit = plane["total_pressure_mass_mean"]
    mach_disk = 0.67 * diameter * math.sqrt(p0_exit / p.ambient_pressure)
    return {
        "air_mass_flow_rate": inflow,
        "outflow_mass_flow_rate": outflow,
        "mass_flow_imbalance": abs(inflow - outflow) / inflow if inflow > 0 else float("nan"),
        "nozzle_exit_mach_mean": plane["mach_area_mean"],
        "nozzle_exit_mach_mass_mean": plane["mach_mass_mean"],
        "nozzle_exit_centerline_mach": float(prof["Mach"][axis].mean()),
        "nozzle_exit_centerline_velocity": float(prof["u_z"][axis].mean()),
        "nozzle_exit_velocity_mean": plane["velocity_area_mean"],
        "nozzle_exit_pressure_mean": plane["pressure_area_mean"],
        "nozzle_exit_total_pressure_mean": p0_exit,
        "nozzle_exit_mass_flow_rate": plane["mass_flow_rate"],
        "max_mach": float(model.mach.max()),
        "centerline_first_mach_maximum_from_exit": shock["first_mach_maximum"],
        "centerline_first_mach_maximum": shock["mach_maximum"],
        "centerline_first_mach_minimum_from_exit": shock["first_mach_minimum_after_maximum"],
        "mach_disk_correlation_from_exit": mach_disk,
        "inlet_total_pressure": p.inlet_total_pressure,
        "ambient_pressure": p.ambient_pressure,
        "converged": bool(result.converged),
        "convergence_criterion": result.criterion,
        "steady_solver": getattr(result, "solver", "explicit"),
        "iterations": int(result.iterations),
        "residual": float(result.residual),
        "steady_tolerance": float(p.steady_tolerance),
        "steady_mass_flow_change": float(p.steady_mass_flow_change),
        "mass_flow_change": (
            float(result.mass_flow_change) if np.isfinite(result.mass_flow_change) else None
        ),
        "cells": int(model.stencil.n_cells),
    }


def solve_gas(
    case: Case,
    mesh: Mesh,
    max_iterations: int | None = None,
    progress: bool = False,
) -> tuple[GasModel, dict[str, Any]]:
    """Iterate the gas of ``case`` on ``mesh`` to its steady state (no cache).

    Returns
    -------
    model : GasModel
        At the steady state.
    summary : dict
        :func:`gas_summary` plus ``wall_time_s`` and ``solve_time_s`` [s].
    """
    t_start = time.perf_counter()
    params = GasParams.from_config(case)
    model = GasModel(mesh, params)
    nozzle_length = float(case.mesh.nozzle_length)
    exit_radius = 0.5 * float(case.mesh.nozzle_diameter)
    nozzle_initial_guess(model, nozzle_length)
    n_max = params.steady_iteration_limit if max_iterations is None else int(max_iterations)
    bar = GasProgress(n_max, progress)
    try:
        result = model.solve_steady(max_iterations=n_max, callback=bar, callback_every=20)
        summary = gas_summary(model, result, nozzle_length, exit_radius)
        bar.finish(summary)
    finally:
        bar.close()
    summary["wall_time_s"] = time.perf_counter() - t_start
    summary["solve_time_s"] = result.wall_time_s
    if not np.isfinite(summary["air_mass_flow_rate"]):
        raise ValueError("the gas solution diverged (non-finite mass flow rate)")
    if not result.converged:
        logger.warning(
            "gas steady state not converged after %d iterations (residual %.2e)",
            result.iterations, result.residual,
        )  # fmt: skip
    return model, summary


def gas_ready(case: Case, cache_dir: Path) -> bool:
    """True if ``cache_dir`` holds a valid steady gas state of ``case`` (sweep gas probe)."""
    folder = Path(cache_dir) / gas_cache_key(case)
    if not folder.is_dir():
        return False
    return CheckpointManager(folder, keep_last=1).latest_valid() is not None


def steady_gas(
    case: Case,
    mesh: Mesh,
    cache_dir: Path | None = None,
    max_iterations: int | None = None,
    progress: bool = False,
) -> tuple[GasModel, dict[str, Any]]:
    """The steady gas of ``case``: from the cache when there, else solved and cached.

    Parameters
    ----------
    case : Case
        Resolved case.
    mesh : Mesh
        Its mesh (:func:`aajet.mesh.build_mesh`).
    cache_dir : Path, optional
        Folder of the cache (one sub-folder per :func:`gas_cache_key`); None: no cache.
    max_iterations : int, optional
        Limit of the steady solve (default: the configured solver's,
        ``gas.implicit_max_iterations`` or ``gas.steady_max_iterations``).
    progress : bool
        Show a progress bar on stderr.

    Returns
    -------
    (GasModel, dict)
        The model at the steady state and its summary (``from_cache`` tells which).
    """
    key = gas_cache_key(case)
    manager = CheckpointManager(Path(cache_dir) / key, keep_last=1) if cache_dir else None
    if manager is not None:
        latest = manager.latest_valid()
        if latest is not None:
            data = manager.read(latest)
            model = GasModel(mesh, GasParams.from_config(case))
            if int(np.asarray(data["gas"]["q"]).shape[0]) == mesh.n_cells:
                model.set_state(data["gas"])
                model.evaluate_residual()  # face gradients for the diagnostics
                summary = dict(data["summary"], from_cache=True, cache_key=key)
                logger.info("steady gas state reused from %s", latest)
                return model, summary
            logger.warning("cached gas state %s does not match the mesh; recomputing", latest)
    model, summary = solve_gas(case, mesh, max_iterations=max_iterations, progress=progress)
    summary = dict(summary, from_cache=False, cache_key=key)
    if manager is not None and not summary["converged"]:
        logger.warning("the unconverged steady gas state is not cached")
    elif manager is not None:
        manager.write(
            {"gas": model.get_state(), "summary": summary, "aajet_version": __version__},
            time=0.0, step=int(summary["iterations"]), case_name=case.case.name, fingerprint=key,
        )  # fmt: skip
        logger.info("steady gas state cached under %s", manager.directory)
    return model, summary
