"""Small allocation-free reductions used inside the time loop (RMS residuals, patch sums)."""

from __future__ import annotations

import math

import numba as nb
import numpy as np


@nb.njit(cache=True, error_model="numpy")
def rms_columns(a: np.ndarray, out: np.ndarray) -> None:
    """out[v] = √(mean_c a[c, v]²)."""
    n, nv = a.shape
    for v in range(nv):
        out[v] = 0.0
    for c in range(n):
        for v in range(nv):
            out[v] += a[c, v] * a[c, v]
    for v in range(nv):
        out[v] = math.sqrt(out[v] / max(n, 1))


@nb.njit(cache=True, error_model="numpy")
def patch_sums(flux: np.ndarray, n_internal: int, bface_patch: np.ndarray, out: np.ndarray) -> None:
    """out[p, v] = Σ over boundary faces b of patch p of flux[n_internal + b, v]."""
    out[:, :] = 0.0
    nv = flux.shape[1]
    for b in range(bface_patch.shape[0]):
        p = bface_patch[b]
        for v in range(nv):
            out[p, v] += flux[n_internal + b, v]


@nb.njit(cache=True, error_model="numpy")
def column_ranges(w: np.ndarray, out: np.ndarray) -> None:
    """out[v] = (max_c w[c, v] − min_c w[c, v])²."""
    n, nv = w.shape
    for v in range(nv):
        lo = w[0, v]
        hi = w[0, v]
        for c in range(1, n):
            x = w[c, v]
            if x < lo:
                lo = x
            elif x > hi:
                hi = x
        out[v] = (hi - lo) ** 2
