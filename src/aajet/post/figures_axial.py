"""Figures along the jet axis: velocity and drag (paper Fig. 9), comparison with the 1-D theory
(paper Figs. 5–6).

Each ``*_figure`` function returns a :class:`~matplotlib.figure.Figure`; each ``plot_*`` function
builds it, writes the PNG atomically and returns the path.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from aajet.post.axial import AxialProfile
from aajet.post.figure_style import (
    ERROR_BARS,
    MM,
    figure_style,
    mark_exit,
    new_figure,
    save_figure,
)
from aajet.theory.particle_velocity import CentrelineVelocity


def _samples_text(profile: AxialProfile) -> str:
    start = profile.statistics_start
    since = f" from t = {start * 1e3:.3g} ms" if math.isfinite(start) else ""
    width = float(np.mean(np.diff(profile.edges))) * MM
    return (f"{profile.snapshots:,} snapshots{since}, {profile.samples:,} particle samples, "
            f"{width:.3g} mm bins")


#: The legend of the 1-D theory curve (``aajet theory``).
THEORY_LABEL = "1-D theory: Fanno nozzle flow, single-particle drag model"


def axial_profile_figure(profile: AxialProfile, title: str | None = None) -> Figure:
    """Mean axial particle velocity and drag force along nozzle and free jet (paper Fig. 9).

    Top: the bin means of u_z of all particles (band: ± 1 standard error) and of the particles
    on the centreline (r′ < R/4, with error bars); bottom: the mean drag force, magnitude and
    axial component, with the standard error of the magnitude as a band. The nozzle exit is
    marked and labelled.
    """
    with figure_style():
        fig, (ax_u, ax_f) = new_figure(2, 1, width=7.0, height=6.4, sharex=True)
        z = profile.centres * MM
        u, se = profile.axial_velocity_mean, profile.axial_velocity_sem
        ax_u.plot(z, u, "-", color="C0", label="all particles: bin mean")
        ax_u.fill_between(z, u - se, u + se, color="C0", alpha=0.25, lw=0,
                          label="all particles: ± 1 standard error")  # fmt: skip
        if np.isfinite(profile.axis_velocity_mean).any():
            ax_u.errorbar(z, profile.axis_velocity_mean, yerr=profile.axis_velocity_sem,
                          fmt="s", ms=3, capsize=1.5, color="C1", label=(
                              f"centreline, r′ < R/4 = {profile.axis_radius * MM:.3g} mm "
                              "(± 1 standard error)"))  # fmt: skip
        mark_exit(ax_u, profile.nozzle_length)
        ax_u.set_ylabel("Mean axial particle velocity u_z [m/s]")
        ax_u.legend(loc="best", fontsize=8)
        f, f_se = profile.drag_magnitude_mean * 1e6, profile.drag_magnitude_sem * 1e6
        ax_f.plot(z, f, "o-", ms=3, color="C3", label="magnitude |F_d|: bin mean")
        if np.isfinite(f_se).any():
            ax_f.fill_between(z, f - f_se, f + f_se, color="C3", alpha=0.25, lw=0,
                              label="magnitude |F_d|: ± 1 standard error")  # fmt: skip
        ax_f.plot(z, profile.drag_axial_mean * 1e6, "--", color="C2",
                  label="axial component F_d,z")  # fmt: skip
        mark_exit(ax_f, profile.nozzle_length, label=False)
        ax_f.set_ylabel("Mean drag force on a particle [µN]")
        ax_f.set_xlabel("Axial position z from the nozzle inlet [mm]")
        ax_f.legend(loc="best", fontsize=8)
        heading = title or "Particle velocity and drag force along the nozzle and free jet"
        ax_u.set_title(f"{heading}\n({_samples_text(profile)})", fontsize=10.5)
    return fig


def plot_axial_profile(
    profile: AxialProfile, path: str | os.PathLike, title: str | None = None
) -> Path:
    """Write :func:`axial_profile_figure` as PNG; returns the path."""
    return save_figure(axial_profile_figure(profile, title), path)


def centreline_comparison_figure(
    runs: Sequence[tuple[str, AxialProfile]],
    theories: Sequence[tuple[str, CentrelineVelocity]],
    use_axis: bool = True,
    run_theory: Sequence[int] | None = None,
    title: str = "Centreline particle velocity (r′ < R/4) against the 1-D theory",
) -> Figure:
    """Simulated centreline particle velocity vs z of runs with 1-D theory curves (Figs. 5–6).

    Top panel: the velocities (simulations with ± 1 standard error of the bin means); bottom
    panel: each run's deviation from its theory, δ(z) = (u_sim(z) − u_theory(z)) / u_theory(z)
    in %, which makes differences of a few per cent visible; the line δ = 0 is labelled.

    Parameters
    ----------
    runs : sequence of (label, AxialProfile)
        The simulations (z = 0 at the nozzle inlet, like the theory); markers.
    theories : sequence of (label, CentrelineVelocity)
        From :func:`aajet.theory.particle_velocity.centreline_velocity`; lines.
    use_axis : bool
        Plot the centreline mean (r′ < axis_radius, R/4) rather than the all-particle mean.
    run_theory : sequence of int, optional
        Index into ``theories`` of each run's own theory (default: the first for all).
    """
    if not runs or not theories:
        raise ValueError("centreline_comparison_figure: need at least one run and one theory")
    which = [0] * len(runs) if run_theory is None else list(run_theory)
    markers = "o^sDv<>p"
    many = len(runs) + len(theories) > 3
    with figure_style():
        fig, (ax, ax_d) = new_figure(
            2, 1, height=6.4 + (0.3 * len(runs) if many else 0.0), sharex=True,
            gridspec_kw={"height_ratios": [2.2, 1.0]},
        )  # fmt: skip
        for i, (label, theory) in enumerate(theories):
            style = ("-", "--", ":", "-.")[i % 4]
            ax.plot(theory.z * MM, theory.particle_velocity, linestyle=style, color="k",
                    lw=1.6 if i == 0 else 1.3, label=label)  # fmt: skip
        ax_d.axhline(0.0, color="k", lw=1.0, label="theory (δ = 0)")
        for i, (label, p) in enumerate(runs):
            series = p.axis_velocity_mean if use_axis else p.axial_velocity_mean
            error = p.axis_velocity_sem if use_axis else p.axial_velocity_sem
            style = {"marker": markers[i % len(markers)], "ms": 3.5, "color": f"C{i}"}
            ax.errorbar(p.centres * MM, series, yerr=error, ls="none", capsize=1.5, label=label,
                        **style)  # fmt: skip
            ref = theories[which[i]][1]
            u_ref = np.interp(p.centres, ref.z, ref.particle_velocity)
            # δ = (u_sim − u_theory) / u_theory, its error SE(u_sim) / u_theory
            delta = 100.0 * (series - u_ref) / u_ref
            ax_d.errorbar(p.centres * MM, delta, yerr=100.0 * error / u_ref, ls="-", lw=0.8,
                          capsize=1.5, **style)  # fmt: skip
        mark_exit(ax, runs[0][1].nozzle_length)
        mark_exit(ax_d, runs[0][1].nozzle_length, label=False)
        ax_d.set_xlabel("Axial position z from the nozzle inlet [mm]")
        ax.set_ylabel("Centreline particle velocity [m/s]")
        ax_d.set_ylabel("Deviation δ from the theory [%]")
        ax_d.legend(loc="lower right", fontsize=8)
        ax.set_title(f"{title}\n({ERROR_BARS} of the bin means)", fontsize=10.5)
        if many:  # long legends go below the plot, not over the curves
            fig.legend(*ax.get_legend_handles_labels(), loc="outside lower center",
                       fontsize="small")  # fmt: skip
        else:
            ax.legend(loc="best")
    return fig


def theory_comparison_figure(
    profile: AxialProfile,
    theory: CentrelineVelocity,
    unresolved: AxialProfile | None = None,
    label: str = "semi-resolved CFD-DEM",
    unresolved_label: str = "unresolved CFD-DEM",
    use_axis: bool = True,
) -> Figure:
    """One run (and optionally its unresolved twin) against the 1-D theory (paper Figs. 5–6).

    See :func:`centreline_comparison_figure`; ``unresolved`` is the unresolved (host-cell) twin.
    """
    runs = [(label, profile)] + ([(unresolved_label, unresolved)] if unresolved is not None else [])
    return centreline_comparison_figure(runs, [(THEORY_LABEL, theory)], use_axis)


def plot_theory_comparison(
    profile: AxialProfile,
    theory: CentrelineVelocity,
    path: str | os.PathLike,
    unresolved: AxialProfile | None = None,
    **kwargs,
) -> Path:
    """Write :func:`theory_comparison_figure` as PNG; returns the path."""
    return save_figure(theory_comparison_figure(profile, theory, unresolved, **kwargs), path)
