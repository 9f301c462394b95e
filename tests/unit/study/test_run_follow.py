"""What a run tells while it goes: the banner before any work, the mesh and gas lines,
``statistics/monitor.csv`` (appended, read back), ``sessions.json`` and the --no-progress lines."""

from __future__ import annotations

import json

import numpy as np
import pytest
from tiny_run import TINY, run_cli

from aajet import __version__
from aajet.study.monitor import COLUMNS, read_monitor


def test_banner_comes_first_then_mesh_then_gas_then_the_monitor_lines(tiny_run):
    assert tiny_run.code == 0
    lines = tiny_run.stdout.splitlines()
    assert lines[0] == (f"aajet {__version__}: case quickstart (paper baseline operating "
                        "point (0.60 MPa, 0.04 g/s, 27 um alumina) on a 2.4x coarser mesh, "
                        "0.4 ms)")  # fmt: skip
    assert lines[1] == f"  output folder: {tiny_run.out}"
    assert lines[2].startswith("  gas: steady state not cached (cache miss): solved first, at "
                               "most 60 implicit iterations (--max-iterations), then cached "
                               "in ")  # fmt: skip
    mesh = next(i for i, line in enumerate(lines) if line.startswith("  mesh: "))
    cells = tiny_run.summary["run"]["mesh_cells"]
    assert lines[mesh].startswith(f"  mesh: {cells:,} cells")
    gas = next(i for i, line in enumerate(lines) if line.startswith("  gas steady state"))
    # --max-iterations 60 stops the solve before its convergence test: it says so
    assert "NOT converged after 60 iterations" in lines[gas]
    first_row = next(i for i, line in enumerate(lines) if line.startswith("  t = "))
    assert mesh < gas < first_row
    log = (tiny_run.out / "log.txt").read_text()
    assert f"aajet {__version__}: case quickstart" in log and "cells" in log
    # 4 µs: no particle reached the planes; the final lines say so, not "not evaluable" x 6
    assert any(line.startswith("  nozzle exit: no crossings after the statistics start "
                               "t = 0.001 ms: its statistics are not evaluable")
               for line in lines)  # fmt: skip


def test_monitor_csv_has_a_row_per_output_interval_and_reads_back(tiny_run):
    path = tiny_run.out / "statistics" / "monitor.csv"
    assert path.read_text().splitlines()[0].split(",") == list(COLUMNS)
    rows = read_monitor(path)
    np.testing.assert_allclose(rows["time_s"], [0.0, 1e-6, 2e-6, 3e-6, 4e-6], atol=1e-12)
    np.testing.assert_array_equal(
        rows["particles_injected"], rows["particles_in_domain"] + rows["particles_exited"]
    )
    assert np.all(np.diff(rows["wall_time_s"]) >= 0.0) and np.all(rows["session"] == 1)
    s = tiny_run.summary
    assert rows["particles_injected"][-1] == s["particles_injected"]
    assert rows["particles_in_domain"][-1] == s["particles_in_domain"]
    # the gas flows in through the inlet at about the steady-state rate
    assert rows["inlet_air_mass_flow_kg_per_s"][-1] == pytest.approx(
        s["air_mass_flow_rate"], rel=0.1
    )
    # no crossing of the exit plane in 4 µs: the statistics columns are empty (NaN), not 0
    assert np.all(rows["exit_crossings"] == 0)
    assert np.isnan(rows["exit_mean_u_z_m_per_s"]).all()
    # one printed line per row with --no-progress
    printed = [line for line in tiny_run.stdout.splitlines() if line.startswith("  t = ")]
    assert len(printed) == rows["time_s"].size
    assert printed[-1].startswith(f"  t = 4.0 µs: particles injected {s['particles_injected']}")


def test_summary_has_the_coupled_air_mass_flow_of_the_statistics_window(tiny_run):
    # the time average of the monitor rows from statistics_start on (1 µs: rows 1–4 µs), with
    # the standard error of those rows; the inlet flow stays near the steady-state rate
    rows = read_monitor(tiny_run.out / "statistics" / "monitor.csv")
    keep = rows["time_s"] >= 1e-6 - 1e-15
    flow = tiny_run.summary["coupled_air_mass_flow"]
    inlet = rows["inlet_air_mass_flow_kg_per_s"][keep]
    assert flow["samples"] == int(keep.sum()) == 4
    assert flow["inlet_kg_per_s"] == pytest.approx(float(inlet.mean()), rel=1e-12)
    assert flow["inlet_sem_kg_per_s"] == pytest.approx(
        float(inlet.std(ddof=1) / np.sqrt(inlet.size)), rel=1e-12
    )
    outlet = rows["outlet_air_mass_flow_kg_per_s"][keep]
    assert flow["outlet_kg_per_s"] == pytest.approx(float(outlet.mean()), rel=1e-12)
    assert flow["inlet_kg_per_s"] == pytest.approx(tiny_run.summary["air_mass_flow_rate"], rel=0.1)
    # the report and the final line give it beside the steady gas's (without particles)
    report = (tiny_run.out / "report.md").read_text()
    assert "| Air mass flow rate, coupled run, inlet (mean of 4 monitor rows" in report
    assert "| Air mass flow rate (steady gas without particles, through the inlet) |" in report
    assert "| Quasi-steady gas: updates / relaxation iterations |" in report
    final = next(line for line in tiny_run.stdout.splitlines() if line.startswith("run "))
    assert f"{flow['inlet_kg_per_s'] * 1e3:.4f} g/s in the coupled run" in final


def test_gas_residual_column_is_the_quasi_steady_relaxation_ratio(tiny_run):
    # the quickstart's quasi-steady gas reports, per update, RMS momentum residual over RMS
    # filtered particle source; empty before the first update with a particle source (the
    # first update, in the first step, has none yet; the next is 1 µs later)
    rows = read_monitor(tiny_run.out / "statistics" / "monitor.csv")
    assert np.isnan(rows["gas_residual"][:2]).all()
    assert np.isfinite(rows["gas_residual"][2:]).all() and (rows["gas_residual"][2:] > 0).all()


def test_sessions_and_the_total_wall_time(tiny_run):
    sessions = json.loads((tiny_run.out / "statistics" / "sessions.json").read_text())["sessions"]
    assert len(sessions) == 1
    (only,) = sessions
    assert only["status"] == "completed" and only["session"] == 1
    assert only["command"].startswith("aajet run --out ") and "--no-progress" in only["command"]
    assert only["simulated_time_s"] == pytest.approx(4e-6)
    run = tiny_run.summary["run"]
    assert run["sessions"] == 1 and run["command"] == only["command"]
    # the session file is updated after the results are written: it holds the longer time
    assert run["total_wall_time_s"] == pytest.approx(run["wall_time_s"], rel=0.05)
    assert only["wall_time_s"] >= run["total_wall_time_s"]


def test_a_resumed_run_adds_a_session_and_keeps_the_earlier_monitor_rows(tiny_run, tmp_path):
    import shutil

    out = tmp_path / "resumed"
    shutil.copytree(tiny_run.out, out)
    code, stdout = run_cli(["run", "--out", str(out), "--gas-cache", str(tiny_run.gas_cache),
                            "--no-progress", "--resume", *TINY,
                            "--set", 'run.end_time="6 us"'])  # fmt: skip
    assert code == 0, stdout
    assert "gas: from the checkpoint at t = 0.004 ms (resumed run)" in stdout
    rows = read_monitor(out / "statistics" / "monitor.csv")
    np.testing.assert_allclose(rows["time_s"], np.arange(7) * 1e-6, atol=1e-12)
    np.testing.assert_array_equal(rows["session"], [1, 1, 1, 1, 2, 2, 2])
    sessions = json.loads((out / "statistics" / "sessions.json").read_text())["sessions"]
    assert [s["status"] for s in sessions] == ["completed", "completed"]
    summary = json.loads((out / "statistics" / "summary.json").read_text())["run"]
    assert summary["sessions"] == 2
    # the total counts the first session too; this session's own time is smaller
    assert summary["total_wall_time_s"] == pytest.approx(
        sessions[0]["wall_time_s"] + summary["wall_time_s"], rel=0.05
    )
    # the rows of the second session continue the first one's wall time
    assert rows["wall_time_s"][4] >= sessions[0]["wall_time_s"]
