"""Following a run while it goes: ``statistics/monitor.csv`` and ``statistics/sessions.json``.

``monitor.csv`` gets one row every ``output.every`` of simulated time (and at the end), each
written and flushed at once, so that ``tail -f statistics/monitor.csv`` follows a run under a
batch scheduler. Columns (SI units, named in the header; an empty cell is a value that does not
exist yet, e.g. the exit-plane statistics before the first crossing after
``run.statistics_start``)::

    time_s                      simulated time
    wall_time_s                 wall-clock time since the start of the run, over every session
    session                     1 for the first session, 2 after the first resume, ...
    particles_injected, particles_in_domain, particles_exited
    exit_crossings              crossings of the nozzle-exit plane used so far (after
                                run.statistics_start, along +z)
    exit_mean_u_z_m_per_s, exit_mean_u_z_sem_m_per_s
                                their mean axial velocity and its standard error s/√n
    exit_centerline_crossings   of them with r′ < R/4 (aajet.post.centreline)
    exit_centerline_u_z_m_per_s, exit_centerline_u_z_sem_m_per_s
    inlet_air_mass_flow_kg_per_s, outlet_air_mass_flow_kg_per_s
                                gas mass flow in through the inlet, out through the other patches
                                (from the last gas update; empty before the first one)
    gas_residual                quasi-steady gas (coupling.gas_stepping): RMS momentum residual
                                of the last relaxation over the RMS filtered particle source,
                                the ratio coupling.gas_tolerance bounds [-]; empty before the
                                first update with a particle source and for time-accurate gas

The running statistics use the same selection as the final ones (:mod:`aajet.post.crossings`),
so the last row's exit-plane values equal those of ``summary.json``.

``sessions.json`` lists the sessions of the run (the first one and each ``--resume``): start
date, command, simulated time reached, wall time and status; it is rewritten atomically at every
monitor row, so the wall time of a session that was killed is lost only since its last row. The
report's total wall time is the sum over the sessions.
"""

from __future__ import annotations

import csv
import datetime as _dt
import io
import json
import logging
import math
import time
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from aajet import __version__
from aajet.config import Case
from aajet.io.csv_table import read_csv
from aajet.mesh.io.atomic import atomic_write_text
from aajet.post.centreline import centreline_radius
from aajet.post.crossings import select_crossings

logger = logging.getLogger(__name__)

MONITOR_FILE = "monitor.csv"
SESSIONS_FILE = "sessions.json"

#: The columns of ``monitor.csv``, in order.
COLUMNS = (
    "time_s", "wall_time_s", "session",
    "particles_injected", "particles_in_domain", "particles_exited",
    "exit_crossings", "exit_mean_u_z_m_per_s", "exit_mean_u_z_sem_m_per_s",
    "exit_centerline_crossings", "exit_centerline_u_z_m_per_s",
    "exit_centerline_u_z_sem_m_per_s",
    "inlet_air_mass_flow_kg_per_s", "outlet_air_mass_flow_kg_per_s", "gas_residual",
)  # fmt: skip

#: A reporter gets (event name, data): "banner", "gas", "monitor" (see aajet.study.pipeline).
Reporter = Callable[[str, Mapping[str, Any]], None]


def _now() -> str:
    return _dt.datetime.now().astimezone().isoformat(timespec="seconds")


class RunSessions:
    """The sessions of one run folder (``statistics/sessions.json``).

    Parameters
    ----------
    out : Path
        The run folder.
    resumed : bool
        True for ``--resume``: the earlier sessions are read and kept; otherwise the list starts
        afresh.
    command : str
        The command line (or Python call) of this session.
    t0 : float, optional
        ``time.perf_counter()`` at the start of this session (default: now).
    """

    def __init__(self, out: Path, resumed: bool, command: str, t0: float | None = None) -> None:
        self.path = Path(out) / "statistics" / SESSIONS_FILE
        self.t0 = time.perf_counter() if t0 is None else float(t0)
        earlier: list[dict[str, Any]] = []
        if resumed and self.path.is_file():
            try:
                earlier = list(json.loads(self.path.read_text())["sessions"])
            except (ValueError, KeyError, TypeError) as error:
                logger.warning("%s unreadable (%s): earlier sessions not counted", self.path, error)
        for entry in earlier:
            if entry.get("status") == "running":  # killed without a final record
                entry["status"] = "stopped without a final record"
        self.entries = earlier + [{
            "session": len(earlier) + 1, "started": _now(), "command": command,
            "aajet_version": __version__, "simulated_time_s": None, "wall_time_s": 0.0,
            "status": "running",
        }]  # fmt: skip
        self.write()

    @property
    def current(self) -> dict[str, Any]:
        """This session's entry."""
        return self.entries[-1]

    @property
    def number(self) -> int:
        """This session's number (1 for a fresh run)."""
        return int(self.current["session"])

    @property
    def earlier_wall_time_s(self) -> float:
        """Wall time of the earlier sessions [s]."""
        return float(sum(float(e.get("wall_time_s") or 0.0) for e in self.entries[:-1]))

    @property
    def total_wall_time_s(self) -> float:
        """Wall time over every session, this one up to now [s]."""
        return self.earlier_wall_time_s + (time.perf_counter() - self.t0)

    def update(self, simulated_time: float | None = None, status: str | None = None) -> None:
        """Record this session's progress (and final status) and rewrite the file."""
        self.current["wall_time_s"] = time.perf_counter() - self.t0
        if simulated_time is not None:
            self.current["simulated_time_s"] = round(float(simulated_time), 12)
        if status is not None:
            self.current["status"] = status
        self.write()

    def write(self) -> None:
        """Write ``sessions.json`` atomically."""
        text = json.dumps({"sessions": self.entries}, indent=2) + "\n"
        atomic_write_text(self.path, text)

    def summary(self) -> dict[str, Any]:
        """The keys of the run dict of ``summary.json``: sessions, total wall time, first start."""
        return {
            "sessions": len(self.entries),
            "total_wall_time_s": self.total_wall_time_s,
            "started": self.entries[0]["started"],
            "command": self.current["command"],
        }


def _cell(value: Any) -> str:
    """CSV text of a value: exact floats, empty for missing values."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return "1" if value else "0"
    if isinstance(value, int | np.integer):
        return str(int(value))
    x = float(value)
    return repr(x) if math.isfinite(x) else ""


def _mean_sem(values: np.ndarray) -> tuple[float | None, float | None]:
    n = values.size
    if n == 0:
        return None, None
    mean = float(values.mean())
    return mean, (float(values.std(ddof=1) / math.sqrt(n)) if n > 1 else None)  # s/√n


class RunMonitor:
    """The monitor callback of a coupled run: one row of ``monitor.csv`` per call.

    Parameters
    ----------
    out : Path
        The run folder.
    case : Case
        The case (statistics start, nozzle radius).
    model : CoupledModel
        The coupled model.
    exit_recorder : PlaneRecorder
        The recorder of the nozzle-exit plane.
    sessions : RunSessions
        The session bookkeeping (wall time over sessions).
    resume_time : float, optional
        Simulated time of the checkpoint a resumed run starts from [s]: the rows from it on
        (written by the interrupted session, whose work is repeated; the resumed session writes
        its own row at that time) are dropped, the earlier ones kept.
    reporter : callable, optional
        Called with ``("monitor", row)`` after each row (the CLI prints it with --no-progress).
    """

    def __init__(
        self,
        out: Path,
        case: Case,
        model: Any,
        exit_recorder: Any,
        sessions: RunSessions,
        resume_time: float | None = None,
        reporter: Reporter | None = None,
    ) -> None:
        self.path = Path(out) / "statistics" / MONITOR_FILE
        self.model, self.recorder, self.sessions = model, exit_recorder, sessions
        self.reporter = reporter
        self.statistics_start = float(case.run.statistics_start)
        self.core = centreline_radius(0.5 * float(case.mesh.nozzle_diameter))
        kept: list[list[str]] = []
        if resume_time is not None and self.path.is_file():
            kept = self._rows_until(resume_time)
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow(COLUMNS)
        writer.writerows(kept)
        atomic_write_text(self.path, buffer.getvalue())

    def _rows_until(self, t: float) -> list[list[str]]:
        """The rows of the existing file with time_s < t."""
        with self.path.open(encoding="utf-8", newline="") as fh:
            rows = list(csv.reader(fh))
        if not rows or tuple(rows[0]) != COLUMNS:
            logger.warning("%s has other columns; starting it afresh", self.path)
            return []
        return [r for r in rows[1:] if r and float(r[0]) < t * (1.0 - 1e-9)]

    def row(self, sim: Any) -> dict[str, Any]:
        """The monitor values now (see the module docstring)."""
        from aajet.gas.diagnostics import inflow_outflow

        p = self.model.particles
        sel = select_crossings(self.recorder.to_dict(), self.statistics_start)
        uz = sel.velocity[:, 2]
        mean, sem = _mean_sem(uz)
        core = uz[sel.r < self.core]
        c_mean, c_sem = _mean_sem(core)
        inflow, outflow = inflow_outflow(self.model.gas)
        if inflow == 0.0 and outflow == 0.0:  # no flux evaluated yet (a resumed run's start)
            inflow = outflow = None
        residual = getattr(self.model.gas, "last_residual", None)
        return {
            "time_s": round(float(sim.time), 12),
            "wall_time_s": self.sessions.total_wall_time_s,
            "session": self.sessions.number,
            "particles_injected": int(p.n_injected),
            "particles_in_domain": int(p.n),
            "particles_exited": int(p.n_removed),
            "exit_crossings": sel.count,
            "exit_mean_u_z_m_per_s": mean,
            "exit_mean_u_z_sem_m_per_s": sem,
            "exit_centerline_crossings": int(core.size),
            "exit_centerline_u_z_m_per_s": c_mean,
            "exit_centerline_u_z_sem_m_per_s": c_sem,
            "inlet_air_mass_flow_kg_per_s": inflow,
            "outlet_air_mass_flow_kg_per_s": outflow,
            "gas_residual": None if residual is None else float(residual),
        }

    def __call__(self, sim: Any) -> None:
        """Append one row (flushed), update the sessions, log it and report it."""
        row = self.row(sim)
        with self.path.open("a", encoding="utf-8", newline="") as fh:
            fh.write(",".join(_cell(row[c]) for c in COLUMNS) + "\n")
            fh.flush()
        self.sessions.update(sim.time)
        logger.info("%s", monitor_line(row))
        if self.reporter is not None:
            self.reporter("monitor", row)


def monitor_line(row: Mapping[str, Any]) -> str:
    """One human-readable line of a monitor row (the log line, --no-progress output)."""
    from aajet.post.precision import with_error

    text = (f"t = {row['time_s'] * 1e6:.1f} µs: particles injected {row['particles_injected']}, "
            f"in the domain {row['particles_in_domain']}, exited {row['particles_exited']}; "
            f"exit plane {row['exit_crossings']} crossings")  # fmt: skip
    if row["exit_crossings"]:
        mean = with_error(row["exit_mean_u_z_m_per_s"], row["exit_mean_u_z_sem_m_per_s"], "m/s")
        core = with_error(row["exit_centerline_u_z_m_per_s"],
                          row["exit_centerline_u_z_sem_m_per_s"], "m/s")  # fmt: skip
        text += f", mean u_z {mean}, centreline ({row['exit_centerline_crossings']}) {core}"
    if row["inlet_air_mass_flow_kg_per_s"] is not None:
        text += (f"; air in {row['inlet_air_mass_flow_kg_per_s'] * 1e3:.4f} g/s, out "
                 f"{row['outlet_air_mass_flow_kg_per_s'] * 1e3:.4f} g/s")  # fmt: skip
    if row.get("gas_residual") is not None:
        text += f", gas residual {row['gas_residual']:.2e}"
    return text + f"; wall {row['wall_time_s']:.0f} s"


def read_monitor(path: str | Path) -> dict[str, np.ndarray]:
    """Read ``monitor.csv`` into columns (empty cells as NaN)."""
    return read_csv(path)
