"""The comparison report from given outcomes (no Dask): CSV columns, figures, report text."""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import pytest
from sweep_stand_in import synthetic_summary

from aajet.io import read_csv
from aajet.sweep import CaseOutcome, sweep_from_dict, write_sweep_report


def _spec(tmp_path, mode="list"):
    data = {
        "sweep": {"name": "r", "base": "quickstart", "mode": mode},
        "parameters": {
            "coupling.drag": ["di_felice", "gidaspow", "beetstra"],
            "particles.mass_flow_rate": ["0.02 g/s", "0.04 g/s", "0.09 g/s"],
        },
    }
    return sweep_from_dict(data, tmp_path, output=tmp_path / "out")


def test_list_sweep_with_a_categorical_parameter(tmp_path):
    spec = _spec(tmp_path)
    first, second, third = spec.cases
    summary = synthetic_summary(first.case)
    partial = {"exit_plane": {"mean_axial_velocity": 321.0}}  # most keys missing
    outcomes = {
        first.name: CaseOutcome(first.name, "finished", wall_time_s=12.0, summary=summary),
        second.name: CaseOutcome(second.name, "finished", summary=partial),
        third.name: CaseOutcome(
            third.name, "failed", error={"type": "RuntimeError", "message": "diverged at 3 us"}
        ),
    }
    written = write_sweep_report(spec, outcomes)

    table = read_csv(written.comparison)
    assert list(table["coupling.drag"]) == ["di_felice", "gidaspow", "beetstra"]
    assert "coupling.drag_" not in "".join(table)  # a model name has no unit column
    assert list(table["particles.mass_flow_rate_g_per_s"]) == [0.02, 0.04, 0.09]
    exit_mean = table["exit_mean_axial_velocity_m_per_s"]
    assert exit_mean[0] == summary["exit_plane"]["mean_axial_velocity"]
    assert exit_mean[1] == 321.0
    assert math.isnan(table["exit_gstar_max_per_m"][1])
    assert math.isnan(table["free_jet_mean_axial_velocity_m_per_s"][2])
    assert list(table["error"]) == ["", "", "RuntimeError: diverged at 3 us"]

    names = sorted(p.name for p in written.figures)
    assert names == sorted(
        f"{kind}_vs_{short}.png"
        for kind in ("velocity", "gstar", "region_shares")
        for short in ("coupling_drag", "mdot")
    )
    report = written.report.read_text(encoding="utf-8")
    assert "- Base case: `quickstart`; mode: list" in report
    assert f"- `{third.name}`: RuntimeError: diverged at 3 us" in report
    assert "| coupling.drag | di_felice, gidaspow, beetstra |" in report
    assert "| 12.0 |" in report  # wall time of the first case


def test_no_finished_case_gives_tables_but_no_figures(tmp_path):
    spec = _spec(tmp_path, mode="grid")
    assert len(spec.cases) == 9
    outcomes = {sc.name: CaseOutcome(sc.name) for sc in spec.cases}  # nothing ran
    written = write_sweep_report(spec, outcomes)
    assert written.figures == []
    assert "0 finished (0 in an earlier run), 0 failed, 9 not run" in written.report.read_text(
        encoding="utf-8"
    )
    assert list(read_csv(written.comparison)["status"]) == ["pending"] * 9


def test_finished_aajet_run_folders_are_compared_with_the_theory(tmp_path):
    """The report's theory section: every finished case against its 1-D theory."""
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "study"))
    from run_folder import make_run

    spec = _spec(tmp_path)
    outcomes = {}
    for sc, factor in zip(spec.cases, (0.99, 1.02, 1.0), strict=True):
        folder = make_run(spec.output / "cases" / sc.name, factor)
        summary = folder / "statistics" / "summary.json"
        outcomes[sc.name] = CaseOutcome(sc.name, "finished", summary_path=summary,
                                        summary=json.loads(summary.read_text()))  # fmt: skip
    outcomes[spec.cases[2].name] = CaseOutcome(spec.cases[2].name, "failed", error={})
    written = write_sweep_report(spec, outcomes)
    assert written.theory == spec.output / "theory" / "comparison.md"
    rows = read_csv(spec.output / "theory" / "comparison.csv")
    assert list(rows["run"]) == [spec.cases[0].name, spec.cases[1].name]  # not the failed one
    assert list(rows["exit_deviation_from_theory"]) == pytest.approx([-0.01, 0.02], abs=1e-12)
    report = written.report.read_text(encoding="utf-8")
    assert "## Against the 1-D theory" in report
    assert "![centreline](theory/figures/centreline_comparison.png)" in report
