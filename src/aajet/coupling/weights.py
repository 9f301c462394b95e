"""Shepard-normalised kernel weights w_ij of each particle's neighbourhood, in CSR layout.

For particle i with support radius H_i and neighbourhood N_i (docs/physics.md §2.1, §2.6;
Zhu et al. 2021 Eq. 14)::

    w_ij = W(|x_p,i − r_j|; H_i) ΔV_j / Σ_{k ∈ N_i} W(|x_p,i − r_k|; H_i) ΔV_k,   Σ_j w_ij = 1

The same w_ij interpolate cell fields to the particle (:mod:`aajet.coupling.interpolate`) and
spread particle quantities to the cells (:mod:`aajet.coupling.deposit`,
:mod:`aajet.coupling.void_fraction`), which makes the exchange conservative. Because the sum
is normalised the kernel constant α cancels. Where Σ W ΔV = 0 (a support so small that only
cells at r = H are in it) the weights fall back to ΔV_j / Σ ΔV_k. The host-cell kernel gives
w = 1 on its one-cell rows (:func:`~aajet.coupling.kernels.host_cell.host_cell_stencil`).
"""

from __future__ import annotations

import numba as nb
import numpy as np

from aajet.coupling.kernels import HOST_CELL, kernel_value
from aajet.coupling.neighbourhood import Neighbourhood


@nb.njit(cache=True, parallel=True)
def _weights(offsets, cells, distances, radius, cell_volumes, kid, kappa):
    n = offsets.shape[0] - 1
    w = np.empty(cells.shape[0])
    for i in nb.prange(n):
        s, e = offsets[i], offsets[i + 1]
        total = 0.0
        for k in range(s, e):
            v = kernel_value(kid, distances[k], radius[i], 3, kappa) * cell_volumes[cells[k]]
            w[k] = v  # W_ij ΔV_j
            total += v
        if total > 0.0:
            for k in range(s, e):
                w[k] /= total  # w_ij = W_ij ΔV_j / Σ_k W_ik ΔV_k
        elif e > s:
            vol = 0.0
            for k in range(s, e):
                vol += cell_volumes[cells[k]]
            for k in range(s, e):
                w[k] = cell_volumes[cells[k]] / vol  # fallback: ΔV_j / Σ_k ΔV_k
    return w


def kernel_weights(
    offsets: np.ndarray,
    cells: np.ndarray,
    distances: np.ndarray,
    radius: np.ndarray,
    cell_volumes: np.ndarray,
    kernel: int,
    kappa: float = 3.0,
) -> np.ndarray:
    """Normalised weights w_ij of CSR neighbourhoods.

    Parameters
    ----------
    offsets : (n + 1,) int64
        CSR row offsets; row i is ``cells[offsets[i]:offsets[i + 1]]``.
    cells : (m,) int64
        Cell indices.
    distances : (m,) float64
        |x_p,i − r_j| [m], aligned with ``cells``.
    radius : (n,) float64
        Support radius H_i [m].
    cell_volumes : (n_cells,) float64
        ΔV_j [m³].
    kernel : int
        Kernel id (:func:`aajet.coupling.kernels.kernel_id`).
    kappa : float
        Support factor κ (Gaussian: h = H/κ).

    Returns
    -------
    (m,) float64
        w_ij, summing to 1 over every non-empty row.

    Raises
    ------
    ValueError
        For the host-cell kernel on rows with more than one cell.
    """
    offsets = np.ascontiguousarray(offsets, dtype=np.int64)
    cells = np.ascontiguousarray(cells, dtype=np.int64)
    if kernel == HOST_CELL:
        if np.any(np.diff(offsets) > 1):
            raise ValueError("the host_cell kernel needs one-cell rows (host_cell_stencil)")
        return np.ones(cells.shape[0])
    return _weights(
        offsets,
        cells,
        np.ascontiguousarray(distances, dtype=np.float64),
        np.ascontiguousarray(radius, dtype=np.float64),
        np.ascontiguousarray(np.abs(cell_volumes), dtype=np.float64),
        int(kernel),
        float(kappa),
    )


def neighbourhood_weights(
    neighbourhood: Neighbourhood, cell_volumes: np.ndarray, kernel: int, kappa: float = 3.0
) -> np.ndarray:
    """:func:`kernel_weights` of a :class:`~aajet.coupling.neighbourhood.Neighbourhood`."""
    return kernel_weights(
        neighbourhood.offsets,
        neighbourhood.cells,
        neighbourhood.distances,
        neighbourhood.radius,
        cell_volumes,
        kernel,
        kappa,
    )
