"""The comparison report of a sweep: ``comparison.csv``, ``figures/*.png``, ``report.md`` and
``theory/`` (the finished cases against the 1-D theory, as ``aajet report`` writes it).

For every varied parameter the figures show, against that parameter, the axial particle
velocity (mean and centreline) at the nozzle exit and the free-jet section, the region shares
(stacked bars) and G*_max; in a grid sweep one line (or bar group) per value of the other
parameters, as in Zhu et al. 2021, Figs. 14-16 (velocity against pressure, one line per abrasive
mass flow rate). Failed cases are listed in the report with their error message.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from aajet.io import write_csv
from aajet.mesh.io.atomic import atomic_write_text
from aajet.post.report import markdown_table
from aajet.sweep.execute import PLANES
from aajet.sweep.figures import write_figures
from aajet.sweep.outcome import CaseOutcome
from aajet.sweep.spec import SweepSpec
from aajet.sweep.table import PLANE_PREFIX, case_values, comparison_columns, value_text

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class SweepReport:
    """Files written by :func:`write_sweep_report`."""

    report: Path
    comparison: Path
    figures: list[Path] = field(default_factory=list)
    theory: Path | None = None


def _fmt(value: float, digits: str = ".4g") -> str:
    return format(value, digits) if math.isfinite(value) else "–"


def _results_table(spec: SweepSpec, outcomes: Mapping[str, CaseOutcome]) -> str:
    header = ["Case", *spec.parameter_keys, "Status"]
    for plane in PLANES:
        p = "exit" if plane == "exit_plane" else "jet"
        header += [f"{p} ū [m/s]", f"{p} u_c [m/s]", f"{p} shares 1/2/3 [%]", f"{p} G*_max [1/m]"]
    header.append("Wall time [s]")
    rows = []
    for sc in spec.cases:
        outcome = outcomes.get(sc.name, CaseOutcome(sc.name))
        v = case_values(outcome.summary)
        params = dict(sc.parameters)
        status = outcome.status + (" (earlier run)" if outcome.skipped else "")
        row: list[Any] = [f"`{sc.name}`", *(value_text(params[k]) for k in spec.parameter_keys)]
        row.append(status)
        for plane in PLANES:
            p = PLANE_PREFIX[plane]
            shares = "/".join(_fmt(v[f"{p}_region_{i}_share"] * 100, ".0f") for i in (1, 2, 3))
            row += [
                _fmt(v[f"{p}_mean_axial_velocity_m_per_s"]),
                _fmt(v[f"{p}_centerline_axial_velocity_m_per_s"]),
                shares,
                _fmt(v[f"{p}_gstar_max_per_m"]),
            ]
        wall = outcome.wall_time_s
        row.append(_fmt(float(wall), ".1f") if isinstance(wall, int | float) else "–")
        rows.append(row)
    return markdown_table(header, rows)


def _theory_comparison(spec: SweepSpec, outcomes: Mapping[str, CaseOutcome]) -> Path | None:
    """``theory/``: the finished cases against the 1-D theory (``aajet report``), or None.

    Cases whose folder is not a complete ``aajet run`` folder (another runner) are left out.
    """
    from aajet.study.comparison import read_run, write_comparison

    runs = []
    for sc in spec.cases:
        outcome = outcomes.get(sc.name, CaseOutcome(sc.name))
        if outcome.status != "finished":
            continue
        try:
            runs.append(read_run(sc.out_dir))
        except (OSError, ValueError) as error:
            logger.info("case %s left out of the theory comparison: %s", sc.name, error)
    if not runs:
        return None
    try:
        write_comparison(runs, spec.output / "theory")
    except (OSError, ValueError, RuntimeError) as error:  # the rest of the report still counts
        logger.warning("theory comparison of the sweep not written: %s", error)
        return None
    return spec.output / "theory" / "comparison.md"


def _report_text(
    spec: SweepSpec,
    outcomes: Mapping[str, CaseOutcome],
    figures: Sequence[tuple[str, str, Path]],
    folder: Path,
    theory: Path | None = None,
) -> str:
    statuses = [outcomes.get(sc.name, CaseOutcome(sc.name)) for sc in spec.cases]
    finished = sum(o.status == "finished" for o in statuses)
    skipped = sum(o.skipped for o in statuses)
    failed = [o for o in statuses if o.status == "failed"]
    pending = sum(o.status == "pending" for o in statuses)
    lines = [f"# Sweep `{spec.name}`", ""]
    if spec.description:
        lines += [spec.description, ""]
    lines += [
        f"- Base case: `{spec.base}`; mode: {spec.mode}; runner: `{spec.runner}`",
        f"- Sweep file: `{spec.source}`" if spec.source else "- Sweep defined in Python",
        f"- Cases: {len(spec.cases)}: {finished} finished ({skipped} in an earlier run), "
        f"{len(failed)} failed" + (f", {pending} not run" if pending else ""),
        "- Per-case results: `cases/<case>/` (summary in `statistics/summary.json`); "
        "all numbers in `comparison.csv`",
        "",
        "## Parameters",
        "",
        markdown_table(
            ["Key", "Values"],
            [[k, ", ".join(value_text(x) for x in v)] for k, v in spec.parameters],
        ),
        "",
    ]
    if spec.fixed:
        lines += ["Fixed for every case (`[set]`):", ""]
        lines += [f"- `{k}` = {value_text(v)}" for k, v in spec.fixed]
        lines.append("")
    if failed:
        lines += ["## Failed cases", ""]
        for o in failed:
            error = o.error or {}
            lines.append(
                f"- `{o.name}`: {error.get('type', 'error')}: {error.get('message', '')} "
                f"(see `cases/{o.name}/FAILED.json`)"
            )
        lines.append("")
    lines += ["## Results", "", _results_table(spec, outcomes), ""]
    lines += [
        "ū: mean axial particle velocity of all crossings; u_c: centreline axial velocity; "
        "shares: particle number shares of regions 1-3; G*_max: maximum turbophoresis "
        "pseudo-gradient (paper Section 4.4).",
        "",
    ]
    if figures:
        lines += ["## Figures", ""]
        for key, title, path in figures:
            lines += [f"### {title}", "", f"![{key}]({path.relative_to(folder).as_posix()})", ""]
    if theory is not None:
        rel = theory.parent.relative_to(folder).as_posix()
        lines += ["## Against the 1-D theory", "",
                  f"Centreline particle velocity of every finished case against the 1-D theory "
                  f"of its operating point (`aajet report`): table in `{rel}/comparison.md`.", "",
                  f"![centreline]({rel}/figures/centreline_comparison.png)", ""]  # fmt: skip
    return "\n".join(lines)


def write_sweep_report(spec: SweepSpec, outcomes: Mapping[str, CaseOutcome]) -> SweepReport:
    """Write ``comparison.csv``, ``figures/*.png`` and ``report.md`` into ``spec.output``.

    Parameters
    ----------
    spec : the sweep.
    outcomes : case name → outcome (finished cases with their parsed summary).

    Returns
    -------
    The written files.
    """
    folder = spec.output
    csv_path = write_csv(
        folder / "comparison.csv",
        comparison_columns(spec, outcomes),
        header_comment=f"aajet sweep {spec.name}: one row per case; NaN where not available",
    )
    figures = write_figures(spec, outcomes, folder / "figures")
    theory = _theory_comparison(spec, outcomes)
    report = folder / "report.md"
    atomic_write_text(report, _report_text(spec, outcomes, figures, folder, theory))
    logger.info("wrote the sweep report %s", report)
    return SweepReport(report, csv_path, [path for _, _, path in figures], theory)
