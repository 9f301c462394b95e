"""The progress bar of the coupled run, with an ETA only once it means something.

The first coupled steps of a run include Numba compilation (first run only) and the start-up of
the particle injection, so a rate measured from the start would first predict hours and then
drift. The bar therefore estimates the remaining time from the rate over a trailing window of
wall time (:data:`RATE_WINDOW_S`) and shows ``ETA –`` until that window holds at least
:data:`MIN_WINDOW_S` seconds after the first step and :data:`MIN_PROGRESS` of the run.
"""

from __future__ import annotations

import collections
import sys
import time
from typing import Any

#: Trailing window of the rate estimate [s of wall time].
RATE_WINDOW_S = 30.0
#: No ETA before the window holds this much wall time [s] ...
MIN_WINDOW_S = 10.0
#: ... and the run has advanced by this fraction of its simulated time.
MIN_PROGRESS = 0.02


def format_duration(seconds: float) -> str:
    """``'1 h 05 min'``, ``'4 min 08 s'``, ``'37 s'``."""
    s = int(round(max(seconds, 0.0)))
    if s >= 3600:
        return f"{s // 3600} h {s % 3600 // 60:02d} min"
    if s >= 60:
        return f"{s // 60} min {s % 60:02d} s"
    return f"{s} s"


class EtaEstimate:
    """Remaining wall time from the simulated-time rate over a trailing wall-time window.

    Parameters
    ----------
    start_time, end_time : float
        Simulated time at which this session starts (0, or the resume time) and ends [s].
    """

    def __init__(self, start_time: float, end_time: float) -> None:
        self.start_time, self.end_time = float(start_time), float(end_time)
        self.samples: collections.deque[tuple[float, float]] = collections.deque()

    def add(self, wall: float, sim_time: float) -> None:
        """Record the simulated time ``sim_time`` [s] reached at wall time ``wall`` [s]."""
        self.samples.append((wall, sim_time))
        while len(self.samples) > 2 and wall - self.samples[1][0] >= RATE_WINDOW_S:
            self.samples.popleft()

    def remaining(self) -> float | None:
        """Estimated remaining wall time [s], or None while it would be meaningless."""
        if len(self.samples) < 2:
            return None
        (w0, t0), (w1, t1) = self.samples[0], self.samples[-1]
        span = self.end_time - self.start_time
        if w1 - w0 < MIN_WINDOW_S or span <= 0 or (t1 - self.start_time) < MIN_PROGRESS * span:
            return None
        if t1 <= t0:
            return None
        return (self.end_time - t1) * (w1 - w0) / (t1 - t0)


class CoupledProgress:
    """tqdm bar over simulated time [µs] with particle counts and a windowed ETA.

    Parameters
    ----------
    end_time : float
        Simulated end time [s].
    enabled : bool
        False: silent (no bar).
    start_time : float
        Simulated time this session starts at [s] (a resumed run's checkpoint time).
    """

    def __init__(self, end_time: float, enabled: bool, start_time: float = 0.0) -> None:
        self.bar = None
        self.eta = EtaEstimate(start_time, end_time)
        self.first_call = True
        if enabled:
            from tqdm import tqdm

            self.bar = tqdm(total=round(end_time * 1e6, 3), desc="coupled run", unit="µs",
                            file=sys.stderr, bar_format="{l_bar}{bar}| {n:.1f}/{total:.1f} µs "
                            "[{elapsed}{postfix}]")  # fmt: skip
            self.bar.n = round(start_time * 1e6, 3)

    def __call__(self, sim: Any) -> None:
        """Update the bar from the simulation ``sim``."""
        if self.bar is None:
            return
        if self.first_call:  # the first call comes before any step (compilation follows)
            self.first_call = False
        else:
            self.eta.add(time.perf_counter(), sim.time)
        model = sim.model
        self.bar.n = round(sim.time * 1e6, 3)
        left = self.eta.remaining()
        self.bar.set_postfix_str(
            f"ETA {format_duration(left) if left is not None else '–'}; particles "
            f"{model.particles.n}, injected {model.particles.n_injected}, exited "
            f"{model.particles.n_removed}", refresh=False,
        )  # fmt: skip
        self.bar.refresh()

    def close(self) -> None:
        """Close the bar (idempotent)."""
        if self.bar is not None:
            self.bar.close()
            self.bar = None
