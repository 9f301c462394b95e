"""Synthetic run folders of ``aajet run`` with known centreline velocities (tests of
``aajet report``, :mod:`aajet.study.comparison`, and of the sweep report's theory section)."""

from __future__ import annotations

import json

import numpy as np

from aajet.config import load_case
from aajet.config.dump import case_to_toml
from aajet.post import axial_profile, write_axial_csv
from aajet.theory import centreline_from_case

FREE_JET_Z = 7.48e-3


def make_run(folder, factor: float, overrides=(), axial_factor: float | None = None):
    """A run folder whose centreline velocities are ``factor`` × the 1-D theory at both planes."""
    case = load_case("zhu2021_baseline", list(overrides))
    theory = centreline_from_case(case)
    folder.mkdir(parents=True)
    (folder / "case.resolved.toml").write_text(case_to_toml(case))
    planes = {}
    for key, z in (("exit_plane", 7e-3), ("free_jet_plane", FREE_JET_Z)):
        u = factor * float(np.interp(z, theory.z, theory.particle_velocity))
        planes[key] = {"z_m": z, "crossings": 1000, "centerline_crossings": 100,
                       "centerline_axial_velocity": u, "centerline_axial_velocity_sem": 0.1,
                       "mean_axial_velocity": 0.95 * u}  # fmt: skip
    stats = folder / "statistics"
    stats.mkdir()
    summary = {"simulated_time_s": 1.5e-3, **planes, "axial": {"snapshots": 1}}
    (stats / "summary.json").write_text(json.dumps(summary))
    z, u = axial_samples(theory, axial_factor or factor)
    zero = np.zeros_like(z)
    snap = {
        "time": 1e-3,
        "position": np.column_stack([zero, zero, z]),
        "velocity": np.column_stack([zero, zero, u]),
        "drag_force": np.zeros((z.size, 3)),
    }
    profile = axial_profile([snap], z_max=7.5e-3, nozzle_radius=0.14e-3, nozzle_length=7e-3)
    write_axial_csv(stats / "axial.csv", profile)
    return folder


def axial_samples(theory, factor: float):
    """Particles on the axis at 300 positions, moving at ``factor`` × the theory."""
    z = np.linspace(0.0, 7.49e-3, 300)
    return z, factor * np.interp(z, theory.z, theory.particle_velocity)
