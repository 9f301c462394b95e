"""Failure handling of ``aajet run``: a broken state stops the run with a clear message.

Each failure is provoked at step 100 of a tiny case (200 coupled steps of 0.02 µs, health
checks every 50 steps, no periodic checkpoints): the run stops naming the simulated time, the
step, the cell or particle and the quantity, exits with code 1 and leaves one checkpoint, of
the last good state (step 50), from which the run resumes.
"""

import numpy as np
import pytest

from aajet.cli import main
from aajet.config import load_case
from aajet.coupling import CoupledModel
from aajet.io.checkpoint import CheckpointManager
from aajet.simulation import SimulationError
from aajet.study import run_case
from aajet.study.health import health_check

OVERRIDES = [
    'mesh.cell_size=["70 um","70 um","110 um"]',
    'run.end_time="4 us"',
    'run.statistics_start="1 us"',
    'output.every="1 us"',
    'output.fields_every="2 us"',
    "output.checkpoint_every=0",
    'particles.mass_flow_rate="0.5 g/s"',
    # the step numbers below are those of the time-accurate gas, CFL-bound to 2 DEM steps
    'coupling.gas_stepping="time_accurate"',
    "coupling.coupling_interval=4",
]
FAIL_STEP = 100
GOOD_STEP = 50


def cli_args(out, cache, overrides=OVERRIDES):
    args = ["run", "--out", str(out), "--gas-cache", str(cache), "--max-iterations", "60"]
    for o in overrides:
        args += ["--set", o]
    return [*args, "--no-progress"]


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return tmp_path_factory.mktemp("failures") / "cache"


def assert_last_good_checkpoint(out):
    manager = CheckpointManager(out / "checkpoints")
    files = manager.files()
    assert [p.name for p in files] == [f"checkpoint_{GOOD_STEP:09d}.h5"]
    header = manager.validate(files[0])  # complete, checksums match
    assert header.step == GOOD_STEP
    assert header.time == pytest.approx(GOOD_STEP * 0.02e-6, rel=1e-9)
    state = manager.read(files[0])
    assert np.all(np.isfinite(state["gas"]["q"]))
    return files[0]


def test_nan_gas_density_exit_1_and_resume(tmp_path, cache, monkeypatch, capsys):
    """NaN in the gas density: exit 1, message with quantity, cell, time, step and the
    checkpoint; ``--resume`` (without the fault) completes the run."""
    out = tmp_path / "nan"
    original = CoupledModel.step

    def step(self):
        dt = original(self)
        if self.n_steps == FAIL_STEP:
            self.gas._w[7, 0] = np.nan
        return dt

    monkeypatch.setattr(CoupledModel, "step", step)
    assert main(cli_args(out, cache)) == 1
    err = capsys.readouterr().err
    assert "the run failed: non-positive or non-finite gas density (nan) at cell 7" in err
    assert f"simulated time {FAIL_STEP * 0.02e-6:.6e} s, step {FAIL_STEP})" in err
    path = assert_last_good_checkpoint(out)
    assert str(path) in err and f"step {GOOD_STEP}" in err
    assert (out / "statistics" / "summary.json").exists()  # outputs of the run so far
    monkeypatch.setattr(CoupledModel, "step", original)
    assert main([*cli_args(out, cache), "--resume"]) == 0
    assert "run completed" in capsys.readouterr().out


def test_negative_pressure_is_a_failure(tmp_path, cache):
    case = load_case(None, OVERRIDES)

    def fault(sim):
        if sim.step_count == FAIL_STEP:
            sim.model.gas._w[11, 4] = -1.0

    with pytest.raises(SimulationError, match=r"gas pressure \(-1.0\) at cell 11") as info:
        run_case(case, tmp_path / "p", cache, max_gas_iterations=60, checks=[fault])
    assert info.value.step == FAIL_STEP
    assert info.value.time == pytest.approx(FAIL_STEP * 0.02e-6, rel=1e-9)
    assert_last_good_checkpoint(tmp_path / "p")


def test_particle_outside_the_mesh_is_a_failure(tmp_path, cache):
    """A particle moved out of the domain (upstream of the inlet) that was not removed."""
    case = load_case(None, OVERRIDES)
    moved = {}

    def fault(sim):
        if sim.step_count == FAIL_STEP:
            s = sim.model.particles.state
            assert s.n > 0
            moved["id"] = int(s.ids[0])
            s.position[0] = (0.0, 0.0, -1e-3)

    with pytest.raises(SimulationError, match="outside the gas mesh") as info:
        run_case(case, tmp_path / "out", cache, max_gas_iterations=60, checks=[fault])
    assert f"particle id {moved['id']} at (0, 0, -0.001) m" in str(info.value)
    assert info.value.step == FAIL_STEP
    assert "checkpoint of the last good state" in str(info.value)
    assert_last_good_checkpoint(tmp_path / "out")


def test_exploding_contacts_are_failures(tmp_path, cache):
    """Particle–particle overlap 0.3 d (positions), then particle–wall overlap 0.3 d (from the
    DEM's wall contacts): both above 0.2 d stop the run."""
    case = load_case(None, OVERRIDES)
    wall_radius = 0.5 * float(case.mesh.nozzle_diameter)
    seen = {}

    def fault(sim):
        if sim.step_count != FAIL_STEP:
            return
        p = sim.model.particles
        s = p.state
        assert s.n >= 2
        health_check(sim.model)  # fine before the faults
        d = float(s.diameter[0])
        x0 = s.position[0].copy()
        saved = s.position[1].copy()
        radial = np.array([x0[0], x0[1], 0.0])
        radial = radial / np.linalg.norm(radial) if np.linalg.norm(radial) > 0 else np.eye(3)[0]
        s.position[1] = x0 - 0.7 * d * radial  # towards the axis, inside the domain
        p._rebuild()
        with pytest.raises(SimulationError, match="pair contact overlap 0.3") as info:
            health_check(sim.model)
        seen["pair"] = str(info.value)
        s.position[1] = saved
        # particle 0 against the nozzle wall (a cylinder): centre 0.2 d from the wall
        s.position[0] = (wall_radius - 0.2 * d, 0.0, 0.5 * float(case.mesh.nozzle_length))
        p._rebuild()
        p.evaluate_forces()

    with pytest.raises(SimulationError, match=r"wall contact overlap 0.\d+ × diameter") as info:
        run_case(case, tmp_path / "ov", cache, max_gas_iterations=60, checks=[fault])
    assert "particle id" in seen["pair"]
    assert "particle id" in str(info.value) and info.value.step == FAIL_STEP
    ratio = float(str(info.value).split("wall contact overlap ")[1].split(" ")[0])
    assert 0.25 < ratio < 0.35
    assert_last_good_checkpoint(tmp_path / "ov")
