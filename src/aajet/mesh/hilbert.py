"""3-D Hilbert space-filling curve: index ↔ integer coordinates, and curve order of points.

Algorithm of J. Skilling, "Programming the Hilbert curve", AIP Conf. Proc. 707 (2004) 381–387:
the coordinates (b bits each) are transformed in place to the "transpose" of the Hilbert index
(``AxestoTranspose``), whose bits, interleaved from the most significant bit of axis 0 down,
form the index H ∈ [0, 2^{3b}). ``TransposetoAxes`` is the inverse. Consecutive indices are
unit steps along one axis (the curve is continuous), and points close on the curve are close in
space, which is what cell renumbering (:mod:`aajet.mesh.renumber`) uses.
"""

from __future__ import annotations

import numba as nb
import numpy as np

#: Largest number of bits per axis (3·21 = 63 bits fit a signed 64-bit index).
MAX_BITS = 21


@nb.njit(cache=True)
def _axes_to_transpose(x, bits):
    """Skilling's AxestoTranspose on the (3,) int64 array x, in place."""
    n = 3
    m = np.int64(1) << (bits - 1)
    q = m
    while q > 1:  # inverse undo
        p = q - 1
        for i in range(n):
            if x[i] & q:
                x[0] ^= p  # invert
            else:
                t = (x[0] ^ x[i]) & p  # exchange
                x[0] ^= t
                x[i] ^= t
        q >>= 1
    for i in range(1, n):  # Gray encode
        x[i] ^= x[i - 1]
    t = np.int64(0)
    q = m
    while q > 1:
        if x[n - 1] & q:
            t ^= q - 1
        q >>= 1
    for i in range(n):
        x[i] ^= t


@nb.njit(cache=True)
def _transpose_to_axes(x, bits):
    """Skilling's TransposetoAxes on the (3,) int64 array x, in place."""
    n = 3
    top = np.int64(2) << (bits - 1)
    t = x[n - 1] >> 1  # Gray decode by H ^ (H/2)
    for i in range(n - 1, 0, -1):
        x[i] ^= x[i - 1]
    x[0] ^= t
    q = np.int64(2)
    while q != top:  # undo excess work
        p = q - 1
        for i in range(n - 1, -1, -1):
            if x[i] & q:
                x[0] ^= p
            else:
                t = (x[0] ^ x[i]) & p
                x[0] ^= t
                x[i] ^= t
        q <<= 1


@nb.njit(cache=True, parallel=True)
def _index(coords, bits):
    n = coords.shape[0]
    out = np.empty(n, dtype=np.int64)
    for k in nb.prange(n):
        x = coords[k].copy()
        _axes_to_transpose(x, bits)
        h = np.int64(0)
        for j in range(bits - 1, -1, -1):  # interleave the transpose, MSB of axis 0 first
            for i in range(3):
                h = (h << 1) | ((x[i] >> j) & 1)
        out[k] = h
    return out


@nb.njit(cache=True, parallel=True)
def _coords(index, bits):
    n = index.shape[0]
    out = np.zeros((n, 3), dtype=np.int64)
    for k in nb.prange(n):
        x = np.zeros(3, dtype=np.int64)
        h = index[k]
        bit = 3 * bits - 1
        for j in range(bits - 1, -1, -1):
            for i in range(3):
                x[i] |= ((h >> bit) & 1) << j
                bit -= 1
        _transpose_to_axes(x, bits)
        out[k] = x
    return out


def _check_bits(bits: int) -> int:
    bits = int(bits)
    if not 1 <= bits <= MAX_BITS:
        raise ValueError(f"bits must be in 1..{MAX_BITS}, got {bits}")
    return bits


def hilbert_index(coords: np.ndarray, bits: int) -> np.ndarray:
    """Hilbert index of integer grid coordinates.

    Parameters
    ----------
    coords : (n, 3) int array
        Coordinates in [0, 2^bits).
    bits : int
        Bits per axis, 1 … :data:`MAX_BITS`.

    Returns
    -------
    (n,) int64
        Position along the curve, in [0, 2^{3·bits}).
    """
    bits = _check_bits(bits)
    c = np.ascontiguousarray(coords, dtype=np.int64).reshape(-1, 3)
    if c.size and (c.min() < 0 or c.max() >= (1 << bits)):
        raise ValueError(f"coordinates must lie in [0, 2^{bits})")
    return _index(c, bits)


def hilbert_coordinates(index: np.ndarray, bits: int) -> np.ndarray:
    """Integer grid coordinates (n, 3) of Hilbert indices (inverse of :func:`hilbert_index`)."""
    bits = _check_bits(bits)
    h = np.ascontiguousarray(index, dtype=np.int64).ravel()
    if h.size and (h.min() < 0 or h.max() >= (1 << (3 * bits))):
        raise ValueError(f"indices must lie in [0, 2^{3 * bits})")
    return _coords(h, bits)


def hilbert_index_of_points(points: np.ndarray, bits: int = 16) -> np.ndarray:
    """Hilbert index of real points on a 2^bits grid over their bounding cube.

    The cube has the bounding box's lower corner and its largest extent as edge, so the
    scaling is the same on all axes.

    Parameters
    ----------
    points : (n, 3) float64
        Positions [m].
    bits : int
        Resolution of the grid per axis.

    Returns
    -------
    (n,) int64
    """
    bits = _check_bits(bits)
    p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    if p.shape[0] == 0:
        return np.zeros(0, dtype=np.int64)
    lower = p.min(axis=0)
    edge = float((p.max(axis=0) - lower).max()) or 1.0
    cells = 1 << bits
    ijk = np.floor((p - lower) / edge * cells).astype(np.int64)
    return _index(np.clip(ijk, 0, cells - 1), bits)


def hilbert_order(points: np.ndarray, bits: int = 16) -> np.ndarray:
    """Permutation that sorts points along the Hilbert curve (stable for ties), (n,) int64."""
    return np.argsort(hilbert_index_of_points(points, bits), kind="stable").astype(np.int64)
