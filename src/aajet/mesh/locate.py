"""Point location: the host cell of each point, by face walking with a k-d-tree fallback.

A point x lies in a convex cell c when it is on the inner side of every face plane,

    d_f(x) = s_f n̂_f · (x − C_f) ≤ τ h_c   for all faces f of c,

with n̂_f the unit normal of face f (out of its owner), s_f = +1 if c owns f and −1 otherwise,
C_f the face centre, h_c = |V_c|^{1/3} and τ a small relative tolerance. Points on a face shared
by two cells are inside both (either may be returned); points on a boundary face are inside.

The walk (the neighbour-to-neighbour search of R. Löhner, "Robust, vectorized search
algorithms for interpolation on unstructured grids", J. Comput. Phys. 118 (1995) 380–387)
starts in a guess cell — the previous host, or the cell whose centre is nearest by k-d tree —
and steps through the face with the largest d_f until all d_f ≤ τ h_c. A walk that leaves the
domain through a boundary face (a point outside, or a non-convex domain) or does not converge
falls back to the exact test on the k cells with the nearest centres, then to a walk from the
nearest centre; a point that fails all of them is outside (host −1).

Kernels are Numba-compiled, parallel over points, and take the plain arrays of a
:class:`CellLocator`, built once per mesh.
"""

from __future__ import annotations

import weakref

import numba as nb
import numpy as np
from scipy.spatial import cKDTree

from aajet.mesh.core import Mesh

#: Below this many points the kernels run on one thread: a parallel launch costs more than the
#: walk (~0.2–2 µs per point), and much more when the cores are oversubscribed.
SERIAL_BELOW = 4096


@nb.njit(cache=True)
def _max_outside(c, x, cfo, cf, sign, normals, centres):
    """Largest signed outside distance d_f of x over the faces of cell c, and its CSR slot."""
    best = -np.inf
    slot = -1
    for k in range(cfo[c], cfo[c + 1]):
        f = cf[k]
        # d_f = s_f n̂_f · (x − C_f)
        d = sign[k] * (
            normals[f, 0] * (x[0] - centres[f, 0])
            + normals[f, 1] * (x[1] - centres[f, 1])
            + normals[f, 2] * (x[2] - centres[f, 2])
        )
        if d > best:
            best = d
            slot = k
    return best, slot


@nb.njit(cache=True, parallel=True)
def _walk(points, start, cfo, cf, sign, other, normals, centres, tol, max_steps):
    """Face walk from start[i]; host cell, or −2 where it left the domain or did not converge."""
    n = points.shape[0]
    host = np.full(n, -2, dtype=np.int64)
    for i in nb.prange(n):
        c = start[i]
        if c < 0:
            continue
        for _ in range(max_steps):
            d, k = _max_outside(c, points[i], cfo, cf, sign, normals, centres)
            if d <= tol[c]:
                host[i] = c
                break
            nxt = other[k]
            if nxt < 0:  # leaves through a boundary face
                break
            c = nxt
    return host


@nb.njit(cache=True, parallel=True)
def _first_containing(points, candidates, cfo, cf, sign, normals, centres, tol):
    """First candidate cell (row-wise) that contains each point, −1 if none."""
    n, m = candidates.shape
    n_cells = cfo.shape[0] - 1
    host = np.full(n, -1, dtype=np.int64)
    for i in nb.prange(n):
        for j in range(m):
            c = candidates[i, j]
            if c < 0 or c >= n_cells:
                continue
            d, _ = _max_outside(c, points[i], cfo, cf, sign, normals, centres)
            if d <= tol[c]:
                host[i] = c
                break
    return host


class CellLocator:
    """Plain-array search structure for locating points in the cells of a mesh.

    Parameters
    ----------
    mesh : Mesh
        Mesh with convex cells (planar or mildly warped faces).
    tolerance : float
        Relative tolerance τ of the inside test (distance τ·h_c, h_c = V_c^{1/3}).
    n_candidates : int
        Number k of nearest cell centres tested exactly when the walk fails.
    max_steps : int
        Walk length after which the walk counts as failed.

    Notes
    -----
    Build it once per mesh (or use :func:`locate_points`, which caches one per mesh); a call
    then allocates only the (n,) outputs and the fallback's candidate lists.
    """

    def __init__(
        self, mesh: Mesh, tolerance: float = 1e-9, n_candidates: int = 16, max_steps: int = 1000
    ) -> None:
        self.n_cells = mesh.n_cells
        self.cell_face_offsets = mesh.cell_face_offsets
        self.cell_faces = mesh.cell_faces
        cell_of_slot = np.repeat(np.arange(self.n_cells), np.diff(self.cell_face_offsets))
        own = mesh.owner[self.cell_faces] == cell_of_slot
        #: +1 where the cell owns the face (normal points out of it), −1 otherwise
        self.face_sign = np.where(own, 1.0, -1.0)
        internal = self.cell_faces < mesh.n_internal_faces
        nb_of = np.full(self.cell_faces.size, -1, dtype=np.int64)
        nb_of[internal] = np.where(
            own[internal],
            mesh.neighbour[self.cell_faces[internal]],
            mesh.owner[self.cell_faces[internal]],
        )
        #: cell across each face slot, −1 for boundary faces
        self.other_cell = nb_of
        areas = np.maximum(mesh.face_areas, 1e-300)
        self.face_normals = np.ascontiguousarray(mesh.face_area_vectors / areas[:, None])
        self.face_centres = mesh.face_centres
        self.cell_centres = mesh.cell_centres
        #: inside-test tolerance per cell [m]
        self.cell_tolerance = tolerance * np.cbrt(np.abs(mesh.cell_volumes))
        self.n_candidates = int(min(n_candidates, self.n_cells))
        self.max_steps = int(max_steps)
        self.tree = cKDTree(self.cell_centres)

    def _args(self) -> tuple:
        return (self.cell_face_offsets, self.cell_faces, self.face_sign)

    def nearest_cells(self, points: np.ndarray, k: int = 1) -> np.ndarray:
        """Cells with the k nearest centres, (n,) for k = 1 else (n, k) int64."""
        _, idx = self.tree.query(points, k=k)
        return np.asarray(idx, dtype=np.int64)

    def locate(self, points: np.ndarray, guess: np.ndarray | None = None) -> np.ndarray:
        """Host cell of each point.

        Parameters
        ----------
        points : (n, 3) float64
            Positions [m].
        guess : (n,) int array, optional
            Start cell of each walk (e.g. the previous host); entries < 0 start at the cell
            with the nearest centre.

        Returns
        -------
        (n,) int64
            Host cell, −1 for points outside the domain.
        """
        points = np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 3)
        n = points.shape[0]
        if n == 0 or self.n_cells == 0:
            return np.full(n, -1, dtype=np.int64)
        if guess is None:
            start = self.nearest_cells(points)
        else:
            start = np.asarray(guess, dtype=np.int64).copy()
            bad = (start < 0) | (start >= self.n_cells)
            if np.any(bad):
                start[bad] = self.nearest_cells(points[bad])
        cfo, cf, sign = self._args()
        threads = nb.get_num_threads()
        if n < SERIAL_BELOW:
            nb.set_num_threads(1)
        try:
            host = _walk(
                points, start, cfo, cf, sign, self.other_cell, self.face_normals,
                self.face_centres, self.cell_tolerance, self.max_steps,
            )  # fmt: skip
            lost = np.flatnonzero(host == -2)
            if lost.size:
                host[lost] = self._fallback(points[lost])
        finally:
            nb.set_num_threads(threads)
        return host

    def _fallback(self, points: np.ndarray) -> np.ndarray:
        cfo, cf, sign = self._args()
        cand = self.nearest_cells(points, k=self.n_candidates).reshape(points.shape[0], -1)
        host = _first_containing(
            points, cand, cfo, cf, sign, self.face_normals, self.face_centres, self.cell_tolerance
        )
        miss = np.flatnonzero(host < 0)
        if miss.size:
            again = _walk(
                points[miss], np.ascontiguousarray(cand[miss, 0]), cfo, cf, sign,
                self.other_cell, self.face_normals, self.face_centres, self.cell_tolerance,
                self.max_steps,
            )  # fmt: skip
            host[miss] = np.where(again >= 0, again, -1)
        return host

    def contains(self, cells: np.ndarray, points: np.ndarray) -> np.ndarray:
        """Whether each point lies in the given cell (the exact inside test), (n,) bool."""
        points = np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 3)
        cand = np.ascontiguousarray(np.asarray(cells, dtype=np.int64).reshape(-1, 1))
        cfo, cf, sign = self._args()
        host = _first_containing(
            points, cand, cfo, cf, sign, self.face_normals, self.face_centres, self.cell_tolerance
        )
        return host >= 0


_LOCATORS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def cell_locator(mesh: Mesh) -> CellLocator:
    """The cached :class:`CellLocator` of ``mesh`` (default parameters)."""
    loc = _LOCATORS.get(mesh)
    if loc is None:
        loc = _LOCATORS[mesh] = CellLocator(mesh)
    return loc


def locate_points(mesh: Mesh, points: np.ndarray, guess: np.ndarray | None = None) -> np.ndarray:
    """Host cell of each point, −1 outside the domain (see :meth:`CellLocator.locate`).

    Parameters
    ----------
    mesh : Mesh
        The mesh; its :class:`CellLocator` is built on the first call and cached.
    points : (n, 3) float64
        Positions [m].
    guess : (n,) int array, optional
        Start cells, e.g. the hosts of the previous time step.

    Returns
    -------
    (n,) int64
    """
    return cell_locator(mesh).locate(points, guess)
