"""Statistics, tables, figures and report at the end of a coupled run (paper §4, Figs. 5–17)."""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Any

import numpy as np

from aajet.config import Case
from aajet.post import (
    axial_profile,
    build_summary,
    gas_exit_profile,
    plane_statistics,
    plot_axial_profile,
    plot_concentration,
    plot_gas_exit,
    plot_radial_velocity,
    plot_region_shares,
    plot_theory_comparison,
    plot_turbophoresis,
    write_axial_csv,
    write_gas_exit_csv,
    write_plane_csv,
    write_regions_csv,
    write_report,
    write_summary_json,
)
from aajet.post.centreline import CENTRELINE_FRACTION
from aajet.study.comparison import coupling_label
from aajet.theory.from_case import centreline_from_case

logger = logging.getLogger(__name__)

#: "Centreline": r′ < this fraction of the nozzle radius (:mod:`aajet.post.centreline`).
CENTERLINE_RADIUS = CENTRELINE_FRACTION


def write_results(
    case: Case,
    out: Path,
    model: Any,
    gas_info: dict[str, Any],
    exit_crossings: dict[str, np.ndarray],
    jet_crossings: dict[str, np.ndarray],
    jet_z: float,
    snapshots: list[dict[str, Any]],
    run: dict[str, Any],
) -> dict[str, Any]:
    """Compute the statistics of a finished (or stopped) run and write every result file.

    Returns the summary dictionary written to ``statistics/summary.json``.
    """
    out = Path(out)
    stats_dir = out / "statistics"
    fig_dir = out / "figures"
    stats_dir.mkdir(parents=True, exist_ok=True)
    fig_dir.mkdir(parents=True, exist_ok=True)
    length = float(case.mesh.nozzle_length)
    radius = 0.5 * float(case.mesh.nozzle_diameter)
    jet_length = float(case.mesh.free_jet_length)
    t_stat = float(case.run.statistics_start)
    t_end = float(run["simulated_time_s"])
    gas = model.gas
    mesh = gas.mesh
    gas_exit = gas_exit_profile(
        mesh.cell_centres, np.asarray(gas.density), np.asarray(gas.velocity),
        np.asarray(gas.pressure), np.asarray(gas.k), np.asarray(gas.epsilon),
        plane_z=length, nozzle_radius=radius, cell_volumes=mesh.cell_volumes,
        temperature=np.asarray(gas.temperature), gamma=float(case.gas.gamma),
        gas_constant=float(case.gas.gas_constant),
    )  # fmt: skip
    ugc = gas_exit.gas_centerline_exit_velocity
    exit_stats = plane_statistics(
        exit_crossings, radius, name="exit", z=length, statistics_start=t_stat, end_time=t_end,
        gas_centerline_exit_velocity=ugc, centerline_radius=CENTERLINE_RADIUS * radius,
    )  # fmt: skip
    jet_stats = plane_statistics(
        jet_crossings, radius, name="free_jet", z=jet_z, statistics_start=t_stat,
        end_time=t_end, outer_radius=2.0 * radius,
        gas_centerline_exit_velocity=ugc, centerline_radius=CENTERLINE_RADIUS * radius,
    )  # fmt: skip
    axial = axial_profile(
        snapshots, z_max=length + jet_length, nozzle_radius=radius, nozzle_length=length,
        statistics_start=t_stat,
    )  # fmt: skip
    particles = model.particles
    run = dict(
        run,
        case=case.case.name,
        particles_injected=int(particles.n_injected),
        particles_in_domain=int(particles.n),
        particles_exited=int(particles.n_removed),
        air_mass_flow_rate=float(gas_info["air_mass_flow_rate"]),
        statistics_start_s=t_stat,
    )
    summary = build_summary(exit_stats, jet_stats, axial, gas_exit, run=run)
    summary["gas_steady_state"] = gas_info
    # the headline numbers also at the top level (issue 6, item 5)
    for key in ("simulated_time_s", "wall_time_s", "particles_injected", "particles_in_domain",
                "particles_exited", "air_mass_flow_rate", "status"):  # fmt: skip
        summary[key] = run[key]
    write_summary_json(stats_dir / "summary.json", summary)
    write_plane_csv(stats_dir / "exit_plane.csv", exit_stats)
    write_plane_csv(stats_dir / "free_jet_plane.csv", jet_stats)
    write_regions_csv(stats_dir / "regions.csv", [exit_stats, jet_stats])
    write_axial_csv(stats_dir / "axial.csv", axial)
    write_gas_exit_csv(stats_dir / "gas_exit_bins.csv", gas_exit)

    figures: list[tuple[str, str]] = []

    def figure(title: str, name: str, plot: Any, *args: Any, **kwargs: Any) -> None:
        try:
            plot(*args, fig_dir / name, **kwargs)
            figures.append((title, f"figures/{name}"))
        except (ValueError, RuntimeError) as error:  # too few samples for a figure
            logger.warning("figure %s not written: %s", name, error)

    figure("Particle velocity and drag along the nozzle and free jet (paper Fig. 9)",
           "axial_velocity_drag.png", plot_axial_profile, axial)  # fmt: skip
    figure("Centreline particle velocity against the 1-D theory (paper Figs. 5-6)",
           "theory_comparison.png", plot_theory_comparison, axial,
           centreline_from_case(case), label=coupling_label(case))  # fmt: skip
    figure("Radial axial-velocity profiles at the exit and the free-jet plane (paper Fig. 10)",
           "radial_velocity.png", plot_radial_velocity, [exit_stats, jet_stats])  # fmt: skip
    figure("Particle number concentration across the planes (paper Figs. 10, 13)",
           "concentration.png", plot_concentration, [exit_stats, jet_stats])  # fmt: skip
    figure("Shares of regions 1-3 (paper Figs. 13, 16)", "region_shares.png",
           plot_region_shares, {"exit": exit_stats, "free jet": jet_stats})  # fmt: skip
    figure("Radial velocity fluctuation and turbophoresis pseudo-gradient G* (paper Fig. 12)",
           "turbophoresis.png", plot_turbophoresis, [exit_stats, jet_stats])  # fmt: skip
    figure("Gas velocity, k and epsilon across the nozzle exit (paper Figs. 11, 17)",
           "gas_exit.png", plot_gas_exit, gas_exit)  # fmt: skip
    write_report(out / "report.md", summary, figures, title=f"aajet run: {case.case.name}")
    return summary
