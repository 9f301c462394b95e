"""The one time loop: a model, a clock, stop criteria, and callbacks on schedules.

The loop knows nothing about gas, particles or files: a *model* is anything with a simulated
``time`` [s] and a ``step() -> dt`` method; writers, statistics samplers, checkpoints and health
checks are callbacks attached by the layers above (``aajet.study``), each on a
:class:`Schedule` of simulated and/or wall-clock time.

Failure handling: a health check raises :class:`SimulationError` (naming the time, step, cell or
particle and the quantity); the loop stops, runs the ``on_failure`` callbacks (for example a
final checkpoint of the last good state) and reports the failure in its result. A
``KeyboardInterrupt`` (Ctrl-C) runs the ``on_interrupt`` callbacks and returns cleanly. With
``defer_interrupt=True`` (main thread only) a first Ctrl-C lets the current step finish, so that
the state seen by ``on_interrupt`` is consistent; a second one interrupts at once. The attribute
:attr:`Simulation.in_step` tells the callbacks whether the interrupt came in the middle of a
step (the model state is then not usable).
"""

from __future__ import annotations

import logging
import math
import signal
import threading
import time as _time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Protocol

logger = logging.getLogger(__name__)


class SteppableModel(Protocol):
    """What the loop drives: a simulated clock and one step at a time."""

    time: float

    def step(self) -> float:
        """Advance by one step; return the step size [s]."""
        ...


class SimulationError(RuntimeError):
    """A physical or numerical failure detected during the run.

    Parameters
    ----------
    quantity : str
        What went wrong, e.g. ``"negative density"``.
    where : str
        The cell or particle, e.g. ``"cell 1234 at (0, 0, 7.0e-3) m"``.
    time : float
        Simulated time of the failure [s].
    step : int
        Step count of the failure.
    """

    def __init__(self, quantity: str, where: str = "", time: float = math.nan, step: int = -1):
        self.quantity = quantity
        self.where = where
        self.time = time
        self.step = step
        #: Appended to the message, e.g. where the checkpoint of the last good state is.
        self.note = ""
        super().__init__(quantity, where, time, step)

    def __str__(self) -> str:
        at = f" at {self.where}" if self.where else ""
        note = f"; {self.note}" if self.note else ""
        return f"{self.quantity}{at} (simulated time {self.time:.6e} s, step {self.step}){note}"


@dataclass
class Schedule:
    """Fires every ``interval`` of simulated time and/or every ``wall_interval`` seconds.

    Attributes
    ----------
    interval : float or None
        Simulated-time period [s]; None: not on simulated time.
    wall_interval : float or None
        Wall-clock period [s]; None: not on wall time.
    start : float
        First simulated time at which it may fire [s].
    at_end : bool
        Also fire once when the loop ends (completed, interrupted or failed).
    next_time : float
        Next simulated time it fires (state, restored on restart).
    last_fired : float
        Simulated time it last fired (NaN: never); the end-of-run call is skipped when it
        already fired at that time, so that an output is not taken twice.
    """

    interval: float | None = None
    wall_interval: float | None = None
    start: float = 0.0
    at_end: bool = False
    next_time: float = field(default=math.nan)
    last_fired: float = field(default=math.nan)
    _next_wall: float = field(default=math.nan, repr=False)

    def __post_init__(self) -> None:
        if self.interval is not None and not self.interval > 0.0:
            raise ValueError(f"schedule interval must be > 0 s, got {self.interval}")
        if self.wall_interval is not None and not self.wall_interval > 0.0:
            raise ValueError(f"schedule wall_interval must be > 0 s, got {self.wall_interval}")
        if math.isnan(self.next_time):
            self.next_time = self.start

    def due(self, sim_time: float, wall: float) -> bool:
        """True when the schedule should fire at simulated time ``sim_time``, wall time ``wall``."""
        if math.isnan(self._next_wall) and self.wall_interval is not None:
            self._next_wall = wall + self.wall_interval
        # a relative tolerance so that accumulated round-off in t never skips an output
        on_time = self.interval is not None and sim_time >= self.next_time * (1.0 - 1e-12)
        on_wall = self.wall_interval is not None and wall >= self._next_wall
        return on_time or on_wall

    def mark(self, sim_time: float, wall: float) -> None:
        """Record that the schedule fired."""
        self.last_fired = sim_time
        if self.interval is not None:
            while self.next_time <= sim_time * (1.0 + 1e-12):
                self.next_time += self.interval
        if self.wall_interval is not None:
            self._next_wall = wall + self.wall_interval


Callback = Callable[["Simulation"], None]


@dataclass(frozen=True)
class SimulationResult:
    """How the loop ended.

    Attributes
    ----------
    status : {"completed", "interrupted", "failed"}
    time : float
        Simulated time reached [s].
    steps : int
        Steps taken in this call.
    wall_time_s : float
        Wall-clock duration of this call [s].
    error : SimulationError or None
        The failure, when ``status == "failed"``.
    """

    status: str
    time: float
    steps: int
    wall_time_s: float
    error: SimulationError | None = None


class Simulation:
    """Drive a model to ``end_time`` with callbacks on schedules.

    Parameters
    ----------
    model : SteppableModel
        The model; its ``time`` is the clock.
    end_time : float
        Simulated time to stop at [s].
    callbacks : sequence of (Schedule, callable)
        Called with this Simulation after a step when the schedule is due.
    checks : sequence of callable
        Health checks called after every step; they raise :class:`SimulationError`.
    on_failure, on_interrupt, on_finish : sequence of callable
        Called when a check fails (with the error stored in :attr:`error`), on Ctrl-C, and
        after the loop whatever the outcome (after the other two).
    max_steps : int, optional
        Safety stop (the run counts as completed when reached).
    defer_interrupt : bool
        In the main thread, a first SIGINT (Ctrl-C) stops the loop after the current step
        instead of inside it; a second one raises at once.

    Attributes
    ----------
    step_count : int
        Steps taken since t = 0 (set it when restarting from a checkpoint).
    in_step : bool
        True while ``model.step()`` runs (an interrupt seen with it True came mid-step).
    """

    def __init__(
        self,
        model: SteppableModel,
        end_time: float,
        callbacks: Sequence[tuple[Schedule, Callback]] = (),
        checks: Sequence[Callback] = (),
        on_failure: Sequence[Callback] = (),
        on_interrupt: Sequence[Callback] = (),
        on_finish: Sequence[Callback] = (),
        max_steps: int | None = None,
        defer_interrupt: bool = False,
    ) -> None:
        if not end_time > 0.0:
            raise ValueError(f"end_time must be > 0 s, got {end_time}")
        self.model = model
        self.end_time = float(end_time)
        self.callbacks = list(callbacks)
        self.checks = list(checks)
        self.on_failure = list(on_failure)
        self.on_interrupt = list(on_interrupt)
        self.on_finish = list(on_finish)
        self.max_steps = max_steps
        self.defer_interrupt = defer_interrupt
        self.in_step = False
        self._interrupt_requested = False
        self.step_count = 0
        self.last_dt = 0.0
        self.error: SimulationError | None = None
        self.wall_start = _time.perf_counter()

    @property
    def time(self) -> float:
        """Simulated time of the model [s]."""
        return float(self.model.time)

    @property
    def wall_elapsed(self) -> float:
        """Wall-clock time since :meth:`run` started [s]."""
        return _time.perf_counter() - self.wall_start

    def _finished(self) -> bool:
        if self.max_steps is not None and self.step_count >= self.max_steps:
            return True
        return self.time >= self.end_time * (1.0 - 1e-12)

    def _fire_due(self) -> None:
        wall = _time.perf_counter()
        for schedule, callback in self.callbacks:
            if schedule.due(self.time, wall):
                callback(self)
                schedule.mark(self.time, wall)

    def _fire_at_end(self) -> None:
        wall = _time.perf_counter()
        for schedule, callback in self.callbacks:
            if schedule.at_end and (schedule.interval is None or schedule.last_fired != self.time):
                callback(self)
                schedule.mark(self.time, wall)

    def _install_interrupt_handler(self):
        """SIGINT handler deferring the first Ctrl-C to the end of the step; returns the old."""
        self._interrupt_requested = False
        if not self.defer_interrupt or threading.current_thread() is not threading.main_thread():
            return None

        def handler(signum, frame):  # noqa: ARG001
            if self._interrupt_requested or not self.in_step:
                raise KeyboardInterrupt
            self._interrupt_requested = True
            logger.warning("Ctrl-C: stopping after the current step (again to stop at once)")

        try:
            return signal.signal(signal.SIGINT, handler)
        except ValueError:  # not the main interpreter thread
            return None

    def run(self) -> SimulationResult:
        """Step until ``end_time`` (or a failure / interrupt); return how it ended."""
        self.wall_start = _time.perf_counter()
        steps_before = self.step_count
        status = "completed"
        previous_handler = self._install_interrupt_handler()
        try:
            self._fire_due()  # outputs due at the start time (t = 0 or the restart time)
            while not self._finished():
                self.in_step = True
                self.last_dt = float(self.model.step())
                self.in_step = False
                self.step_count += 1
                for check in self.checks:
                    check(self)
                if self._interrupt_requested:
                    raise KeyboardInterrupt
                self._fire_due()
        except SimulationError as error:
            status = "failed"
            if error.step < 0:
                error.step = self.step_count
            if math.isnan(error.time):
                error.time = self.time
            self.error = error
            logger.error("run failed: %s", error)
            for callback in self.on_failure:
                callback(self)
        except KeyboardInterrupt:
            status = "interrupted"
            logger.warning(
                "interrupted at simulated time %.6e s (step %d)", self.time, self.step_count
            )
            for callback in self.on_interrupt:
                callback(self)
        finally:
            if previous_handler is not None:
                signal.signal(signal.SIGINT, previous_handler)
        if status == "completed":
            self._fire_at_end()
        for callback in self.on_finish:
            callback(self)
        return SimulationResult(
            status=status,
            time=self.time,
            steps=self.step_count - steps_before,
            wall_time_s=self.wall_elapsed,
            error=self.error,
        )
