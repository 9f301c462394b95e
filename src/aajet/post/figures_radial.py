"""Figures of jet cross-sections: radial velocity with fit (paper Figs. 10b, 13a, 14), number
concentration (Figs. 10c, 13), region shares (Figs. 13b, 16a/c) and u′/U_g,c with G* (Figs. 12,
13c, 16b/d).

Functions take one or several :class:`~aajet.post.crossings.PlaneStatistics` (e.g. exit and
free-jet plane, or several cases); ``*_figure`` returns the Figure, ``plot_*`` writes the PNG and
returns the path.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from aajet.post.crossings import PlaneStatistics
from aajet.post.figure_style import MM, figure_style, new_figure, save_figure
from aajet.post.radial import RegionShares


def _as_list(planes: PlaneStatistics | Sequence[PlaneStatistics]) -> list[PlaneStatistics]:
    return [planes] if isinstance(planes, PlaneStatistics) else list(planes)


def _label(p: PlaneStatistics) -> str:
    z = f", z = {p.z * MM:.3g} mm" if math.isfinite(p.z) else ""
    return f"{p.name}{z} (n = {p.crossings})"


def radial_velocity_figure(planes: PlaneStatistics | Sequence[PlaneStatistics]) -> Figure:
    """Mean axial particle velocity per radial bin (± standard error) with the polynomial fit."""
    with figure_style():
        fig, (ax,) = new_figure()
        for i, p in enumerate(_as_list(planes)):
            b, v = p.bins, p.axial_velocity
            ax.errorbar(
                b.centres * MM,
                v.mean,
                yerr=v.sem,
                fmt="o",
                ms=4,
                capsize=2,
                color=f"C{i}",
                label=_label(p),
            )
            sampled = np.flatnonzero(v.count > 0)
            if np.isfinite(p.fit.coefficients).all() and sampled.size:
                # the fit is drawn over the sampled radii only (no extrapolation)
                r = np.linspace(0.0, b.edges[sampled[-1] + 1], 200)
                ax.plot(
                    r * MM,
                    p.fit(r),
                    "-",
                    color=f"C{i}",
                    label=f"{p.name}: even fit, degree {p.fit.degree}",
                )
        ax.set_xlabel("Radial distance r′ [mm]")
        ax.set_ylabel("Axial particle velocity u_z [m/s]")
        ax.set_title("Radial particle-velocity distribution")
        ax.legend(loc="best")
    return fig


def plot_radial_velocity(planes, path: str | os.PathLike) -> Path:
    """Write :func:`radial_velocity_figure`; returns the path."""
    return save_figure(radial_velocity_figure(planes), path)


def concentration_figure(planes: PlaneStatistics | Sequence[PlaneStatistics]) -> Figure:
    """Number flux per unit area (± Poisson error) and the area PDF per radial bin."""
    with figure_style():
        fig, (ax_f, ax_p) = new_figure(1, 2, width=10.0)
        for i, p in enumerate(_as_list(planes)):
            c = p.concentration
            r = p.bins.centres * MM
            # 1/(m² s) → 1/(mm² ms): × 1e-6 × 1e-3
            ax_f.errorbar(
                r,
                c.flux * 1e-9,
                yerr=c.flux_sem * 1e-9,
                fmt="o-",
                ms=4,
                capsize=2,
                color=f"C{i}",
                label=_label(p),
            )
            ax_p.step(
                p.bins.edges * MM,
                np.append(c.pdf, c.pdf[-1:]) * 1e-6,
                where="post",
                color=f"C{i}",
                label=p.name,
            )
        ax_f.set_xlabel("Radial distance r′ [mm]")
        ax_f.set_ylabel("Particle number flux [1/(mm² ms)]")
        ax_f.set_title("Particle number concentration")
        ax_f.legend(loc="best")
        ax_p.set_xlabel("Radial distance r′ [mm]")
        ax_p.set_ylabel("Area probability density [1/mm²]")
        ax_p.set_title("Normalised over the section area")
        ax_p.legend(loc="best")
    return fig


def plot_concentration(planes, path: str | os.PathLike) -> Path:
    """Write :func:`concentration_figure`; returns the path."""
    return save_figure(concentration_figure(planes), path)


def _shares_of(entry: Any) -> tuple[np.ndarray, np.ndarray, float, np.ndarray]:
    """(fractions, sem, G*_max, edges) from PlaneStatistics, RegionShares or a summary dict."""
    if isinstance(entry, PlaneStatistics):
        g = entry.turbophoresis.gstar_max if entry.turbophoresis else math.nan
        return entry.regions.fraction, entry.regions.fraction_sem, g, entry.regions.edges
    if isinstance(entry, RegionShares):
        return entry.fraction, entry.fraction_sem, math.nan, entry.edges
    frac = np.array([math.nan if f is None else f for f in entry["region_shares"]], float)
    sem = np.array(
        [math.nan if f is None else f for f in entry.get("region_shares_sem", [None] * 3)], float
    )
    g = entry.get("gstar_max")
    edges = np.asarray(entry.get("region_edges_m", [math.nan, math.nan]), float)
    return frac, sem, math.nan if g is None else float(g), edges


def region_shares_figure(cases: Mapping[str, Any]) -> Figure:
    """Grouped bars of the region 1–3 shares per case, with G*_max per case if known.

    Parameters
    ----------
    cases : mapping label → PlaneStatistics, RegionShares or summary plane dict
        E.g. {"exit": exit_stats, "free jet": jet_stats} (paper Fig. 13b) or one plane of
        several runs {"0.43 MPa": s1, …} (Fig. 16a/c).
    """
    data = {k: _shares_of(v) for k, v in cases.items()}
    has_g = any(math.isfinite(d[2]) for d in data.values())
    edges = next(iter(data.values()))[3] if data else np.array([math.nan, math.nan])
    with figure_style():
        fig, axes = new_figure(1, 2 if has_g else 1, width=10.0 if has_g else 6.4)
        ax = axes[0]
        n = max(len(data), 1)
        width = 0.8 / n
        x = np.arange(3)
        for i, (label, (frac, sem, _, _)) in enumerate(data.items()):
            ax.bar(
                x + (i - 0.5 * (n - 1)) * width,
                frac * 100.0,
                width,
                yerr=sem * 100.0,
                capsize=2,
                label=label,
                color=f"C{i}",
            )
        e = edges * MM
        ax.set_xticks(x, [f"1: 0–{e[0]:.3g}", f"2: {e[0]:.3g}–{e[1]:.3g}", f"3: ≥ {e[1]:.3g}"])
        ax.set_xlabel("Region (r′ range [mm])")
        ax.set_ylabel("Particle number share [%]")
        ax.set_title("Particle shares of regions 1–3")
        ax.legend(loc="best")
        if has_g:
            ax_g = axes[1]
            labels = list(data)
            g = [data[k][2] for k in labels]
            ax_g.bar(np.arange(len(labels)), g, 0.6, color=[f"C{i}" for i in range(len(labels))])
            ax_g.set_xticks(np.arange(len(labels)), labels)
            ax_g.set_xlabel("Case / plane [–]")
            ax_g.set_ylabel("G*_max [1/m]")
            ax_g.set_title("Maximum turbophoresis pseudo-gradient")
    return fig


def plot_region_shares(cases: Mapping[str, Any], path: str | os.PathLike) -> Path:
    """Write :func:`region_shares_figure`; returns the path."""
    return save_figure(region_shares_figure(cases), path)


def turbophoresis_figure(planes: PlaneStatistics | Sequence[PlaneStatistics]) -> Figure:
    """u′/U_g,c and G* = −∂(u′/U_g,c)²/∂r′ vs r′ (paper Fig. 12), zone boundaries marked."""
    with figure_style():
        fig, (ax_u, ax_g) = new_figure(2, 1, height=6.0, sharex=True)
        zones_drawn = False
        for i, p in enumerate(_as_list(planes)):
            t = p.turbophoresis
            if t is None:
                continue
            r = t.bins.centres * MM
            ax_u.plot(r, t.normalised_rms, "o-", ms=4, color=f"C{i}", label=_label(p))
            ax_g.plot(
                r,
                t.gstar,
                "o-",
                ms=4,
                color=f"C{i}",
                label=f"{p.name}: G*_max = {t.gstar_max:.3g} 1/m",
            )
            if not zones_drawn:
                for e in t.zones.edges * MM:
                    ax_g.axvline(e, color="0.5", ls=":", lw=1.0)
                zones_drawn = True
        ax_g.axhline(0.0, color="k", lw=0.8)
        ax_u.set_ylabel("u′ / U_g,c [–]")
        ax_u.set_title("Radial particle-velocity fluctuation and pseudo-gradient G*")
        ax_g.set_ylabel("G* [1/m]")
        ax_g.set_xlabel("Radial distance r′ [mm]")
        for ax in (ax_u, ax_g):
            if ax.get_legend_handles_labels()[0]:
                ax.legend(loc="best")
    return fig


def plot_turbophoresis(planes, path: str | os.PathLike) -> Path:
    """Write :func:`turbophoresis_figure`; returns the path."""
    return save_figure(turbophoresis_figure(planes), path)
