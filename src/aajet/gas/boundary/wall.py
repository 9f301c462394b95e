"""``wall``: no-slip adiabatic wall (u = 0, ∂T/∂n = 0); slip when the run is inviscid.

With k–ε the wall shear comes from the standard wall function (ν_t at the wall face,
:mod:`aajet.gas.turbulence.wall_functions`), k has zero gradient and ε is fixed in wall cells.
Patch data: data[0] = 1 for a no-slip (viscous) wall, 0 for an inviscid (slip) wall.
"""

from __future__ import annotations

import numba as nb
import numpy as np

NAME = "wall"
ID = 1


@nb.njit(cache=True, error_model="numpy")
def apply(
    wc: np.ndarray, nx: float, ny: float, nz: float, data: np.ndarray,
    gamma: float, gas_constant: float, ghost: np.ndarray, face: np.ndarray,
) -> None:  # fmt: skip
    """Face state u_f = 0 (no-slip) or u_c − (u_c·n) n (inviscid); ρ, p, k, ε copied."""
    for v in range(wc.shape[0]):
        face[v] = wc[v]
    if data[0] > 0.5:
        face[1] = 0.0
        face[2] = 0.0
        face[3] = 0.0
    else:
        un = wc[1] * nx + wc[2] * ny + wc[3] * nz
        face[1] = wc[1] - un * nx
        face[2] = wc[2] - un * ny
        face[3] = wc[3] - un * nz
    for v in range(wc.shape[0]):
        ghost[v] = face[v]
