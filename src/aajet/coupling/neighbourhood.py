"""Kernel neighbourhood N_i of each particle, with the wall extension of the support radius.

Support radius and target volume (docs/physics.md §2.1, §2.4; Zhu et al. 2021 §3.1)::

    H_0 = κ d,      V_t = 4π H_0³ / 3,      V(H) = Σ_{j ∈ N(H)} ΔV_j

N(H) is the set of cells whose centres lie within H of the particle *and* that are reachable
from the host cell through internal faces without leaving the ball of radius H — so the support
never crosses a wall: a cell behind a wall (e.g. across the nozzle lip) is only included if the
gas around the wall's edge connects it to the particle inside the ball. Near walls (and other
boundaries) V(H_0) < V_t; H then grows in increments of 0.05 d (``increment``) on
[κd, c κd] (c = ``cap_factor``, default 2) until V(H) ≥ V_t (Wang & Liu 2020, as stated in
Zhu et al. 2021 §3.1; the increment scheme is the spec's ASSUMED algorithm). A particle that
still falls short at the cap keeps H = c κd and is flagged ``capped``.

Algorithm: a level-by-level flood fill from the host cell over the cell adjacency graph.
Define D(c) = min over face-paths host → c of the largest centre distance |x_p − r_j| along
the path (D(host) = 0); then N(H) = {c : D(c) ≤ H}. At level H the flood accepts every
neighbour of an accepted cell with |x_p − r_j| ≤ H and defers those with H < |x_p − r_j| ≤
H_cap; if V(H) < V_t the level jumps to the first increment that reaches the nearest deferred
cell, which releases the deferred cells within it and continues the flood. Away from
re-entrant walls D(c) = |x_p − r_c| and N(H) equals a brute-force distance search (checked in
the tests). The kernel is Numba-compiled, parallel over particles, with a per-thread
workspace (one flag per cell) that is reset after every particle, so nothing O(n_cells) is
touched per call; rows are written to a reusable slab and compacted into CSR.
"""

from __future__ import annotations

import logging
import math
import weakref
from dataclasses import dataclass

import numba as nb
import numpy as np

from aajet.mesh.core import Mesh

logger = logging.getLogger(__name__)

_INITIAL_CAPACITY = 1024


@dataclass(frozen=True)
class Neighbourhood:
    """The neighbourhoods N_i of a set of particles, in CSR layout.

    Attributes
    ----------
    offsets : (n + 1,) int64
        Row i is ``cells[offsets[i]:offsets[i + 1]]``; empty for particles with host −1.
    cells : (m,) int64
        Cell indices, ascending within each row.
    distances : (m,) float64
        |x_p,i − r_j| [m], aligned with ``cells``.
    radius : (n,) float64
        Support radius H_i [m] (κd, or larger after the wall extension).
    volume : (n,) float64
        Σ_{j ∈ N_i} ΔV_j [m³].
    capped : (n,) bool
        True where V_t was not reached with H ≤ cap_factor·κd.
    """

    offsets: np.ndarray
    cells: np.ndarray
    distances: np.ndarray
    radius: np.ndarray
    volume: np.ndarray
    capped: np.ndarray

    @property
    def n_particles(self) -> int:
        """Number of rows."""
        return int(self.offsets.shape[0] - 1)


def support_radius(diameter: np.ndarray | float, kappa: float = 3.0) -> np.ndarray:
    """Unextended support radius H_0 = κ d [m] (docs/physics.md §2.2: radius κd = 81 µm)."""
    return kappa * np.asarray(diameter, dtype=np.float64)


def cell_adjacency(mesh: Mesh) -> tuple[np.ndarray, np.ndarray]:
    """CSR cell → face-neighbour cells over the internal faces of ``mesh``.

    Returns
    -------
    offsets : (n_cells + 1,) int64
    neighbours : (2 n_internal_faces,) int64
    """
    ni = mesh.n_internal_faces
    own = mesh.owner[:ni]
    nei = mesh.neighbour
    a = np.concatenate([own, nei])
    b = np.concatenate([nei, own])
    order = np.argsort(a, kind="stable")
    offsets = np.zeros(mesh.n_cells + 1, dtype=np.int64)
    np.cumsum(np.bincount(a, minlength=mesh.n_cells), out=offsets[1:])
    return offsets, np.ascontiguousarray(b[order], dtype=np.int64)


@nb.njit(cache=True, inline="always")
def _distance(x, centres, c):
    dx = x[0] - centres[c, 0]
    dy = x[1] - centres[c, 1]
    dz = x[2] - centres[c, 2]
    return math.sqrt(dx * dx + dy * dy + dz * dz)  # |x_p − r_c|


@nb.njit(cache=True)
def _grow(a, n):
    out = np.empty(2 * a.shape[0], dtype=a.dtype)
    out[:n] = a[:n]
    return out


_UNSEEN, _INSIDE, _DEFERRED, _OUTSIDE = 0, 1, 2, 3


@nb.njit(cache=True)
def _grow_one(
    x, host, r0, r_cap, step, v_target, centres, volumes, adj_off, adj, state,
    queue, dcell, ddist, touched, out_cells, out_dist,
):  # fmt: skip
    """Level-by-level flood fill of one support; see the module docstring.

    Cells are ``_INSIDE`` (accepted, d ≤ level and face-connected to accepted cells),
    ``_DEFERRED`` (adjacent to an accepted cell, level < d ≤ H_cap) or ``_OUTSIDE``
    (d > H_cap). Raising the level releases the deferred cells with d ≤ level and the flood
    continues from them, so the accepted set at level H is {c : D(c) ≤ H}.
    """
    room = out_cells.shape[0]
    level = r0
    state[host] = _INSIDE
    touched[0] = host
    n_touched = 1
    queue[0] = host
    q_tail = 1
    out_cells[0] = host
    out_dist[0] = _distance(x, centres, host)
    count = 1
    vol = volumes[host]
    n_def = 0
    capped = False
    while True:
        q_head = 0
        while q_head < q_tail:
            c = queue[q_head]
            q_head += 1
            for s in range(adj_off[c], adj_off[c + 1]):
                nb_cell = adj[s]
                if state[nb_cell] != _UNSEEN:
                    continue
                if n_touched >= touched.shape[0]:
                    touched = _grow(touched, n_touched)
                touched[n_touched] = nb_cell
                n_touched += 1
                d = _distance(x, centres, nb_cell)  # |x_p − r_j|
                if d <= level:
                    state[nb_cell] = _INSIDE
                    if q_tail >= queue.shape[0]:
                        queue = _grow(queue, q_tail)
                    queue[q_tail] = nb_cell
                    q_tail += 1
                    if count < room:
                        out_cells[count] = nb_cell
                        out_dist[count] = d
                    count += 1
                    vol += volumes[nb_cell]  # V(H) = Σ ΔV_j
                elif d <= r_cap:
                    state[nb_cell] = _DEFERRED
                    if n_def >= dcell.shape[0]:
                        dcell = _grow(dcell, n_def)
                        ddist = _grow(ddist, n_def)
                    dcell[n_def] = nb_cell
                    ddist[n_def] = d
                    n_def += 1
                else:
                    state[nb_cell] = _OUTSIDE
        if vol >= v_target:
            break
        if level >= r_cap or n_def == 0:
            level = r_cap
            capped = True
            break
        # V only changes when the nearest deferred cell is reached: jump to that level
        d_min = ddist[0]
        for t in range(1, n_def):
            d_min = min(d_min, ddist[t])
        jump = math.ceil((d_min - r0) / step)
        level = r0 + jump * step  # H = κd + k·0.05d
        if level < d_min:
            level += step
        level = min(level, r_cap)
        if queue.shape[0] < n_def:
            queue = np.empty(2 * n_def, dtype=np.int64)  # drained: nothing to copy
        q_tail = 0
        kept = 0
        for t in range(n_def):
            c = dcell[t]
            if ddist[t] <= level:
                state[c] = _INSIDE
                queue[q_tail] = c
                q_tail += 1
                if count < room:
                    out_cells[count] = c
                    out_dist[count] = ddist[t]
                count += 1
                vol += volumes[c]
            else:
                dcell[kept] = c
                ddist[kept] = ddist[t]
                kept += 1
        n_def = kept
    for t in range(n_touched):
        state[touched[t]] = _UNSEEN
    return level, count, vol, capped, queue, dcell, ddist, touched


@nb.njit(cache=True, parallel=True)
def _search_pass(
    points, host, r0, r_cap, step, v_target, centres, volumes, adj_off, adj, state,
    slab_cells, slab_dist,
):  # fmt: skip
    """All particles; row i of the slab receives the first ``slab.shape[1]`` cells of N_i."""
    n = points.shape[0]
    n_ws = state.shape[0]
    radius = r0.copy()
    count = np.zeros(n, dtype=np.int64)
    volume = np.zeros(n)
    capped = np.zeros(n, dtype=np.bool_)
    for w in nb.prange(n_ws):
        size = max(_INITIAL_CAPACITY, slab_cells.shape[1])
        queue = np.empty(size, dtype=np.int64)
        dcell = np.empty(size, dtype=np.int64)
        ddist = np.empty(size)
        touched = np.empty(size, dtype=np.int64)
        for i in range(w, n, n_ws):
            if host[i] < 0:
                continue
            level, cnt, vol, cap, queue, dcell, ddist, touched = _grow_one(
                points[i], host[i], r0[i], r_cap[i], step[i], v_target[i], centres, volumes,
                adj_off, adj, state[w], queue, dcell, ddist, touched, slab_cells[i],
                slab_dist[i],
            )  # fmt: skip
            radius[i] = level
            count[i] = cnt
            volume[i] = vol
            capped[i] = cap
    return radius, count, volume, capped


@nb.njit(cache=True, parallel=True)
def _compact(count, slab_cells, slab_dist, offsets, cells, dist):
    """Copy the slab rows into the CSR arrays, each row sorted by cell index."""
    for i in nb.prange(count.shape[0]):
        m = count[i]
        s = offsets[i]
        order = np.argsort(slab_cells[i, :m])
        for k in range(m):
            cells[s + k] = slab_cells[i, order[k]]
            dist[s + k] = slab_dist[i, order[k]]


class NeighbourhoodSearch:
    """Plain arrays of one mesh for repeated neighbourhood searches.

    Parameters
    ----------
    mesh : Mesh
        The mesh (cell centres, volumes and internal-face adjacency are copied once).

    Notes
    -----
    Holds a per-thread workspace (one int8 flag per cell and thread) and a slab of
    n_particles × m row buffers that is enlarged when a neighbourhood outgrows it (that call
    then runs the search twice), so steady-state calls allocate only their outputs.
    """

    def __init__(self, mesh: Mesh) -> None:
        self.n_cells = mesh.n_cells
        self.centres = np.ascontiguousarray(mesh.cell_centres)
        self.volumes = np.ascontiguousarray(np.abs(mesh.cell_volumes))
        self.adjacency_offsets, self.adjacency = cell_adjacency(mesh)
        self._state = np.zeros((0, self.n_cells), dtype=np.int8)
        self._slab_cells = np.zeros((0, 256), dtype=np.int64)
        self._slab_dist = np.zeros((0, 256))

    def _workspace(self, n: int, width: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        n_ws = nb.get_num_threads()
        if self._state.shape[0] != n_ws:
            self._state = np.zeros((n_ws, self.n_cells), dtype=np.int8)
        rows, cols = self._slab_cells.shape
        if rows < n or cols < width:
            rows = max(rows, int(1.5 * n) + 16)
            cols = max(cols, width)
            self._slab_cells = np.empty((rows, cols), dtype=np.int64)
            self._slab_dist = np.empty((rows, cols))
        return self._state, self._slab_cells, self._slab_dist

    def find(
        self,
        points: np.ndarray,
        host: np.ndarray,
        diameter: np.ndarray | float,
        kappa: float = 3.0,
        cap_factor: float = 2.0,
        increment: float = 0.05,
        target_factor: float = 1.0,
    ) -> Neighbourhood:
        """Neighbourhoods of particles at ``points`` in cells ``host``.

        Parameters
        ----------
        points : (n, 3) float64
            Particle centres [m].
        host : (n,) int
            Host cells (e.g. from :func:`aajet.mesh.search.locate_points`); −1 gives an empty
            row. The host cell is always part of N_i.
        diameter : float or (n,) float64
            Particle diameters d [m].
        kappa : float
            Support factor κ (H_0 = κd).
        cap_factor : float
            Largest support radius as a multiple of κd (≥ 1; 1 disables the extension).
        increment : float
            Growth step of H as a multiple of d.
        target_factor : float
            Target volume as a multiple of 4π(κd)³/3.

        Returns
        -------
        Neighbourhood
        """
        if not (kappa > 0.0 and cap_factor >= 1.0 and increment > 0.0 and target_factor >= 0.0):
            raise ValueError(
                f"need kappa > 0, cap_factor ≥ 1, increment > 0, target_factor ≥ 0; got "
                f"{kappa}, {cap_factor}, {increment}, {target_factor}"
            )
        points = np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 3)
        n = points.shape[0]
        host = np.ascontiguousarray(np.asarray(host, dtype=np.int64).reshape(-1))
        if host.shape[0] != n:
            raise ValueError(f"{n} points but {host.shape[0]} host cells")
        if np.any(host >= self.n_cells):
            raise ValueError("host cell index out of range")
        d = np.ascontiguousarray(np.broadcast_to(np.asarray(diameter, dtype=np.float64), (n,)))
        if np.any(~(d > 0.0)):
            raise ValueError("particle diameters must be > 0")
        r0 = kappa * d  # H_0 = κ d
        r_cap = cap_factor * r0  # H ≤ c κ d
        step = increment * d  # ΔH = 0.05 d
        v_target = target_factor * (4.0 / 3.0) * np.pi * r0**3  # V_t = 4π(κd)³/3
        width = 0
        while True:
            state, slab_cells, slab_dist = self._workspace(n, width)
            radius, count, volume, capped = _search_pass(
                points, host, r0, r_cap, step, v_target, self.centres, self.volumes,
                self.adjacency_offsets, self.adjacency, state, slab_cells, slab_dist,
            )  # fmt: skip
            width = int(count.max()) if n else 0
            if width <= slab_cells.shape[1]:
                break
            width = int(1.25 * width) + 8
            logger.debug("neighbourhood slab enlarged to %d cells per particle", width)
        offsets = np.zeros(n + 1, dtype=np.int64)
        np.cumsum(count, out=offsets[1:])
        cells = np.empty(offsets[-1], dtype=np.int64)
        dist = np.empty(offsets[-1])
        _compact(count, slab_cells, slab_dist, offsets, cells, dist)
        if logger.isEnabledFor(logging.DEBUG):
            logger.debug(
                "neighbourhoods: %d particles, %d entries, %d extended, %d capped",
                n, offsets[-1], int(np.count_nonzero(radius > r0)), int(capped.sum()),
            )  # fmt: skip
        return Neighbourhood(offsets, cells, dist, radius, volume, capped)


_SEARCHES: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def neighbourhood_search(mesh: Mesh) -> NeighbourhoodSearch:
    """The cached :class:`NeighbourhoodSearch` of ``mesh``."""
    search = _SEARCHES.get(mesh)
    if search is None:
        search = _SEARCHES[mesh] = NeighbourhoodSearch(mesh)
    return search


def find_neighbourhoods(
    mesh: Mesh,
    points: np.ndarray,
    host: np.ndarray,
    diameter: np.ndarray | float,
    kappa: float = 3.0,
    cap_factor: float = 2.0,
    increment: float = 0.05,
    target_factor: float = 1.0,
) -> Neighbourhood:
    """Neighbourhoods N_i on ``mesh``; see :meth:`NeighbourhoodSearch.find`."""
    return neighbourhood_search(mesh).find(
        points, host, diameter, kappa, cap_factor, increment, target_factor
    )
