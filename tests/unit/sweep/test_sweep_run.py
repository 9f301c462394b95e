"""Acceptance (issue 7 item 4): 4 tiny cases on a LocalCluster with 2 workers; one fails, the
other three finish and the report names the failure; a re-run skips the finished cases and
retries the failed one. The gas state of each gas key is computed once."""

from __future__ import annotations

import collections
import math

from sweep_stand_in import CALLS_LOG, CASE_SECONDS_ENV, GAS_LOG, REJECT_ENV, TIMES_LOG, read_log

from aajet.io import read_csv, read_json
from aajet.sweep import FAILED_FILE, STATE_FILE, SUMMARY_FILE, load_sweep, run_sweep, runner


def _check_csv_equals_summaries(spec, result):
    table = read_csv(spec.output / "comparison.csv")
    assert list(table["case"]) == [sc.name for sc in spec.cases]
    for row, sc in enumerate(spec.cases):
        summary = result.outcomes[sc.name].summary
        if summary is None:
            assert math.isnan(table["exit_mean_axial_velocity_m_per_s"][row])
            continue
        assert summary == read_json(sc.out_dir / SUMMARY_FILE)
        for prefix, plane in (("exit", "exit_plane"), ("free_jet", "free_jet_plane")):
            p = summary[plane]
            assert table[f"{prefix}_mean_axial_velocity_m_per_s"][row] == p["mean_axial_velocity"]
            assert (
                table[f"{prefix}_centerline_axial_velocity_m_per_s"][row]
                == p["centerline_axial_velocity"]
            )
            assert table[f"{prefix}_gstar_max_per_m"][row] == p["gstar_max"]
            assert table[f"{prefix}_crossings"][row] == p["crossings"]
            shares = [table[f"{prefix}_region_{i}_share"][row] for i in (1, 2, 3)]
            assert shares == p["region_shares"]
        assert table["air_mass_flow_rate_kg_per_s"][row] == summary["air_mass_flow_rate"]
        assert table["particles_injected"][row] == summary["particles_injected"]
        assert table["gas.inlet_total_pressure_MPa"][row] == sc.case.gas.inlet_total_pressure / 1e6
    return table


def test_sweep_with_a_failure_then_resume(tiny_sweep_file, monkeypatch):
    spec = load_sweep(tiny_sweep_file)
    gas_dir = spec.output / "gas_cache"
    failing = spec.cases[0]  # the first case of its gas group: its group goes on without it
    monkeypatch.setenv(REJECT_ENV, failing.name)  # inherited by the spawned workers
    seen = []
    result = run_sweep(spec, n_workers=2, progress=seen.append)

    assert result.failed == [failing.name]
    assert result.finished == [sc.name for sc in spec.cases[1:]]
    assert not result.skipped and not result.ok
    assert sorted(o.name for o in seen) == sorted(sc.name for sc in spec.cases)
    # each gas state computed once although two workers ran the cases of each pressure
    assert collections.Counter(read_log(gas_dir / GAS_LOG)) == {
        spec.cases[0].gas_key: 1,
        spec.cases[2].gas_key: 1,
    }
    assert sorted(read_log(gas_dir / CALLS_LOG)) == sorted(sc.name for sc in spec.cases)

    failed = read_json(failing.out_dir / FAILED_FILE)
    assert failed["type"] == "ValueError" and failing.name in failed["message"]
    assert "Traceback" in failed["traceback"]
    state = read_json(spec.output / STATE_FILE)
    assert state["counts"] == {"failed": 1, "finished": 3}
    assert state["cases"][failing.name]["status"] == "failed"
    assert state["cases"][failing.name]["error"]["type"] == "ValueError"
    finished = state["cases"][spec.cases[3].name]
    assert finished["status"] == "finished" and finished["wall_time_s"] > 0
    assert finished["summary"].endswith("statistics/summary.json")

    report = (spec.output / "report.md").read_text(encoding="utf-8")
    assert "## Failed cases" in report
    assert f"`{failing.name}`: ValueError: the stand-in runner rejects {failing.name}" in report
    assert "3 finished (0 in an earlier run), 1 failed" in report
    for path in result.figures:
        assert path.is_file() and path.stat().st_size > 1000
        assert f"figures/{path.name}" in report
    assert {p.name for p in result.figures} == {
        f"{kind}_vs_{short}.png"
        for kind in ("velocity", "gstar", "region_shares")
        for short in ("p0", "mdot")
    }
    table = _check_csv_equals_summaries(spec, result)
    assert list(table["status"]) == ["failed", "finished", "finished", "finished"]
    assert "ValueError" in table["error"][0]

    # re-run: the three finished cases are skipped, the failed one is retried (and now passes)
    monkeypatch.delenv(REJECT_ENV)
    again = run_sweep(load_sweep(tiny_sweep_file), n_workers=2)
    assert again.ok and again.skipped == [sc.name for sc in spec.cases[1:]]
    calls = collections.Counter(read_log(gas_dir / CALLS_LOG))
    assert calls == {failing.name: 2, **{sc.name: 1 for sc in spec.cases[1:]}}
    assert len(read_log(gas_dir / GAS_LOG)) == 2  # still cached
    assert not (failing.out_dir / FAILED_FILE).exists()
    report = (spec.output / "report.md").read_text(encoding="utf-8")
    assert "## Failed cases" not in report
    assert "4 finished (3 in an earlier run), 0 failed" in report
    _check_csv_equals_summaries(spec, again)
    assert read_json(spec.output / STATE_FILE)["counts"] == {"finished": 4}


def test_nothing_to_run_starts_no_cluster(tiny_sweep_file, monkeypatch):
    spec = load_sweep(tiny_sweep_file)
    for sc in spec.cases:
        (sc.out_dir / SUMMARY_FILE).parent.mkdir(parents=True)
        (sc.out_dir / SUMMARY_FILE).write_text('{"wall_time_s": 2.5}', encoding="utf-8")

    def no_cluster(*args, **kwargs):
        raise AssertionError("a cluster was started")

    monkeypatch.setattr("aajet.sweep.runner.open_client", no_cluster)
    result = run_sweep(spec, report=False)
    assert result.ok and len(result.skipped) == 4
    assert result.outcomes[spec.cases[0].name].wall_time_s == 2.5


def test_existing_scheduler_and_changed_settings(tiny_sweep_file, caplog):
    """On a running scheduler (as from dask-jobqueue); a case whose settings changed since it
    finished is run again, not skipped."""
    from distributed import LocalCluster

    with LocalCluster(
        n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        address = cluster.scheduler_address
        result = run_sweep(load_sweep(tiny_sweep_file), address, n_workers=3, report=False)
        assert result.ok and "--workers is ignored" in caplog.text
        text = tiny_sweep_file.read_text(encoding="utf-8").replace("0.5 ms", "0.6 ms")
        tiny_sweep_file.write_text(text, encoding="utf-8")
        again = run_sweep(load_sweep(tiny_sweep_file), address, report=False)
    assert again.ok and again.skipped == []
    assert "finished with other settings; running it again" in caplog.text


def test_the_rest_of_a_gas_group_starts_once_its_gas_state_is_cached(tiny_sweep_file, monkeypatch):
    """With a gas probe, a group's other cases start while its first case is still running."""
    monkeypatch.setenv(CASE_SECONDS_ENV, "4")  # each case runs 4 s after its 0.3 s gas state
    monkeypatch.setattr(runner, "GAS_POLL_SECONDS", 0.2)
    spec = load_sweep(tiny_sweep_file)
    result = run_sweep(spec, n_workers=4, report=False)
    assert result.ok
    gas_dir = spec.output / "gas_cache"
    times = {}
    for line in (gas_dir / TIMES_LOG).read_text(encoding="utf-8").split():
        name, start, end = line.split(",")
        times[name] = (float(start), float(end))
    for leader, follower in ((spec.cases[0], spec.cases[1]), (spec.cases[2], spec.cases[3])):
        assert times[follower.name][0] < times[leader.name][1] - 1.0  # overlapped by > 1 s
    # and still each gas state computed once
    assert collections.Counter(read_log(gas_dir / GAS_LOG)) == {
        spec.cases[0].gas_key: 1,
        spec.cases[2].gas_key: 1,
    }
