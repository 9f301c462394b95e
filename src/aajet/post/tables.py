"""CSV tables of ``statistics/``: exit_plane.csv, free_jet_plane.csv, regions.csv, axial.csv.

Column names carry their units (``r_m``, ``u_z_mean_m_per_s``, ``drag_magnitude_mean_N``); one
header line, comma-separated, numbers written exactly (shortest round-trip text), NaN as
``nan``. Files are written atomically by :func:`aajet.io.csv_table.write_csv`;
:func:`read_axial_csv` reads ``axial.csv`` back into an :class:`AxialProfile`.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from aajet.io.csv_table import read_csv, write_csv
from aajet.post.axial import AxialProfile
from aajet.post.crossings import PlaneStatistics
from aajet.post.gas_profiles import GasExitProfile


def plane_columns(stats: PlaneStatistics) -> dict[str, np.ndarray]:
    """Per-radial-bin columns of one plane."""
    b, v, c = stats.bins, stats.axial_velocity, stats.concentration
    cols: dict[str, np.ndarray] = {
        "r_inner_m": b.edges[:-1],
        "r_outer_m": b.edges[1:],
        "r_m": b.centres,
        "count": v.count,
        "u_z_mean_m_per_s": v.mean,
        "u_z_std_m_per_s": v.std,
        "u_z_sem_m_per_s": v.sem,
        "u_z_fit_m_per_s": stats.fit(b.centres),
        "number_flux_per_m2_per_s": c.flux,
        "number_flux_sem_per_m2_per_s": c.flux_sem,
        "area_pdf_per_m2": c.pdf,
        "area_pdf_sem_per_m2": c.pdf_sem,
    }
    t = stats.turbophoresis
    nan = np.full(b.size, np.nan)
    cols["u_r_mean_m_per_s"] = nan if t is None else t.radial_velocity_mean
    cols["u_r_rms_m_per_s"] = nan if t is None else t.radial_velocity_rms
    cols["u_r_rms_over_U_gc"] = nan if t is None else t.normalised_rms
    cols["gstar_per_m"] = nan if t is None else t.gstar
    cols["u_r_rms_over_U_gc_sem"] = nan if t is None else t.normalised_rms_sem
    cols["gstar_sem_per_m"] = nan if t is None else t.gstar_sem
    return cols


def write_plane_csv(path: str | os.PathLike, stats: PlaneStatistics) -> Path:
    """``exit_plane.csv`` / ``free_jet_plane.csv``: one row per radial bin."""
    return write_csv(path, plane_columns(stats))


def write_regions_csv(path: str | os.PathLike, planes: Sequence[PlaneStatistics]) -> Path:
    """``regions.csv``: one row per plane and region (1–3)."""
    cols: dict[str, list] = {
        k: [] for k in ("plane", "region", "r_inner_m", "r_outer_m", "count", "share", "share_sem")
    }
    for s in planes:
        e = s.regions.edges
        bounds = ((0.0, e[0]), (e[0], e[1]), (e[1], np.inf))
        for i, (lo, hi) in enumerate(bounds):
            cols["plane"].append(s.name)
            cols["region"].append(i + 1)
            cols["r_inner_m"].append(lo)
            cols["r_outer_m"].append(hi)
            cols["count"].append(int(s.regions.count[i]))
            cols["share"].append(float(s.regions.fraction[i]))
            cols["share_sem"].append(float(s.regions.fraction_sem[i]))
    return write_csv(path, cols)


def write_axial_csv(path: str | os.PathLike, profile: AxialProfile) -> Path:
    """``axial.csv``: one row per axial bin."""
    return write_csv(
        path,
        {
            "z_inner_m": profile.edges[:-1],
            "z_outer_m": profile.edges[1:],
            "z_m": profile.centres,
            "count": profile.count,
            "u_z_mean_m_per_s": profile.axial_velocity_mean,
            "u_z_std_m_per_s": profile.axial_velocity_std,
            "drag_magnitude_mean_N": profile.drag_magnitude_mean,
            "drag_magnitude_std_N": profile.drag_magnitude_std,
            "drag_z_mean_N": profile.drag_axial_mean,
            "axis_count": profile.axis_count,
            "axis_u_z_mean_m_per_s": profile.axis_velocity_mean,
            "axis_u_z_std_m_per_s": profile.axis_velocity_std,
        },
    )


def write_gas_exit_csv(path: str | os.PathLike, gas: GasExitProfile) -> Path:
    """``gas_exit.csv``: gas radial profiles at the exit plane, one row per bin."""
    b = gas.bins
    return write_csv(
        path,
        {
            "r_m": b.centres,
            "cells": gas.cells,
            "u_z_m_per_s": gas.axial_velocity,
            "speed_m_per_s": gas.speed,
            "mach": gas.mach,
            "density_kg_per_m3": gas.density,
            "pressure_Pa": gas.pressure,
            "k_m2_per_s2": gas.turbulent_kinetic_energy,
            "epsilon_m2_per_s3": gas.dissipation_rate,
        },
    )


#: Columns of ``axial.csv``, in order (the reader checks them).
AXIAL_COLUMNS = (
    "z_inner_m", "z_outer_m", "z_m", "count", "u_z_mean_m_per_s", "u_z_std_m_per_s",
    "drag_magnitude_mean_N", "drag_z_mean_N", "axis_count", "axis_u_z_mean_m_per_s",
)  # fmt: skip


def read_axial_csv(
    path: str | os.PathLike,
    axis_radius: float = math.nan,
    snapshots: int = 0,
    nozzle_length: float = math.nan,
    statistics_start: float = math.nan,
) -> AxialProfile:
    """Read ``axial.csv`` (written by :func:`write_axial_csv`) back into an AxialProfile.

    Parameters
    ----------
    path : path-like
        The file.
    axis_radius, snapshots, nozzle_length, statistics_start
        The profile's scalars, which the table does not hold ([m], count, [m], [s]); take them
        from the run's ``summary.json`` and case.

    Raises
    ------
    ValueError
        If a column is missing or the bins are not contiguous.
    """
    cols = read_csv(path)
    missing = [c for c in AXIAL_COLUMNS if c not in cols]
    if missing:
        raise ValueError(f"{path}: not an axial.csv table, missing columns {missing}")
    inner = np.asarray(cols["z_inner_m"], dtype=float)
    outer = np.asarray(cols["z_outer_m"], dtype=float)
    if inner.size == 0 or not np.allclose(inner[1:], outer[:-1], rtol=1e-9, atol=0.0):
        raise ValueError(f"{path}: the axial bins are empty or not contiguous")
    return AxialProfile(
        edges=np.append(inner, outer[-1]),
        count=np.asarray(cols["count"], dtype=np.int64),
        axial_velocity_mean=np.asarray(cols["u_z_mean_m_per_s"], dtype=float),
        axial_velocity_std=np.asarray(cols["u_z_std_m_per_s"], dtype=float),
        drag_magnitude_mean=np.asarray(cols["drag_magnitude_mean_N"], dtype=float),
        drag_axial_mean=np.asarray(cols["drag_z_mean_N"], dtype=float),
        axis_count=np.asarray(cols["axis_count"], dtype=np.int64),
        axis_velocity_mean=np.asarray(cols["axis_u_z_mean_m_per_s"], dtype=float),
        axis_radius=float(axis_radius),
        snapshots=int(snapshots),
        nozzle_length=float(nozzle_length),
        statistics_start=float(statistics_start),
        axis_velocity_std=(
            np.asarray(cols["axis_u_z_std_m_per_s"], dtype=float)
            if "axis_u_z_std_m_per_s" in cols else None
        ),
        drag_magnitude_std=(
            np.asarray(cols["drag_magnitude_std_N"], dtype=float)
            if "drag_magnitude_std_N" in cols else None
        ),
    )
