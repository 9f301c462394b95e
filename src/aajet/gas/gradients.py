"""Least-squares cell gradients of the primitive variables, with neighbour minima and maxima.

∇φ_c = Σ_j g_cj (φ_j − φ_c), g_cj the stored weight vectors of :class:`~aajet.gas.stencil.Stencil`
(inverse-distance weighted least squares); boundary faces contribute their face values. The
same sweep records min/max of φ over the cell and its neighbours, which the limiter needs.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from aajet.gas.limiters import cell_limiter
from aajet.gas.turbulence.k_epsilon import cell_eddy_viscosity


@nb.njit(cache=True, error_model="numpy", inline="always")
def _cell_gradient(
    w: np.ndarray, w_face: np.ndarray, cf_other: np.ndarray, lsq_weights: np.ndarray, c: int,
    v: int, j0: int, j1: int,
) -> tuple[float, float, float, float, float]:  # fmt: skip
    """(∂φ/∂x, ∂φ/∂y, ∂φ/∂z, min φ, max φ) of variable ``v`` over cell ``c`` and its
    neighbours, accumulated in registers (array stores would force reloads: the compiler
    cannot assume the arrays do not alias)."""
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
    return gx, gy, gz, lo, hi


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
        for v in range(nv):
            gx, gy, gz, lo, hi = _cell_gradient(w, w_face, cf_other, lsq_weights, c, v, j0, j1)
            grad[c, v, 0] = gx
            grad[c, v, 1] = gy
            grad[c, v, 2] = gz
            w_min[c, v] = lo
            w_max[c, v] = hi


@nb.njit(cache=True, parallel=True, error_model="numpy")
def cell_gradients(
    w: np.ndarray,
    w_face: np.ndarray,
    cf_offsets: np.ndarray,
    cf_other: np.ndarray,
    lsq_weights: np.ndarray,
    r_cf: np.ndarray,
    eps2_scale: np.ndarray,
    w_range2: np.ndarray,
    limit: bool,
    turbulent: bool,
    realisability: bool,
    viscous: bool,
    gas_constant: float,
    grad: np.ndarray,
    w_min: np.ndarray,
    w_max: np.ndarray,
    psi: np.ndarray,
    mu_t: np.ndarray,
    grad_t: np.ndarray,
) -> None:
    """Everything the face fluxes need per cell, in one sweep over the cells.

    The same numbers as :func:`lsq_gradients`, then (``limit``)
    :func:`aajet.gas.limiters.limiter_venkatakrishnan` into ``psi``, (``turbulent``)
    :func:`aajet.gas.turbulence.k_epsilon.eddy_viscosity` into ``mu_t`` and (``viscous``)
    :func:`temperature_gradient` into ``grad_t``, without storing and re-reading the cell's
    gradients in between (one pass over memory and one parallel launch instead of four).
    """
    n = w.shape[0]
    nv = w.shape[1]
    for c in nb.prange(n):
        j0 = cf_offsets[c]
        j1 = cf_offsets[c + 1]
        for v in range(nv):
            gx, gy, gz, lo, hi = _cell_gradient(w, w_face, cf_other, lsq_weights, c, v, j0, j1)
            grad[c, v, 0] = gx
            grad[c, v, 1] = gy
            grad[c, v, 2] = gz
            w_min[c, v] = lo
            w_max[c, v] = hi
            if limit:
                psi[c, v] = cell_limiter(
                    gx, gy, gz, hi - w[c, v], lo - w[c, v], eps2_scale[c] * w_range2[v], r_cf,
                    j0, j1,
                )  # fmt: skip
        if turbulent:
            mu_t[c] = cell_eddy_viscosity(w[c, 0], w[c, 5], w[c, 6], grad[c], realisability)
        if viscous:
            _cell_temperature_gradient(w, grad, c, gas_constant, grad_t)


@nb.njit(cache=True, error_model="numpy", inline="always")
def _cell_temperature_gradient(
    w: np.ndarray, grad: np.ndarray, c: int, gas_constant: float, out: np.ndarray
) -> None:  # fmt: skip
    """∇T = (∇p − R T ∇ρ)/(ρ R) of cell ``c`` into out[c] [K/m]."""
    inv = 1.0 / (w[c, 0] * gas_constant)
    rt = w[c, 4] / w[c, 0]  # R T
    for j in range(3):
        out[c, j] = (grad[c, 4, j] - rt * grad[c, 0, j]) * inv


@nb.njit(cache=True, parallel=True, error_model="numpy")
def temperature_gradient(
    w: np.ndarray, grad: np.ndarray, gas_constant: float, out: np.ndarray
) -> None:
    """∇T = (∇p − R T ∇ρ)/(ρ R) per cell (n, 3) [K/m] from the primitive gradients."""
    for c in nb.prange(w.shape[0]):
        _cell_temperature_gradient(w, grad, c, gas_constant, out)


@nb.njit(cache=True, parallel=True, error_model="numpy")
def gauss_gradient(
    face_values: np.ndarray,
    area: np.ndarray,
    normal: np.ndarray,
    cf_offsets: np.ndarray,
    cf_faces: np.ndarray,
    cf_sign: np.ndarray,
    volume: np.ndarray,
    out: np.ndarray,
) -> None:
    """Green–Gauss gradient ∇φ_c = (1/V_c) Σ_f s_cf φ_f A_f n_f (n_cells, 3) from one value
    per face, gathered per cell over the cell → faces CSR (s_cf = +1 when c owns f)."""
    for c in nb.prange(volume.shape[0]):
        gx = 0.0
        gy = 0.0
        gz = 0.0
        for j in range(cf_offsets[c], cf_offsets[c + 1]):
            f = cf_faces[j]
            sa = cf_sign[j] * face_values[f] * area[f]
            gx += sa * normal[f, 0]
            gy += sa * normal[f, 1]
            gz += sa * normal[f, 2]
        inv = 1.0 / volume[c]
        out[c, 0] = gx * inv
        out[c, 1] = gy * inv
        out[c, 2] = gz * inv
