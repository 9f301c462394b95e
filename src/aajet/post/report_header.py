"""The opening of ``report.md``: what was run, how, when, by which command, and how long.

From the resolved case and the ``run`` dict of ``summary.json``: the case and its description,
the operating point (pressures absolute and gauge, temperature, abrasive mass flow rate and
particles), the nozzle and the mesh (cells), the gas model, the coupling, the aajet version,
the date, the command and the wall time over every session of the run (a resumed run has
several). Every value carries its unit.
"""

from __future__ import annotations

import datetime as _dt
from collections.abc import Mapping
from typing import Any

from aajet import __version__
from aajet.config import Case
from aajet.post.names import words
from aajet.post.precision import significant


def _mm(x: float) -> str:
    return f"{significant(x, scale=1e3)} mm"


def _duration(seconds: Any) -> str:
    if not isinstance(seconds, int | float):
        return "not recorded"
    s = float(seconds)
    if s >= 3600:
        return f"{s / 3600:.2f} h ({s:,.0f} s)"
    if s >= 60:
        return f"{s / 60:.1f} min ({s:,.0f} s)"
    return f"{s:.1f} s"


def operating_point(case: Case) -> str:
    """``'p₀ = 0.701 MPa absolute (0.600 MPa gauge), T₀ = 293 K, ...'``."""
    g, p = case.gas, case.particles
    return (f"inlet total pressure p₀ = {significant(g.inlet_total_pressure_absolute, 4, 1e-6)} "
            f"MPa absolute ({significant(g.inlet_total_pressure_gauge, 3, 1e-6)} MPa gauge), "
            f"total temperature T₀ = {significant(g.total_temperature, 4)} K, ambient "
            f"{significant(g.ambient_pressure, 4, 1e-3)} kPa; abrasive "
            f"{significant(p.mass_flow_rate, 3, 1e3)} g/s of {significant(p.diameter, 3, 1e6)} µm "
            f"particles of {significant(p.density, 4)} kg/m³")  # fmt: skip


def geometry(case: Case) -> str:
    """Nozzle and free-jet region in words and mm."""
    m = case.mesh
    if m.imported:
        return f"{words(m.generator)} {m.path} (nozzle diameter {_mm(m.nozzle_diameter)})"
    return (f"{words(m.generator)}, diameter d_n = {_mm(m.nozzle_diameter)}, length "
            f"L = {_mm(m.nozzle_length)}; free jet {_mm(m.free_jet_width)} wide, "
            f"{_mm(m.free_jet_length)} long")  # fmt: skip


def mesh_text(case: Case, cells: Any) -> str:
    """``'4,820 cells; target cell size 60 × 60 × 100 µm'``."""
    size = " × ".join(significant(c, 3, 1e6) for c in case.mesh.cell_size)
    count = f"{int(cells):,} cells" if isinstance(cells, int) else "cell count not recorded"
    if case.mesh.imported:
        return f"{count} (imported)"
    return f"{count}; target cell size {size} µm (radial × radial × axial)"


def coupling_text(case: Case) -> str:
    """The coupling method, kernel, support, drag and gas stepping in words."""
    c, dt = case.coupling, float(case.particles.time_step)
    kernel = words(c.kernel)
    support = ""
    if c.method != "unresolved":
        support = f", support radius κd with κ = {c.support_factor:g}"
    step = c.coupling_interval * dt
    return (f"{words(c.method)}, {kernel}{support}; {words(c.drag)}; "
            f"{words(c.gas_stepping)}; coupling step {significant(step, 3, 1e9)} ns = "
            f"{c.coupling_interval} DEM steps of {significant(dt, 3, 1e9)} ns")  # fmt: skip


def gas_text(case: Case) -> str:
    """The gas model in words."""
    g = case.gas
    return (f"compressible volume-averaged Navier–Stokes, {words(g.flux)}, {words(g.turbulence)}, "
            f"ideal gas γ = {g.gamma:g}")  # fmt: skip


def header_rows(case: Case | None, summary: Mapping[str, Any]) -> list[tuple[str, str]]:
    """(item, value with unit) rows of the report's opening table.

    Parameters
    ----------
    case : Case or None
        The resolved case; without it only the run dict is shown.
    summary : dict
        ``summary.json``.
    """
    run = dict(summary.get("run") or {})
    rows: list[tuple[str, str]] = []
    if case is not None:
        rows += [
            ("Case", f"`{case.case.name}`" + (f": {case.case.description}"
                                               if case.case.description else "")),  # fmt: skip
            ("Operating point", operating_point(case)),
            ("Nozzle", geometry(case)),
            ("Mesh", mesh_text(case, run.get("mesh_cells"))),
            ("Gas", gas_text(case)),
            ("Coupling", coupling_text(case)),
        ]
    elif run.get("case"):
        rows.append(("Case", f"`{run['case']}`"))
    status = run.get("status", "not recorded")
    sim = run.get("simulated_time_s")
    start = run.get("statistics_start_s")
    steps = run.get("steps")
    simulated = f"; {significant(sim, 4, 1e3)} ms simulated" if isinstance(sim, float) else ""
    rows.append(("Run", f"{status}{simulated}"
                 + (f" in {int(steps):,} coupling steps" if isinstance(steps, int) else "")
                 + (f"; statistics from t = {significant(start, 3, 1e3)} ms"
                    if isinstance(start, int | float) else "")))  # fmt: skip
    if run.get("started_from"):
        rows.append(("Started from", f"the final state of `{run['started_from']}` "
                     f"({run.get('particles_carried_over', 0)} particles carried over, t = 0 "
                     "restarted)"))  # fmt: skip
    if isinstance(run.get("resumed_from_time_s"), int | float):
        rows.append(("Resumed", f"from the checkpoint at t = "
                     f"{significant(run['resumed_from_time_s'], 4, 1e3)} ms"))  # fmt: skip
    sessions = run.get("sessions")
    total = run.get("total_wall_time_s", run.get("wall_time_s"))
    wall = f"{_duration(total)} in total"
    if isinstance(sessions, int):
        wall += f" over {sessions} session{'s' if sessions != 1 else ''}"
    if isinstance(run.get("coupled_wall_time_s"), int | float):
        wall += (f"; this session {_duration(run.get('wall_time_s'))}, of which the coupled run "
                 f"{_duration(run['coupled_wall_time_s'])}")  # fmt: skip
    rows.append(("Wall time", wall))
    if run.get("started"):
        rows.append(("Started", str(run["started"]).replace("T", " ")))
    if run.get("command"):
        rows.append(("Command", f"`{run['command']}`"))
    rows.append(("aajet version", str(run.get("aajet_version", __version__))))
    rows.append(("Report written", _dt.datetime.now().astimezone().isoformat(
        sep=" ", timespec="seconds")))  # fmt: skip
    return rows
