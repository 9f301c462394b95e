"""Per-boundary-face tables of the boundary conditions: condition id, patch data, patch index.

Patch data (:data:`~aajet.gas.boundary.N_DATA` values per face) by condition:
``total_pressure_inlet`` (p₀, T₀, I, ℓ); ``pressure_outlet`` and ``opening``
(p_amb, T_amb, k_amb, ε_amb); ``wall`` (1 for no-slip, 0 for an inviscid run); ``slip`` unused.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aajet.gas.boundary import N_DATA, boundary_id
from aajet.gas.params import GasParams
from aajet.mesh.core import Mesh


@dataclass(frozen=True, eq=False)
class BoundaryTables:
    """Boundary-face arrays (index b = face − n_internal).

    Attributes
    ----------
    bc_id : (n_boundary,) int64
    bc_data : (n_boundary, N_DATA) float64
    bface_patch : (n_boundary,) int64 index into ``mesh.patches``
    conditions : dict patch name → condition name
    """

    bc_id: np.ndarray
    bc_data: np.ndarray
    bface_patch: np.ndarray
    conditions: dict[str, str]


def boundary_tables(mesh: Mesh, params: GasParams) -> BoundaryTables:
    """Tables of every boundary face of ``mesh`` under ``params`` (see module docstring)."""
    ni = mesh.n_internal_faces
    nb = mesh.n_faces - ni
    bc_id = np.zeros(nb, dtype=np.int64)
    bc_data = np.zeros((nb, N_DATA))
    bface_patch = np.zeros(nb, dtype=np.int64)
    conditions: dict[str, str] = {}
    p = params
    for i, patch in enumerate(mesh.patches):
        name = p.boundary_condition_of(patch.name, patch.type)
        conditions[patch.name] = name
        s = slice(patch.start - ni, patch.start - ni + patch.size)
        bc_id[s] = boundary_id(name)
        bface_patch[s] = i
        if name == "total_pressure_inlet":
            bc_data[s] = (
                p.inlet_total_pressure, p.total_temperature,
                p.inlet_turbulence_intensity, p.inlet_length_scale,
            )  # fmt: skip
        elif name in ("pressure_outlet", "opening"):
            bc_data[s] = (
                p.ambient_pressure, p.ambient_temperature,
                p.ambient_turbulence_kinetic_energy, p.ambient_dissipation_rate,
            )  # fmt: skip
        elif name == "wall":
            bc_data[s, 0] = 1.0 if p.viscous else 0.0
    return BoundaryTables(bc_id, bc_data, bface_patch, conditions)
