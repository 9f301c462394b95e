"""The progress bars of a run: the steady gas solve and the coupled run.

The gas bar counts iterations against the solver's limit and shows no ETA (the solve stops
when its criterion is met, usually well before the limit, so a time to the limit would
mislead); it ends by saying which criterion was met after how many iterations, or that the
limit was reached unconverged.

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
from collections.abc import Mapping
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


def convergence_text(info: Mapping[str, Any], wall_s: float | None = None) -> str:
    """How a steady gas solve ended, from its summary (:func:`aajet.study.gas_stage.gas_summary`).

    ``'converged after 274 iterations: density residual 9.9e-07 below gas.steady_tolerance =
    1e-06'``, the mass-flow criterion alike, or ``'NOT converged after 500 iterations (the
    limit): density residual 2.3e-05, gas.steady_tolerance = 1e-06'``; with ``wall_s`` the
    wall time follows the iteration count (``'after 274 iterations in 23 s: ...'``).
    """
    n = int(info["iterations"])
    done = f"after {n:,} iterations" + (f" in {wall_s:.0f} s" if wall_s is not None else "")
    tol = info.get("steady_tolerance")
    tol_text = f" = {tol:.3g}" if isinstance(tol, int | float) else ""
    if not info.get("converged"):
        goal = f", gas.steady_tolerance{tol_text}" if tol_text else ""
        return f"NOT converged {done} (the limit): density residual {info['residual']:.2g}{goal}"
    if info.get("convergence_criterion") == "mass_flow":
        limit = info.get("steady_mass_flow_change")
        change = info.get("mass_flow_change")
        limit_text = f" = {limit:.3g}" if isinstance(limit, int | float) else ""
        value = f" {change:.2g}" if isinstance(change, int | float) else ""
        return (f"converged {done}: inlet mass flow change{value} below "
                f"gas.steady_mass_flow_change{limit_text}")  # fmt: skip
    return (f"converged {done}: density residual {info['residual']:.2g} below "
            f"gas.steady_tolerance{tol_text}")  # fmt: skip


class GasProgress:
    """tqdm bar over the iterations of the steady gas solve, without an ETA.

    Parameters
    ----------
    limit : int
        The iteration limit of the solve (its total, counting iterations before a resume).
    enabled : bool
        False: silent (no bar).
    start : int
        Iterations done before this session (a resumed solve).
    """

    def __init__(self, limit: int, enabled: bool, start: int = 0) -> None:
        self.bar = None
        self.start = int(start)
        if enabled:
            from tqdm import tqdm

            self.bar = tqdm(total=int(limit), desc="gas steady state", unit="it",
                            file=sys.stderr, initial=self.start,
                            bar_format="{desc}: {n_fmt} of at most {total_fmt} iterations "
                            "|{bar}| [{elapsed}{postfix}]")  # fmt: skip

    def __call__(self, p: Any) -> None:
        """Update from a :class:`aajet.gas.SteadyProgress` (absolute iteration numbers)."""
        if self.bar is not None:
            self.bar.set_postfix_str(f"density residual {p.residual:.2e}, mass imbalance "
                                     f"{p.imbalance:.2e}", refresh=False)  # fmt: skip
            self.bar.update(int(p.iteration) - self.bar.n)

    def finish(self, info: Mapping[str, Any]) -> None:
        """End the bar with :func:`convergence_text` of the solve's summary ``info``."""
        if self.bar is None:
            return
        self.bar.n = int(info["iterations"])
        self.bar.bar_format = "{desc} [{elapsed}]"  # the bar gives way to the outcome
        self.bar.set_description_str(f"gas steady state {convergence_text(info)}", refresh=False)
        self.close()

    def close(self) -> None:
        """Close the bar (idempotent)."""
        if self.bar is not None:
            self.bar.close()
            self.bar = None
