"""Least-squares cell gradients of the primitive variables, with neighbour minima and maxima.

∇φ_c = Σ_j g_cj (φ_j − φ_c), g_cj the stored weight vectors of :class:`~aajet.gas.stencil.Stencil`
(inverse-distance weighted least squares); boundary faces contribute their face values. The
same sweep records min/max of φ over the cell and its neighbours, which the limiter needs.
"""

from __future__ import annotations

import numba as nb
import numpy as np


@nb.njit(cache=True, parallel=True, error_model="numpy")
def lsq_gradients(
    w: np.ndarray,
    w_face: np.ndarray,
    cf_offsets: np.ndarray,
    cf_other: np.ndarray,
    lsq_weights: np.ndarray,
    grad: np.ndarray,
    w_min: np.ndarray,
    w_max: np.ndarray,
) -> None:
    """Fill ``grad`` (n, n_var, 3), ``w_min`` and ``w_max`` (n, n_var).

    Parameters
    ----------
    w : (n, n_var) cell values
    w_face : (n_boundary, n_var) boundary face values
    cf_offsets, cf_other, lsq_weights : stencil arrays
    """
    n = w.shape[0]
    nv = w.shape[1]
    for c in nb.prange(n):
        j0 = cf_offsets[c]
        j1 = cf_offsets[c + 1]
        # one variable at a time, accumulated in registers (array stores would force reloads:
        # the compiler cannot assume the arrays do not alias)
        for v in range(nv):
            wc = w[c, v]
            gx = 0.0
            gy = 0.0
            gz = 0.0
            lo = wc
            hi = wc
            for j in range(j0, j1):
                o = cf_other[j]
                val = w[o, v] if o >= 0 else w_face[-1 - o, v]
                dv = val - wc
                # ∇φ_c += g_cj (φ_j − φ_c)
                gx += lsq_weights[j, 0] * dv
                gy += lsq_weights[j, 1] * dv
                gz += lsq_weights[j, 2] * dv
                lo = min(lo, val)
                hi = max(hi, val)
            grad[c, v, 0] = gx
            grad[c, v, 1] = gy
            grad[c, v, 2] = gz
            w_min[c, v] = lo
            w_max[c, v] = hi


@nb.njit(cache=True, parallel=True, error_model="numpy")
def temperature_gradient(
    w: np.ndarray, grad: np.ndarray, gas_constant: float, out: np.ndarray
) -> None:
    """∇T = (∇p − R T ∇ρ)/(ρ R) per cell (n, 3) [K/m] from the primitive gradients."""
    for c in nb.prange(w.shape[0]):
        inv = 1.0 / (w[c, 0] * gas_constant)
        rt = w[c, 4] / w[c, 0]  # R T
        for j in range(3):
            out[c, j] = (grad[c, 4, j] - rt * grad[c, 0, j]) * inv
