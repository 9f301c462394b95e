"""Gas void fraction: per cell (conservative, kernel-spread) and per particle (Eq. 17).

Per cell, with the normalised weights w_ij (docs/physics.md §2.6)::

    V_s,j = Σ_i w_ij V_p,i,        ε_j = max(1 − V_s,j / ΔV_j, ε_min)

so Σ_j (1 − ε_j) ΔV_j = Σ_i V_p,i exactly where no cell is clipped; ε_min = 0.4 (ASSUMED,
spec §2.6) keeps the gas equations well posed, and the clipped cells are counted.

Per particle, the corrected void fraction of Zhu et al. 2021 Eq. 17 over the same
neighbourhood, without kernel weighting (spec §2.1, item 5)::

    ε̃_i = 1 − Σ_{j ∈ N_i} V_s,j / Σ_{j ∈ N_i} ΔV_j

with V_s,j the solid volume of cell j. The spec's simple approximation is particle-centre
assignment: each particle's whole volume in its host cell (:func:`host_solid_volume`);
passing the kernel-spread field of :func:`kernel_solid_volume` is the smoother alternative.
Both include the particle's own volume. ε̃ is clipped at ε_min too.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from aajet.coupling.deposit import scatter

#: Default lower clip of the gas void fraction (docs/physics.md §2.6, ASSUMED).
MIN_VOID_FRACTION = 0.4


def particle_volume(diameter: np.ndarray | float) -> np.ndarray:
    """V_p = π d³ / 6 [m³] of spheres of diameter d [m]."""
    d = np.asarray(diameter, dtype=np.float64)
    return np.pi / 6.0 * d**3


def kernel_solid_volume(
    offsets: np.ndarray,
    cells: np.ndarray,
    weights: np.ndarray,
    particle_volumes: np.ndarray,
    n_cells: int,
) -> np.ndarray:
    """V_s,j = Σ_i w_ij V_p,i [m³]: particle volume spread with the kernel weights.

    Parameters
    ----------
    offsets, cells, weights : CSR stencil
        Row offsets (n + 1,), cells (m,) and normalised weights (m,).
    particle_volumes : (n,) float64
        V_p,i [m³].
    n_cells : int
        Number of cells.

    Returns
    -------
    (n_cells,) float64
    """
    return scatter(offsets, cells, weights, np.asarray(particle_volumes).reshape(-1), n_cells)


def host_solid_volume(host: np.ndarray, particle_volumes: np.ndarray, n_cells: int) -> np.ndarray:
    """V_s,j = Σ_{i: host_i = j} V_p,i [m³]: particle-centre assignment.

    Parameters
    ----------
    host : (n,) int
        Host cells; particles with −1 are ignored.
    particle_volumes : (n,) float64
        V_p,i [m³].
    n_cells : int
        Number of cells.
    """
    host = np.asarray(host, dtype=np.int64).reshape(-1)
    vol = np.broadcast_to(np.asarray(particle_volumes, dtype=np.float64), host.shape)
    inside = host >= 0
    return np.bincount(host[inside], weights=vol[inside], minlength=int(n_cells)).astype(np.float64)


def cell_void_fraction(
    solid_volume: np.ndarray,
    cell_volumes: np.ndarray,
    min_void_fraction: float = MIN_VOID_FRACTION,
) -> tuple[np.ndarray, int]:
    """ε_j = max(1 − V_s,j/ΔV_j, ε_min) per cell.

    Parameters
    ----------
    solid_volume : (n_cells,) float64
        V_s,j [m³] (e.g. :func:`kernel_solid_volume`).
    cell_volumes : (n_cells,) float64
        ΔV_j [m³].
    min_void_fraction : float
        ε_min [-].

    Returns
    -------
    eps : (n_cells,) float64
        Gas void fraction [-].
    n_clipped : int
        Number of cells where 1 − V_s,j/ΔV_j < ε_min.
    """
    raw = 1.0 - np.asarray(solid_volume) / np.abs(np.asarray(cell_volumes))  # 1 − V_s,j/ΔV_j
    clipped = raw < min_void_fraction
    return np.where(clipped, min_void_fraction, raw), int(np.count_nonzero(clipped))


@nb.njit(cache=True, parallel=True)
def _eq17(offsets, cells, solid_volume, cell_volumes):
    n = offsets.shape[0] - 1
    eps = np.ones(n)
    for i in nb.prange(n):
        vs = 0.0
        vc = 0.0
        for k in range(offsets[i], offsets[i + 1]):
            vs += solid_volume[cells[k]]
            vc += cell_volumes[cells[k]]
        if vc > 0.0:
            eps[i] = 1.0 - vs / vc  # ε̃ = 1 − Σ V_p / Σ ΔV_c  (Zhu et al. 2021 Eq. 17)
    return eps


def particle_void_fraction(
    offsets: np.ndarray,
    cells: np.ndarray,
    solid_volume: np.ndarray,
    cell_volumes: np.ndarray,
    min_void_fraction: float = MIN_VOID_FRACTION,
) -> tuple[np.ndarray, int]:
    """Corrected void fraction ε̃_i over each neighbourhood (Zhu et al. 2021 Eq. 17).

    Parameters
    ----------
    offsets, cells : CSR neighbourhoods
        Row offsets (n + 1,) and cells (m,) of N_i.
    solid_volume : (n_cells,) float64
        Solid volume per cell V_s,j [m³] (:func:`host_solid_volume` or
        :func:`kernel_solid_volume`).
    cell_volumes : (n_cells,) float64
        ΔV_j [m³].
    min_void_fraction : float
        ε_min [-].

    Returns
    -------
    eps : (n,) float64
        ε̃_i [-]; 1 for empty rows.
    n_clipped : int
        Number of particles where ε̃_i < ε_min before clipping.
    """
    raw = _eq17(
        np.ascontiguousarray(offsets, dtype=np.int64),
        np.ascontiguousarray(cells, dtype=np.int64),
        np.ascontiguousarray(solid_volume, dtype=np.float64),
        np.ascontiguousarray(np.abs(cell_volumes), dtype=np.float64),
    )
    clipped = raw < min_void_fraction
    return np.where(clipped, min_void_fraction, raw), int(np.count_nonzero(clipped))
