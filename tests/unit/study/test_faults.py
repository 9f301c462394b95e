"""Faults during a run, injected into tiny cases: each ends with a clear message, the right exit
status and a usable checkpoint, and loses nothing written before.

* a full disk when a checkpoint is written (an ``OSError(ENOSPC)`` from the low-level write,
  log.txt failing from then on as well), and when a figure is written;
* a checkpoint corrupted in each way (truncated, a flipped bit in the data, a flipped bit in
  the HDF5 metadata) before ``--resume``;
* a numerical blow-up of the gas (a fixed gas time step past its stability limit), and a NaN
  put into the gas at a step that is no multiple of the full health check's period.

The case: 70 × 70 × 110 µm cells, 4 µs of the time-accurate gas (CFL-bound to 2 DEM steps of
10 ns: 200 coupled steps), a checkpoint every 1 µs (50 steps), 60 steady gas iterations.
"""

from __future__ import annotations

import errno
import json
import shutil

import numpy as np
import pytest

from aajet.cli import main
from aajet.config import load_case
from aajet.coupling import CoupledModel
from aajet.io import CheckpointManager, checkpoint, checkpoint_file, log_file
from aajet.simulation import SimulationError
from aajet.study import pipeline, run_case

OVERRIDES = [
    'mesh.cell_size=["70 um","70 um","110 um"]',
    'run.end_time="4 us"',
    'run.statistics_start="1 us"',
    'output.every="1 us"',
    'output.fields_every="2 us"',
    'output.checkpoint_every="1 us"',
    'particles.mass_flow_rate="0.5 g/s"',
    'coupling.gas_stepping="time_accurate"',
    "coupling.coupling_interval=4",
]


def cli_args(out, cache, overrides=OVERRIDES, *extra):
    args = ["run", "--out", str(out), "--gas-cache", str(cache), "--max-iterations", "60"]
    for o in overrides:
        args += ["--set", o]
    return [*args, "--no-progress", *extra]


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return tmp_path_factory.mktemp("faults") / "cache"


def checkpoint_names(out):
    return [p.name for p in CheckpointManager(out / "checkpoints").files()]


def summary_of(out):
    return json.loads((out / "statistics" / "summary.json").read_text())


def assert_log_intact(out):
    text = (out / "log.txt").read_text(encoding="utf-8")
    assert text.endswith("\n") and "aajet.study.pipeline" in text
    return text


def no_temporaries(out):
    return [p for p in out.rglob(".*.tmp")]


def test_disk_full_at_a_checkpoint(tmp_path, cache, monkeypatch, capsys):
    """The third checkpoint (step 150) meets a full disk: exit 1, the file named, no traceback,
    no temporary file, log.txt of whole lines, the two earlier checkpoints valid; once space is
    free, --resume continues from step 100 and completes."""
    out = tmp_path / "run"
    real_bytes = CheckpointManager._write_bytes
    real_write, real_log = checkpoint_file._write, log_file._write

    def disk_full(fd, data):
        raise OSError(errno.ENOSPC, "No space left on device")

    def write_bytes(self, final, data):
        if final.name == "checkpoint_000000150.h5":  # from here on the disk is full
            monkeypatch.setattr(checkpoint_file, "_write", disk_full)
            monkeypatch.setattr(log_file, "_write", lambda fd, data: real_log(fd, data[:9])
                                or disk_full(fd, data))  # fmt: skip
        return real_bytes(self, final, data)

    monkeypatch.setattr(CheckpointManager, "_write_bytes", write_bytes)
    assert main(cli_args(out, cache)) == 1
    err = capsys.readouterr().err
    assert "checkpoint_000000150.h5" in err and "the disk is full" in err
    assert "the earlier checkpoints are kept" in err
    assert "Traceback" not in err and "Logging error" not in err
    assert checkpoint_names(out) == ["checkpoint_000000050.h5", "checkpoint_000000100.h5"]
    assert no_temporaries(out) == []
    assert_log_intact(out)
    manager = CheckpointManager(out / "checkpoints")
    assert manager.latest_valid() == out / "checkpoints" / "checkpoint_000000100.h5"
    monkeypatch.setattr(checkpoint_file, "_write", real_write)
    monkeypatch.setattr(log_file, "_write", real_log)
    monkeypatch.setattr(CheckpointManager, "_write_bytes", real_bytes)
    assert main([*cli_args(out, cache), "--resume"]) == 0
    assert summary_of(out)["status"] == "completed"
    assert summary_of(out)["run"]["resumed_from_time_s"] == pytest.approx(2e-6, rel=1e-9)


def test_disk_full_while_the_figures_are_written(tmp_path, cache, monkeypatch, capsys):
    """A full disk at the first figure: exit 1 naming the figure, summary.json says
    "incomplete" (never "completed"), no hidden temporary figure is left; a --resume writes
    the outputs again and only then says "completed"."""
    from matplotlib.figure import Figure

    out = tmp_path / "run"
    real = Figure.savefig

    def full(self, fh, *args, **kwargs):
        fh.write(b"\x89PNG partial")
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(Figure, "savefig", full)
    assert main(cli_args(out, cache)) == 1
    err = capsys.readouterr().err
    assert "figures/axial_velocity_drag.png" in err and "the disk is full" in err
    assert "Traceback" not in err
    assert summary_of(out)["status"] == "incomplete"
    assert not (out / "figures" / "axial_velocity_drag.png").exists()
    assert no_temporaries(out) == []
    assert_log_intact(out)
    monkeypatch.setattr(Figure, "savefig", real)
    assert main([*cli_args(out, cache), "--resume"]) == 0
    assert summary_of(out)["status"] == "completed"
    assert (out / "figures" / "axial_velocity_drag.png").stat().st_size > 1000


def test_a_full_disk_that_fails_sessions_json_too_keeps_the_first_error(
    tmp_path, cache, monkeypatch, capsys
):
    """The figure write fails, then (the disk still full) so does the final sessions.json
    update: the message names the figure, not sessions.json, the reason is in log.txt, and
    the run's log handler is detached (a sweep worker would write later runs into it)."""
    import logging

    from matplotlib.figure import Figure

    from aajet.io.log_file import RunLogHandler
    from aajet.study import monitor

    out = tmp_path / "run"
    real_write = monitor.atomic_write_text
    full = {"on": False}

    def savefig(self, fh, *args, **kwargs):
        full["on"] = True
        raise OSError(errno.ENOSPC, "No space left on device")

    def write_text(path, text):
        if full["on"]:
            raise OSError(errno.ENOSPC, "No space left on device")
        return real_write(path, text)

    monkeypatch.setattr(Figure, "savefig", savefig)
    monkeypatch.setattr(monitor, "atomic_write_text", write_text)
    assert main(cli_args(out, cache)) == 1
    err = capsys.readouterr().err
    assert "figures/axial_velocity_drag.png" in err and "sessions.json" not in err
    log = assert_log_intact(out)
    assert "run stopped: cannot write" in log and "axial_velocity_drag.png" in log
    assert "statistics/sessions.json not updated" in log
    handlers = logging.getLogger("aajet").handlers
    assert not [h for h in handlers if isinstance(h, RunLogHandler)]


def _truncate(path):
    with open(path, "r+b") as fh:
        fh.truncate(path.stat().st_size // 2)


def _flip_data(path):
    raw = bytearray(path.read_bytes())
    raw[len(raw) // 2] ^= 0x10
    path.write_bytes(bytes(raw))


def _flip_metadata(path):
    raw = bytearray(path.read_bytes())
    raw[300] ^= 0x08  # inside the first object headers, before any dataset
    path.write_bytes(bytes(raw))


@pytest.fixture(scope="module")
def half_run(tmp_path_factory, cache):
    """A run stopped at 2 µs (checkpoints at steps 50 and 100) to corrupt and resume."""
    out = tmp_path_factory.mktemp("half") / "run"
    short = [o for o in OVERRIDES if not o.startswith("run.end_time")] + ['run.end_time="2 us"']
    assert main(cli_args(out, cache, short)) == 0
    assert checkpoint_names(out) == ["checkpoint_000000050.h5", "checkpoint_000000100.h5"]
    return out


@pytest.mark.parametrize(
    "corrupt",
    [_truncate, _flip_data, _flip_metadata],
    ids=["truncated", "bit flip in the data", "bit flip in the metadata"],
)
def test_resume_falls_back_from_a_corrupt_checkpoint(tmp_path, cache, half_run, corrupt,
                                                     capsys, caplog):  # fmt: skip
    """The newest checkpoint damaged: --resume refuses it within seconds (bounded by the
    whole-file checksum), continues from the previous one and completes."""
    import time

    out = tmp_path / "run"
    shutil.copytree(half_run, out)
    newest = out / "checkpoints" / "checkpoint_000000100.h5"
    corrupt(newest)
    start = time.perf_counter()
    with pytest.raises(checkpoint.CheckpointError):
        CheckpointManager(out / "checkpoints").validate(newest)
    assert time.perf_counter() - start < 2.0
    assert main([*cli_args(out, cache), "--resume"]) == 0
    assert "falling back to the previous checkpoint" in caplog.text
    assert "resumed at t = 1.000000e-06 s (step 50" in assert_log_intact(out)
    summary = summary_of(out)
    assert summary["status"] == "completed"
    assert summary["run"]["resumed_from_time_s"] == pytest.approx(1e-6, rel=1e-9)


def test_blow_up_is_caught_at_the_step_it_appears(tmp_path, cache, monkeypatch):
    """A fixed gas step of 80 ns (the gas limit is 28 ns here) blows the explicit gas up.
    The preflight check that refuses it is switched off to let the blow-up happen; the run
    must stop at the very step a non-finite or non-positive density first appears, name the
    cell and its position, keep the checkpoints written before and write a checkpoint and the
    statistics of the last good state."""
    monkeypatch.setattr(pipeline, "preflight", lambda case: None)
    case = load_case(None, [*OVERRIDES, 'run.gas_time_step="80 ns"',
                            'output.checkpoint_every="0.16 us"'])  # fmt: skip
    first_bad = {}

    def witness(sim):  # runs before the run's own checks, every step
        rho = np.asarray(sim.model.gas.density)
        if "step" not in first_bad and not np.all(np.isfinite(rho) & (rho > 0)):
            first_bad["step"] = sim.step_count

    out = tmp_path / "blow"
    with pytest.raises(SimulationError) as info:
        run_case(case, out, cache, max_gas_iterations=60, checks=[witness])
    error = info.value
    assert error.step == first_bad["step"] < 50  # long before the next full health check
    message = str(error)
    assert "non-positive or non-finite gas density" in message
    assert "at cell" in message and " m (simulated time" in message
    assert "above the gas stability limit" in message  # the cause is named
    names = checkpoint_names(out)
    steps = [int(n[11:20]) for n in names]
    assert steps and max(steps) < error.step  # the good checkpoints before it are kept
    manager = CheckpointManager(out / "checkpoints")
    state = manager.read(manager.latest_valid())
    assert np.all(np.isfinite(state["gas"]["q"]))
    summary = summary_of(out)
    assert summary["status"] == "failed" and "non-finite gas density" in summary["run"]["error"]
    assert summary["simulated_time_s"] == pytest.approx(state["clock"]["time"], rel=1e-12)
    assert (out / "report.md").is_file()


def test_nan_is_caught_at_its_step_not_at_the_next_health_check(tmp_path, cache, monkeypatch):
    case = load_case(None, OVERRIDES)
    original = CoupledModel.step

    def step(self):
        dt = original(self)
        if self.n_steps == 37:
            self.gas._w[5, 4] = np.nan  # the pressure of cell 5
        return dt

    monkeypatch.setattr(CoupledModel, "step", step)
    with pytest.raises(SimulationError) as info:
        run_case(case, tmp_path / "nan", cache, max_gas_iterations=60)
    assert info.value.step == 37
    assert "non-positive or non-finite gas pressure (nan) at cell 5" in str(info.value)
    assert summary_of(tmp_path / "nan")["status"] == "failed"
