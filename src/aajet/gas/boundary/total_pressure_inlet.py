"""``total_pressure_inlet``: subsonic inflow at given total pressure and temperature.

Flow normal to the patch; total pressure p₀ and total temperature T₀ imposed, the one outgoing
characteristic taken from the interior: the Riemann invariant R⁺ = q + 2a/(γ−1), q = u·n with n
the outward normal (Carlson, "Inflow/outflow boundary conditions with application to FUN3D",
NASA/TM-2011-217181, §2.2; Blazek 2015, §8.4.1). With u_b = −V n and
a_b² = (γ−1)(H₀ − V²/2), H₀ = c_p T₀, the invariant gives in closed form

    (γ−1)/4 (R⁺ + V)² + V²/2 = H₀   →   V = [−(γ−1)R⁺/2 + √D] / ((γ−1)/2 + 1),
    D = (γ+1) H₀ − (γ−1)(R⁺)²/2,

then a_b = (γ−1)(R⁺ + V)/2, T_b = a_b²/(γR), p_b = p₀ (T_b/T₀)^{γ/(γ−1)}, ρ_b = p_b/(R T_b).
V is clipped at 0 (the inlet stagnates instead of reversing). Unlike extrapolating the static
pressure, the state depends smoothly on the interior near stagnation (dV/dp is bounded).
Turbulence from intensity I and length scale ℓ: k = 1.5 (I V)², ε = C_μ^¾ k^{3/2}/ℓ (OpenFOAM
turbulentIntensityKineticEnergyInlet, turbulentMixingLengthDissipationRateInlet).
Ghost state = face state = boundary state. Patch data: (p₀ [Pa], T₀ [K], I [-], ℓ [m]).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from aajet.gas.turbulence.k_epsilon import C_MU

NAME = "total_pressure_inlet"
ID = 2

_C_MU_75 = C_MU**0.75


@nb.njit(cache=True, error_model="numpy")
def inflow_state(
    q_c: float, a_c: float, p0: float, t0: float, gamma: float, gas_constant: float
) -> tuple[float, float, float, float]:
    """(ρ_b, V, p_b, T_b) of subsonic inflow at (p₀, T₀) with the interior invariant R⁺."""
    g = gamma - 1.0
    h0 = gamma * gas_constant * t0 / g
    r_plus = q_c + 2.0 * a_c / g
    disc = max((gamma + 1.0) * h0 - 0.5 * g * r_plus * r_plus, 0.0)
    speed = max((-0.5 * g * r_plus + math.sqrt(disc)) / (0.5 * g + 1.0), 0.0)
    if speed > 0.0:
        a_b = 0.5 * g * (r_plus + speed)
        t = a_b * a_b / (gamma * gas_constant)
    else:
        t = t0
    t = min(t, t0)
    p = p0 * (t / t0) ** (gamma / g)
    return p / (gas_constant * t), speed, p, t


@nb.njit(cache=True, error_model="numpy")
def apply(
    wc: np.ndarray, nx: float, ny: float, nz: float, data: np.ndarray,
    gamma: float, gas_constant: float, ghost: np.ndarray, face: np.ndarray,
) -> None:  # fmt: skip
    """Boundary state from (p₀, T₀, I, ℓ) and the interior Riemann invariant."""
    p0, t0, intensity, length = data[0], data[1], data[2], data[3]
    q_c = wc[1] * nx + wc[2] * ny + wc[3] * nz
    a_c = math.sqrt(gamma * wc[4] / wc[0])
    rho, speed, p, _ = inflow_state(q_c, a_c, p0, t0, gamma, gas_constant)
    face[0] = rho
    face[1] = -speed * nx
    face[2] = -speed * ny
    face[3] = -speed * nz
    face[4] = p
    if wc.shape[0] > 5:
        k = max(1.5 * (intensity * speed) ** 2, 1e-10)
        face[5] = k
        face[6] = _C_MU_75 * k**1.5 / length
    for v in range(wc.shape[0]):
        ghost[v] = face[v]
