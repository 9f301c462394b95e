"""Outcomes of sweep cases: what became of each case, the sweep state file, resume checks."""

from __future__ import annotations

import contextlib
import logging
import shutil
from collections.abc import Mapping
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from aajet.io import read_json, write_json
from aajet.io.run_folder import CHECKPOINT_FOLDER, GAS_CHECKPOINT_FOLDER, checkpoint_files
from aajet.sweep.execute import FAILED_FILE, SUMMARY_FILE, read_summary
from aajet.sweep.spec import SweepCase, SweepSpec

logger = logging.getLogger(__name__)

STATE_FILE = "sweep_state.json"
CASE_RECORD = "sweep_case.json"


@dataclass
class CaseOutcome:
    """What became of one case of a sweep.

    Attributes
    ----------
    name : the case name.
    status : ``"finished"``, ``"failed"`` or ``"pending"`` (not run: interrupted sweep).
    skipped : finished in an earlier run and not run again.
    wall_time_s : wall time of the runner call [s] (of the earlier run for a skipped case,
        from its summary, if given).
    summary_path : its ``statistics/summary.json``.
    summary : the parsed summary (finished cases).
    error : the ``FAILED.json`` record (failed cases): ``type``, ``message``, ``traceback``.
    """

    name: str
    status: str = "pending"
    skipped: bool = False
    wall_time_s: float | None = None
    summary_path: Path | None = None
    summary: dict[str, Any] | None = None
    error: dict[str, Any] | None = None

    def state(self) -> dict[str, Any]:
        """The entry of this case in ``sweep_state.json`` (no traceback: see FAILED.json)."""
        entry: dict[str, Any] = {"status": self.status, "skipped": self.skipped}
        entry["wall_time_s"] = self.wall_time_s
        if self.summary_path is not None:
            entry["summary"] = str(self.summary_path)
        if self.error is not None:
            entry["error"] = {k: self.error.get(k) for k in ("type", "message")}
        return entry


@dataclass
class SweepResult:
    """The outcome of :func:`run_sweep`.

    Attributes
    ----------
    spec : the sweep.
    outcomes : case name → :class:`CaseOutcome`, in sweep order.
    report_path, comparison_path : ``report.md`` and ``comparison.csv`` (``None`` if not
        written).
    figures : the figure files written.
    """

    spec: SweepSpec
    outcomes: dict[str, CaseOutcome]
    report_path: Path | None = None
    comparison_path: Path | None = None
    figures: list[Path] = field(default_factory=list)

    def names(self, status: str) -> list[str]:
        """The cases with this status, in sweep order."""
        return [n for n, o in self.outcomes.items() if o.status == status]

    @property
    def failed(self) -> list[str]:
        """Names of the failed cases."""
        return self.names("failed")

    @property
    def finished(self) -> list[str]:
        """Names of the finished cases (run now or earlier)."""
        return self.names("finished")

    @property
    def skipped(self) -> list[str]:
        """Names of the cases finished in an earlier run and skipped."""
        return [n for n, o in self.outcomes.items() if o.skipped]

    @property
    def ok(self) -> bool:
        """Whether every case is finished."""
        return all(o.status == "finished" for o in self.outcomes.values())


def write_state(spec: SweepSpec, outcomes: Mapping[str, CaseOutcome]) -> Path:
    """Rewrite ``<output>/sweep_state.json`` (case name → status, wall time, summary or error)."""
    counts: dict[str, int] = {}
    for outcome in outcomes.values():
        counts[outcome.status] = counts.get(outcome.status, 0) + 1
    state = {
        "sweep": spec.name,
        "source": str(spec.source) if spec.source else None,
        "runner": spec.runner,
        "updated": datetime.now(UTC).isoformat(timespec="seconds"),
        "counts": counts,
        "cases": {name: outcome.state() for name, outcome in outcomes.items()},
    }
    return write_json(spec.output / STATE_FILE, state)


def case_record(spec: SweepSpec, sc: SweepCase) -> dict[str, Any]:
    """The content of ``<case>/sweep_case.json``: parameters, gas key and settings fingerprint."""
    return {
        "sweep": spec.name,
        "case": sc.name,
        "index": sc.index,
        "parameters": dict(sc.parameters),
        "gas_key": sc.gas_key,
        "fingerprint": sc.fingerprint,
    }


#: ``summary.json`` statuses of a case that completed (a summary without status: an older
#: runner's, which wrote it only on success).
COMPLETED_STATUSES = ("completed", None)


def earlier_status(sc: SweepCase) -> str:
    """What an earlier sweep left of ``sc``: its summary status, ``"failed"`` (FAILED.json),
    ``"killed"`` (checkpoints, no summary) or ``"none"``."""
    summary = read_summary(sc.out_dir)
    if summary is not None:
        status = summary.get("status")
        return "completed" if status in COMPLETED_STATUSES else str(status)
    if (sc.out_dir / FAILED_FILE).is_file():
        return "failed"
    if checkpoint_files(sc.out_dir):
        return "killed"
    return "none"


def prepare_rerun(sc: SweepCase, resume: bool) -> str:
    """Make the folder of a case about to run ready, and say how it runs.

    A case that was interrupted, killed or stopped while writing its outputs keeps its
    checkpoints (the runner resumes from them); one that failed, completed (and is run again)
    or is run again from scratch (``resume`` False) has them deleted.

    Returns
    -------
    str
        ``"new"``, ``"resume"`` or ``"restart"``.
    """
    status = earlier_status(sc)
    if status == "none":
        return "new"
    if resume and status in ("interrupted", "incomplete", "killed"):
        logger.info("case %s: %s in an earlier run; resuming it from its checkpoints",
                    sc.name, status if status != "killed" else "stopped")  # fmt: skip
        return "resume"
    for folder in (sc.out_dir / GAS_CHECKPOINT_FOLDER, sc.out_dir / CHECKPOINT_FOLDER):
        if folder.is_dir():
            shutil.rmtree(folder)
    logger.info("case %s: %s in an earlier run; running it again from t = 0", sc.name, status)
    return "restart"


def earlier_outcome(sc: SweepCase) -> CaseOutcome | None:
    """A finished outcome if ``sc`` completed in an earlier run with the same settings.

    A case whose summary has another status (``failed``, ``interrupted``, ``incomplete``) is
    not finished: it runs again, and the log says why.
    """
    summary = read_summary(sc.out_dir)
    if summary is None:
        return None
    status = summary.get("status")
    if status not in COMPLETED_STATUSES:
        action = "running it again from t = 0"
        if status in ("interrupted", "incomplete") and checkpoint_files(sc.out_dir):
            action = "resuming it from its checkpoints"
        logger.warning("case %s: status %r in an earlier run; %s", sc.name, status, action)
        return None
    record_path = sc.out_dir / CASE_RECORD
    if record_path.is_file():
        with contextlib.suppress(OSError, ValueError):
            if read_json(record_path).get("fingerprint") != sc.fingerprint:
                logger.warning("case %s: finished with other settings; running it again", sc.name)
                return None
    wall = summary.get("wall_time_s", (summary.get("run") or {}).get("wall_time_s"))
    return CaseOutcome(
        sc.name,
        "finished",
        skipped=True,
        wall_time_s=wall if isinstance(wall, int | float) else None,
        summary_path=sc.out_dir / SUMMARY_FILE,
        summary=summary,
    )


def outcome_of(record: Mapping[str, Any]) -> CaseOutcome:
    """The outcome described by a record of :func:`aajet.sweep.execute.execute_case`."""
    if record.get("status") == "finished":
        return CaseOutcome(
            str(record["case"]),
            "finished",
            wall_time_s=record.get("wall_time_s"),
            summary_path=Path(record["summary_path"]),
            summary=record.get("summary"),
        )
    return CaseOutcome(
        str(record["case"]), "failed", wall_time_s=record.get("wall_time_s"), error=dict(record)
    )
