"""The AAJ study of one case: mesh → steady gas → coupled transient → statistics → report.

:func:`run_case` is what ``aajet run`` and the sweep workers call. It writes the run folder of
DESIGN.md ("Outputs of a run"): ``case.resolved.toml``, ``log.txt``, gas and particle VTK
series, ``statistics/*.csv`` and ``summary.json``, ``figures/*.png`` and ``report.md``.

The coupled transient is driven by :class:`aajet.simulation.Simulation` with these callbacks:
particle snapshots every ``output.every`` (axial statistics, ``particles/*.vtp``), gas fields
every ``output.fields_every`` and a progress bar; the exit and free-jet planes are recorded by
the DEM plane recorders.
"""

from __future__ import annotations

import logging
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from aajet import __version__
from aajet.config import Case, case_to_toml
from aajet.coupling import CoupledModel
from aajet.dem.records import PlaneRecorder
from aajet.io import (
    FieldSeriesWriter,
    ParticleSeriesWriter,
    RunDirectory,
    attach_log_file,
    detach_log_file,
)
from aajet.mesh import build_mesh
from aajet.simulation import Schedule, Simulation, SimulationError
from aajet.study.gas_outputs import write_gas_outputs
from aajet.study.gas_stage import steady_gas
from aajet.study.results import write_results

logger = logging.getLogger(__name__)

#: The free-jet recorder sits this many axial cells upstream of the outlet, so every particle
#: is recorded before the outlet removes it.
FREE_JET_PLANE_OFFSET_CELLS = 0.5


class _Progress:
    """tqdm bar over simulated time [µs] with particle counts; silent when disabled."""

    def __init__(self, end_time: float, enabled: bool) -> None:
        self.bar = None
        if enabled:
            from tqdm import tqdm

            self.bar = tqdm(total=round(end_time * 1e6, 3), desc="coupled run", unit="µs",
                            file=sys.stderr, bar_format="{l_bar}{bar}| {n:.1f}/{total:.1f} µs "
                            "[{elapsed}<{remaining}] {postfix}")  # fmt: skip

    def __call__(self, sim: Simulation) -> None:
        if self.bar is None:
            return
        model = sim.model
        self.bar.n = round(sim.time * 1e6, 3)
        self.bar.set_postfix(
            particles=model.particles.n, injected=model.particles.n_injected,
            exited=model.particles.n_removed, refresh=False,
        )  # fmt: skip
        self.bar.refresh()

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def _health_check(every: int):
    """A check of the gas and particle state every ``every`` steps (raises SimulationError)."""

    def check(sim: Simulation) -> None:
        if sim.step_count % every:
            return
        gas = sim.model.gas
        rho = np.asarray(gas.density)
        p = np.asarray(gas.pressure)
        for name, field in (("density", rho), ("pressure", p)):
            bad = np.flatnonzero(~np.isfinite(field) | (field <= 0.0))
            if bad.size:
                c = int(bad[0])
                where = f"cell {c} at {tuple(np.round(gas.mesh.cell_centres[c], 9))} m"
                raise SimulationError(
                    f"non-positive or non-finite gas {name} ({field[c]!r})", where
                )
        n = sim.model.particles.n
        if n:
            v = sim.model.particles.state.velocity[:n]
            bad = np.flatnonzero(~np.all(np.isfinite(v), axis=1))
            if bad.size:
                pid = int(sim.model.particles.state.ids[bad[0]])
                raise SimulationError("non-finite particle velocity", f"particle id {pid}")

    return check


def run_case(
    case: Case,
    out_dir: Path | str | None = None,
    gas_cache_dir: Path | str | None = None,
    progress: bool = False,
    max_gas_iterations: int | None = None,
) -> dict[str, Any]:
    """Run the AAJ study of ``case`` into ``out_dir``; return the summary dictionary.

    Parameters
    ----------
    case : Case
        Resolved, validated case.
    out_dir : path, optional
        Results folder (default ``case.output_directory``).
    gas_cache_dir : path, optional
        Cache of steady gas states (default ``<out_dir>/../.gas_cache``, shared by the runs
        written next to each other).
    progress : bool
        Progress bars on stderr.
    max_gas_iterations : int, optional
        Limit of the steady gas solve (default ``gas.steady_max_iterations``).

    Returns
    -------
    dict
        The content of ``statistics/summary.json``.

    Raises
    ------
    SimulationError
        When the coupled run fails (after the outputs of the last good state are written).
    """
    t_start = time.perf_counter()
    out = Path(out_dir) if out_dir is not None else Path(case.output_directory)
    run_dir = RunDirectory(out)
    run_dir.write_resolved_case(f"# aajet {__version__}\n" + case_to_toml(case))
    handler = attach_log_file(out)
    cache = Path(gas_cache_dir) if gas_cache_dir is not None else out.parent / ".gas_cache"
    progress_bar: _Progress | None = None
    try:
        logger.info("aajet %s: case %s into %s", __version__, case.case.name, out)
        mesh = build_mesh(case.mesh)
        logger.info("mesh: %s", mesh)
        gas, gas_info = steady_gas(case, mesh, cache, max_gas_iterations, progress)
        write_gas_outputs(gas, case, out, gas_info)
        model = CoupledModel.from_case(case, mesh, gas)
        length = float(case.mesh.nozzle_length)
        jet_length = float(case.mesh.free_jet_length)
        dz = float(case.mesh.cell_size[2])
        exit_rec = model.particles.add_plane_recorder(
            PlaneRecorder((0.0, 0.0, length), (0.0, 0.0, 1.0), "exit_plane")
        )
        jet_z = length + jet_length - FREE_JET_PLANE_OFFSET_CELLS * dz
        jet_rec = model.particles.add_plane_recorder(
            PlaneRecorder((0.0, 0.0, jet_z), (0.0, 0.0, 1.0), "free_jet_plane")
        )
        snapshots: list[dict[str, Any]] = []
        callbacks: list[tuple[Schedule, Any]] = []

        def sample(sim: Simulation) -> None:
            p = model.particles
            n = p.n
            snapshots.append({
                "time": sim.time,
                "position": p.state.position[:n].copy(),
                "velocity": p.state.velocity[:n].copy(),
                "drag_force": np.asarray(model.particle_fluid_force[:n]).copy(),
                "diameter": p.state.diameter[:n].copy(),
            })  # fmt: skip

        callbacks.append((Schedule(interval=case.output.every, at_end=True), sample))
        if case.output.write_particles:
            particle_series = ParticleSeriesWriter(out)

            def write_particles(sim: Simulation) -> None:
                snap = snapshots[-1]
                particle_series.write(sim.time, snap["position"], {
                    "velocity": snap["velocity"], "fluid_force": snap["drag_force"],
                    "diameter": snap["diameter"],
                })  # fmt: skip

            callbacks.append((Schedule(interval=case.output.every, at_end=True), write_particles))
        if case.output.write_fields:
            field_series = FieldSeriesWriter(out, basename="fields")
            from aajet.gas.diagnostics import cell_fields

            def write_fields(sim: Simulation) -> None:
                data = cell_fields(model.gas)
                data["void_fraction"] = np.asarray(model.gas.void_fraction).copy()
                field_series.write(sim.time, mesh, data)

            callbacks.append(
                (Schedule(interval=case.output.fields_every, at_end=True), write_fields)
            )
        progress_bar = _Progress(case.run.end_time, progress)
        callbacks.append((Schedule(wall_interval=0.5, at_end=True), progress_bar))
        sim = Simulation(model, case.run.end_time, callbacks=callbacks, checks=[_health_check(50)])
        result = sim.run()
        progress_bar.close()
        logger.info("coupled run %s at t = %.6e s after %d steps (%.1f s)",
                    result.status, result.time, result.steps, result.wall_time_s)  # fmt: skip
        summary = write_results(
            case, out, model, gas_info, exit_rec.to_dict(), jet_rec.to_dict(), jet_z, snapshots,
            run={
                "status": result.status,
                "simulated_time_s": result.time,
                "wall_time_s": time.perf_counter() - t_start,
                "coupled_wall_time_s": result.wall_time_s,
                "steps": result.steps,
            },
        )  # fmt: skip
        if result.status == "failed":
            raise result.error
        return summary
    finally:
        if progress_bar is not None:
            progress_bar.close()
        detach_log_file(handler)
