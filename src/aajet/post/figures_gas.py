"""Figure of the gas radial profiles at the nozzle exit: velocity, Mach, k, ε (paper Figs. 11, 17).

``gas_exit_figure`` returns the Figure, ``plot_gas_exit`` writes the PNG and returns the path.
The profiles are bin means over the cells around the exit plane (:mod:`aajet.post.gas_profiles`);
bins without a cell are left out, so a coarse mesh shows fewer points, joined by lines. The
gas centreline exit velocity U_g,c (r′ < R/4) is a labelled horizontal line.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from aajet.post.figure_style import MM, figure_style, mark_wall, new_figure, save_figure
from aajet.post.gas_profiles import GasExitProfile


def _finite(r: np.ndarray, f: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    ok = np.isfinite(f)
    return r[ok], f[ok]


def gas_exit_figure(
    profiles: GasExitProfile | Mapping[str, GasExitProfile],
    nozzle_radius: float | None = None,
    title: str | None = None,
) -> Figure:
    """Four panels over r′: u_z and |u|, Mach number, k, ε; one line per case.

    Parameters
    ----------
    profiles : GasExitProfile or mapping label → GasExitProfile
        One case, or several (paper Fig. 17: different pressures / mass flow rates).
    nozzle_radius : float, optional
        R [m]: the wall r′ = R is drawn and the radial axis ends just beyond it (default: the
        outer edge of the bins).
    title : str, optional
        Figure title (default: "Gas across the nozzle exit").
    """
    single = isinstance(profiles, GasExitProfile)
    cases = {"": profiles} if single else dict(profiles)
    with figure_style():
        fig, axes = new_figure(2, 2, width=10.0, height=7.0, sharex=True)
        ax_u, ax_m, ax_k, ax_e = axes
        radius = nozzle_radius
        for i, (label, g) in enumerate(cases.items()):
            r = g.bins.centres * MM
            c = f"C{i}"
            prefix = f"{label}: " if label else ""
            ax_u.plot(*_finite(r, g.axial_velocity), "o-", ms=4, color=c,
                      label=f"{prefix}axial velocity u_z")  # fmt: skip
            ax_u.plot(*_finite(r, g.speed), "--", color=c, label=f"{prefix}speed |u|")
            ax_u.axhline(g.gas_centerline_exit_velocity, color=c, ls=":", lw=1.0,
                         label=f"{prefix}U_g,c = {g.gas_centerline_exit_velocity:.0f} m/s "
                         "(r′ < R/4)")  # fmt: skip
            ax_m.plot(*_finite(r, g.mach), "o-", ms=4, color=c, label=label or None)
            ax_k.plot(*_finite(r, g.turbulent_kinetic_energy), "o-", ms=4, color=c,
                      label=label or None)  # fmt: skip
            eps = g.dissipation_rate
            ax_e.plot(*_finite(r, eps), "o-", ms=4, color=c, label=label or None)
            if np.all(eps[np.isfinite(eps)] > 0) and np.isfinite(eps).any():
                ax_e.set_yscale("log")
            if radius is None:
                radius = float(g.bins.edges[-1])
        if nozzle_radius is not None:
            for ax in axes:
                mark_wall(ax, nozzle_radius, label=ax is ax_u)
        ax_u.set_xlim(0.0, 1.05 * radius * MM)
        ax_u.set_ylabel("Gas velocity [m/s]")
        ax_m.set_ylabel("Mach number [–]")
        ax_k.set_ylabel("Turbulent kinetic energy k [m²/s²]")
        ax_e.set_ylabel("Dissipation rate ε [m²/s³]")
        for ax in (ax_k, ax_e):
            ax.set_xlabel("Radial distance from the jet axis r′ [mm]")
        for ax in axes:
            if ax.get_legend_handles_labels()[0]:
                ax.legend(loc="best", fontsize=8)
        fig.suptitle(title or "Gas across the nozzle exit (bin means over the cells at z = L)")
    return fig


def plot_gas_exit(
    profiles: GasExitProfile | Mapping[str, GasExitProfile],
    path: str | os.PathLike,
    **kwargs,
) -> Path:
    """Write :func:`gas_exit_figure`; returns the path."""
    return save_figure(gas_exit_figure(profiles, **kwargs), path)
