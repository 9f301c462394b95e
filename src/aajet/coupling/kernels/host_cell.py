"""Host-cell "kernel" of unresolved CFD-DEM: all weight goes to the cell holding the particle.

For particle i in host cell c_i the stencil is the single cell {c_i} with weight w = 1, so
interpolation returns the host-cell value and deposition puts the whole particle quantity into
the host cell (particle-centre method; e.g. Zhu et al. 2021 §3.1, "conventional unresolved
CFD-DEM"). There is no radial profile W(r): the stencil is built by :func:`host_cell_stencil`
instead of a radius search.
"""

from __future__ import annotations

import numpy as np

NAME = "host_cell"
ID = 2


def host_cell_stencil(host: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """CSR stencil of the host cells: one cell per located particle, weight 1.

    Parameters
    ----------
    host : (n,) int array
        Host cell of each particle, −1 for a particle outside the mesh (empty row).

    Returns
    -------
    offsets : (n + 1,) int64
        Row i is ``cells[offsets[i]:offsets[i + 1]]``.
    cells : (m,) int64
        Host cells of the located particles.
    weights : (m,) float64
        All 1.
    """
    host = np.asarray(host, dtype=np.int64).reshape(-1)
    found = host >= 0
    offsets = np.zeros(host.size + 1, dtype=np.int64)
    np.cumsum(found, out=offsets[1:])
    cells = np.ascontiguousarray(host[found])
    return offsets, cells, np.ones(cells.size)
