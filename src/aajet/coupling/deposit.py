"""Particle → cell transfer of momentum and drag work with the interpolation weights.

With the same normalised weights w_ij that interpolate the gas to the particles
(docs/physics.md §2.6, Zhu et al. 2021 Eq. 8)::

    F_p,j = Σ_i w_ij F_i / ΔV_j          [N/m³]   momentum source (gas gets −F_p,j)
    q_j   = Σ_i w_ij (F_i · u_p,i) / ΔV_j [W/m³]  drag work (gas total energy gets −q_j)

Because Σ_j w_ij = 1 for every particle, Σ_j F_p,j ΔV_j = Σ_i F_i and Σ_j q_j ΔV_j =
Σ_i F_i · u_p,i to round-off: the exchange conserves momentum and energy.

The scatter runs serially over the particles' CSR entries: ~10⁴–10⁵ entries per call (a few
hundred particles × ~100 cells), cheaper than resolving write races between threads.
"""

from __future__ import annotations

import numba as nb
import numpy as np


@nb.njit(cache=True)
def _scatter(offsets, cells, weights, values, n_cells):
    n = offsets.shape[0] - 1
    m = values.shape[1]
    out = np.zeros((n_cells, m))
    for i in range(n):
        for k in range(offsets[i], offsets[i + 1]):
            w = weights[k]
            c = cells[k]
            for a in range(m):
                out[c, a] += w * values[i, a]  # Σ_i w_ij v_i
    return out


def scatter(
    offsets: np.ndarray, cells: np.ndarray, weights: np.ndarray, values: np.ndarray, n_cells: int
) -> np.ndarray:
    """Σ_i w_ij v_i per cell (no division by the volume).

    Parameters
    ----------
    offsets, cells, weights : CSR stencil
        Row offsets (n + 1,), cell indices (m,) and normalised weights (m,).
    values : (n,) or (n, k) float64
        Particle quantities v_i (any unit).
    n_cells : int
        Number of cells of the mesh.

    Returns
    -------
    (n_cells,) or (n_cells, k) float64
        Cell totals, in the unit of ``values``.
    """
    values = np.asarray(values, dtype=np.float64)
    if values.ndim not in (1, 2):
        raise ValueError(f"values must be (n,) or (n, k), got shape {values.shape}")
    scalar = values.ndim == 1
    out = _scatter(
        np.ascontiguousarray(offsets, dtype=np.int64),
        np.ascontiguousarray(cells, dtype=np.int64),
        np.ascontiguousarray(weights, dtype=np.float64),
        np.ascontiguousarray(values[:, None] if scalar else values),
        int(n_cells),
    )
    return out[:, 0] if scalar else out


def deposit(
    offsets: np.ndarray,
    cells: np.ndarray,
    weights: np.ndarray,
    values: np.ndarray,
    cell_volumes: np.ndarray,
) -> np.ndarray:
    """Σ_i w_ij v_i / ΔV_j: a particle quantity as a density per cell volume.

    Parameters
    ----------
    offsets, cells, weights : CSR stencil
        As in :func:`scatter`.
    values : (n,) or (n, k) float64
        Particle quantities v_i.
    cell_volumes : (n_cells,) float64
        ΔV_j [m³].

    Returns
    -------
    (n_cells,) or (n_cells, k) float64
        [unit of ``values``/m³].
    """
    volumes = np.abs(np.asarray(cell_volumes, dtype=np.float64))
    out = scatter(offsets, cells, weights, values, volumes.shape[0])
    return out / (volumes if out.ndim == 1 else volumes[:, None])  # / ΔV_j


def momentum_source(
    offsets: np.ndarray,
    cells: np.ndarray,
    weights: np.ndarray,
    forces: np.ndarray,
    cell_volumes: np.ndarray,
) -> np.ndarray:
    """F_p,j = Σ_i w_ij F_i / ΔV_j [N/m³], the particle force density per cell.

    Parameters
    ----------
    offsets, cells, weights : CSR stencil
        As in :func:`scatter`.
    forces : (n, 3) float64
        Fluid force on each particle F_i [N] (drag and the other coupling forces).
    cell_volumes : (n_cells,) float64
        ΔV_j [m³].

    Returns
    -------
    (n_cells, 3) float64
        F_p,j [N/m³]; the gas momentum equation receives −F_p,j (Newton's third law).
    """
    return deposit(offsets, cells, weights, np.asarray(forces).reshape(-1, 3), cell_volumes)


def drag_work_source(
    offsets: np.ndarray,
    cells: np.ndarray,
    weights: np.ndarray,
    forces: np.ndarray,
    particle_velocities: np.ndarray,
    cell_volumes: np.ndarray,
) -> np.ndarray:
    """q_j = Σ_i w_ij (F_i · u_p,i) / ΔV_j [W/m³], the power the gas spends on the particles.

    Parameters
    ----------
    offsets, cells, weights : CSR stencil
        As in :func:`scatter`.
    forces : (n, 3) float64
        Fluid force on each particle F_i [N].
    particle_velocities : (n, 3) float64
        u_p,i [m/s].
    cell_volumes : (n_cells,) float64
        ΔV_j [m³].

    Returns
    -------
    (n_cells,) float64
        q_j [W/m³]; the gas total-energy equation receives −q_j.
    """
    forces = np.asarray(forces, dtype=np.float64).reshape(-1, 3)
    u_p = np.asarray(particle_velocities, dtype=np.float64).reshape(-1, 3)
    power = np.einsum("ij,ij->i", forces, u_p)  # F_i · u_p,i [W]
    return deposit(offsets, cells, weights, power, cell_volumes)
