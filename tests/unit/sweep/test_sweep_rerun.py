"""A sweep re-run: only completed cases are finished; failed ones start again from t = 0,
interrupted or killed ones keep their checkpoints (the runner resumes them), and the log says
which and why."""

from __future__ import annotations

import json
import logging

import pytest

from aajet.sweep import load_sweep, run_sweep
from aajet.sweep.outcome import earlier_outcome, earlier_status, prepare_rerun


def _leave(sc, status=None, failed=False, checkpoints=False):
    stats = sc.out_dir / "statistics"
    stats.mkdir(parents=True, exist_ok=True)
    if status is not None:
        (stats / "summary.json").write_text(json.dumps({"status": status, "exit_plane": {}}))
    if failed:
        (sc.out_dir / "FAILED.json").write_text(json.dumps({"status": "failed"}))
    if checkpoints:
        folder = sc.out_dir / "checkpoints"
        folder.mkdir(parents=True, exist_ok=True)
        (folder / "checkpoint_000000100.h5").write_bytes(b"state")
    return sc.out_dir / "checkpoints"


@pytest.mark.parametrize(
    ("left", "status", "action", "kept"),
    [
        ({"status": "failed", "checkpoints": True}, "failed", "restart", False),
        ({"failed": True, "checkpoints": True}, "failed", "restart", False),
        ({"status": "interrupted", "checkpoints": True}, "interrupted", "resume", True),
        ({"status": "incomplete", "checkpoints": True}, "incomplete", "resume", True),
        ({"checkpoints": True}, "killed", "resume", True),
        ({"status": "completed", "checkpoints": True}, "completed", "restart", False),
        ({}, "none", "new", False),
    ],
    ids=["failed", "FAILED.json", "interrupted", "incomplete", "killed", "completed", "new"],
)
def test_how_each_earlier_state_is_run_again(tiny_sweep_file, left, status, action, kept):
    sc = load_sweep(tiny_sweep_file).cases[0]
    folder = _leave(sc, **left)
    assert earlier_status(sc) == status
    assert prepare_rerun(sc, resume=True) == action
    assert (folder / "checkpoint_000000100.h5").exists() == kept


def test_no_resume_runs_an_interrupted_case_from_scratch(tiny_sweep_file):
    sc = load_sweep(tiny_sweep_file).cases[0]
    folder = _leave(sc, status="interrupted", checkpoints=True)
    assert prepare_rerun(sc, resume=False) == "restart"
    assert not folder.exists()


def test_only_a_completed_summary_counts_as_finished(tiny_sweep_file, caplog):
    spec = load_sweep(tiny_sweep_file)
    statuses = ("failed", "incomplete", "interrupted", "completed")
    for sc, status in zip(spec.cases, statuses, strict=True):
        _leave(sc, status=status)
    with caplog.at_level(logging.WARNING, logger="aajet.sweep"):
        finished = [earlier_outcome(sc) is not None for sc in spec.cases]
    assert finished == [False, False, False, True]
    for status in statuses[:3]:  # no checkpoints: all three start again
        assert f"status '{status}' in an earlier run; running it again from t = 0" in caplog.text


def test_the_log_says_which_cases_resume_and_which_start_again(tiny_sweep_file, caplog):
    spec = load_sweep(tiny_sweep_file)
    for sc, status in zip(spec.cases, ("failed", "incomplete", "interrupted"), strict=False):
        _leave(sc, status=status, checkpoints=True)
    with caplog.at_level(logging.WARNING, logger="aajet.sweep"):
        assert [earlier_outcome(sc) for sc in spec.cases[:3]] == [None, None, None]
    names = [sc.name for sc in spec.cases]
    assert f"{names[0]}: status 'failed' in an earlier run; running it again from t = 0" in (
        caplog.text
    )
    for name, status in zip(names[1:3], ("incomplete", "interrupted"), strict=True):
        assert f"{name}: status '{status}' in an earlier run; resuming it from its checkpoints" in (
            caplog.text
        )


def test_a_rerun_redoes_the_failed_and_incomplete_cases(tiny_sweep_file):
    spec = load_sweep(tiny_sweep_file)
    _leave(spec.cases[0], status="failed", checkpoints=True)
    _leave(spec.cases[1], status="incomplete")
    first = run_sweep(spec, n_workers=2, report=False)
    assert first.ok and first.skipped == []
    again = run_sweep(load_sweep(tiny_sweep_file), n_workers=2, report=False)
    assert sorted(again.skipped) == sorted(sc.name for sc in spec.cases)


def test_the_sweep_runner_resumes_or_starts_over(tmp_path, monkeypatch):
    """aajet's sweep runner: checkpoints there → resume; refused (other settings) → overwrite;
    none → a plain run."""
    from aajet.config import load_case
    from aajet.io.checkpoint import CheckpointError
    from aajet.study import sweep_case

    calls = []

    def fake_run(case, out, cache, resume=False, overwrite=False):
        calls.append((resume, overwrite))
        if resume and refuse:
            raise CheckpointError("other settings")
        return {"status": "completed"}

    monkeypatch.setattr(sweep_case, "run_case", fake_run)
    case = load_case(None)
    refuse = False
    sweep_case.run_sweep_case(case, tmp_path / "a", None)
    (tmp_path / "b" / "checkpoints").mkdir(parents=True)
    (tmp_path / "b" / "checkpoints" / "checkpoint_000000001.h5").write_bytes(b"x")
    sweep_case.run_sweep_case(case, tmp_path / "b", None)
    refuse = True
    sweep_case.run_sweep_case(case, tmp_path / "b", None)
    assert calls == [(False, False), (True, False), (True, False), (False, True)]


def test_temporaries_of_a_sweep_killed_while_reporting_are_removed(tiny_sweep_file):
    """The report, tables and figures of a sweep are written atomically; a kill among them
    leaves hidden temporaries, which the next run of the sweep removes."""
    spec = load_sweep(tiny_sweep_file)
    for sc in spec.cases:  # every case finished: no cluster is started
        _leave(sc, status="completed")
    stale = [spec.output / ".report.md.a1.tmp", spec.output / "figures" / ".v.png.a2.tmp",
             spec.output / "theory" / "figures" / ".c.png.a3.tmp"]  # fmt: skip
    for path in stale:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text("half", encoding="utf-8")
    result = run_sweep(spec, report=False)
    assert len(result.skipped) == len(spec.cases)
    assert not [p for p in stale if p.exists()]
