"""monitor.csv rows against the final statistics of the same crossings, and the file's
bookkeeping on a resume (rows from the resume time on are dropped)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from aajet.config import load_case
from aajet.post.crossings import plane_statistics
from aajet.study.monitor import COLUMNS, RunMonitor, RunSessions, monitor_line, read_monitor

R = 0.14e-3


class _Recorder:
    def __init__(self, data):
        self.data = data

    def to_dict(self):
        return self.data


class _Gas:
    boundary_conditions = {"inlet": "total_pressure_inlet", "outlet": "pressure_outlet"}

    def mass_flow_rates(self):
        return {"inlet": -8.0e-5, "outlet": 7.9e-5}


def _model(n=5, injected=9, removed=4):
    particles = SimpleNamespace(n=n, n_injected=injected, n_removed=removed)
    return SimpleNamespace(particles=particles, gas=_Gas())


def _crossings(seed=3, n=400):
    rng = np.random.default_rng(seed)
    r = R * np.sqrt(rng.random(n))
    phi = 2 * np.pi * rng.random(n)
    pos = np.column_stack([r * np.cos(phi), r * np.sin(phi), np.full(n, 7e-3)])
    uz = 95.0 * (1 - (r / R) ** 2) + rng.normal(0, 2, n)
    vel = np.column_stack([np.zeros(n), np.zeros(n), uz])
    time = np.linspace(0.0, 4e-4, n)
    return {"id": np.arange(n), "time": time, "position": pos, "velocity": vel,
            "direction": np.ones(n, dtype=np.int8)}  # fmt: skip


def test_running_exit_statistics_equal_the_final_ones(tmp_path):
    case = load_case("quickstart")
    data = _crossings()
    sessions = RunSessions(tmp_path, resumed=False, command="test")
    monitor = RunMonitor(tmp_path, case, _model(), _Recorder(data), sessions)
    row = monitor.row(SimpleNamespace(time=4e-4))
    final = plane_statistics(data, R, statistics_start=case.run.statistics_start,
                             end_time=4e-4)  # fmt: skip
    assert row["exit_crossings"] == final.crossings > 0
    assert row["exit_mean_u_z_m_per_s"] == pytest.approx(final.mean_axial_velocity, rel=1e-12)
    assert row["exit_mean_u_z_sem_m_per_s"] == pytest.approx(final.mean_axial_velocity_sem,
                                                             rel=1e-12)  # fmt: skip
    assert row["exit_centerline_crossings"] == final.centerline_count
    assert row["exit_centerline_u_z_m_per_s"] == pytest.approx(final.centerline_axial_velocity,
                                                               rel=1e-12)  # fmt: skip
    assert row["exit_centerline_u_z_sem_m_per_s"] == pytest.approx(
        final.centerline_axial_velocity_sem, rel=1e-12)  # fmt: skip
    assert row["inlet_air_mass_flow_kg_per_s"] == pytest.approx(8.0e-5)
    assert row["outlet_air_mass_flow_kg_per_s"] == pytest.approx(7.9e-5)
    assert "centreline" in monitor_line(row) and "±" in monitor_line(row)


def test_rows_are_appended_flushed_and_trimmed_on_resume(tmp_path):
    case = load_case("quickstart")
    sessions = RunSessions(tmp_path, resumed=False, command="first")
    monitor = RunMonitor(tmp_path, case, _model(), _Recorder(_crossings()), sessions)
    path = tmp_path / "statistics" / "monitor.csv"
    for k in range(5):
        monitor(SimpleNamespace(time=k * 1e-4))
        # each row is on disk as soon as it is written (what tail -f reads)
        assert len(path.read_text().splitlines()) == k + 2
    assert read_monitor(path)["time_s"].tolist() == pytest.approx([0, 1e-4, 2e-4, 3e-4, 4e-4])
    again = RunSessions(tmp_path, resumed=True, command="second")
    assert again.number == 2 and again.entries[0]["command"] == "first"
    RunMonitor(tmp_path, case, _model(), _Recorder(_crossings()), again, resume_time=2e-4)
    rows = read_monitor(path)
    assert path.read_text().splitlines()[0].split(",") == list(COLUMNS)
    assert rows["time_s"].tolist() == pytest.approx([0, 1e-4])  # from 2e-4 on: written again


def test_a_killed_session_is_marked_and_its_time_still_counts(tmp_path):
    first = RunSessions(tmp_path, resumed=False, command="first")
    first.current["wall_time_s"] = 12.5  # the last record of a session that was killed
    first.write()
    second = RunSessions(tmp_path, resumed=True, command="second")
    assert second.entries[0]["status"] == "stopped without a final record"
    assert second.earlier_wall_time_s == pytest.approx(12.5)
    assert second.total_wall_time_s >= 12.5
    fresh = RunSessions(tmp_path, resumed=False, command="third")
    assert len(fresh.entries) == 1 and fresh.earlier_wall_time_s == 0.0
