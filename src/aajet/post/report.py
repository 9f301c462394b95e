"""``report.md``: what ran, how long, the key numbers, the figures with captions, extra tables.

The report is assembled from the ``summary.json`` dict (:mod:`aajet.post.summary`), a list of
(title, PNG path relative to the report) pairs and optional tables, and written atomically.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from aajet.mesh.io.atomic import atomic_write_text

#: Key numbers of a plane: (summary key, label, unit, scale for display).
KEY_NUMBERS = (
    ("crossings", "Crossings used", "–", 1.0),
    ("mean_axial_velocity", "Mean axial particle velocity", "m/s", 1.0),
    ("centerline_axial_velocity", "Centreline axial particle velocity", "m/s", 1.0),
    ("centerline_axial_velocity_fit", "Centreline velocity from the fit", "m/s", 1.0),
    ("gas_centerline_exit_velocity", "Gas centreline exit velocity U_g,c", "m/s", 1.0),
    ("gstar_max", "G*_max", "1/m", 1.0),
    ("r_at_gstar_max_m", "r′ at G*_max", "mm", 1e3),
)
PLANES = (("exit_plane", "nozzle exit"), ("free_jet_plane", "free-jet section"))


def _fmt(value: Any, scale: float = 1.0) -> str:
    """A number for a table cell (4 significant digits), '–' for missing values."""
    if value is None:
        return "–"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        v = value * scale
        return f"{v:.4g}" if math.isfinite(v) else "–"
    return str(value)


def markdown_table(header: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    """A GitHub-flavoured markdown table."""
    lines = [
        "| " + " | ".join(str(h) for h in header) + " |",
        "|" + "|".join("---" for _ in header) + "|",
    ]
    lines += ["| " + " | ".join(_fmt(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def _table_from(table: Any) -> str:
    """Markdown from a list of row dicts, a dict of columns, or (header, rows)."""
    if isinstance(table, str):
        return table
    if isinstance(table, Mapping):
        header = list(table)
        cols = [list(table[h]) for h in header]
        return markdown_table(header, list(zip(*cols, strict=True)))
    if isinstance(table, tuple) and len(table) == 2:
        return markdown_table(table[0], table[1])
    rows = list(table)
    if rows and isinstance(rows[0], Mapping):
        header = list(rows[0])
        return markdown_table(header, [[r.get(h) for h in header] for r in rows])
    raise TypeError("table: expected str, dict of columns, (header, rows) or list of dicts")


def _run_section(run: Mapping[str, Any]) -> str:
    if not run:
        return "_No run information given._"
    return markdown_table(["Item", "Value"], [[k, v] for k, v in run.items()])


def _key_numbers(summary: Mapping[str, Any]) -> str:
    planes = [(k, label) for k, label in PLANES if k in summary]
    header = ["Quantity", "Unit"] + [label for _, label in planes]
    rows = []
    for key, label, unit, scale in KEY_NUMBERS:
        rows.append([label, unit] + [_fmt(summary[k].get(key), scale) for k, _ in planes])
    for i in range(3):
        vals = []
        for k, _ in planes:
            shares = summary[k].get("region_shares") or [None] * 3
            vals.append("–" if shares[i] is None else f"{100.0 * shares[i]:.1f}")
        rows.append([f"Region {i + 1} share", "%", *vals])
    return markdown_table(header, rows)


def write_report(
    path: str | os.PathLike,
    summary: Mapping[str, Any],
    figures: Sequence[tuple[str, str]],
    tables: Mapping[str, Any] | None = None,
    title: str | None = None,
) -> Path:
    """Write ``report.md`` and return its path.

    Parameters
    ----------
    path : path-like
        Output file.
    summary : dict
        The ``summary.json`` dict; its ``run`` sub-dict (case, wall time, simulated time,
        version, …) is listed as is.
    figures : list of (title, relative PNG path)
        Each becomes a section with the image and the title as caption.
    tables : dict title → table, optional
        Extra tables: markdown text, a dict of columns, (header, rows) or a list of row dicts.
    title : str, optional
        Heading; default from ``summary["run"]["case"]``.
    """
    run = dict(summary.get("run", {}))
    case = run.get("case") or run.get("name") or "aajet run"
    out = [f"# {title or f'aajet report: {case}'}", ""]
    out += ["## Run", "", _run_section(run), ""]
    if any(k in summary for k, _ in PLANES):
        out += ["## Key numbers", "", _key_numbers(summary), ""]
        notes = []
        for k, label in PLANES:
            sub = summary.get(k)
            if sub and sub.get("statistics_start_s") is not None:
                notes.append(
                    f"{label}: {sub.get('crossings_recorded', '?')} crossings recorded, "
                    f"{sub.get('crossings_discarded_transient', '?')} before t = "
                    f"{_fmt(sub['statistics_start_s'], 1e3)} ms discarded."
                )
            zones = (sub or {}).get("gstar_zones")
            if zones:
                notes.append(
                    f"{label}: G* zone reading (small / positive / negative) "
                    f"matches the paper: {_fmt(zones.get('matches_paper'))}."
                )
        out += [f"- {n}" for n in notes] + ([""] if notes else [])
    if "axial" in summary:
        ax = summary["axial"]
        out += ["## Axial profile", "", markdown_table(["Item", "Value"], list(ax.items())), ""]
    if "gas_exit" in summary:
        g = {k: v for k, v in summary["gas_exit"].items() if k != "units"}
        out += ["## Gas at the exit", "", markdown_table(["Item", "Value"], list(g.items())), ""]
    for name, table in (tables or {}).items():
        out += [f"## {name}", "", _table_from(table), ""]
    if figures:
        out += ["## Figures", ""]
        for i, (cap, rel) in enumerate(figures, start=1):
            out += [
                f"### Figure {i}: {cap}",
                "",
                f"![{cap}]({Path(rel).as_posix()})",
                "",
                f"*Figure {i}. {cap}.*",
                "",
            ]
    atomic_write_text(path, "\n".join(out).rstrip() + "\n")
    return Path(path)
