"""Boundary conditions of the gas solver, registered by name.

Config value = registry key = module name: ``total_pressure_inlet``, ``pressure_outlet``,
``opening``, ``wall``, ``slip``. Each module holds a scalar njit ``apply`` that, from the
owner-cell primitive state and the patch data, writes

* the *ghost* state, the right state of the face's Riemann problem, and
* the *face* state, the boundary value used by gradients and viscous fluxes.

Walls and slip walls take their inviscid flux from the mirror of the reconstructed interior
state inside the face kernel (zero mass and energy flux exactly). The integer ``ID`` of each
module is what the kernels dispatch on; :func:`apply_boundary_conditions` is the dispatch.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from aajet.gas.boundary import opening, pressure_outlet, slip, total_pressure_inlet, wall

BOUNDARY_MODULES = {m.NAME: m for m in (slip, wall, total_pressure_inlet, pressure_outlet, opening)}
BOUNDARY_CONDITIONS: dict[str, int] = {name: m.ID for name, m in BOUNDARY_MODULES.items()}
#: number of per-face data values (patch parameters) of every condition
N_DATA = 4
SLIP_ID = slip.ID
WALL_ID = wall.ID


def boundary_id(name: str) -> int:
    """Integer id of a boundary condition; raises ValueError listing the known names."""
    try:
        return BOUNDARY_CONDITIONS[name]
    except KeyError:
        known = ", ".join(BOUNDARY_CONDITIONS)
        raise ValueError(f"unknown boundary condition {name!r}; known: {known}") from None


@nb.njit(cache=True, parallel=True, error_model="numpy")
def apply_boundary_conditions(
    w: np.ndarray,
    bc_id: np.ndarray,
    bc_data: np.ndarray,
    bface_cell: np.ndarray,
    normal: np.ndarray,
    n_internal: int,
    gamma: float,
    gas_constant: float,
    ghost: np.ndarray,
    face: np.ndarray,
) -> None:
    """Fill ``ghost`` and ``face`` (n_boundary, n_var) for every boundary face."""
    nb_ = bc_id.shape[0]
    for b in nb.prange(nb_):
        c = bface_cell[b]
        f = n_internal + b
        nx, ny, nz = normal[f, 0], normal[f, 1], normal[f, 2]
        i = bc_id[b]
        if i == slip.ID:
            slip.apply(w[c], nx, ny, nz, bc_data[b], gamma, gas_constant, ghost[b], face[b])
        elif i == wall.ID:
            wall.apply(w[c], nx, ny, nz, bc_data[b], gamma, gas_constant, ghost[b], face[b])
        elif i == total_pressure_inlet.ID:
            total_pressure_inlet.apply(
                w[c], nx, ny, nz, bc_data[b], gamma, gas_constant, ghost[b], face[b]
            )
        elif i == pressure_outlet.ID:
            pressure_outlet.apply(
                w[c], nx, ny, nz, bc_data[b], gamma, gas_constant, ghost[b], face[b]
            )
        else:
            opening.apply(w[c], nx, ny, nz, bc_data[b], gamma, gas_constant, ghost[b], face[b])


__all__ = ["BOUNDARY_CONDITIONS", "BOUNDARY_MODULES", "N_DATA", "boundary_id"]
