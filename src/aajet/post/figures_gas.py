"""Figure of the gas radial profiles at the nozzle exit: velocity, Mach, k, ε (paper Figs. 11, 17).

``gas_exit_figure`` returns the Figure, ``plot_gas_exit`` writes the PNG and returns the path.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from aajet.post.figure_style import MM, figure_style, new_figure, save_figure
from aajet.post.gas_profiles import GasExitProfile


def gas_exit_figure(profiles: GasExitProfile | Mapping[str, GasExitProfile]) -> Figure:
    """Four panels over r′: u_z and |u|, Mach number, k, ε; one line per case.

    Parameters
    ----------
    profiles : GasExitProfile or mapping label → GasExitProfile
        One case, or several (paper Fig. 17: different pressures / mass flow rates).
    """
    cases = {"gas": profiles} if isinstance(profiles, GasExitProfile) else dict(profiles)
    with figure_style():
        fig, axes = new_figure(2, 2, width=10.0, height=7.0, sharex=True)
        ax_u, ax_m, ax_k, ax_e = axes
        for i, (label, g) in enumerate(cases.items()):
            r = g.bins.centres * MM
            c = f"C{i}"
            ax_u.plot(
                r,
                g.axial_velocity,
                "o-",
                ms=4,
                color=c,
                label=f"{label}: u_z (U_g,c = {g.gas_centerline_exit_velocity:.0f} m/s)",
            )
            ax_u.plot(r, g.speed, "--", color=c, label=f"{label}: |u|")
            ax_m.plot(r, g.mach, "o-", ms=4, color=c, label=label)
            ax_k.plot(r, g.turbulent_kinetic_energy, "o-", ms=4, color=c, label=label)
            eps = g.dissipation_rate
            ax_e.plot(r, eps, "o-", ms=4, color=c, label=label)
            if np.all(eps[np.isfinite(eps)] > 0) and np.isfinite(eps).any():
                ax_e.set_yscale("log")
        ax_u.set_ylabel("Gas velocity [m/s]")
        ax_m.set_ylabel("Mach number [–]")
        ax_k.set_ylabel("Turbulent kinetic energy k [m²/s²]")
        ax_e.set_ylabel("Dissipation rate ε [m²/s³]")
        for ax in (ax_k, ax_e):
            ax.set_xlabel("Radial distance r′ [mm]")
        for ax in axes:
            ax.legend(loc="best")
        fig.suptitle("Gas at the nozzle exit")
    return fig


def plot_gas_exit(
    profiles: GasExitProfile | Mapping[str, GasExitProfile], path: str | os.PathLike
) -> Path:
    """Write :func:`gas_exit_figure`; returns the path."""
    return save_figure(gas_exit_figure(profiles), path)
