"""Explicit time steps: acoustic (and viscous) CFL limit per cell, and the SSP-RK schemes.

Δt_c = CFL V_c / (Λ_c + 2 Λ_v,c), Λ_c = ½ Σ_f (|u·n_f| + a) A_f,
Λ_v,c = max(4/3, γ/Pr) ((μ + μ_t)/ρ) ½ Σ_f A_f² / V_c
(Blazek 2015, §6.1.4, Eqs. 6.18–6.21, with the face sum in place of the projected areas).
Time-accurate runs use min_c Δt_c; local time stepping uses Δt_c itself.

SSP Runge–Kutta in Shu–Osher form, stage i: q ← a₀ q⁰ + a₁ q + b Δt R(q)
(Gottlieb, Shu & Tadmor, SIAM Rev. 43 (2001) 89, Eqs. 4.1 and 4.2).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

#: (a₀, a₁, b) of every stage
SSP_RK: dict[str, tuple[tuple[float, float, float], ...]] = {
    "ssp_rk2": ((1.0, 0.0, 1.0), (0.5, 0.5, 0.5)),
    "ssp_rk3": ((1.0, 0.0, 1.0), (0.75, 0.25, 0.25), (1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0)),
}


def stages_of(name: str) -> tuple[tuple[float, float, float], ...]:
    """Stage coefficients of an SSP-RK scheme; raises ValueError listing the known names."""
    try:
        return SSP_RK[name]
    except KeyError:
        raise ValueError(f"unknown time integration {name!r}; known: {', '.join(SSP_RK)}") from None


@nb.njit(cache=True, parallel=True, error_model="numpy")
def local_time_steps(
    w: np.ndarray,
    mu: np.ndarray,
    mu_t: np.ndarray,
    turbulent: bool,
    viscous: bool,
    cf_offsets: np.ndarray,
    cf_faces: np.ndarray,
    normal: np.ndarray,
    area: np.ndarray,
    volume: np.ndarray,
    gamma: float,
    prandtl: float,
    cfl: float,
    dt: np.ndarray,
) -> None:
    """Fill ``dt`` [s] with the stable local time step of every cell (module docstring)."""
    n = w.shape[0]
    coef = max(4.0 / 3.0, gamma / prandtl)
    for c in nb.prange(n):
        rho = w[c, 0]
        a = math.sqrt(gamma * w[c, 4] / rho)
        lam_c = 0.0
        sum_a2 = 0.0
        for j in range(cf_offsets[c], cf_offsets[c + 1]):
            f = cf_faces[j]
            un = w[c, 1] * normal[f, 0] + w[c, 2] * normal[f, 1] + w[c, 3] * normal[f, 2]
            lam_c += (abs(un) + a) * area[f]
            sum_a2 += area[f] * area[f]
        lam_c *= 0.5
        lam_v = 0.0
        if viscous:
            mu_eff = mu[c] + (mu_t[c] if turbulent else 0.0)
            lam_v = coef * mu_eff / rho * 0.5 * sum_a2 / volume[c]
        dt[c] = cfl * volume[c] / (lam_c + 2.0 * lam_v)
