"""``slip``: inviscid wall / symmetry plane: u·n = 0, zero shear, zero heat and k, ε flux.

Face state: the cell state with the normal velocity removed, u_f = u_c − (u_c·n) n.
Patch data: unused.
"""

from __future__ import annotations

import numba as nb
import numpy as np

NAME = "slip"
ID = 0


@nb.njit(cache=True, error_model="numpy")
def apply(
    wc: np.ndarray, nx: float, ny: float, nz: float, data: np.ndarray,
    gamma: float, gas_constant: float, ghost: np.ndarray, face: np.ndarray,
) -> None:  # fmt: skip
    """Face state u_f = u_c − (u_c·n) n, other variables copied; ghost = face state."""
    un = wc[1] * nx + wc[2] * ny + wc[3] * nz
    for v in range(wc.shape[0]):
        face[v] = wc[v]
    face[1] = wc[1] - un * nx
    face[2] = wc[2] - un * ny
    face[3] = wc[3] - un * nz
    for v in range(wc.shape[0]):
        ghost[v] = face[v]
