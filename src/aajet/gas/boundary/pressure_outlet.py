"""``pressure_outlet``: static pressure outlet.

Characteristic choice on the normal velocity of the owner cell q = u_c·n (n outward), a_c:

* subsonic outflow (0 ≤ q < a): p_b = p_amb with the entropy, the tangential velocity, k and
  ε of the interior and the outgoing Riemann invariant R⁺ = q + 2a/(γ−1) (Blazek 2015,
  §8.4.2; Carlson, NASA/TM-2011-217181, §2.3): ρ_b = ρ_c (p_b/p_c)^{1/γ},
  a_b = √(γ p_b/ρ_b), q_b = R⁺ − 2a_b/(γ−1);
* supersonic outflow (q ≥ a): everything extrapolated;
* backflow (q < 0): ambient air enters normal to the patch, p_b = p_amb, T_b = T_amb,
  u_b = (u_c·n) n, k and ε the ambient values.

Ghost state = face state. Patch data: (p_amb [Pa], T_amb [K], k_amb [m²/s²], ε_amb [m²/s³]).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

NAME = "pressure_outlet"
ID = 3


@nb.njit(cache=True, error_model="numpy")
def subsonic_outflow(
    wc: np.ndarray, nx: float, ny: float, nz: float, p_b: float, gamma: float,
    face: np.ndarray,
) -> None:  # fmt: skip
    """Face state of subsonic outflow at the static pressure ``p_b`` (module docstring)."""
    g = gamma - 1.0
    q = wc[1] * nx + wc[2] * ny + wc[3] * nz
    a = math.sqrt(gamma * wc[4] / wc[0])
    r_plus = q + 2.0 * a / g
    rho_b = wc[0] * (p_b / wc[4]) ** (1.0 / gamma)
    a_b = math.sqrt(gamma * p_b / rho_b)
    q_b = r_plus - 2.0 * a_b / g
    for v in range(wc.shape[0]):
        face[v] = wc[v]
    face[0] = rho_b
    face[1] = wc[1] + (q_b - q) * nx
    face[2] = wc[2] + (q_b - q) * ny
    face[3] = wc[3] + (q_b - q) * nz
    face[4] = p_b


@nb.njit(cache=True, error_model="numpy")
def apply(
    wc: np.ndarray, nx: float, ny: float, nz: float, data: np.ndarray,
    gamma: float, gas_constant: float, ghost: np.ndarray, face: np.ndarray,
) -> None:  # fmt: skip
    """Boundary state of a static-pressure outlet (see module docstring)."""
    p_amb, t_amb = data[0], data[1]
    q = wc[1] * nx + wc[2] * ny + wc[3] * nz
    a = math.sqrt(gamma * wc[4] / wc[0])
    if q >= a:
        for v in range(wc.shape[0]):
            face[v] = wc[v]
    elif q >= 0.0:
        subsonic_outflow(wc, nx, ny, nz, p_amb, gamma, face)
    else:
        for v in range(wc.shape[0]):
            face[v] = wc[v]
        face[0] = p_amb / (gas_constant * t_amb)
        face[1] = q * nx
        face[2] = q * ny
        face[3] = q * nz
        face[4] = p_amb
        if wc.shape[0] > 5:
            face[5] = data[2]
            face[6] = data[3]
    for v in range(wc.shape[0]):
        ghost[v] = face[v]
