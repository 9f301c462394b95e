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


@nb.njit(cache=True, parallel=True, error_model="numpy")
def column_ranges(w: np.ndarray, out: np.ndarray) -> None:
    """out[v] = (max_c w[c, v] − min_c w[c, v])².

    Parallel over fixed blocks of rows (min and max per block, then over the blocks), so the
    result does not depend on the number of threads.
    """
    n, nv = w.shape
    block = 4096
    n_blocks = max((n + block - 1) // block, 1)
    lo = np.empty((n_blocks, nv))
    hi = np.empty((n_blocks, nv))
    for b in nb.prange(n_blocks):
        c0 = b * block
        c1 = min(c0 + block, n)
        for v in range(nv):
            a = w[c0, v]
            z = a
            for c in range(c0 + 1, c1):
                x = w[c, v]
                a = min(a, x)
                z = max(z, x)
            lo[b, v] = a
            hi[b, v] = z
    for v in range(nv):
        a = lo[0, v]
        z = hi[0, v]
        for b in range(1, n_blocks):
            a = min(a, lo[b, v])
            z = max(z, hi[b, v])
        out[v] = (z - a) ** 2
