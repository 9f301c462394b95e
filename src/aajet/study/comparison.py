"""Finished runs side by side and against the 1-D theory (paper Fig. 5): ``aajet report``.

The paper compares the semi-resolved and the unresolved CFD-DEM centreline particle velocity
with the 1-D theory (Zhu et al. 2021, §4.2, Fig. 5). A run folder written by ``aajet run``
holds everything needed for that: ``case.resolved.toml`` (for the theory),
``statistics/summary.json`` (plane statistics) and ``statistics/axial.csv`` (axial profile).
:func:`read_run` loads one; :func:`write_comparison` writes, into its own folder,

- ``comparison.md``: the table below, the figure and which run is closest to the theory;
- ``comparison.csv`` and ``comparison.json``: one row per run;
- ``figures/centreline_comparison.png``: the near-axis particle velocity of every run against z,
  with the 1-D theory of every distinct operating point.

Per run and plane the deviation from the theory is
δ = (u_c,sim − u_c,theory) / u_c,theory, where u_c,sim is the mean axial velocity of the crossings
with r′ < ``centerline_radius_m`` and u_c,theory the 1-D centreline velocity at the plane's z.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from aajet.config import Case, load_case
from aajet.io.csv_table import write_csv
from aajet.io.json_file import read_json, write_json
from aajet.io.run_folder import remove_stale_temporaries
from aajet.mesh.io.atomic import atomic_write_text
from aajet.post import AxialProfile, centreline_comparison_figure, read_axial_csv
from aajet.post.centreline import centreline_radius
from aajet.post.figure_style import save_figure
from aajet.post.names import words
from aajet.post.precision import significant, with_error
from aajet.post.report import markdown_table
from aajet.theory import CentrelineVelocity, centreline_from_case, theory_inputs

logger = logging.getLogger(__name__)

#: The files of a run folder that a comparison reads.
RUN_FILES = ("case.resolved.toml", "statistics/summary.json", "statistics/axial.csv")
PLANES = (("exit_plane", "exit"), ("free_jet_plane", "free jet"))
FIGURE = "figures/centreline_comparison.png"


@dataclass(frozen=True)
class RunRecord:
    """One finished run, read back from its folder.

    Attributes
    ----------
    path : Path
        The run folder.
    case : Case
        Its resolved case.
    summary : dict
        Its ``statistics/summary.json``.
    axial : AxialProfile
        Its axial profile (``statistics/axial.csv``).
    """

    path: Path
    case: Case
    summary: dict[str, Any]
    axial: AxialProfile


def coupling_label(case: Case) -> str:
    """'semi-resolved CFD-DEM (double cosine kernel, κ = 3)' / 'unresolved CFD-DEM (host-cell
    averaging)': the coupling in the words of :mod:`aajet.post.names`."""
    c = case.coupling
    if c.method == "unresolved":
        return f"{words(c.method)} ({words(c.kernel)})"
    return f"{words(c.method)} ({words(c.kernel)}, κ = {c.support_factor:g})"


#: Sections whose keys never distinguish runs in a legend (names, descriptions, output folders).
_UNLABELLED_SECTIONS = ("case", "output")


def differing_settings(cases: Sequence[Case]) -> list[str]:
    """The ``section.key`` names whose values differ among ``cases``, in case-file order."""
    from aajet.config.sections import SECTION_TYPES

    keys = []
    for name, section_type in SECTION_TYPES.items():
        if name in _UNLABELLED_SECTIONS:
            continue
        for key, spec in section_type.specs().items():
            shown = {repr(spec.show(getattr(getattr(c, name), key))) for c in cases}
            if len(shown) > 1:
                keys.append(f"{name}.{key}")
    return keys


def settings_text(case: Case, keys: Sequence[str], most: int = 3) -> str:
    """``'inlet_total_pressure = 0.43 MPa, mass_flow_rate = 0.02 g/s'`` for the given keys."""
    from aajet.config.sections import SECTION_TYPES

    parts = []
    for dotted in keys[:most]:
        name, key = dotted.split(".", 1)
        value = SECTION_TYPES[name].specs()[key].show(getattr(getattr(case, name), key))
        parts.append(f"{key} = {value}")
    return ", ".join(parts) + (", …" if len(keys) > most else "")


def read_run(path: str | Path) -> RunRecord:
    """Load a run folder written by ``aajet run``.

    Raises
    ------
    FileNotFoundError
        If the folder lacks one of :data:`RUN_FILES` (the message names the missing ones).
    """
    path = Path(path)
    missing = [name for name in RUN_FILES if not (path / name).is_file()]
    if missing:
        raise FileNotFoundError(
            f"{path}: not a finished run folder of `aajet run`; missing {', '.join(missing)}"
        )
    case = load_case(path / "case.resolved.toml")
    summary = read_json(path / "statistics" / "summary.json")
    axial_info = summary.get("axial") or {}
    radius = 0.5 * float(case.mesh.nozzle_diameter)
    axial = read_axial_csv(
        path / "statistics" / "axial.csv",
        axis_radius=float(axial_info.get("axis_radius_m") or centreline_radius(radius)),
        snapshots=int(axial_info.get("snapshots") or 0),
        nozzle_length=float(case.mesh.nozzle_length),
        statistics_start=float(case.run.statistics_start),
    )
    return RunRecord(path, case, summary, axial)


def _number(value: Any) -> float:
    return math.nan if value is None else float(value)


def comparison_rows(
    runs: Sequence[RunRecord],
    theories: Sequence[CentrelineVelocity],
    keys: Sequence[str] | None = None,
) -> list[dict[str, Any]]:
    """One row per run: centreline velocities at both planes, theory and deviation (SI).

    ``keys``: the settings that tell the runs apart (default :func:`differing_settings`).
    """
    if keys is None:
        keys = differing_settings([r.case for r in runs])
    rows = []
    for run, theory in zip(runs, theories, strict=True):
        row: dict[str, Any] = {
            "run": run.path.name,
            "case": run.case.case.name,
            "settings": settings_text(run.case, keys, most=len(keys)),
            "coupling": coupling_label(run.case),
            "drag": run.case.coupling.drag,
            "simulated_time_s": _number(run.summary.get("simulated_time_s")),
        }
        for key, short in PLANES:
            plane = run.summary.get(key) or {}
            prefix = short.replace(" ", "_")
            z = _number(plane.get("z_m"))
            sim = _number(plane.get("centerline_axial_velocity"))
            # u_c,theory(z): linear interpolation of the 1-D centreline solution
            ref = math.nan
            if math.isfinite(z):
                ref = float(np.interp(z, theory.z, theory.particle_velocity))
            row[f"{prefix}_crossings"] = int(plane.get("crossings") or 0)
            row[f"{prefix}_centerline_crossings"] = int(plane.get("centerline_crossings") or 0)
            row[f"{prefix}_centerline_velocity_m_per_s"] = sim
            row[f"{prefix}_centerline_velocity_sem_m_per_s"] = _number(
                plane.get("centerline_axial_velocity_sem")
            )
            row[f"{prefix}_theory_velocity_m_per_s"] = ref
            # δ = (u_sim − u_theory) / u_theory
            row[f"{prefix}_deviation_from_theory"] = (sim - ref) / ref if ref else math.nan
            row[f"{prefix}_mean_velocity_m_per_s"] = _number(plane.get("mean_axial_velocity"))
            row[f"{prefix}_mean_velocity_sem_m_per_s"] = _number(
                plane.get("mean_axial_velocity_sem")
            )
        rows.append(row)
    return rows


def _theory_groups(runs: Sequence[RunRecord]) -> tuple[list[CentrelineVelocity], list[int]]:
    """The theory of every run, computed once per distinct operating point; group index per run."""
    keys: list[dict[str, float]] = []
    solutions: list[CentrelineVelocity] = []
    group: list[int] = []
    for run in runs:
        inputs = theory_inputs(run.case)
        if inputs not in keys:
            keys.append(inputs)
            solutions.append(centreline_from_case(run.case))
        group.append(keys.index(inputs))
    return solutions, group


def _pct(x: float, sem: float = math.nan) -> str:
    """A deviation in %, with its standard error when known ('not evaluable' if missing)."""
    return with_error(100.0 * x, 100.0 * sem if math.isfinite(sem) else None, "%", signed=True)


def _ratio(a: float, b: float) -> float:
    return a / b if b and math.isfinite(b) else math.nan


def _velocity(value: float, sem: float) -> str:
    return with_error(value, sem if math.isfinite(sem) else None)


def closest_at_exit(rows: Sequence[dict[str, Any]]) -> dict[str, Any] | None:
    """The row with the smallest |δ| at the exit, or None with fewer than two comparable rows."""
    ranked = [r for r in rows if math.isfinite(r["exit_deviation_from_theory"])]
    if len(ranked) < 2:
        return None
    return min(ranked, key=lambda r: abs(r["exit_deviation_from_theory"]))


def _markdown(
    rows: list[dict[str, Any]],
    runs: Sequence[RunRecord],
    figure: str | None,
    best: dict[str, Any] | None,
) -> str:
    header = ["run", "settings that differ", "coupling", "plane", "crossings (centreline)",
              "u_c simulated [m/s]", "u_c 1-D theory [m/s]", "deviation",
              "mean u_z [m/s]"]  # fmt: skip
    table = []
    for i, row in enumerate(rows):
        for _, short in PLANES:
            p = short.replace(" ", "_")
            table.append([
                f"[{i + 1}] {row['run']}", row["settings"] or "–", row["coupling"], short,
                f"{row[f'{p}_crossings']} ({row[f'{p}_centerline_crossings']})",
                _velocity(row[f"{p}_centerline_velocity_m_per_s"],
                          row[f"{p}_centerline_velocity_sem_m_per_s"]),
                significant(row[f"{p}_theory_velocity_m_per_s"], 4),
                _pct(row[f"{p}_deviation_from_theory"],
                     _ratio(row[f"{p}_centerline_velocity_sem_m_per_s"],
                            row[f"{p}_theory_velocity_m_per_s"])),
                _velocity(row[f"{p}_mean_velocity_m_per_s"],
                          row[f"{p}_mean_velocity_sem_m_per_s"]),
            ])  # fmt: skip
    lines = [
        "# aajet report: runs against the 1-D theory",
        "",
        "Centreline particle velocity u_c: mean axial velocity of the crossings with "
        "r′ < R/4, R the nozzle radius (± its standard error, crossings taken as independent). "
        "Theory: the Fanno nozzle and the Li-type particle model of each run's case "
        "(`aajet theory`), at the plane's z. Deviation = (simulated − theory) / theory.",
        "",
        markdown_table(header, table),
        "",
    ]
    if best is not None:
        lines += [
            f"Closest to the theory at the nozzle exit: **{best['run']}** ({best['coupling']}, "
            f"{_pct(best['exit_deviation_from_theory'])}).",
            "",
        ]
    lines += ["## Runs", ""]
    lines += [f"{i + 1}. `{r.path}`: case {r.case.case.name}, {coupling_label(r.case)}, "
              f"{words(r.case.coupling.drag)}" for i, r in enumerate(runs)]  # fmt: skip
    if figure:
        lines += ["", "## Centreline particle velocity", "", f"![centreline]({figure})"]
    return "\n".join(lines) + "\n"


def _legend_labels(
    runs: Sequence[RunRecord], keys: Sequence[str], group: Sequence[int], n_theories: int
) -> tuple[list[str], list[str]]:
    """Short legend texts of the runs and of the theories.

    A run is named by its coupling when that is unique, else by ``[i]`` and the settings in
    which the runs differ; a theory by the settings in which the operating points differ.
    """
    couplings = [coupling_label(r.case) for r in runs]
    if len(set(couplings)) == len(couplings):
        run_labels = couplings
    else:
        run_labels = [f"[{i + 1}] " + (settings_text(r.case, keys) or r.path.name)
                      for i, r in enumerate(runs)]  # fmt: skip
    if n_theories == 1:
        return run_labels, ["1-D theory"]
    first = [runs[group.index(k)].case for k in range(n_theories)]
    theory_keys = differing_settings(first)
    return run_labels, [f"1-D theory: {settings_text(c, theory_keys)}" for c in first]


def write_comparison(runs: Sequence[RunRecord], out: str | Path) -> dict[str, Any]:
    """Write comparison.md, comparison.csv, comparison.json and the figure into ``out``.

    Returns
    -------
    dict
        ``rows`` (one dict per run, SI), ``files`` (the written paths) and ``closest_at_exit``
        (the run name, or None with fewer than two comparable runs).
    """
    if not runs:
        raise ValueError("write_comparison: no runs")
    out = Path(out)
    remove_stale_temporaries(out, ("", "figures"))  # of a comparison killed while written
    solutions, group = _theory_groups(runs)
    theories = [solutions[g] for g in group]
    keys = differing_settings([r.case for r in runs])
    rows = comparison_rows(runs, theories, keys)
    files = []
    figure: str | None = FIGURE
    try:
        labels = _legend_labels(runs, keys, group, len(solutions))
        fig = centreline_comparison_figure(
            [(label, r.axial) for label, r in zip(labels[0], runs, strict=True)],
            list(zip(labels[1], solutions, strict=True)),
            run_theory=group,
        )
        files.append(save_figure(fig, out / FIGURE))
    except (ValueError, RuntimeError) as error:
        logger.warning("figure %s not written: %s", FIGURE, error)
        figure = None
    columns = {key: np.asarray([row[key] for row in rows]) for key in rows[0]}
    files.append(write_csv(out / "comparison.csv", columns))
    best = closest_at_exit(rows)
    closest = None if best is None else best["run"]
    files.append(write_json(out / "comparison.json", {"rows": rows, "closest_at_exit": closest}))
    md = out / "comparison.md"
    atomic_write_text(md, _markdown(rows, runs, figure, best))
    files.append(md)
    logger.info("comparison of %d runs written to %s", len(runs), out)
    return {"rows": rows, "files": [str(f) for f in files], "closest_at_exit": closest}
