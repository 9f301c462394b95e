"""Checkpoints of the coupled run: periodic, the last good state, on a failure and on an
interrupt; and the periodic health check that keeps the last good state in memory.

Used by :func:`aajet.study.pipeline.run_case`; the checkpoint contents are those of
:mod:`aajet.study.checkpointing`.
"""

from __future__ import annotations

import logging
import time
from pathlib import Path
from typing import Any

from aajet.config import Case
from aajet.simulation import Schedule, Simulation
from aajet.study import checkpointing
from aajet.study.health import health_check

logger = logging.getLogger(__name__)


class RunCheckpoints:
    """Checkpoints of the coupled run: periodic, last good state, failure and interrupt."""

    def __init__(
        self,
        out: Path,
        case: Case,
        model: Any,
        schedules: dict[str, Schedule],
        snapshots: list,
        case_toml: str,
        fingerprint: str,
        gas_info: dict,
    ) -> None:
        self.case, self.model, self.schedules = case, model, schedules
        self.snapshots, self.case_toml, self.fingerprint = snapshots, case_toml, fingerprint
        self.gas_info = gas_info
        self.manager = checkpointing.checkpoint_manager(out, case.output.keep_checkpoints)
        self.last_good: dict[str, Any] | None = None
        self.last_written: Path | None = None

    def capture(self, sim: Simulation) -> dict[str, Any]:
        return checkpointing.capture_state(
            self.model, sim.step_count, self.schedules, self.snapshots, self.case_toml,
            self.fingerprint, self.gas_info,
        )  # fmt: skip

    def write_state(self, state: dict[str, Any]) -> Path:
        clock = state["clock"]
        self.last_written = self.manager.write(
            state, clock["time"], clock["step"], case_name=self.case.case.name,
            fingerprint=self.fingerprint,
        )  # fmt: skip
        return self.last_written

    def periodic(self, sim: Simulation) -> None:
        """Checkpoint of the current state (its own schedule marked first), after a full
        health check; it becomes the last good state."""
        health_check(sim.model)
        self.schedules["checkpoint"].mark(sim.time, time.perf_counter())
        state = self.capture(sim)
        self.write_state(state)
        self.last_good = state

    def restore_last_good(self) -> bool:
        """Put the last good state back into the model (and the snapshots); True if done.

        After a failure the model holds the broken state; the outputs are then those of the
        last good state, the one the checkpoint holds.
        """
        if self.last_good is None:
            return False
        try:
            _, restored = checkpointing.restore_state(self.last_good, self.model, self.schedules)
        except (ValueError, KeyError) as exc:
            logger.error("could not restore the last good state: %s", exc)
            return False
        self.snapshots[:] = restored
        return True

    def remember(self, sim: Simulation) -> None:
        """In-memory copy of the state, taken after a successful health check."""
        self.last_good = self.capture(sim)

    def on_failure(self, sim: Simulation) -> None:
        if self.last_good is None:
            logger.error("no good state to checkpoint (the run failed before the first check)")
            return
        path = self.write_state(self.last_good)
        clock = self.last_good["clock"]
        logger.error("checkpoint of the last good state (t = %.6e s, step %d): %s",
                     clock["time"], clock["step"], path)  # fmt: skip
        self.restore_last_good()

    def on_interrupt(self, sim: Simulation) -> None:
        if sim.in_step:  # interrupted inside a step: the current state is half updated
            if self.last_good is None:
                logger.warning("interrupted inside the first steps: no checkpoint written")
                return
            path = self.write_state(self.last_good)
            self.restore_last_good()
        else:
            path = self.write_state(self.capture(sim))
        logger.warning("interrupted: checkpoint %s written; continue with 'aajet run CASE "
                       "--resume --out %s'", path, self.manager.directory.parent)  # fmt: skip


def health_check_callback(every: int, checkpoints: RunCheckpoints | None = None):
    """Check of the state every ``every`` steps; keeps the last good state in memory."""

    def check(sim: Simulation) -> None:
        if sim.step_count % every:
            return
        health_check(sim.model)
        if checkpoints is not None:
            checkpoints.remember(sim)

    return check
