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


def centreline_comparison_figure(
    runs: Sequence[tuple[str, AxialProfile]],
    theories: Sequence[tuple[str, CentrelineVelocity]],
    use_axis: bool = True,
    run_theory: Sequence[int] | None = None,
    title: str = "Particle velocity: simulation vs 1-D theory",
) -> Figure:
    """Simulated centreline particle velocity vs z of runs with 1-D theory curves (Figs. 5–6).

    Top panel: the velocities; bottom panel: each run's deviation from its theory,
    δ(z) = (u_sim(z) − u_theory(z)) / u_theory(z) in %, which makes differences of a few per cent
    visible.

    Parameters
    ----------
    runs : sequence of (label, AxialProfile)
        The simulations (z = 0 at the nozzle inlet, like the theory); markers.
    theories : sequence of (label, CentrelineVelocity)
        From :func:`aajet.theory.particle_velocity.centreline_velocity`; lines.
    use_axis : bool
        Plot the near-axis mean (r′ < axis_radius) rather than the all-particle mean.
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
        ax_d.axhline(0.0, color="k", lw=1.0)
        for i, (label, p) in enumerate(runs):
            series = p.axis_velocity_mean if use_axis else p.axial_velocity_mean
            style = {"marker": markers[i % len(markers)], "ms": 3.5, "color": f"C{i}"}
            ax.plot(p.centres * MM, series, ls="none", label=label, **style)
            ref = theories[which[i]][1]
            u_ref = np.interp(p.centres, ref.z, ref.particle_velocity)
            # δ = (u_sim − u_theory) / u_theory
            ax_d.plot(p.centres * MM, 100.0 * (series - u_ref) / u_ref, ls="-", lw=0.8, **style)
        _mark_exit(ax, runs[0][1].nozzle_length)
        _mark_exit(ax_d, runs[0][1].nozzle_length)
        ax_d.set_xlabel("Axial position z from the nozzle inlet [mm]")
        ax.set_ylabel("Centreline particle velocity [m/s]")
        ax_d.set_ylabel("Deviation from theory [%]")
        ax.set_title(title)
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
    return centreline_comparison_figure(runs, [("1-D theory", theory)], use_axis)


def plot_theory_comparison(
    profile: AxialProfile,
    theory: CentrelineVelocity,
    path: str | os.PathLike,
    unresolved: AxialProfile | None = None,
    **kwargs,
) -> Path:
    """Write :func:`theory_comparison_figure` as PNG; returns the path."""
    return save_figure(theory_comparison_figure(profile, theory, unresolved, **kwargs), path)
