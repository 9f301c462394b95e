"""Uniform bins for the broad phase: a sorted particle grid and a static triangle grid.

*Particles* are few and the domain is long and thin (a 7 mm nozzle), so the particle grid is
not a dense array of cells: each particle gets the linear index of its bin
``key = cx + nx (cy + ny cz)``, the (key, index) pairs are sorted in place, and the particles
of a run of bins are found by binary search. Bins are at least 2 r_max + skin wide, so the
contacts of a particle lie in its own and the 26 adjacent bins; bins along x are contiguous in
the key, so 9 searches cover them.

*Triangles* never move, so they are binned once into a dense CSR grid: a triangle is listed in
every bin its bounding box, widened by ``margin`` (largest radius + skin), overlaps. The
triangles within ``margin`` of a point are then all listed in the point's own bin.
"""

from __future__ import annotations

import logging

import numba
import numpy as np

logger = logging.getLogger(__name__)

#: Bits of a packed sort key used for the particle index (n < 2**26).
INDEX_BITS = 26
INDEX_MASK = (1 << INDEX_BITS) - 1
#: Largest number of bins of the particle grid (keys < 2**36).
MAX_PARTICLE_BINS = 1 << 36
#: Largest number of bins of the triangle grid.
MAX_TRIANGLE_BINS = 1 << 22


def grid_shape(lower: np.ndarray, upper: np.ndarray, h: float, max_bins: int):
    """Bin size (≥ h) and bin counts covering [lower, upper] with at most ``max_bins`` bins."""
    extent = np.maximum(np.asarray(upper) - np.asarray(lower), 0.0)
    while True:
        dims = np.floor(extent / h).astype(np.int64) + 1
        if int(np.prod(dims)) <= max_bins:
            return h, dims
        h *= 1.25


@numba.njit(cache=True, inline="always")
def bin_index(x, origin, inv_h, dim):
    """Bin of coordinate x along one axis, clamped to [0, dim - 1]."""
    c = int(np.floor((x - origin) * inv_h))
    if c < 0:
        return 0
    if c >= dim:
        return dim - 1
    return c


@numba.njit(cache=True)
def sort_particles_by_bin(n, pos, origin, inv_h, dims, packed, sorted_key, sorted_idx):
    """Fill ``sorted_key``/``sorted_idx`` (first n entries) with bin keys in ascending order."""
    nx, ny, nz = dims[0], dims[1], dims[2]
    for i in range(n):
        cx = bin_index(pos[i, 0], origin[0], inv_h, nx)
        cy = bin_index(pos[i, 1], origin[1], inv_h, ny)
        cz = bin_index(pos[i, 2], origin[2], inv_h, nz)
        key = cx + nx * (cy + ny * cz)
        packed[i] = (key << INDEX_BITS) | i  # (key, index) in one int64
    buf = packed[:n]
    buf.sort()
    for m in range(n):
        sorted_key[m] = packed[m] >> INDEX_BITS
        sorted_idx[m] = packed[m] & INDEX_MASK


@numba.njit(cache=True, inline="always")
def lower_bound(keys, n, value):
    """First m < n with keys[m] >= value (n if none)."""
    lo, hi = 0, n
    while lo < hi:
        mid = (lo + hi) >> 1
        if keys[mid] < value:
            lo = mid + 1
        else:
            hi = mid
    return lo


@numba.njit(cache=True)
def _bin_triangles(tri, origin, inv_h, dims, margin, cell_start, cell_tris, fill):
    """Count (fill=False) or list (fill=True) triangles per bin of a dense grid."""
    nx, ny, nz = dims[0], dims[1], dims[2]
    for t in range(tri.shape[0]):
        lo = np.empty(3, np.int64)
        hi = np.empty(3, np.int64)
        for a in range(3):
            vmin = min(tri[t, 0, a], tri[t, 1, a], tri[t, 2, a]) - margin
            vmax = max(tri[t, 0, a], tri[t, 1, a], tri[t, 2, a]) + margin
            lo[a] = bin_index(vmin, origin[a], inv_h, dims[a])
            hi[a] = bin_index(vmax, origin[a], inv_h, dims[a])
        for cz in range(lo[2], hi[2] + 1):
            for cy in range(lo[1], hi[1] + 1):
                for cx in range(lo[0], hi[0] + 1):
                    c = cx + nx * (cy + ny * cz)
                    if fill:
                        cell_tris[cell_start[c]] = t
                        cell_start[c] += 1
                    else:
                        cell_start[c + 1] += 1
    return nx * ny * nz


class TriangleGrid:
    """Dense CSR bins of the triangles, for the particles' wall-candidate search.

    Parameters
    ----------
    triangles : (n_tri, 3, 3) float64
        Vertex coordinates [m].
    margin : float
        Largest particle radius plus skin [m]: every triangle within ``margin`` of a point is
        listed in that point's bin.

    Attributes
    ----------
    origin, upper : (3,) float64
        Corners of the gridded box (triangles' bounding box widened by ``margin``) [m].
    inv_h : float
        1 / bin size [1/m].
    dims : (3,) int64
        Bins along x, y, z.
    cell_start : (n_bins + 1,) int64; cell_tris : (k,) int32
        CSR lists of triangles per bin.
    """

    def __init__(self, triangles: np.ndarray, margin: float) -> None:
        self.margin = float(margin)
        tri = np.ascontiguousarray(triangles, dtype=np.float64)
        if tri.shape[0] == 0:
            self.origin = np.zeros(3)
            self.upper = np.zeros(3)
            self.inv_h = 1.0
            self.dims = np.ones(3, dtype=np.int64)
            self.cell_start = np.zeros(2, dtype=np.int64)
            self.cell_tris = np.zeros(0, dtype=np.int32)
            return
        pts = tri.reshape(-1, 3)
        self.origin = pts.min(axis=0) - self.margin
        self.upper = pts.max(axis=0) + self.margin
        h, self.dims = grid_shape(self.origin, self.upper, 2.0 * self.margin, MAX_TRIANGLE_BINS)
        self.inv_h = 1.0 / h
        n_bins = int(np.prod(self.dims))
        start = np.zeros(n_bins + 1, dtype=np.int64)
        _bin_triangles(tri, self.origin, self.inv_h, self.dims, self.margin, start, start, False)
        start = np.cumsum(start)
        cell_tris = np.zeros(int(start[-1]), dtype=np.int32)
        cursor = start[:-1].copy()
        _bin_triangles(
            tri, self.origin, self.inv_h, self.dims, self.margin, cursor, cell_tris, True
        )
        self.cell_start = start
        self.cell_tris = cell_tris
        logger.debug(
            "triangle grid %s bins of %.3g m, %d entries for %d triangles",
            tuple(self.dims), h, cell_tris.size, tri.shape[0],
        )  # fmt: skip
