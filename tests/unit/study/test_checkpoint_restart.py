"""Checkpoint and restart of ``aajet run``: a resumed run gives the uninterrupted run's results.

A tiny case (4 µs, 200 coupled steps of 0.02 µs, checkpoints every 1 µs = 50 steps) is run
once without interruption (the reference), then stopped at mid-time in several ways and resumed.
With one Numba thread the particle positions and the gas state are bitwise equal and the
statistics files identical.
"""

import filecmp
import logging
import os
import signal

import numba
import numpy as np
import pytest

from aajet.cli import main
from aajet.config import load_case
from aajet.coupling import CoupledModel
from aajet.io import read_pvd
from aajet.io.checkpoint import CheckpointManager
from aajet.study import run_case
from aajet.study.checkpointing import resume_fingerprint

OVERRIDES = [
    'mesh.cell_size=["70 um","70 um","110 um"]',
    'run.end_time="4 us"',
    'run.statistics_start="1 us"',
    'output.every="1 us"',
    'output.fields_every="2 us"',
    'output.checkpoint_every="1 us"',
    'particles.mass_flow_rate="0.5 g/s"',
    # the step numbers below are those of the time-accurate gas, CFL-bound to 2 DEM steps
    'coupling.gas_stepping="time_accurate"',
    "coupling.coupling_interval=4",
]
CSVS = ("axial.csv", "exit_plane.csv", "free_jet_plane.csv", "regions.csv")


def cli_args(overrides, out, cache):
    args = ["run", "--out", str(out), "--gas-cache", str(cache), "--max-iterations", "60"]
    for o in overrides:
        args += ["--set", o]
    return [*args, "--no-progress"]


class FinalState:
    """A check that keeps the state of the last step (gas q, particle ids and positions)."""

    def __init__(self):
        self.data = None

    def __call__(self, sim):
        if sim.time >= sim.end_time * (1.0 - 1e-12):
            s = sim.model.particles.state
            self.data = {
                "q": sim.model.gas.q.copy(),
                "ids": s.ids[: s.n].copy(),
                "position": s.position[: s.n].copy(),
                "velocity": s.velocity[: s.n].copy(),
                "step": sim.step_count,
            }


@pytest.fixture(scope="module")
def one_thread():
    threads = numba.get_num_threads()
    numba.set_num_threads(1)
    yield
    numba.set_num_threads(threads)


@pytest.fixture(scope="module")
def reference(tmp_path_factory, one_thread):
    root = tmp_path_factory.mktemp("restart")
    final = FinalState()
    case = load_case(None, OVERRIDES)
    summary = run_case(case, root / "reference", root / "cache", max_gas_iterations=60,
                       checks=[final])  # fmt: skip
    assert final.data["step"] == 200
    return {"root": root, "out": root / "reference", "final": final.data, "summary": summary}


def assert_same_results(reference, out, final):
    ref = reference["final"]
    np.testing.assert_array_equal(final["ids"], ref["ids"])
    assert final["step"] == ref["step"]
    for key in ("q", "position", "velocity"):  # bitwise with one Numba thread
        np.testing.assert_array_equal(final[key], ref[key], err_msg=key)
    for name in CSVS:
        assert filecmp.cmp(reference["out"] / "statistics" / name, out / "statistics" / name,
                           shallow=False), name  # fmt: skip
    for series in ("particles.pvd", "fields.pvd"):
        assert read_pvd(out / series) == read_pvd(reference["out"] / series), series
        assert all((out / f).exists() for _, f in read_pvd(out / series))


def test_resume_after_interrupt_equals_uninterrupted_run(reference):
    """Ctrl-C between two steps (a check raising KeyboardInterrupt at step 77): a checkpoint of
    the current state is written; the resumed run equals the reference bitwise."""
    case = load_case(None, OVERRIDES)
    out, cache = reference["root"] / "interrupted", reference["root"] / "cache"

    def stop(sim):
        if sim.step_count == 77:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt, match="--resume"):
        run_case(case, out, cache, max_gas_iterations=60, checks=[stop])
    manager = CheckpointManager(out / "checkpoints")
    assert [p.name for p in manager.files()] == ["checkpoint_000000050.h5",
                                                 "checkpoint_000000077.h5"]  # fmt: skip
    header = manager.read_header(manager.latest_valid())
    assert header.step == 77 and header.fingerprint == resume_fingerprint(case)
    assert header.time == pytest.approx(77 * 0.02e-6, rel=1e-9)
    final = FinalState()
    summary = run_case(case, out, cache, max_gas_iterations=60, resume=True, checks=[final])
    assert_same_results(reference, out, final.data)
    for key in (
        "particles_injected",
        "particles_exited",
        "particles_in_domain",
        "simulated_time_s",
    ):
        assert summary[key] == reference["summary"][key], key


def test_resume_with_longer_end_time_via_cli(reference, monkeypatch, capsys):
    """``aajet run`` to T/2 (checkpoint at T/2), then ``--resume`` with end_time T: equal to
    the uninterrupted run to T."""
    out, cache = reference["root"] / "half", reference["root"] / "cache"
    half = [o if not o.startswith("run.end_time") else 'run.end_time="2 us"' for o in OVERRIDES]
    assert main(cli_args(half, out, cache)) == 0
    assert (
        CheckpointManager(out / "checkpoints")
        .read_header(CheckpointManager(out / "checkpoints").latest_valid())
        .step
        == 100
    )
    final = FinalState()
    original = CoupledModel.step

    def step(self):
        dt = original(self)
        if self.n_steps == 200:
            final.data = {"q": self.gas.q.copy(), "ids": self.particles.state.ids[
                : self.particles.n].copy(), "position": self.particles.state.position[
                : self.particles.n].copy(), "velocity": self.particles.state.velocity[
                : self.particles.n].copy(), "step": self.n_steps}  # fmt: skip
        return dt

    monkeypatch.setattr(CoupledModel, "step", step)
    assert main([*cli_args(OVERRIDES, out, cache), "--resume"]) == 0
    assert "run completed" in capsys.readouterr().out
    assert_same_results(reference, out, final.data)


def test_real_ctrl_c_is_deferred_to_the_end_of_the_step(reference, monkeypatch, capsys):
    """SIGINT in the middle of a step: the step finishes, a checkpoint of that state is
    written, exit code 130 with the resume command; the resumed run equals the reference."""
    out, cache = reference["root"] / "sigint", reference["root"] / "cache"
    original = CoupledModel.step

    def step(self):
        if self.n_steps == 33:
            signal.raise_signal(signal.SIGINT)  # arrives inside the step (main thread)
        return original(self)

    monkeypatch.setattr(CoupledModel, "step", step)
    assert main(cli_args(OVERRIDES, out, cache)) == 130
    err = capsys.readouterr().err
    assert "--resume" in err and "checkpoint_000000034.h5" in err
    monkeypatch.setattr(CoupledModel, "step", original)
    final = FinalState()
    case = load_case(None, OVERRIDES)
    run_case(case, out, cache, max_gas_iterations=60, resume=True, checks=[final])
    assert_same_results(reference, out, final.data)


def test_resume_falls_back_on_a_corrupt_checkpoint(reference, caplog):
    """The newest checkpoint truncated: the previous one is used (with a warning), and the
    results are still those of the uninterrupted run."""
    caplog.set_level(logging.INFO, logger="aajet")
    case = load_case(None, OVERRIDES)
    out, cache = reference["root"] / "corrupt", reference["root"] / "cache"

    def stop(sim):
        if sim.step_count == 120:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_case(case, out, cache, max_gas_iterations=60, checks=[stop])
    newest = out / "checkpoints" / "checkpoint_000000120.h5"
    data = newest.read_bytes()
    newest.write_bytes(data[: len(data) // 2])
    final = FinalState()
    run_case(case, out, cache, max_gas_iterations=60, resume=True, checks=[final])
    assert "falling back to the previous checkpoint" in caplog.text
    assert "resuming from" in caplog.text and "checkpoint_000000100.h5" in caplog.text
    assert_same_results(reference, out, final.data)


def test_resume_refuses_another_case_and_a_missing_checkpoint(reference, capsys):
    """A checkpoint of another case (other seed and mass flow) and a folder without
    checkpoints: exit 2, naming every key that differs with both values."""
    cache = reference["root"] / "cache"
    other = [*OVERRIDES, "run.seed=7"]
    changed = [*other, 'particles.mass_flow_rate="0.4 g/s"']
    assert main([*cli_args(changed, reference["out"], cache), "--resume"]) == 2
    err = capsys.readouterr().err
    assert "cannot resume" in err and "written with other settings" in err
    assert "particles.mass_flow_rate: '0.5 g/s' in the checkpoint, '0.4 g/s' now" in err
    assert "run.seed: 12345 in the checkpoint, 7 now" in err
    assert "run.end_time" not in err.split("A resume may")[0]
    assert f"'--from {reference['out']} --out NEW_DIR'" in err  # the other way to new settings
    # end_time and [output] may change: same fingerprint
    longer = [*OVERRIDES, 'run.end_time="8 us"', 'output.every="2 us"']
    assert resume_fingerprint(load_case(None, longer)) == resume_fingerprint(
        load_case(None, OVERRIDES)
    )
    assert resume_fingerprint(load_case(None, other)) != resume_fingerprint(
        load_case(None, OVERRIDES)
    )
    empty = reference["root"] / "empty"
    assert main([*cli_args(OVERRIDES, empty, cache), "--resume"]) == 2
    assert "no valid checkpoint" in capsys.readouterr().err


def test_resume_of_a_finished_run_changes_nothing(reference):
    """Resuming from the checkpoint at the end time (a run killed while writing its results)
    adds no output twice: the statistics equal the reference."""
    import shutil

    out = reference["root"] / "finished"
    shutil.copytree(reference["out"], out)
    final = FinalState()
    run_case(load_case(None, OVERRIDES), out, reference["root"] / "cache",
             max_gas_iterations=60, resume=True, checks=[final])  # fmt: skip
    assert final.data is None  # no step taken
    for name in CSVS:
        assert filecmp.cmp(reference["out"] / "statistics" / name, out / "statistics" / name,
                           shallow=False), name  # fmt: skip
    assert read_pvd(out / "particles.pvd") == read_pvd(reference["out"] / "particles.pvd")


def test_a_session_that_extends_a_completed_run_and_dies_leaves_it_not_completed(reference):
    """The completed run resumed with a later end time, and the new session stopped by an
    error no handler expects (as a kill would stop it): summary.json no longer says
    "completed" (a sweep would take the case for finished); a resume completes it."""
    import json
    import shutil

    out = reference["root"] / "extended"
    shutil.copytree(reference["out"], out)
    summary = out / "statistics" / "summary.json"
    assert json.loads(summary.read_text())["status"] == "completed"
    longer = [o if not o.startswith("run.end_time") else 'run.end_time="5 us"' for o in OVERRIDES]
    case, cache = load_case(None, longer), reference["root"] / "cache"

    def die(sim):
        if sim.step_count == 220:
            raise MemoryError("killed")

    with pytest.raises(MemoryError):
        run_case(case, out, cache, max_gas_iterations=60, resume=True, checks=[die])
    left = json.loads(summary.read_text())
    assert left["status"] == "incomplete" and left["run"]["status"] == "incomplete"
    assert "a new session of this run started on" in left["message"]
    assert left["simulated_time_s"] == reference["summary"]["simulated_time_s"]  # kept
    done = run_case(case, out, cache, max_gas_iterations=60, resume=True)
    assert done["status"] == "completed" and "message" not in done
    assert json.loads(summary.read_text())["simulated_time_s"] == pytest.approx(5e-6)


def test_sigkill_at_random_moments_always_resumes(reference):
    """``aajet run`` killed (SIGKILL) at random moments, 5 times, each time continued with
    ``--resume`` when a checkpoint exists: every checkpoint file present is valid (atomic
    writes), and the final results equal those of the uninterrupted run."""
    import random
    import subprocess
    import sys
    import time

    out, cache = reference["root"] / "killed", reference["root"] / "cache"
    frequent = [*OVERRIDES, 'output.checkpoint_every="0.2 us"']
    code = "import sys; from aajet.cli import main; sys.exit(main(sys.argv[1:]))"
    env = dict(os.environ, NUMBA_NUM_THREADS="1")
    rng = random.Random(20261213)

    def command(resume):
        args = cli_args(frequent, out, cache) + (["--resume"] if resume else [])
        return [sys.executable, "-c", code, *args]

    def has_checkpoint():
        folder = out / "checkpoints"
        return folder.is_dir() and CheckpointManager(folder).latest_valid() is not None

    kills = 0
    for _ in range(5):
        proc = subprocess.Popen(command(has_checkpoint()), env=env, stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL)  # fmt: skip
        time.sleep(rng.uniform(1.5, 4.5))
        if proc.poll() is None:
            proc.send_signal(signal.SIGKILL)
            kills += 1
        proc.wait()
        if (out / "checkpoints").is_dir():
            manager = CheckpointManager(out / "checkpoints")
            for path in manager.files():
                manager.validate(path)  # raises on a corrupt or partial file
        for series in ("particles.pvd", "fields.pvd"):
            if (out / series).exists():
                assert all((out / f).exists() for _, f in read_pvd(out / series))
    assert kills >= 3
    done = subprocess.run(command(has_checkpoint()), env=env, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    for name in CSVS:
        assert filecmp.cmp(reference["out"] / "statistics" / name, out / "statistics" / name,
                           shallow=False), name  # fmt: skip
    assert read_pvd(out / "particles.pvd") == read_pvd(reference["out"] / "particles.pvd")


def test_quasi_steady_resume_equals_uninterrupted_run(tmp_path, one_thread):
    """The same with the quasi-steady gas of the bundled cases (80 coupled steps of 50 ns):
    interrupted at step 37 and resumed, the run equals the uninterrupted one bitwise."""
    overrides = [o for o in OVERRIDES if not o.startswith("coupling.")]
    overrides += ['coupling.gas_stepping="quasi_steady"', "coupling.coupling_interval=5"]
    case = load_case(None, overrides)
    cache = tmp_path / "cache"
    reference = FinalState()
    run_case(case, tmp_path / "reference", cache, max_gas_iterations=60, checks=[reference])
    assert reference.data["step"] == 80

    def stop(sim):
        if sim.step_count == 37:
            raise KeyboardInterrupt

    out = tmp_path / "interrupted"
    with pytest.raises(KeyboardInterrupt):
        run_case(case, out, cache, max_gas_iterations=60, checks=[stop])
    final = FinalState()
    run_case(case, out, cache, max_gas_iterations=60, resume=True, checks=[final])
    assert final.data["step"] == 80
    np.testing.assert_array_equal(final.data["ids"], reference.data["ids"])
    for key in ("q", "position", "velocity"):
        np.testing.assert_array_equal(final.data[key], reference.data[key], err_msg=key)
    for name in CSVS:
        assert filecmp.cmp(tmp_path / "reference" / "statistics" / name,
                           out / "statistics" / name, shallow=False), name  # fmt: skip
