"""The generic time loop: schedules, stop criteria, failure and interrupt handling."""

import math

import pytest

from aajet.simulation import Schedule, Simulation, SimulationError


class Decay:
    """dy/dt = −y with forward Euler; exact reference y = exp(−t) for small dt."""

    def __init__(self, dt: float = 1e-3):
        self.time = 0.0
        self.y = 1.0
        self.dt = dt

    def step(self) -> float:
        self.y -= self.dt * self.y
        self.time += self.dt
        return self.dt


def test_runs_to_end_time_and_fires_on_schedule():
    model = Decay(1e-3)
    times = []
    sim = Simulation(
        model, 0.1, callbacks=[(Schedule(interval=0.01), lambda s: times.append(s.time))]
    )
    result = sim.run()
    assert result.status == "completed"
    assert result.steps == 100
    assert model.time == pytest.approx(0.1, rel=1e-12)
    # fires at t = 0, 0.01, …, 0.1 exactly once each (11 outputs), within one step of each time
    assert len(times) == 11
    assert all(abs(t - 0.01 * i) < 1e-3 + 1e-12 for i, t in enumerate(times))
    # Euler on dy/dt = −y: y(0.1) = (1 − dt)^100, within 1e-4 of exp(−0.1)
    assert model.y == pytest.approx((1 - 1e-3) ** 100, rel=1e-12)
    assert abs(model.y - math.exp(-0.1)) < 1e-4


def test_schedule_with_steps_longer_than_interval_fires_once_per_step():
    model = Decay(0.05)
    fired = []
    Simulation(
        model, 0.2, callbacks=[(Schedule(interval=0.01), lambda s: fired.append(s.time))]
    ).run()
    assert len(fired) == 5  # t = 0, 0.05, 0.1, 0.15, 0.2


def test_failure_runs_failure_callbacks_and_reports():
    model = Decay()
    seen = {}

    def check(sim):
        if sim.step_count == 7:
            raise SimulationError("negative density", "cell 3")

    sim = Simulation(
        model, 1.0, checks=[check], on_failure=[lambda s: seen.setdefault("t", s.time)]
    )
    result = sim.run()
    assert result.status == "failed"
    assert result.steps == 7
    assert result.error.step == 7
    assert result.error.time == pytest.approx(7e-3)
    assert "negative density at cell 3" in str(result.error)
    assert seen["t"] == pytest.approx(7e-3)


def test_keyboard_interrupt_is_clean():
    class Interrupting(Decay):
        def step(self):
            if self.time > 5e-3:
                raise KeyboardInterrupt
            return super().step()

    calls = []
    sim = Simulation(
        Interrupting(),
        1.0,
        on_interrupt=[lambda s: calls.append("int")],
        on_finish=[lambda s: calls.append("fin")],
    )
    result = sim.run()
    assert result.status == "interrupted"
    assert calls == ["int", "fin"]


def test_at_end_and_max_steps_and_bad_arguments():
    fired = []
    sim = Simulation(
        Decay(),
        1.0,
        callbacks=[(Schedule(interval=10.0, at_end=True), lambda s: fired.append(s.step_count))],
        max_steps=3,
    )
    assert sim.run().steps == 3
    assert fired == [0, 3]
    with pytest.raises(ValueError, match="end_time"):
        Simulation(Decay(), 0.0)
    with pytest.raises(ValueError, match="interval"):
        Schedule(interval=-1.0)
