"""The numbers of a sweep comparison: per-case values from the summaries, parameter axes, CSV."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from aajet.config.dump import toml_value
from aajet.config.sections import SECTION_TYPES
from aajet.config.units import parse_unit
from aajet.sweep.execute import PLANES
from aajet.sweep.outcome import CaseOutcome
from aajet.sweep.spec import SweepCase, SweepSpec

PLANE_PREFIX = {"exit_plane": "exit", "free_jet_plane": "free_jet"}
#: Per-plane columns of comparison.csv: (summary key, column suffix).
PLANE_COLUMNS = (
    ("crossings", "crossings"),
    ("mean_axial_velocity", "mean_axial_velocity_m_per_s"),
    ("centerline_axial_velocity", "centerline_axial_velocity_m_per_s"),
    ("gstar_max", "gstar_max_per_m"),
)
#: Run columns: (summary key, column name).
RUN_COLUMNS = (
    ("simulated_time_s", "simulated_time_s"),
    ("wall_time_s", "wall_time_s"),
    ("particles_injected", "particles_injected"),
    ("air_mass_flow_rate", "air_mass_flow_rate_kg_per_s"),
)
LABELS = {
    "gas.inlet_total_pressure": "Inlet pressure p_g (as set; gauge by default)",
    "particles.mass_flow_rate": "Abrasive mass flow rate",
    "particles.diameter": "Particle diameter",
    "mesh.nozzle_diameter": "Nozzle diameter",
}


@dataclass(frozen=True)
class Axis:
    """How a varied parameter is shown: label, and per value its text and position."""

    key: str
    label: str
    numeric: bool
    texts: tuple[str, ...]

    def position(self, case: SweepCase) -> float:
        """The x position of ``case`` on this axis (display unit, or the value's index)."""
        if self.numeric:
            return display_value(self.key, case)
        return float(self.texts.index(value_text(dict(case.parameters)[self.key])))

    def tick(self, case: SweepCase) -> str:
        """The tick label of ``case``: its value in the display unit (the unit is on the axis)."""
        if self.numeric:
            return f"{self.position(case):.4g}"
        return value_text(dict(case.parameters)[self.key])


def value_text(value: Any) -> str:
    """A parameter value as text: strings as they are, other values as TOML."""
    return value if isinstance(value, str) else toml_value(value)


def display_unit(key: str) -> tuple[str, float]:
    """The display unit of a quantity key and its factor to SI (``("", 1.0)`` otherwise)."""
    section, _, name = key.partition(".")
    spec = SECTION_TYPES[section].specs()[name]
    if spec.kind != "quantity" or not spec.unit:
        return "", 1.0
    factor, _, _ = parse_unit(spec.unit)
    return spec.unit, float(factor)


def display_value(key: str, case: SweepCase) -> float:
    """The value of ``key`` in ``case``, in the display unit."""
    section, _, name = key.partition(".")
    value = getattr(getattr(case.case, section), name)
    _, factor = display_unit(key)
    return float(f"{float(value) / factor:.12g}")  # 9e-5 kg/s -> 0.09 g/s, not 0.09000000000000001


def parameter_axis(spec: SweepSpec, key: str) -> Axis:
    """How the varied ``key`` is shown in figures: numeric (display unit) or by value."""
    section, _, name = key.partition(".")
    kind = SECTION_TYPES[section].specs()[name].kind
    values = dict(spec.parameters)[key]
    unit, _ = display_unit(key)
    label = LABELS.get(key, key) + (f" [{unit}]" if unit else "")
    numeric = kind in ("quantity", "int") and all(
        isinstance(getattr(getattr(c.case, section), name), int | float) for c in spec.cases
    )
    return Axis(key, label, numeric, tuple(value_text(v) for v in values))


def _number(value: Any) -> float:
    return (
        float(value) if isinstance(value, int | float) and not isinstance(value, bool) else math.nan
    )


def _run_value(summary: Mapping[str, Any], key: str) -> float:
    if key in summary:
        return _number(summary[key])
    run = summary.get("run")
    return _number(run.get(key)) if isinstance(run, Mapping) else math.nan


def case_values(summary: Mapping[str, Any] | None) -> dict[str, float]:
    """The numeric comparison columns of one case (NaN where the summary has no value)."""
    summary = summary or {}
    out = {column: _run_value(summary, key) for key, column in RUN_COLUMNS}
    for plane in PLANES:
        sub = summary.get(plane) if isinstance(summary.get(plane), Mapping) else {}
        prefix = PLANE_PREFIX[plane]
        for key, suffix in PLANE_COLUMNS:
            out[f"{prefix}_{suffix}"] = _number(sub.get(key))
        shares = sub.get("region_shares")
        shares = shares if isinstance(shares, list) and len(shares) == 3 else [None] * 3
        for i, share in enumerate(shares, start=1):
            out[f"{prefix}_region_{i}_share"] = _number(share)
    return out


def unit_column(key: str) -> str | None:
    """The CSV column of ``key``'s value in its display unit (``gas.p_MPa``), if it has one."""
    unit, _ = display_unit(key)
    if not unit:
        return None
    return f"{key}_{unit.replace('/', '_per_').replace('^', '').replace(' ', '_')}"


def comparison_columns(
    spec: SweepSpec, outcomes: Mapping[str, CaseOutcome]
) -> dict[str, np.ndarray]:
    """The columns of ``comparison.csv``: one row per case, in sweep order.

    ``case``, ``index``, ``status``, each varied key as written and (quantities) in its display
    unit, ``gas_key``, the run and plane values of :func:`case_values` (NaN where missing) and
    ``error`` (type and message of a failed case).
    """
    text: dict[str, list[Any]] = {"case": [], "index": [], "status": []}
    for key, _ in spec.parameters:
        text[key] = []
        if unit_column(key):
            text[unit_column(key)] = []
    text["gas_key"] = []
    numbers: dict[str, list[float]] = {}
    errors: list[str] = []
    for sc in spec.cases:
        outcome = outcomes.get(sc.name, CaseOutcome(sc.name))
        params = dict(sc.parameters)
        text["case"].append(sc.name)
        text["index"].append(sc.index)
        text["status"].append(outcome.status)
        for key, _ in spec.parameters:
            text[key].append(value_text(params[key]))
            if unit_column(key):
                text[unit_column(key)].append(display_value(key, sc))
        text["gas_key"].append(sc.gas_key)
        error = outcome.error or {}
        errors.append(f"{error.get('type')}: {error.get('message')}" if error else "")
        for column, value in case_values(outcome.summary).items():
            numbers.setdefault(column, []).append(value)
    out = {k: np.asarray(v) for k, v in text.items()}
    out.update({k: np.asarray(v, dtype=np.float64) for k, v in numbers.items()})
    out["error"] = np.asarray(errors, dtype=str)
    return out
