"""A cheap check after every coupled step: a blow-up is caught at the step it appears.

The full health check of a run (:func:`aajet.study.health.health_check`: particles inside
the mesh, contact overlaps) runs every few dozen steps; a numerical blow-up of the gas (a
time step past its stability limit, a diverging source) turns the state non-finite within a
step or two, and checking only every few dozen steps would let it spread and be found late,
far from its cause. :func:`blowup_check` scans the gas density and pressure and the particle
positions and velocities after every step (a few microseconds for the paper mesh, no
allocation) and stops the run at the first non-finite or non-positive value, naming the
quantity, the cell or particle and its position.
"""

from __future__ import annotations

import math
from typing import Any

import numba as nb
import numpy as np

from aajet.simulation import SimulationError


@nb.njit(cache=True)
def first_non_positive(values: np.ndarray) -> int:
    """Index of the first value that is not finite and > 0 (NaN included), or -1."""
    for i in range(values.shape[0]):
        v = values[i]
        if not (v > 0.0 and v < math.inf):
            return i
    return -1


@nb.njit(cache=True)
def first_non_finite_row(values: np.ndarray, n: int) -> int:
    """Index of the first of the ``n`` first rows with a non-finite entry, or -1."""
    for i in range(n):
        for j in range(values.shape[1]):
            if not math.isfinite(values[i, j]):
                return i
    return -1


def _point(x: np.ndarray) -> str:
    return "(" + ", ".join(f"{float(v):.6g}" for v in x) + ")"


def blowup_check(sim: Any) -> None:
    """Raise :class:`SimulationError` if the state of ``sim.model`` has blown up.

    Parameters
    ----------
    sim : aajet.simulation.Simulation
        Its ``model`` is a :class:`aajet.coupling.CoupledModel`, between two steps.

    Raises
    ------
    SimulationError
        Naming the quantity ("non-positive or non-finite gas density (nan)") and where
        ("cell 7 at (x, y, z) m", "particle id 12 at ...").
    """
    model = sim.model
    gas = model.gas
    for name in ("density", "pressure"):
        field = getattr(gas, name)
        c = first_non_positive(field)
        if c >= 0:
            where = f"cell {c} at {_point(gas.mesh.cell_centres[c])} m"
            raise SimulationError(
                f"non-positive or non-finite gas {name} ({float(field[c])!r})", where
            )
    particles = model.particles
    n = int(particles.n)
    if n == 0:
        return
    state = particles.state
    for name in ("position", "velocity"):
        i = first_non_finite_row(getattr(state, name), n)
        if i >= 0:
            raise SimulationError(
                f"non-finite particle {name}",
                f"particle id {int(state.ids[i])} at {_point(state.position[i])} m",
            )


def fixed_step_note(case: Any, gas: Any) -> str:
    """What to add to a gas failure when a fixed gas step above the gas stability limit is set.

    Parameters
    ----------
    case : aajet.config.Case
        The case (``run.gas_time_step``, ``coupling.gas_stepping``, ``gas.cfl``).
    gas : aajet.gas.GasModel
        The gas of the run; after a failure it holds the last good state, whose stability
        limit is given (it may differ from the limit at the start of the coupled run).

    Returns
    -------
    str
        The note, or ``""`` when the step is automatic, the gas quasi-steady, or the fixed step
        within the limit.
    """
    fixed = case.run.gas_time_step
    if fixed is None or case.coupling.gas_stepping != "time_accurate":
        return ""
    limit = float(gas.stable_time_step())
    if not fixed > limit:
        return ""
    return (f"run.gas_time_step = {fixed:.3g} s is fixed and above the gas stability limit "
            f"({limit:.3g} s at gas.cfl = {case.gas.cfl:g} in the last good state): use "
            '"auto" or a smaller step')  # fmt: skip
