"""A new run that starts from the final state of another run (``aajet run CASE --from RUN_DIR``).

The gas and the particles of the newest valid checkpoint of ``RUN_DIR`` (``checkpoints/``; a
completed run writes one at its end time) become the initial state of a new run of ``CASE`` at
t = 0: for example a developed jet whose abrasive mass flow rate is then changed, which saves
the start-up transient (the first particles need ≈ 0.14 ms to reach the exit, docs/physics.md
§7). What is carried over and what starts afresh:

* carried: the gas state (conserved variables, void fraction, particle sources), every particle
  (position, velocity, spin, diameter, id, contact history) and the coupling's per-particle
  state (fluid force, the void-fraction history, turbulent-dispersion state);
* afresh, from the new case: the clock (t = 0), the injector (its mass flow rate and random
  generator), the plane recorders and the removal records (the statistics of the new run count
  only its own crossings), the output schedules. The carried particles count as injected at
  t = 0, so that injected = in the domain + exited still holds.

The two cases must share the mesh and the gas settings (their :func:`aajet.config.identity.
gas_state_key`): the carried gas is a solution of those settings, and the steady-gas summary of
the source run (air mass flow rate, exit Mach number) is reused for the new run's statistics.
Particle, coupling, run and output settings may differ.
"""

from __future__ import annotations

import json
import logging
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from aajet.config import Case
from aajet.config.identity import gas_state_key
from aajet.config.loader import case_from_dict
from aajet.io.checkpoint import CheckpointError
from aajet.study.checkpointing import CHECKPOINT_FOLDER, checkpoint_manager

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class InitialState:
    """The final state of another run, read from its newest valid checkpoint.

    Attributes
    ----------
    run_dir : Path
        The source run folder.
    checkpoint : Path
        The checkpoint read.
    time : float
        Simulated time of the checkpoint in the source run [s].
    source_case : str
        ``case.name`` of the source run.
    data : dict
        The run state (:func:`aajet.study.checkpointing.capture_state`).
    gas_info : dict
        The source run's steady-gas summary.
    """

    run_dir: Path
    checkpoint: Path
    time: float
    source_case: str
    data: dict[str, Any]
    gas_info: dict[str, Any]


def _differing_gas_keys(source: Case, case: Case) -> list[str]:
    from aajet.study.comparison import differing_settings

    return [k for k in differing_settings([source, case]) if k.split(".")[0] in ("mesh", "gas")]


def read_initial_state(run_dir: str | Path, case: Case) -> InitialState:
    """The final state of the run in ``run_dir``, checked against the new ``case``.

    Parameters
    ----------
    run_dir : path
        A run folder of ``aajet run`` (with ``checkpoints/``).
    case : Case
        The case of the new run.

    Returns
    -------
    InitialState

    Raises
    ------
    CheckpointError
        No valid checkpoint in ``run_dir``, or the source run has other mesh or gas settings
        (the message names the differing keys).
    """
    run_dir = Path(run_dir)
    need = "--from needs the folder of an `aajet run` whose checkpoints were kept"
    if not run_dir.is_dir():
        what = "not a folder" if run_dir.exists() else "no such folder"
        raise CheckpointError(f"{run_dir}: {what} ({need})")
    folder = run_dir / CHECKPOINT_FOLDER
    # a manager only over an existing folder: it would create one in the source run
    manager = checkpoint_manager(run_dir, keep_last=1) if folder.is_dir() else None
    path = manager.latest_valid() if manager is not None else None
    if manager is None or path is None:
        raise CheckpointError(f"{run_dir}: no valid checkpoint in {folder} to start from ({need})")
    data = manager.read(path)
    source = case_from_dict(tomllib.loads(str(data["case_toml"])))
    if gas_state_key(source) != gas_state_key(case):
        keys = _differing_gas_keys(source, case)
        raise CheckpointError(
            f"{run_dir} ran other mesh or gas settings than this case"
            + (f" ({', '.join(keys)} differ)" if keys else "")
            + "; --from needs the same [mesh] and [gas] (particle, coupling, run and output "
            "settings may differ)"
        )
    time = float(data["clock"]["time"])
    logger.info("starting from %s (%s at t = %.6e s)", path, source.case.name, time)
    return InitialState(run_dir, path, time, source.case.name, data,
                        json.loads(str(data["gas_info"])))  # fmt: skip


def apply_initial_state(model: Any, state: InitialState) -> int:
    """Load the gas and particles of ``state`` into a freshly built ``model`` at t = 0.

    Parameters
    ----------
    model : CoupledModel
        Built from the new case on the same mesh, with its plane recorders added.
    state : InitialState

    Returns
    -------
    int
        The number of particles carried over.
    """
    data = state.data
    gas = dict(data["gas"], time=0.0)
    model.gas.set_state(gas)
    model.gas.evaluate_residual()  # fluxes and gradients of the loaded state (diagnostics)
    for name, value in data.get("gas_lagged", {}).items():
        target = getattr(model.gas, name, None)
        if isinstance(target, np.ndarray) and target.shape == np.shape(value):
            target[...] = value
    p = model.particles
    source = data["particles"]
    fresh = p.state_dict()  # the new case's injectors, empty recorders
    carried = int(len(source["particles"]["ids"]))
    particles = dict(source, time=0.0, step_count=0, n_injected=carried, n_removed=0,
                     injectors=fresh["injectors"], removed=fresh["removed"],
                     planes=fresh["planes"])  # fmt: skip
    p.load_state_dict(particles)
    coupling = dict(data["coupling"], time=0.0, n_steps=0,
                    rng_state=model.state_dict()["rng_state"])  # fmt: skip
    model.load_state_dict(coupling)
    logger.info("%d particles and the gas carried over from %s", carried, state.run_dir)
    return carried
