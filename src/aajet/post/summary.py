"""The ``statistics/summary.json`` schema: plain dicts built from the post-processing results.

Layout (schema version 1); every number is SI, unit-less keys carry the unit in ``units``::

    {
      "schema_version": 1,
      "run": {...},                      # free-form, from the run driver (case, times, version)
      "exit_plane":     PLANE,           # nozzle exit z = L
      "free_jet_plane": PLANE,           # end of the free jet z = L + L_j (optional)
      "axial":          {...},           # optional, see axial_summary
      "gas_exit":       {...},           # optional, see gas_summary
    }

    PLANE = {
      "crossings": int,                  # crossings used (after the transient)
      "mean_axial_velocity": float,      # m/s, all crossings
      "centerline_axial_velocity": float,  # m/s, crossings with r' < centerline_radius_m
      "region_shares": [f1, f2, f3],     # sum 1 (null if no crossings)
      "gstar_max": float | null,         # 1/m (null without a gas centreline velocity)
      ... counts, bins, fit, zones (see plane_summary)
    }

NaN is written as ``null`` (strict JSON).
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from aajet.mesh.io.atomic import atomic_write_text
from aajet.post.axial import AxialProfile
from aajet.post.centreline import CENTRELINE_DEFINITION
from aajet.post.crossings import PlaneStatistics
from aajet.post.gas_profiles import GasExitProfile
from aajet.post.precision import significant

SCHEMA_VERSION = 1
#: Keys every plane sub-dict must have.
PLANE_KEYS = (
    "crossings",
    "mean_axial_velocity",
    "centerline_axial_velocity",
    "region_shares",
    "gstar_max",
)
PLANE_UNITS = {
    "mean_axial_velocity": "m/s",
    "mean_axial_velocity_sem": "m/s",
    "centerline_axial_velocity_fit_sem": "m/s",
    "gstar_max_sem": "1/m",
    "centerline_axial_velocity": "m/s",
    "centerline_axial_velocity_sem": "m/s",
    "centerline_axial_velocity_fit": "m/s",
    "region_shares": "1",
    "gstar_max": "1/m",
    "gas_centerline_exit_velocity": "m/s",
}


def json_ready(obj: Any) -> Any:
    """Convert numpy scalars/arrays to Python types and NaN/inf to None, recursively."""
    if isinstance(obj, Mapping):
        return {str(k): json_ready(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [json_ready(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return json_ready(obj.tolist())
    if isinstance(obj, np.bool_ | bool):
        return bool(obj)
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, float | np.floating):
        x = float(obj)
        return x if math.isfinite(x) else None
    return obj


def plane_summary(stats: PlaneStatistics) -> dict[str, Any]:
    """The summary sub-dict of one plane (``exit_plane`` / ``free_jet_plane``)."""
    sel, reg, fit = stats.selection, stats.regions, stats.fit
    out: dict[str, Any] = {
        "name": stats.name,
        "z_m": stats.z,
        "nozzle_radius_m": stats.nozzle_radius,
        "statistics_start_s": stats.statistics_start,
        "duration_s": round(stats.duration, 12),  # to 1 ps: no accumulated round-off
        "crossings": sel.count,
        "crossings_recorded": sel.total,
        "crossings_discarded_transient": sel.discarded_transient,
        "crossings_discarded_direction": sel.discarded_direction,
        "crossings_discarded_repeat": sel.discarded_repeat,
        "mean_axial_velocity": stats.mean_axial_velocity,
        "mean_axial_velocity_sem": stats.mean_axial_velocity_sem,
        "centerline_axial_velocity": stats.centerline_axial_velocity,
        "centerline_axial_velocity_sem": stats.centerline_axial_velocity_sem,
        "centerline_axial_velocity_fit": stats.centerline_axial_velocity_fit,
        "centerline_axial_velocity_fit_sem": fit.value_at_axis_sem,
        "centerline_radius_m": stats.centerline_radius,
        "centerline_definition": CENTRELINE_DEFINITION,
        "centerline_crossings": stats.centerline_count,
        "region_shares": reg.fraction,
        "region_shares_sem": reg.fraction_sem,
        "region_counts": reg.count,
        "region_edges_m": reg.edges,
        "gstar_max": None,
        "gstar_max_sem": None,
        "r_at_gstar_max_m": None,
        "gas_centerline_exit_velocity": None,
        "velocity_fit": {
            "degree": fit.degree,
            "powers": list(fit.powers),
            "coefficients": fit.coefficients,
            "rms_residual_m_per_s": fit.rms_residual,
        },
        "bins": {
            "edges_m": stats.bins.edges,
            "count": stats.axial_velocity.count,
            "u_z_mean_m_per_s": stats.axial_velocity.mean,
        },
        "units": dict(PLANE_UNITS),
    }
    tur = stats.turbophoresis
    if tur is not None:
        z = tur.zones
        out.update(
            gstar_max=tur.gstar_max,
            gstar_max_sem=tur.gstar_max_sem,
            r_at_gstar_max_m=tur.r_at_gstar_max,
            gas_centerline_exit_velocity=tur.gas_centerline_exit_velocity,
            gstar_zones={
                "edges_m": z.edges,
                "mean_gstar_per_m": z.mean_gstar,
                "mean_gstar_sem_per_m": z.mean_gstar_sem,
                "inner_small": z.inner_small,
                "middle_positive": z.middle_positive,
                "outer_negative": z.outer_negative,
                "matches_paper": z.matches_paper,
                "not_evaluable": dict(z.not_evaluable or {}),
            },
        )
    out["not_evaluable"] = not_evaluable_reasons(stats)
    return json_ready(out)


def not_evaluable_reasons(stats: PlaneStatistics) -> dict[str, str]:
    """Why each statistic of a plane that has no value could not be evaluated.

    Returns
    -------
    dict
        Summary key → reason, for the keys whose value is NaN / null.
    """
    sel = stats.selection
    start_ms = f"{significant(stats.statistics_start, 3, 1e3)} ms"
    core = f"{CENTRELINE_DEFINITION} = {significant(stats.centerline_radius, 3, 1e3)} mm"
    reasons: dict[str, str] = {}
    if sel.count == 0:
        none = (f"no crossing of this plane after the statistics start t = {start_ms} "
                f"({sel.total} recorded, {sel.discarded_transient} before it)")  # fmt: skip
        for key in ("mean_axial_velocity", "region_shares", "centerline_axial_velocity_fit",
                    "centerline_axial_velocity"):  # fmt: skip
            reasons[key] = none
    elif sel.count == 1:
        reasons["mean_axial_velocity_sem"] = "one crossing: no standard error"
    if sel.count and stats.centerline_count == 0:
        reasons["centerline_axial_velocity"] = f"no crossing with {core} after t = {start_ms}"
    elif stats.centerline_count == 1:
        reasons["centerline_axial_velocity_sem"] = f"one crossing with {core}: no standard error"
    if sel.count and not math.isfinite(stats.centerline_axial_velocity_fit):
        reasons["centerline_axial_velocity_fit"] = (
            f"{sel.count} crossings, fewer than the {len(stats.fit.powers)} fit coefficients"
        )
    tur = stats.turbophoresis
    if tur is None:
        reasons["gstar_max"] = "no gas centreline exit velocity U_g,c to normalise u′ with"
        reasons["gas_centerline_exit_velocity"] = "no gas exit profile given to the statistics"
    elif not math.isfinite(tur.gstar_max):
        reasons["gstar_max"] = ("no two neighbouring radial bins with ≥ 2 crossings each "
                                "(u′ needs two crossings per bin, G* two bins)")  # fmt: skip
    if "gstar_max" in reasons:
        reasons["r_at_gstar_max_m"] = reasons["gstar_max"]
    return reasons


def axial_summary(profile: AxialProfile) -> dict[str, Any]:
    """Key numbers of the axial profile: counts, peak drag and where, velocity at the exit."""
    c = profile.centres
    f = profile.drag_magnitude_mean
    ok = np.isfinite(f)
    i_max = int(np.nanargmax(f)) if ok.any() else -1
    exit_vel = math.nan
    if math.isfinite(profile.nozzle_length):
        inside = np.flatnonzero(profile.edges[1:] <= profile.nozzle_length * (1 + 1e-9))
        if inside.size:
            exit_vel = profile.axial_velocity_mean[inside[-1]]
    return json_ready(
        {
            "snapshots": profile.snapshots,
            "samples": profile.samples,
            "bin_width_m": float(np.mean(np.diff(profile.edges))),
            "axis_radius_m": profile.axis_radius,
            "statistics_start_s": profile.statistics_start,
            "drag_magnitude_max_N": f[i_max] if i_max >= 0 else None,
            "z_at_drag_max_m": c[i_max] if i_max >= 0 else None,
            "axial_velocity_last_nozzle_bin_m_per_s": exit_vel,
            "axial_velocity_max_m_per_s": (
                np.nanmax(profile.axial_velocity_mean)
                if np.isfinite(profile.axial_velocity_mean).any()
                else None
            ),
        }
    )


def gas_summary(gas: GasExitProfile) -> dict[str, Any]:
    """Key numbers of the gas exit profile."""
    return json_ready(
        {
            "plane_z_m": gas.plane_z,
            "gas_centerline_exit_velocity": gas.gas_centerline_exit_velocity,
            "mach_max": np.nanmax(gas.mach) if np.isfinite(gas.mach).any() else None,
            "cells": int(gas.cells.sum()),
            "layer_spacing_m": gas.layer_spacing,
            "units": {"gas_centerline_exit_velocity": "m/s"},
        }
    )


def build_summary(
    exit_plane: PlaneStatistics,
    free_jet_plane: PlaneStatistics | None = None,
    axial: AxialProfile | None = None,
    gas_exit: GasExitProfile | None = None,
    run: Mapping[str, Any] | None = None,
) -> dict[str, Any]:
    """The whole ``summary.json`` dict (see the module docstring)."""
    out: dict[str, Any] = {"schema_version": SCHEMA_VERSION, "run": json_ready(dict(run or {}))}
    out["exit_plane"] = plane_summary(exit_plane)
    if free_jet_plane is not None:
        out["free_jet_plane"] = plane_summary(free_jet_plane)
    if axial is not None:
        out["axial"] = axial_summary(axial)
    if gas_exit is not None:
        out["gas_exit"] = gas_summary(gas_exit)
    validate_summary(out)
    return out


def validate_summary(summary: Mapping[str, Any]) -> None:
    """Raise ``ValueError`` listing what is missing or inconsistent in a summary dict."""
    problems = []
    if summary.get("schema_version") != SCHEMA_VERSION:
        problems.append(f"schema_version must be {SCHEMA_VERSION}")
    if "exit_plane" not in summary:
        problems.append("missing 'exit_plane'")
    for plane in ("exit_plane", "free_jet_plane"):
        sub = summary.get(plane)
        if sub is None:
            continue
        problems += [f"{plane}: missing '{k}'" for k in PLANE_KEYS if k not in sub]
        shares = sub.get("region_shares")
        if shares is not None and len(shares) != 3:
            problems.append(f"{plane}: region_shares must have 3 entries")
        elif shares is not None and None not in shares and abs(sum(shares) - 1.0) > 1e-9:
            problems.append(f"{plane}: region_shares sum to {sum(shares)}, not 1")
    if problems:
        raise ValueError("invalid summary: " + "; ".join(problems))


def write_summary_json(path: str | os.PathLike, summary: Mapping[str, Any]) -> Path:
    """Write the summary as strict JSON (NaN → null), atomically; returns the path."""
    text = json.dumps(json_ready(summary), indent=2, allow_nan=False) + "\n"
    atomic_write_text(path, text)
    return Path(path)
