"""Kernel interpolation of cell fields to the particles (Zhu et al. 2021 Eqs. 14 and 16).

For particle i with normalised weights w_ij (:mod:`aajet.coupling.weights`)::

    φ(x_p,i) = Σ_{j ∈ N_i} w_ij φ_j

for any cell field φ: gas velocity (Eq. 14; Ũ_r = U_g(x_p) − U_p is Eq. 16), density,
viscosity, pressure gradient, k, ε. A constant field is reproduced to round-off because
Σ_j w_ij = 1. Particles with an empty row (outside the mesh) get 0.
"""

from __future__ import annotations

import numba as nb
import numpy as np


@nb.njit(cache=True, parallel=True)
def _interpolate(offsets, cells, weights, field):
    n = offsets.shape[0] - 1
    m = field.shape[1]
    out = np.zeros((n, m))
    for i in nb.prange(n):
        for k in range(offsets[i], offsets[i + 1]):
            w = weights[k]
            c = cells[k]
            for a in range(m):
                out[i, a] += w * field[c, a]  # φ_i = Σ_j w_ij φ_j
    return out


def interpolate(
    offsets: np.ndarray, cells: np.ndarray, weights: np.ndarray, field: np.ndarray
) -> np.ndarray:
    """Kernel-weighted value of a cell field at each particle.

    Parameters
    ----------
    offsets : (n + 1,) int64
        CSR row offsets.
    cells : (m,) int64
        Cell indices of the rows.
    weights : (m,) float64
        Normalised weights w_ij.
    field : (n_cells,) or (n_cells, k) float64
        Cell values φ_j (any unit).

    Returns
    -------
    (n,) or (n, k) float64
        φ(x_p,i), in the unit of ``field``; the shape follows ``field``.
    """
    field = np.asarray(field, dtype=np.float64)
    scalar = field.ndim == 1
    if field.ndim not in (1, 2):
        raise ValueError(f"field must be (n_cells,) or (n_cells, k), got shape {field.shape}")
    data = np.ascontiguousarray(field[:, None] if scalar else field)
    out = _interpolate(
        np.ascontiguousarray(offsets, dtype=np.int64),
        np.ascontiguousarray(cells, dtype=np.int64),
        np.ascontiguousarray(weights, dtype=np.float64),
        data,
    )
    return out[:, 0] if scalar else out
