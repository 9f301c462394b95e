"""Ctrl-C and SIGTERM: a checkpoint, the statistics and figures so far, summary.json with status
"interrupted", the exit status 128 + signal, and a --resume that continues; in the coupled run
and in the steady gas solve. A folder holding those checkpoints refuses a new run unless
--resume or --overwrite.

The runs are separate ``aajet run`` processes (the signal goes to them, not to pytest) on the
tiny case of the fault tests (70 × 70 × 110 µm cells, time-accurate gas, 20 ns steps).
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from aajet.cli import main
from aajet.io.checkpoint import CheckpointManager
from aajet.study.interrupts import DeferredInterrupt, last_signal, sigterm_as_interrupt

pytestmark = pytest.mark.skipif(not hasattr(signal, "SIGTERM"), reason="needs POSIX signals")

OVERRIDES = [
    'mesh.cell_size=["70 um","70 um","110 um"]',
    'run.statistics_start="1 us"',
    'output.every="1 us"',
    'output.fields_every="2 us"',
    'output.checkpoint_every="1 us"',
    'particles.mass_flow_rate="0.5 g/s"',
    'coupling.gas_stepping="time_accurate"',
    "coupling.coupling_interval=4",
]


def run_args(out, cache, overrides, iterations):
    args = ["run", "--out", str(out), "--gas-cache", str(cache), "--no-progress",
            "--max-iterations", str(iterations)]  # fmt: skip
    for o in overrides:
        args += ["--set", o]
    return args


def start(args):
    env = dict(os.environ, NUMBA_NUM_THREADS="1")
    return subprocess.Popen([sys.executable, "-m", "aajet", *args], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)  # fmt: skip


def wait_for(path, child, seconds=240.0):
    deadline = time.monotonic() + seconds
    while not path.exists():
        if child.poll() is not None:
            raise AssertionError(f"the run ended before {path.name}: {child.communicate()[1]}")
        assert time.monotonic() < deadline, f"{path} did not appear"
        time.sleep(0.05)


def summary_of(out):
    return json.loads((out / "statistics" / "summary.json").read_text())


def test_sigterm_in_the_coupled_run_saves_everything_and_resumes(tmp_path, capsys):
    out, cache = tmp_path / "run", tmp_path / "cache"
    child = start(run_args(out, cache, [*OVERRIDES, 'run.end_time="60 us"'], 60))
    try:
        wait_for(out / "checkpoints" / "checkpoint_000000050.h5", child)
        child.send_signal(signal.SIGTERM)
        _, err = child.communicate(timeout=120)
    finally:
        if child.poll() is None:
            child.kill()
    assert child.returncode == 143, err
    assert "interrupted at simulated time" in err and "--resume --out" in err
    assert "Traceback" not in err
    summary = summary_of(out)
    assert summary["status"] == "interrupted"
    stopped = summary["simulated_time_s"]
    assert 1e-6 <= stopped < 60e-6
    assert (out / "figures" / "axial_velocity_drag.png").is_file()
    assert (out / "report.md").is_file() and (out / "statistics" / "axial.csv").is_file()
    files = sorted((out / "checkpoints").glob("checkpoint_*.h5"))
    # the interrupt's own checkpoint, of the state it stopped at: after step 50, or step 50's
    # file itself when the signal came while step 50 was being checkpointed (a loaded machine)
    assert int(files[-1].name[11:20]) >= 50 and files[-1].name in err
    header = CheckpointManager(out / "checkpoints").read_header(files[-1])
    assert header.time == pytest.approx(stopped, rel=1e-9)

    # a new run into the folder is refused, and says which option to use
    again = run_args(out, cache, [*OVERRIDES, 'run.end_time="60 us"'], 60)
    assert main(again) == 2
    refused = capsys.readouterr().err
    assert f"--out = '{out}'" in refused and "checkpoint(s) of a coupled run" in refused
    assert "--resume to continue that run, --overwrite to delete" in refused
    # --resume continues (to a nearer end time) and completes
    end = f'run.end_time="{(stopped + 1e-6) * 1e6:.3f} us"'
    assert main([*run_args(out, cache, [*OVERRIDES, end], 60), "--resume"]) == 0
    summary = summary_of(out)
    assert summary["status"] == "completed"
    assert summary["run"]["resumed_from_time_s"] == pytest.approx(stopped, rel=1e-9)


def test_sigint_in_the_steady_gas_checkpoints_it_and_resume_continues(tmp_path, capsys):
    """The gas solve is interrupted after its first checkpoints: exit 130, a gas checkpoint,
    summary.json "interrupted" at the gas stage; --resume restores it and goes on to the
    iteration limit, counting the iterations before the interrupt."""
    out, cache = tmp_path / "run", tmp_path / "cache"
    slow = [*OVERRIDES, 'run.end_time="2 us"', "output.gas_checkpoint_every=40",
            "gas.steady_mass_flow_change=0", "gas.steady_tolerance=1e-12"]  # fmt: skip
    child = start(run_args(out, cache, slow, 100_000))
    gas = out / "checkpoints" / "gas_steady"
    try:
        wait_for(gas / "checkpoint_000000080.h5", child)
        child.send_signal(signal.SIGINT)
        _, err = child.communicate(timeout=120)
    finally:
        if child.poll() is None:
            child.kill()
    assert child.returncode == 130, err
    assert "interrupted in the steady gas solve at iteration" in err, err
    iteration = int(err.split("at iteration ")[1].split(";")[0])
    assert iteration >= 80
    assert (gas / f"checkpoint_{iteration:09d}.h5").is_file()
    summary = summary_of(out)
    assert summary["status"] == "interrupted" and summary["stage"] == "gas_steady_state"

    capsys.readouterr()
    assert main([*run_args(out, cache, slow, iteration + 40), "--resume"]) == 0
    assert f"gas: steady state solve resumed from its checkpoints in {gas}" in (
        capsys.readouterr().out
    )  # the banner
    log = (out / "log.txt").read_text(encoding="utf-8")
    assert f"steady gas resumed from {gas / f'checkpoint_{iteration:09d}.h5'}" in log
    summary = summary_of(out)
    assert summary["status"] == "completed"
    state = summary["gas_steady_state"]
    assert state["iterations"] == iteration + 40 and state["resumed_from_iteration"] == iteration
    # tolerance 1e-12: not converged, so not cached, and its checkpoints stay for a later resume
    assert state["converged"] is False and state["from_cache"] is False
    assert gas.is_dir()


def test_overwrite_deletes_the_checkpoints_and_starts_again(tmp_path):
    out = tmp_path / "run"
    (out / "checkpoints" / "gas_steady").mkdir(parents=True)
    (out / "checkpoints" / "checkpoint_000000100.h5").write_bytes(b"x")
    (out / "checkpoints" / "gas_steady" / "checkpoint_000000040.h5").write_bytes(b"x")
    (out / "figures").mkdir()
    (out / "figures" / ".axial.png.abc.tmp").write_bytes(b"left by a kill")
    from aajet.config import ConfigError
    from aajet.io.run_folder import prepare_run_folder

    with pytest.raises(ConfigError) as info:
        prepare_run_folder(out)
    message = str(info.value)
    assert "1 checkpoint(s) of a coupled run, the newest at step 100" in message
    assert "1 checkpoint(s) of a steady gas solve" in message
    assert "--resume" in message and "--overwrite" in message
    prepare_run_folder(out, resume=True)  # kept
    assert (out / "checkpoints" / "checkpoint_000000100.h5").exists()
    assert not (out / "figures" / ".axial.png.abc.tmp").exists()  # stale temporary removed
    prepare_run_folder(out, overwrite=True)
    assert not (out / "checkpoints").exists()


def test_sigterm_acts_as_ctrl_c_and_is_recorded():
    # from Python's own SIGINT handler, whatever the tests before left (the contract of
    # sigterm_as_interrupt is stated for it); raise_signal delivers to this (the main) thread
    signal.signal(signal.SIGINT, signal.default_int_handler)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    with sigterm_as_interrupt(), pytest.raises(KeyboardInterrupt):
        signal.raise_signal(signal.SIGTERM)
        time.sleep(1.0)
    assert last_signal() == signal.SIGTERM
    with sigterm_as_interrupt(), pytest.raises(KeyboardInterrupt):
        signal.raise_signal(signal.SIGINT)
        time.sleep(1.0)
    assert last_signal() == signal.SIGINT


def test_deferred_interrupt_waits_for_the_loop_then_a_second_signal_stops_at_once():
    before = (signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM))
    with DeferredInterrupt() as interrupt:
        signal.raise_signal(signal.SIGTERM)
        time.sleep(0.1)
        assert interrupt.requested and interrupt.signum == signal.SIGTERM
        with pytest.raises(KeyboardInterrupt):
            signal.raise_signal(signal.SIGINT)
            time.sleep(1.0)
    assert (signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM)) == before


def test_a_kill_in_the_steady_gas_loses_at_most_the_iterations_since_its_last_checkpoint(
    tmp_path,
):
    """SIGKILL cannot be caught: the periodic gas checkpoints bound the loss, and --resume
    continues from the newest one rather than from iteration 0."""
    out, cache = tmp_path / "run", tmp_path / "cache"
    slow = [*OVERRIDES, 'run.end_time="2 us"', "output.gas_checkpoint_every=40",
            "gas.steady_mass_flow_change=0", "gas.steady_tolerance=1e-12"]  # fmt: skip
    child = start(run_args(out, cache, slow, 100_000))
    gas = out / "checkpoints" / "gas_steady"
    try:
        wait_for(gas / "checkpoint_000000120.h5", child)
        child.kill()
        child.communicate(timeout=60)
    finally:
        if child.poll() is None:
            child.kill()
    assert child.returncode == -signal.SIGKILL
    newest = max(int(p.name[11:20]) for p in gas.glob("checkpoint_*.h5"))
    assert newest >= 120
    assert main([*run_args(out, cache, slow, newest + 20), "--resume"]) == 0
    state = summary_of(out)["gas_steady_state"]
    assert state["resumed_from_iteration"] == newest and state["iterations"] == newest + 20
