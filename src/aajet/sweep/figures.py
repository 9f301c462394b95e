"""Figures of a sweep comparison against each varied parameter (Zhu et al. 2021, Figs. 14-16)."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from aajet.post.figure_style import figure_style, new_figure, save_figure
from aajet.post.radial import REGION_FRACTIONS
from aajet.sweep.execute import PLANES
from aajet.sweep.keys import SHORT_NAMES
from aajet.sweep.outcome import CaseOutcome
from aajet.sweep.spec import SweepCase, SweepSpec
from aajet.sweep.table import PLANE_PREFIX, Axis, case_values, parameter_axis, value_text

PLANE_TITLE = {"exit_plane": "Nozzle exit", "free_jet_plane": "Free-jet section"}


def _groups(
    spec: SweepSpec, key: str, outcomes: Mapping[str, CaseOutcome]
) -> dict[str, list[SweepCase]]:
    """Finished cases by the values of the other parameters (grid), or all together (list)."""
    others = [k for k, _ in spec.parameters if k != key] if spec.mode == "grid" else []
    groups: dict[str, list[SweepCase]] = {}
    for sc in spec.cases:
        if outcomes.get(sc.name, CaseOutcome(sc.name)).status != "finished":
            continue
        params = dict(sc.parameters)
        label = ", ".join(value_text(params[k]) for k in others) or "all cases"
        groups.setdefault(label, []).append(sc)
    return groups


def _line_figure(
    spec: SweepSpec, axis: Axis, outcomes: Mapping[str, CaseOutcome], quantity: str
) -> Any:
    """Velocity (``quantity="velocity"``) or G*_max against one parameter, both planes."""
    groups = _groups(spec, axis.key, outcomes)
    with figure_style():
        fig, axes = new_figure(1, 2, width=11.0, height=4.4, sharey=True)
        for ax, plane in zip(axes, PLANES, strict=True):
            prefix = PLANE_PREFIX[plane]
            for i, (label, cases) in enumerate(groups.items()):
                cases = sorted(cases, key=axis.position)
                x = [axis.position(c) for c in cases]
                values = [case_values(outcomes[c.name].summary) for c in cases]
                if quantity == "velocity":
                    centre = [v[f"{prefix}_centerline_axial_velocity_m_per_s"] for v in values]
                    mean = [v[f"{prefix}_mean_axial_velocity_m_per_s"] for v in values]
                    ax.plot(x, centre, "o-", color=f"C{i}", label=f"{label}: centreline")
                    ax.plot(x, mean, "s--", color=f"C{i}", label=f"{label}: mean")
                else:
                    g = [v[f"{prefix}_gstar_max_per_m"] for v in values]
                    ax.plot(x, g, "o-", color=f"C{i}", label=label)
            ax.set_title(PLANE_TITLE[plane])
            ax.set_xlabel(axis.label)
            if not axis.numeric:
                ax.set_xticks(range(len(axis.texts)), axis.texts)
            if ax.get_legend_handles_labels()[0]:
                ax.legend(loc="best")
        axes[0].set_ylabel(
            "Axial particle velocity [m/s]" if quantity == "velocity" else "G*_max [1/m]"
        )
    return fig


def _shares_figure(spec: SweepSpec, axis: Axis, outcomes: Mapping[str, CaseOutcome]) -> Any:
    """Stacked region-share bars per case, ordered by the parameter, both planes."""
    groups = _groups(spec, axis.key, outcomes)
    f1, f2 = REGION_FRACTIONS
    names = (
        f"region 1: r′ < {f1:.2f} R",
        f"region 2: {f1:.2f}–{f2:.2f} R",
        f"region 3: ≥ {f2:.2f} R",
    )
    with figure_style():
        n = sum(len(c) for c in groups.values())
        fig, axes = new_figure(1, 2, width=max(9.0, 1.1 * n), height=4.8, sharey=True)
        for ax, plane in zip(axes, PLANES, strict=True):
            prefix = PLANE_PREFIX[plane]
            positions, ticks, shares, place = [], [], [], 0.0
            for label, cases in groups.items():
                first = place
                for c in sorted(cases, key=axis.position):
                    v = case_values(outcomes[c.name].summary)
                    shares.append([v[f"{prefix}_region_{i}_share"] * 100.0 for i in (1, 2, 3)])
                    positions.append(place)
                    ticks.append(axis.tick(c))
                    place += 1.0
                if len(groups) > 1:  # the other parameters' values above each bar group
                    ax.text(0.5 * (first + place - 1.0), 102.0, label, ha="center", fontsize=8)
                place += 0.6  # gap between groups
            bottom = np.zeros(len(positions))
            for i in range(3):
                height = np.nan_to_num(np.asarray([s[i] for s in shares], dtype=np.float64))
                ax.bar(positions, height, 0.8, bottom=bottom, color=f"C{i}", label=names[i])
                bottom += height
            ax.set_axisbelow(True)
            ax.set_xticks(positions, ticks, fontsize=8)
            ax.set_title(PLANE_TITLE[plane])
            ax.set_xlabel(axis.label)
            ax.set_ylim(0.0, 108.0 if len(groups) > 1 else 100.0)
        axes[0].set_ylabel("Particle number share [%]")
        handles, labels = axes[0].get_legend_handles_labels()
        fig.legend(handles, labels, loc="outside lower center", ncols=3)
    return fig


def write_figures(
    spec: SweepSpec, outcomes: Mapping[str, CaseOutcome], folder: Path
) -> list[tuple[str, str, Path]]:
    """Write the figures of every varied parameter; returns (parameter, title, path) triples."""
    written = []
    if not any(o.status == "finished" for o in outcomes.values()):
        return written
    for key, values in spec.parameters:
        if len(values) < 2:
            continue
        axis = parameter_axis(spec, key)
        short = SHORT_NAMES.get(key, key.replace(".", "_"))
        items = (
            ("velocity", "Axial particle velocity", _line_figure(spec, axis, outcomes, "velocity")),
            ("gstar", "G*_max", _line_figure(spec, axis, outcomes, "gstar")),
            ("region_shares", "Region shares", _shares_figure(spec, axis, outcomes)),
        )
        for stem, title, fig in items:
            path = save_figure(fig, folder / f"{stem}_vs_{short}.png")
            written.append((key, f"{title} against {axis.label}", path))
    return written
