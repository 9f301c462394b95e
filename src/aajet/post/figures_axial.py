"""Figures along the jet axis: velocity and drag (paper Fig. 9), comparison with the 1-D theory
(paper Figs. 5–6).

Each ``*_figure`` function returns a :class:`~matplotlib.figure.Figure`; each ``plot_*`` function
builds it, writes the PNG atomically and returns the path.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from aajet.post.axial import AxialProfile
from aajet.post.figure_style import MM, figure_style, new_figure, save_figure
from aajet.theory.particle_velocity import CentrelineVelocity


def _mark_exit(ax, nozzle_length: float) -> None:
    if math.isfinite(nozzle_length):
        ax.axvline(nozzle_length * MM, color="0.3", ls="--", lw=1.0, label="nozzle exit")


def axial_profile_figure(profile: AxialProfile, title: str | None = None) -> Figure:
    """Mean axial particle velocity and drag force along nozzle and free jet (paper Fig. 9)."""
    with figure_style():
        fig, (ax_u, ax_f) = new_figure(2, 1, height=6.0, sharex=True)
        z = profile.centres * MM
        ax_u.plot(z, profile.axial_velocity_mean, "o-", ms=3, label="all particles")
        if np.isfinite(profile.axis_velocity_mean).any():
            ax_u.plot(
                z,
                profile.axis_velocity_mean,
                "s--",
                ms=2.5,
                label=f"r′ < {profile.axis_radius * MM:.3g} mm",
            )
        _mark_exit(ax_u, profile.nozzle_length)
        ax_u.set_ylabel("Mean particle velocity u_z [m/s]")
        ax_u.legend(loc="best")
        ax_f.plot(z, profile.drag_magnitude_mean * 1e6, "o-", ms=3, color="C3", label="|F_d|")
        ax_f.plot(z, profile.drag_axial_mean * 1e6, "--", color="C1", label="F_d,z")
        _mark_exit(ax_f, profile.nozzle_length)
        ax_f.set_ylabel("Mean drag force [µN]")
        ax_f.set_xlabel("Axial position z from the nozzle inlet [mm]")
        ax_f.legend(loc="best")
        ax_u.set_title(
            title or f"Axial profiles ({profile.snapshots} snapshots, {profile.samples} samples)"
        )
    return fig


def plot_axial_profile(
    profile: AxialProfile, path: str | os.PathLike, title: str | None = None
) -> Path:
    """Write :func:`axial_profile_figure` as PNG; returns the path."""
    return save_figure(axial_profile_figure(profile, title), path)


def theory_comparison_figure(
    profile: AxialProfile,
    theory: CentrelineVelocity,
    unresolved: AxialProfile | None = None,
    label: str = "semi-resolved CFD-DEM",
    unresolved_label: str = "unresolved CFD-DEM",
    use_axis: bool = True,
) -> Figure:
    """Simulated centreline particle velocity vs z with the 1-D theory (paper Figs. 5–6).

    Parameters
    ----------
    profile : AxialProfile
        The simulation (z = 0 at the nozzle inlet, like the theory).
    theory : CentrelineVelocity
        From :func:`aajet.theory.particle_velocity.centreline_velocity`.
    unresolved : AxialProfile, optional
        The unresolved (host-cell) twin run.
    use_axis : bool
        Plot the near-axis mean (r′ < axis_radius) rather than the all-particle mean.
    """

    def series(p: AxialProfile) -> np.ndarray:
        return p.axis_velocity_mean if use_axis else p.axial_velocity_mean

    with figure_style():
        fig, (ax,) = new_figure(1, 1)
        ax.plot(theory.z * MM, theory.particle_velocity, "-", color="k", label="1-D theory")
        ax.plot(profile.centres * MM, series(profile), "o", ms=3.5, color="C0", label=label)
        if unresolved is not None:
            ax.plot(
                unresolved.centres * MM,
                series(unresolved),
                "^",
                ms=3.5,
                color="C3",
                label=unresolved_label,
            )
        _mark_exit(ax, profile.nozzle_length)
        ax.set_xlabel("Axial position z from the nozzle inlet [mm]")
        ax.set_ylabel("Centreline particle velocity [m/s]")
        ax.set_title("Particle velocity: simulation vs 1-D theory")
        ax.legend(loc="best")
    return fig


def plot_theory_comparison(
    profile: AxialProfile,
    theory: CentrelineVelocity,
    path: str | os.PathLike,
    unresolved: AxialProfile | None = None,
    **kwargs,
) -> Path:
    """Write :func:`theory_comparison_figure` as PNG; returns the path."""
    return save_figure(theory_comparison_figure(profile, theory, unresolved, **kwargs), path)
