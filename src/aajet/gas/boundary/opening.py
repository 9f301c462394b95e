"""``opening``: entrainment boundary open to the ambient.

On the normal velocity of the owner cell q = u_c·n:
* inflow (q < 0): total pressure and temperature are the ambient ones, p₀ = p_amb,
  T₀ = T_amb, flow normal to the patch, the state from the interior Riemann invariant as in
  :mod:`~aajet.gas.boundary.total_pressure_inlet`; ambient k and ε;
* outflow: static p_b = p_amb when subsonic (with the outgoing Riemann invariant, as
  :func:`aajet.gas.boundary.pressure_outlet.subsonic_outflow`), full extrapolation when
  supersonic.
Ghost state = face state. Patch data: (p_amb [Pa], T_amb [K], k_amb [m²/s²], ε_amb [m²/s³]).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from aajet.gas.boundary.pressure_outlet import subsonic_outflow
from aajet.gas.boundary.total_pressure_inlet import inflow_state

NAME = "opening"
ID = 4


@nb.njit(cache=True, error_model="numpy")
def apply(
    wc: np.ndarray, nx: float, ny: float, nz: float, data: np.ndarray,
    gamma: float, gas_constant: float, ghost: np.ndarray, face: np.ndarray,
) -> None:  # fmt: skip
    """Boundary state of an opening (see module docstring)."""
    p_amb, t_amb = data[0], data[1]
    q = wc[1] * nx + wc[2] * ny + wc[3] * nz
    a = math.sqrt(gamma * wc[4] / wc[0])
    for v in range(wc.shape[0]):
        face[v] = wc[v]
    if q >= 0.0:
        if q < a:
            subsonic_outflow(wc, nx, ny, nz, p_amb, gamma, face)
    else:
        rho, speed, p, _ = inflow_state(q, a, p_amb, t_amb, gamma, gas_constant)
        face[0] = rho
        face[1] = -speed * nx
        face[2] = -speed * ny
        face[3] = -speed * nz
        face[4] = p
        if wc.shape[0] > 5:
            face[5] = data[2]
            face[6] = data[3]
    for v in range(wc.shape[0]):
        ghost[v] = face[v]
