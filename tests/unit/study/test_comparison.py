"""Runs against the 1-D theory (``aajet report``): deviations with known answers, files, errors.

Synthetic run folders are built with the theory's own exit and free-jet velocities scaled by a
known factor, so every deviation is known exactly; the theory is the independent reference
(Fanno + Li-type model, checked against spec/physics.md in tests/unit/theory).
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from run_folder import axial_samples, make_run

from aajet.cli import EXIT_INVALID_INPUT, EXIT_OK, main
from aajet.config import load_case
from aajet.io.csv_table import read_csv
from aajet.study.comparison import (
    coupling_label,
    differing_settings,
    read_run,
    write_comparison,
)
from aajet.theory import centreline_from_case


@pytest.fixture
def two_runs(tmp_path):
    semi = make_run(tmp_path / "semi", 0.996)
    unres = make_run(tmp_path / "unres", 1.031,
                     ["coupling.method=unresolved", "coupling.kernel=host_cell"])  # fmt: skip
    return semi, unres


def test_deviations_equal_the_imposed_factors_and_the_closest_run_is_named(two_runs, tmp_path):
    result = write_comparison([read_run(p) for p in two_runs], tmp_path / "cmp")
    semi, unres = result["rows"]
    assert semi["exit_deviation_from_theory"] == pytest.approx(-0.004, abs=1e-12)
    assert unres["exit_deviation_from_theory"] == pytest.approx(0.031, abs=1e-12)
    assert semi["free_jet_deviation_from_theory"] == pytest.approx(-0.004, abs=1e-12)
    assert result["closest_at_exit"] == "semi"
    assert unres["coupling"] == "unresolved CFD-DEM (host-cell averaging)"
    assert semi["coupling"] == "semi-resolved CFD-DEM (double cosine kernel, κ = 3)"
    ref = centreline_from_case(load_case("zhu2021_baseline")).exit_particle_velocity
    assert semi["exit_theory_velocity_m_per_s"] == pytest.approx(ref, rel=1e-6)


def test_files_are_written_and_read_back(two_runs, tmp_path):
    out = tmp_path / "cmp"
    write_comparison([read_run(p) for p in two_runs], out)
    for name in ("comparison.md", "comparison.csv", "comparison.json",
                 "figures/centreline_comparison.png"):  # fmt: skip
        assert (out / name).stat().st_size > 0, name
    table = read_csv(out / "comparison.csv")
    np.testing.assert_allclose(table["exit_deviation_from_theory"], [-0.004, 0.031], atol=1e-12)
    text = (out / "comparison.md").read_text()
    assert "Closest to the theory at the nozzle exit: **semi**" in text
    # the deviations with their standard errors, SE(u_c)/u_theory = 0.1 m/s / 92.8 m/s
    assert "-0.40 ± 0.11 %" in text and "+3.10 ± 0.11 %" in text
    assert "![centreline](figures/centreline_comparison.png)" in text


def test_temporaries_of_a_killed_comparison_are_removed(two_runs, tmp_path):
    out = tmp_path / "cmp"
    (out / "figures").mkdir(parents=True)
    stale = [out / ".comparison.md.x1.tmp", out / "figures" / ".centreline_comparison.png.x2.tmp"]
    for path in stale:
        path.write_text("half", encoding="utf-8")
    write_comparison([read_run(p) for p in two_runs], out)
    assert not [p for p in stale if p.exists()]
    assert not list(out.rglob(".*.tmp"))


def test_read_run_restores_the_axial_profile(two_runs):
    run = read_run(two_runs[0])
    z, u = axial_samples(centreline_from_case(run.case), 0.996)
    # the bin means of the samples, computed here independently of axial_profile
    idx = np.searchsorted(run.axial.edges, z, side="right") - 1
    n = np.bincount(idx, minlength=run.axial.count.size)
    mean = np.bincount(idx, weights=u, minlength=n.size) / np.maximum(n, 1)
    np.testing.assert_array_equal(run.axial.axis_count, n)
    np.testing.assert_allclose(run.axial.axis_velocity_mean[n > 0], mean[n > 0], rtol=1e-12)
    # the centreline core r′ < R/4 (aajet.post.centreline) of the 0.14 mm radius
    assert run.axial.nozzle_length == 7e-3 and run.axial.axis_radius == pytest.approx(0.035e-3)


def test_different_operating_points_get_their_own_theory(tmp_path):
    low = make_run(tmp_path / "low", 1.0, ["gas.inlet_total_pressure=0.43 MPa"])
    high = make_run(tmp_path / "high", 1.0)
    rows = write_comparison([read_run(low), read_run(high)], tmp_path / "cmp")["rows"]
    assert rows[0]["exit_deviation_from_theory"] == pytest.approx(0.0, abs=1e-12)
    assert rows[1]["exit_deviation_from_theory"] == pytest.approx(0.0, abs=1e-12)
    assert rows[0]["exit_theory_velocity_m_per_s"] < rows[1]["exit_theory_velocity_m_per_s"]
    # what tells the runs apart, for the legend and the table
    assert differing_settings([read_run(low).case, read_run(high).case]) == [
        "gas.inlet_total_pressure"
    ]
    assert rows[0]["settings"] == "inlet_total_pressure = 0.43 MPa"
    assert rows[1]["settings"] == "inlet_total_pressure = 0.6 MPa"


def test_cli_report_prints_writes_and_rejects_a_non_run_folder(two_runs, tmp_path, capsys):
    out = tmp_path / "cli"
    assert main(["report", *map(str, two_runs), "--out", str(out)]) == EXIT_OK
    text = capsys.readouterr().out
    assert "closest to the theory at the exit: semi" in text
    assert "deviation +3.10 ± 0.11 %" in text
    assert (out / "comparison.md").is_file()
    assert main(["report", *map(str, two_runs), "--json", "--out", str(out)]) == EXIT_OK
    doc = json.loads(capsys.readouterr().out)
    assert doc["closest_at_exit"] == "semi" and len(doc["rows"]) == 2
    (tmp_path / "empty").mkdir()
    assert main(["report", str(tmp_path / "empty")]) == EXIT_INVALID_INPUT
    err = capsys.readouterr().err
    assert "not a finished run folder" in err and "statistics/summary.json" in err


def test_coupling_label_of_the_gaussian_kernel():
    case = load_case("quickstart", ["coupling.kernel=gaussian", "coupling.support_factor=2.5"])
    assert coupling_label(case) == "semi-resolved CFD-DEM (Gaussian kernel, κ = 2.5)"
