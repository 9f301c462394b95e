"""One case on a worker, without Dask: runner look-up, contract checks, FAILED.json."""

from __future__ import annotations

import pytest

from aajet.io import read_json
from aajet.sweep import FAILED_FILE, SUMMARY_FILE, execute_case, load_sweep, resolve_runner
from aajet.sweep.execute import missing_keys


def test_resolve_runner_forms():
    import sweep_stand_in

    assert resolve_runner("sweep_stand_in:run_case") is sweep_stand_in.run_case
    assert resolve_runner("sweep_stand_in.run_case") is sweep_stand_in.run_case
    with pytest.raises(ModuleNotFoundError):
        resolve_runner("no_such_module_xyz:run_case")
    with pytest.raises(AttributeError):
        resolve_runner("sweep_stand_in:no_such_function")
    with pytest.raises(TypeError):
        resolve_runner("sweep_stand_in:REJECT_ENV")
    with pytest.raises(ValueError):
        resolve_runner("run_case")


def test_success_record_and_stale_failure_removed(tiny_sweep_file, tmp_path):
    sc = load_sweep(tiny_sweep_file).cases[0]
    sc.out_dir.mkdir(parents=True)
    (sc.out_dir / FAILED_FILE).write_text("{}", encoding="utf-8")  # from an earlier try
    record = execute_case("sweep_stand_in:run_case", sc.case, sc.out_dir, tmp_path / "gas")
    assert record["status"] == "finished" and record["case"] == sc.name
    assert record["missing_keys"] == []
    assert record["summary"] == read_json(sc.out_dir / SUMMARY_FILE)
    assert not (sc.out_dir / FAILED_FILE).exists()


def test_failure_is_recorded_not_raised(tiny_sweep_file, tmp_path, monkeypatch):
    monkeypatch.setenv("AAJET_SWEEP_STAND_IN_REJECT", "tiny_1_")
    sc = load_sweep(tiny_sweep_file).cases[1]
    sc.out_dir.mkdir(parents=True)
    (sc.out_dir / SUMMARY_FILE).parent.mkdir()
    (sc.out_dir / SUMMARY_FILE).write_text("{}", encoding="utf-8")  # stale: must not count
    record = execute_case("sweep_stand_in:run_case", sc.case, sc.out_dir, tmp_path / "gas")
    assert record["status"] == "failed" and record["type"] == "ValueError"
    assert "rejects tiny_1_" in record["message"]
    assert "Traceback" in record["traceback"] and "sweep_stand_in.py" in record["traceback"]
    assert read_json(sc.out_dir / FAILED_FILE) == record
    assert not (sc.out_dir / SUMMARY_FILE).exists()


def test_runner_that_writes_no_summary_breaks_the_contract(tiny_sweep_file, tmp_path):
    sc = load_sweep(tiny_sweep_file).cases[0]
    record = execute_case("sweep_stand_in:forgetful_run_case", sc.case, sc.out_dir, None)
    assert record["status"] == "failed" and record["type"] == "RunnerContractError"
    assert "statistics/summary.json" in record["message"]


def test_missing_keys_accepts_run_subdict():
    summary = {
        "run": {"simulated_time_s": 1.0, "wall_time_s": 1.0},
        "particles_injected": 3,
        "exit_plane": {"crossings": 1, "mean_axial_velocity": 1.0},
    }
    assert missing_keys(summary) == [
        "air_mass_flow_rate",
        "exit_plane.centerline_axial_velocity",
        "exit_plane.region_shares",
        "exit_plane.gstar_max",
        "free_jet_plane",
    ]
