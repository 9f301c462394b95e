"""Radius search: the cells whose centres lie within a distance R of each point.

This is the neighbourhood N_i of the semi-resolved coupling (docs/physics.md §2.1, §2.5):
all cells j with |x_p − r_j| ≤ R, R = κd. Cell centres are binned once into a uniform grid of
cubic bins (:class:`CellCentreGrid`); a query scans the bins overlapping the cube [x − R, x + R]
and keeps the centres with |x − r_j|² ≤ R². Two Numba passes (count, then fill) build the CSR
result without Python lists; each row is sorted ascending.
"""

from __future__ import annotations

import weakref

import numba as nb
import numpy as np

from aajet.mesh.core import Mesh

#: Below this many points the query runs on one thread (a parallel launch costs more).
SERIAL_BELOW = 256


@nb.njit(cache=True)
def _scan(x, r, centres, lower, bin_size, shape, bin_offsets, bin_cells, out, start):
    """Number of cells within r of x; with a non-empty ``out`` also write them from ``start``."""
    lo = np.empty(3, dtype=np.int64)
    hi = np.empty(3, dtype=np.int64)
    for a in range(3):
        # a small margin keeps centres at exactly r inside the scanned bins despite rounding
        lo[a] = max(int(np.floor((x[a] - r - lower[a]) / bin_size - 1e-9)), 0)
        hi[a] = min(int(np.floor((x[a] + r - lower[a]) / bin_size + 1e-9)), shape[a] - 1)
        if lo[a] > hi[a]:
            return 0
    r2 = r * r
    write = out.shape[0] > 0
    count = 0
    for i in range(lo[0], hi[0] + 1):
        for j in range(lo[1], hi[1] + 1):
            base = (i * shape[1] + j) * shape[2]
            for k in range(lo[2], hi[2] + 1):
                b = base + k
                for s in range(bin_offsets[b], bin_offsets[b + 1]):
                    c = bin_cells[s]
                    dx = x[0] - centres[c, 0]
                    dy = x[1] - centres[c, 1]
                    dz = x[2] - centres[c, 2]
                    # |x − r_c|² ≤ R²
                    if dx * dx + dy * dy + dz * dz <= r2:
                        if write:
                            out[start + count] = c
                        count += 1
    return count


@nb.njit(cache=True, parallel=True)
def _query(points, radii, centres, lower, bin_size, shape, bin_offsets, bin_cells):
    n = points.shape[0]
    counts = np.zeros(n, dtype=np.int64)
    empty = np.empty(0, dtype=np.int64)
    for i in nb.prange(n):
        counts[i] = _scan(
            points[i], radii[i], centres, lower, bin_size, shape, bin_offsets, bin_cells, empty, 0
        )
    offsets = np.zeros(n + 1, dtype=np.int64)
    for i in range(n):
        offsets[i + 1] = offsets[i] + counts[i]
    cells = np.empty(offsets[n], dtype=np.int64)
    for i in nb.prange(n):
        s = offsets[i]
        _scan(
            points[i], radii[i], centres, lower, bin_size, shape, bin_offsets, bin_cells, cells, s
        )
        cells[s : offsets[i + 1]] = np.sort(cells[s : offsets[i + 1]])
    return offsets, cells


class CellCentreGrid:
    """Uniform bin grid over the cell centres of a mesh, reusable for many radius queries.

    Parameters
    ----------
    mesh : Mesh
        The mesh.
    bin_size : float, optional
        Edge of the cubic bins [m]; default 2·⟨V_c⟩^{1/3}. Enlarged if the grid would hold more
        than ``max(8 n_cells, 4096)`` bins.

    Attributes
    ----------
    lower : (3,) float64
        Lower corner of the grid [m].
    shape : (3,) int64
        Bins along x, y, z.
    bin_offsets, bin_cells : int64 arrays
        CSR bin → cells, cells ascending within a bin.
    """

    def __init__(self, mesh: Mesh, bin_size: float | None = None) -> None:
        self.centres = mesh.cell_centres
        n = self.centres.shape[0]
        if n == 0:
            raise ValueError("CellCentreGrid: mesh has no cells")
        self.lower = self.centres.min(axis=0)
        extent = self.centres.max(axis=0) - self.lower
        if bin_size is None:
            bin_size = 2.0 * float(np.cbrt(np.abs(mesh.cell_volumes).mean()))
        if not bin_size > 0.0:
            raise ValueError(f"CellCentreGrid: bin_size must be > 0, got {bin_size}")
        max_bins = max(8 * n, 4096)
        while True:
            shape = np.floor(extent / bin_size).astype(np.int64) + 1
            if int(np.prod(shape)) <= max_bins:
                break
            bin_size *= 1.25
        self.bin_size = float(bin_size)
        self.shape = shape
        ijk = np.floor((self.centres - self.lower) / self.bin_size).astype(np.int64)
        ijk = np.clip(ijk, 0, shape - 1)
        linear = (ijk[:, 0] * shape[1] + ijk[:, 1]) * shape[2] + ijk[:, 2]
        self.bin_cells = np.argsort(linear, kind="stable").astype(np.int64)
        self.bin_offsets = np.zeros(int(np.prod(shape)) + 1, dtype=np.int64)
        np.cumsum(np.bincount(linear, minlength=int(np.prod(shape))), out=self.bin_offsets[1:])

    def query(
        self, points: np.ndarray, radius: float | np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Cells whose centres lie within ``radius`` of each point.

        Parameters
        ----------
        points : (n, 3) float64
            Query positions [m].
        radius : float or (n,) float64
            Search radius R [m], ≥ 0; a centre at distance exactly R is included.

        Returns
        -------
        offsets : (n + 1,) int64
            Row i is ``cells[offsets[i]:offsets[i + 1]]``.
        cells : (offsets[-1],) int64
            Cell indices, ascending within each row.
        """
        points = np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 3)
        radii = np.broadcast_to(np.asarray(radius, dtype=np.float64), (points.shape[0],))
        if not np.all(np.isfinite(radii) & (radii >= 0.0)):
            raise ValueError("radius must be ≥ 0 and finite")
        threads = nb.get_num_threads()
        if points.shape[0] < SERIAL_BELOW:
            nb.set_num_threads(1)
        try:
            return _query(
                points, np.ascontiguousarray(radii), self.centres, self.lower, self.bin_size,
                self.shape, self.bin_offsets, self.bin_cells,
            )  # fmt: skip
        finally:
            nb.set_num_threads(threads)


_GRIDS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def cell_centre_grid(mesh: Mesh) -> CellCentreGrid:
    """The cached :class:`CellCentreGrid` of ``mesh`` (default bin size)."""
    grid = _GRIDS.get(mesh)
    if grid is None:
        grid = _GRIDS[mesh] = CellCentreGrid(mesh)
    return grid


def radius_search(
    mesh: Mesh, points: np.ndarray, radius: float | np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """CSR lists of the cells whose centres lie within ``radius`` [m] of each point.

    See :meth:`CellCentreGrid.query`; the grid is built on the first call and cached per mesh.
    """
    return cell_centre_grid(mesh).query(points, radius)
