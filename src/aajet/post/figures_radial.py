"""Figures of jet cross-sections: radial velocity with fit (paper Figs. 10b, 13a, 14), number
concentration (Figs. 10c, 13), region shares (Figs. 13b, 16a/c) and u′/U_g,c with G* (Figs. 12,
13c, 16b/d).

Functions take one or several :class:`~aajet.post.crossings.PlaneStatistics` (e.g. exit and
free-jet plane, or several cases); ``*_figure`` returns the Figure, ``plot_*`` writes the PNG and
returns the path. Every error bar is ± 1 standard error (crossings taken as independent), and
says so; the radial axis ends one bin beyond the outermost crossing, at least at the nozzle wall
r′ = R, which is drawn and labelled. Given the particle diameter d, the band R − d/2 < r′ < R,
where no particle centre fits inside the nozzle, is shaded and labelled.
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
from aajet.post.figure_style import (
    BINOMIAL_ERROR_BARS,
    ERROR_BARS,
    MM,
    figure_style,
    mark_wall,
    mark_wall_band,
    new_figure,
    plane_label,
    save_figure,
)
from aajet.post.names import words
from aajet.post.precision import with_error
from aajet.post.radial import RegionShares
from aajet.post.turbophoresis import ZONE_FRACTIONS

#: The terms of the even polynomial fit, by power of r′.
_FIT_TERMS = {0: "a₀", 2: "a₂r′²", 4: "a₄r′⁴", 6: "a₆r′⁶"}


def _as_list(planes: PlaneStatistics | Sequence[PlaneStatistics]) -> list[PlaneStatistics]:
    return [planes] if isinstance(planes, PlaneStatistics) else list(planes)


def _label(p: PlaneStatistics) -> str:
    return plane_label(p.name, p.z, p.crossings)


def _radial_limit(planes: Sequence[PlaneStatistics], counts: Sequence[np.ndarray]) -> float:
    """Right end of the radial axis [mm]: one bin beyond the last sampled bin, at least R."""
    right = max(p.nozzle_radius for p in planes)
    for p, c in zip(planes, counts, strict=True):
        sampled = np.flatnonzero(np.asarray(c) > 0)
        if sampled.size:
            right = max(right, p.bins.edges[min(sampled[-1] + 2, p.bins.size)])
    return 1.02 * right * MM


def radial_velocity_figure(
    planes: PlaneStatistics | Sequence[PlaneStatistics], particle_diameter: float | None = None
) -> Figure:
    """Mean axial particle velocity per radial bin (± standard error) with the polynomial fit.

    A bin of one crossing has no standard error: it is drawn as an open marker, labelled.
    """
    planes = _as_list(planes)
    with figure_style():
        fig, (ax,) = new_figure(width=7.0, height=5.6)
        single_label = True
        for i, p in enumerate(planes):
            b, v = p.bins, p.axial_velocity
            ax.errorbar(b.centres * MM, np.where(v.count > 1, v.mean, np.nan), yerr=v.sem,
                        fmt="o", ms=4, capsize=2, color=f"C{i}", label=f"{_label(p)}: bin means",
                        zorder=3)  # fmt: skip
            one = v.count == 1
            if one.any():
                ax.plot(b.centres[one] * MM, v.mean[one], "o", ms=4, mfc="none", color=f"C{i}",
                        zorder=3, label="one crossing in the bin: no standard error"
                        if single_label else None)  # fmt: skip
                single_label = False
            sampled = np.flatnonzero(v.count > 0)
            if np.isfinite(p.fit.coefficients).all() and sampled.size:
                # the fit is drawn over the sampled radii only (no extrapolation)
                r = np.linspace(0.0, b.edges[sampled[-1] + 1], 200)
                terms = " + ".join(_FIT_TERMS[k] for k in p.fit.powers)
                axis = with_error(p.fit.value_at_axis, p.fit.value_at_axis_sem, "m/s")
                ax.plot(r * MM, p.fit(r), "-", color=f"C{i}",
                        label=f"{words(p.name)}: fit {terms}, u_z(0) = {axis}")  # fmt: skip
        mark_wall(ax, planes[0].nozzle_radius)
        mark_wall_band(ax, planes[0].nozzle_radius, particle_diameter)
        ax.set_xlim(0.0, _radial_limit(planes, [p.axial_velocity.count for p in planes]))
        ax.set_xlabel("Radial distance from the jet axis r′ [mm]")
        ax.set_ylabel("Mean axial particle velocity u_z [m/s]")
        ax.set_title(f"Axial particle velocity across the jet ({ERROR_BARS} of the bin mean)",
                     fontsize=10.5)  # fmt: skip
        _legend_below(fig, ax)
    return fig


def _legend_below(fig: Figure, *axes: Any) -> None:
    """One legend of the given axes below the plot, so that it covers no data."""
    handles, labels = [], []
    for ax in axes:
        h, lb = ax.get_legend_handles_labels()
        handles += h
        labels += lb
    fig.legend(handles, labels, loc="outside lower center", fontsize=8, ncols=1)


def plot_radial_velocity(planes, path: str | os.PathLike, **kwargs: Any) -> Path:
    """Write :func:`radial_velocity_figure`; returns the path."""
    return save_figure(radial_velocity_figure(planes, **kwargs), path)


def concentration_figure(
    planes: PlaneStatistics | Sequence[PlaneStatistics], particle_diameter: float | None = None
) -> Figure:
    """Particle number concentration per radial bin: the share of the crossings per unit area
    of the annulus [1/mm²] (± binomial standard error), with the uniform value 1/(πR²)."""
    planes = _as_list(planes)
    with figure_style():
        fig, (ax,) = new_figure(width=7.0, height=5.6)
        for i, p in enumerate(planes):
            c = p.concentration
            ax.errorbar(p.bins.centres * MM, c.pdf / MM**2, yerr=c.pdf_sem / MM**2, fmt="o-",
                        ms=4, capsize=2, color=f"C{i}", label=_label(p))  # fmt: skip
        radius = planes[0].nozzle_radius
        uniform = 1.0 / (math.pi * (radius * MM) ** 2)
        text = f"uniform over the nozzle section, 1/(πR²) = {uniform:.3g} 1/mm²"
        ax.axhline(uniform, color="k", ls=":", lw=1.0, label=text)
        edges = planes[0].regions.edges * MM
        for k, e in enumerate(edges):
            ax.axvline(e, color="0.6", ls=":", lw=1.0, label=(
                f"region boundaries, r′ = {edges[0]:.3g} and {edges[1]:.3g} mm" if k == 0
                else None))  # fmt: skip
        for k, centre in enumerate((0.5 * edges[0], 0.5 * (edges[0] + edges[1]),
                                    0.5 * (edges[1] + radius * MM))):  # fmt: skip
            ax.annotate(f"region {k + 1}", (centre, 1.0), xycoords=("data", "axes fraction"),
                        xytext=(0, -12), textcoords="offset points", ha="center", fontsize=8,
                        color="0.35")  # fmt: skip
        mark_wall(ax, radius)
        mark_wall_band(ax, radius, particle_diameter)
        ax.set_xlim(0.0, _radial_limit(planes, [p.concentration.count for p in planes]))
        ax.set_ylim(bottom=0.0)
        ax.set_xlabel("Radial distance from the jet axis r′ [mm]")
        ax.set_ylabel("Share of crossings per area [1/mm²]")
        ax.set_title(f"Particle number concentration across the jet ({BINOMIAL_ERROR_BARS})",
                     fontsize=10.5)  # fmt: skip
        _legend_below(fig, ax)
    return fig


def plot_concentration(planes, path: str | os.PathLike, **kwargs: Any) -> Path:
    """Write :func:`concentration_figure`; returns the path."""
    return save_figure(concentration_figure(planes, **kwargs), path)


def _shares_of(entry: Any) -> tuple[np.ndarray, np.ndarray, float, float, np.ndarray]:
    """(fractions, sem, G*_max, its sem, edges) from PlaneStatistics, RegionShares or a dict."""
    if isinstance(entry, PlaneStatistics):
        t = entry.turbophoresis
        g, gs = (t.gstar_max, t.gstar_max_sem) if t is not None else (math.nan, math.nan)
        return entry.regions.fraction, entry.regions.fraction_sem, g, gs, entry.regions.edges
    if isinstance(entry, RegionShares):
        return entry.fraction, entry.fraction_sem, math.nan, math.nan, entry.edges
    frac = np.array([math.nan if f is None else f for f in entry["region_shares"]], float)
    sem = np.array(
        [math.nan if f is None else f for f in entry.get("region_shares_sem", [None] * 3)], float
    )
    g, gs = entry.get("gstar_max"), entry.get("gstar_max_sem")
    edges = np.asarray(entry.get("region_edges_m", [math.nan, math.nan]), float)
    return (frac, sem, math.nan if g is None else float(g), math.nan if gs is None else float(gs),
            edges)  # fmt: skip


def region_shares_figure(cases: Mapping[str, Any], show_gstar: bool = False) -> Figure:
    """Grouped bars of the region 1–3 shares per case (± binomial standard error).

    Parameters
    ----------
    cases : mapping label → PlaneStatistics, RegionShares or summary plane dict
        E.g. {"nozzle exit": exit_stats, "free-jet section": jet_stats} (paper Fig. 13b) or one
        plane of several runs {"0.43 MPa": s1, …} (Fig. 16a/c); the labels are the legend.
    show_gstar : bool
        Add a panel with G*_max ± its standard error per case (Fig. 16b/d).
    """
    data = {k: _shares_of(v) for k, v in cases.items()}
    has_g = show_gstar and any(math.isfinite(d[2]) for d in data.values())
    edges = next(iter(data.values()))[4] if data else np.array([math.nan, math.nan])
    with figure_style():
        fig, axes = new_figure(1, 2 if has_g else 1, width=10.0 if has_g else 6.4)
        ax = axes[0]
        n = max(len(data), 1)
        width = 0.8 / n
        x = np.arange(3)
        for i, (label, (frac, sem, *_)) in enumerate(data.items()):
            ax.bar(x + (i - 0.5 * (n - 1)) * width, frac * 100.0, width, yerr=sem * 100.0,
                   capsize=3, label=label, color=f"C{i}")  # fmt: skip
        e = edges * MM
        ax.set_xticks(x, [f"region 1\nr′ < {e[0]:.3g} mm", f"region 2\n{e[0]:.3g}–{e[1]:.3g} mm",
                          f"region 3\nr′ ≥ {e[1]:.3g} mm"])  # fmt: skip
        ax.set_xlabel("Region of the jet cross-section (radial distance r′ [mm])")
        ax.set_ylabel("Share of the crossings [%]")
        ax.set_title(f"Particle shares of regions 1–3 ({BINOMIAL_ERROR_BARS})", fontsize=10.5)
        ax.legend(loc="best")
        if has_g:
            ax_g = axes[1]
            labels = list(data)
            g = [data[k][2] for k in labels]
            gs = [data[k][3] for k in labels]
            ax_g.bar(np.arange(len(labels)), g, 0.6, yerr=gs, capsize=3,
                     color=[f"C{i}" for i in range(len(labels))])  # fmt: skip
            ax_g.axhline(0.0, color="k", lw=0.8, label="G* = 0")
            ax_g.legend(loc="best", fontsize=8)
            ax_g.set_xticks(np.arange(len(labels)), labels)
            ax_g.set_xlabel("Case [–]")
            ax_g.set_ylabel("G*_max [1/m]")
            ax_g.set_title("Largest turbophoresis pseudo-gradient", fontsize=10.5)
    return fig


def plot_region_shares(cases: Mapping[str, Any], path: str | os.PathLike, **kwargs) -> Path:
    """Write :func:`region_shares_figure`; returns the path."""
    return save_figure(region_shares_figure(cases, **kwargs), path)


def turbophoresis_figure(
    planes: PlaneStatistics | Sequence[PlaneStatistics], particle_diameter: float | None = None
) -> Figure:
    """u′/U_g,c and G* = −∂(u′/U_g,c)²/∂r′ vs r′ (paper Fig. 12), ± standard errors, with the
    zone boundaries of the paper's reading (0.10 and 0.12 mm for R = 0.14 mm) labelled."""
    planes = _as_list(planes)
    with figure_style():
        fig, (ax_u, ax_g) = new_figure(2, 1, width=7.0, height=7.6, sharex=True)
        counts = []
        for i, p in enumerate(planes):
            t = p.turbophoresis
            if t is None:
                continue
            counts.append(np.where(np.isfinite(t.normalised_rms), t.count, 0))
            r = t.bins.centres * MM
            ax_u.errorbar(r, t.normalised_rms, yerr=t.normalised_rms_sem, fmt="o-", ms=4,
                          capsize=2, color=f"C{i}", label=_label(p))  # fmt: skip
            best = f"{words(p.name)}: G*_max = {with_error(t.gstar_max, t.gstar_max_sem, '1/m')}"
            if math.isfinite(t.r_at_gstar_max):
                best += f" at r′ = {t.r_at_gstar_max * MM:.3g} mm"
            ax_g.errorbar(r, t.gstar, yerr=t.gstar_sem, fmt="o-", ms=4, capsize=2,
                          color=f"C{i}", label=best)  # fmt: skip
        radius = planes[0].nozzle_radius
        zones = radius * np.asarray(ZONE_FRACTIONS) * MM
        for k, e in enumerate(zones):
            ax_g.axvline(e, color="0.5", ls=":", lw=1.0, label=(
                f"zone boundaries of the paper's reading, r′ = {zones[0]:.3g} and {zones[1]:.3g} mm"
                if k == 0 else None))  # fmt: skip
        ax_g.axhline(0.0, color="k", lw=0.8, label="G* = 0")
        for ax in (ax_u, ax_g):
            mark_wall(ax, radius, label=ax is ax_u)
            mark_wall_band(ax, radius, particle_diameter, label=ax is ax_u)
        with_data = [p for p in planes if p.turbophoresis is not None]
        right = _radial_limit(with_data, counts) if with_data else 1.02 * radius * MM
        ax_g.set_xlim(0.0, right)
        for ax in (ax_u, ax_g):  # 3.0 × 10⁻⁴ with the power once above the axis, not 0.00030
            ax.ticklabel_format(axis="y", style="sci", scilimits=(-2, 3), useMathText=True)
        ax_u.set_ylabel("u′ / U_g,c [–]")
        ax_u.set_title(f"Radial velocity fluctuation u′ and pseudo-gradient G* across the jet\n"
                       f"({ERROR_BARS})", fontsize=10.5)  # fmt: skip
        ax_g.set_ylabel("G* = −∂(u′/U_g,c)²/∂r′ [1/m]")
        ax_g.set_xlabel("Radial distance from the jet axis r′ [mm]")
        _legend_below(fig, ax_u, ax_g)
    return fig


def plot_turbophoresis(planes, path: str | os.PathLike, **kwargs: Any) -> Path:
    """Write :func:`turbophoresis_figure`; returns the path."""
    return save_figure(turbophoresis_figure(planes, **kwargs), path)
