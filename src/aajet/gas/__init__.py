"""Compressible gas solver: volume-averaged Navier–Stokes with k–ε (docs/physics.md §1.4).

Public API
----------
GasModel : the solver (state, ``step``, ``stable_time_step``, ``solve_steady``, fields).
GasParams : its frozen parameters (SI); ``GasParams.from_config(case)``.
SteadyResult, SteadyProgress : what ``solve_steady`` returns and reports.
"""

import os

# Numba's OpenMP threading layer spins at barriers by default; on a machine shared with other
# processes (CI runners, laptops) a spinning worker steals the core the kernel needs and a
# 1-ms kernel takes a scheduler time slice. Passive waiting costs ~µs per launch when idle.
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

from aajet.gas.model import GasModel  # noqa: E402
from aajet.gas.params import GasParams  # noqa: E402
from aajet.gas.steady import SteadyProgress, SteadyResult  # noqa: E402

__all__ = ["GasModel", "GasParams", "SteadyProgress", "SteadyResult"]
