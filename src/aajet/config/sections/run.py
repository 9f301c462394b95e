"""``[run]``: simulated time span, statistics window, gas time step, threads."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from aajet.config.dimensions import TIME
from aajet.config.errors import ConfigError
from aajet.config.schema import Section, integer, quantity


@dataclass(frozen=True)
class RunSection(Section):
    """Run control (times in s). ``gas_time_step`` ``None`` means "auto" (from ``gas.cfl``)."""

    NAME: ClassVar[str] = "run"
    TITLE: ClassVar[str] = "Run control: simulated time, statistics window, time step, threads."
    RULES: ClassVar[tuple[str, ...]] = ("statistics_start < end_time",)

    end_time: float = quantity(
        1.5e-3,
        TIME,
        "ms",
        "simulated physical time of the coupled run (paper: 1.5 ms)",
        gt=0.0,
        le=10.0,
    )
    statistics_start: float = quantity(
        0.3e-3, TIME, "ms", "time from which statistics are accumulated", ge=0.0, le=10.0
    )
    gas_time_step: float | None = quantity(
        None, TIME, "s", 'gas time step; "auto": from gas.cfl', gt=0.0, le=1e-3, auto=True
    )
    threads: int = integer(
        0,
        "worker threads of the numba kernels; 0: all that Numba may use (NUMBA_NUM_THREADS, "
        "by default the CPU cores); at most that number",
        ge=0,
        le=4096,
    )
    seed: int = integer(12345, "seed of the run's other random numbers", ge=0)

    def issues(self) -> list[ConfigError]:
        """Return the violated rules (see ``RULES``)."""
        if self.statistics_start >= self.end_time:
            return [
                self.error("statistics_start", f"must be smaller than {self.shown('end_time')}")
            ]
        return []
