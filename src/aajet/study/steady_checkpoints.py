"""The steady gas solve of a run, checkpointed as it goes so that a kill or Ctrl-C loses little.

The solve iterates :meth:`aajet.gas.GasModel.solve_steady`; its progress callback (every
:data:`CALLBACK_EVERY` iterations, between two iterations, where the state is consistent)
writes the gas state (:meth:`~aajet.gas.GasModel.get_state`, which includes the iteration count)
to ``<run>/checkpoints/gas_steady/`` every ``output.gas_checkpoint_every`` iterations, and stops
the solve cleanly after a checkpoint when Ctrl-C or SIGTERM came
(:class:`aajet.study.interrupts.DeferredInterrupt`). ``--resume`` restores the newest valid gas
checkpoint of the same gas settings (key :func:`aajet.study.gas_stage.gas_cache_key`) and goes
on to the solver's iteration limit in all (``gas.implicit_max_iterations`` or
``gas.steady_max_iterations``). A checkpoint also holds the steady solver's own state
(:attr:`aajet.gas.GasModel.steady_solver_state`: for the implicit solver its CFL ramp, residual
scale, best iterate, frozen limiter and history), so that the resumed solve is the
uninterrupted one bit for bit; the explicit solver's convergence tests restart with the
resumed solve (the relative residual against the largest residual seen since the resume, the
mass-flow window filling again).

Once solved, the state goes into the gas cache in the layout :func:`aajet.study.gas_stage.
steady_gas` reads (so later runs reuse it) and the gas checkpoints are deleted. A cache hit
takes :func:`~aajet.study.gas_stage.steady_gas` unchanged.
"""

from __future__ import annotations

import logging
import shutil
import time
from pathlib import Path
from typing import Any

import numpy as np

from aajet import __version__
from aajet.config import Case
from aajet.gas import GasModel, GasParams
from aajet.gas.initial import nozzle_initial_guess
from aajet.io import CheckpointManager
from aajet.io.checkpoint import CheckpointError
from aajet.io.run_folder import GAS_CHECKPOINT_FOLDER
from aajet.mesh import Mesh
from aajet.study.checkpointing import GAS_LAGGED
from aajet.study.gas_stage import gas_cache_key, gas_ready, gas_summary, steady_gas
from aajet.study.interrupts import DeferredInterrupt, RunInterrupted
from aajet.study.progress import GasProgress

logger = logging.getLogger(__name__)

#: Iterations between two calls of the progress callback (bar, checkpoints, interrupts).
CALLBACK_EVERY = 20

#: Gas checkpoints kept (the newest and one before it, in case the newest is damaged).
KEEP_GAS_CHECKPOINTS = 2


def gas_checkpoint_manager(out: Path | str) -> CheckpointManager:
    """The manager of ``<out>/checkpoints/gas_steady``."""
    return CheckpointManager(Path(out) / GAS_CHECKPOINT_FOLDER, keep_last=KEEP_GAS_CHECKPOINTS,
                             required=("gas",))  # fmt: skip


def _restore(model: GasModel, out: Path, key: str) -> bool:
    """Load the newest valid gas checkpoint of gas key ``key`` into ``model``; True if one."""
    folder = Path(out) / GAS_CHECKPOINT_FOLDER
    if not folder.is_dir():
        return False
    manager = gas_checkpoint_manager(out)
    path = manager.latest_valid()
    if path is None:
        return False
    header = manager.read_header(path)
    if header.fingerprint != key:
        raise CheckpointError(
            f"gas checkpoint {path} is of other mesh or gas settings (gas key "
            f"{header.fingerprint}, this case {key}); run with --overwrite to start again"
        )
    data = manager.read(path)
    if np.asarray(data["gas"]["q"]).shape != model.q.shape:
        raise CheckpointError(f"gas checkpoint {path} does not match the mesh of this case")
    model.set_state(data["gas"])
    for name, value in data.get("gas_lagged", {}).items():
        target = getattr(model, name, None)
        if isinstance(target, np.ndarray) and target.shape == np.shape(value):
            target[...] = value
    solver = data.get("gas_solver")
    if solver is not None:
        model.steady_solver_state = {name: np.asarray(value) for name, value in solver.items()}
        model.steady_solver_state["solver"] = str(np.asarray(solver["solver"]).astype(str))
    logger.info("steady gas resumed from %s at iteration %d", path, model.iteration)
    return True


def _solver_state(model: GasModel) -> dict[str, Any]:
    """A copy of the steady solver's state (:attr:`GasModel.steady_solver_state`) in types a
    checkpoint stores (arrays and strings)."""
    state = model.steady_solver_state or {}
    return {name: value if isinstance(value, str) else np.array(value)
            for name, value in state.items()}  # fmt: skip


def _lagged(model: GasModel) -> dict[str, np.ndarray]:
    """Work arrays the next iteration reads before recomputing them (see GAS_LAGGED)."""
    return {name: np.asarray(getattr(model, name)).copy() for name in GAS_LAGGED
            if hasattr(model, name)}  # fmt: skip


def solve_gas_checkpointed(
    case: Case,
    mesh: Mesh,
    out: Path | str,
    max_iterations: int | None = None,
    progress: bool = False,
    resume: bool = False,
) -> tuple[GasModel, dict[str, Any]]:
    """Iterate the gas of ``case`` to its steady state with checkpoints in ``out`` (no cache).

    Parameters
    ----------
    case, mesh : the case and its mesh.
    out : the run folder (checkpoints in ``<out>/checkpoints/gas_steady``).
    max_iterations : total iteration limit (default: the configured solver's,
        ``gas.implicit_max_iterations`` or ``gas.steady_max_iterations``), counting
        the iterations before a resume.
    progress : progress bar on stderr.
    resume : continue from the newest gas checkpoint when there is one.

    Returns
    -------
    (GasModel, dict)
        The model at the steady state and :func:`aajet.study.gas_stage.gas_summary` plus
        ``wall_time_s``, ``solve_time_s`` [s] and ``resumed_from_iteration``.

    Raises
    ------
    RunInterrupted
        On Ctrl-C or SIGTERM, after a gas checkpoint.
    ValueError
        If the solution diverged.
    """
    t_start = time.perf_counter()
    params = GasParams.from_config(case)
    model = GasModel(mesh, params)
    key = gas_cache_key(case)
    nozzle_length = float(case.mesh.nozzle_length)
    exit_radius = 0.5 * float(case.mesh.nozzle_diameter)
    if not (resume and _restore(model, Path(out), key)):
        nozzle_initial_guess(model, nozzle_length)
    resume_state = model.steady_solver_state
    first = int(model.iteration)
    n_max = params.steady_iteration_limit if max_iterations is None else int(max_iterations)
    remaining = max(1, n_max - first)
    every = int(case.output.gas_checkpoint_every)
    manager = gas_checkpoint_manager(out) if every > 0 else None
    bar = GasProgress(n_max, progress, start=first)
    last = {"checkpoint": first}

    def write_checkpoint() -> Path | None:
        if manager is None:
            return None
        state = {"gas": model.get_state(), "gas_lagged": _lagged(model),
                 "aajet_version": __version__}  # fmt: skip
        solver = _solver_state(model)
        if solver:
            state["gas_solver"] = solver
        path = manager.write(state, time=0.0, step=int(model.iteration), case_name=case.name,
                             fingerprint=key)  # fmt: skip
        last["checkpoint"] = int(model.iteration)
        return path

    with DeferredInterrupt() as interrupt:

        def report(p: Any) -> None:
            bar(p)
            if manager is not None and p.iteration - last["checkpoint"] >= every:
                write_checkpoint()
            if interrupt.requested:
                path = write_checkpoint()
                where = f"checkpoint {path}" if path else "no checkpoint (gas_checkpoint_every = 0)"
                raise RunInterrupted(
                    f"interrupted in the steady gas solve at iteration {p.iteration}; {where}; "
                    f"continue with 'aajet run CASE --resume --out {out}'", interrupt.signum,
                )  # fmt: skip

        try:
            result = model.solve_steady(
                max_iterations=remaining, callback=report, callback_every=CALLBACK_EVERY,
                resume_state=resume_state,
            )
            summary = gas_summary(model, result, nozzle_length, exit_radius)
            summary["iterations"] = int(model.iteration)
            bar.finish(summary)
        finally:
            bar.close()
    summary["resumed_from_iteration"] = first
    summary["wall_time_s"] = time.perf_counter() - t_start
    summary["solve_time_s"] = result.wall_time_s
    if not np.isfinite(summary["air_mass_flow_rate"]):
        raise ValueError("the gas solution diverged (non-finite mass flow rate)")
    if not result.converged:
        logger.warning("gas steady state not converged after %d iterations (residual %.2e)",
                       model.iteration, result.residual)  # fmt: skip
    return model, summary


def steady_gas_checkpointed(
    case: Case,
    mesh: Mesh,
    out: Path | str,
    cache_dir: Path | None = None,
    max_iterations: int | None = None,
    progress: bool = False,
    resume: bool = False,
) -> tuple[GasModel, dict[str, Any]]:
    """The steady gas of ``case``: from the cache when there, else solved with checkpoints.

    The cache layout is that of :func:`aajet.study.gas_stage.steady_gas`; only a converged
    state is cached, and the gas checkpoints of ``out`` are deleted once it is (without a
    cache, or unconverged, they are kept).

    Returns
    -------
    (GasModel, dict)
        The model at the steady state and its summary (``from_cache`` tells which).
    """
    folder = Path(out) / GAS_CHECKPOINT_FOLDER
    if cache_dir is not None and gas_ready(case, Path(cache_dir)):
        if folder.is_dir():  # solved meanwhile (another run of the same gas): not needed
            shutil.rmtree(folder)
        return steady_gas(case, mesh, cache_dir, max_iterations, progress)
    model, summary = solve_gas_checkpointed(case, mesh, out, max_iterations, progress, resume)
    key = gas_cache_key(case)
    summary = dict(summary, from_cache=False, cache_key=key)
    if cache_dir is not None and not summary["converged"]:
        # an unconverged state is not reused by later runs and sweep cases (its key does not
        # know the iteration limit): it stays this run's, labelled in its summary
        logger.warning("the unconverged steady gas state is not cached")
    elif cache_dir is not None:
        manager = CheckpointManager(Path(cache_dir) / key, keep_last=1)
        manager.write(
            {"gas": model.get_state(), "summary": summary, "aajet_version": __version__},
            time=0.0, step=int(summary["iterations"]), case_name=case.name, fingerprint=key,
        )  # fmt: skip
        logger.info("steady gas state cached under %s", manager.directory)
        if folder.is_dir():
            shutil.rmtree(folder)
    return model, summary
