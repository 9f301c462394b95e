"""Rusanov (local Lax–Friedrichs) flux.

Rusanov, USSR Comput. Math. Math. Phys. 1 (1962) 304; Toro (2009) §10.5.1, Eq. (10.56):
F = ½ (F_L + F_R) − ½ S⁺ (U_R − U_L), S⁺ = max(|q_L| + a_L, |q_R| + a_R).
"""

from __future__ import annotations

import math

import numba as nb

from aajet.gas.fluxes.euler import euler_flux

NAME = "rusanov"
ID = 2


@nb.njit(cache=True, error_model="numpy", inline="always")
def flux(
    rl: float, ul: float, vl: float, wl: float, pl: float,
    rr: float, ur: float, vr: float, wr: float, pr: float,
    nx: float, ny: float, nz: float, gamma: float, mach_inf: float,
) -> tuple[float, float, float, float, float]:  # fmt: skip
    """Rusanov flux per unit area from left/right primitive states."""
    ql = ul * nx + vl * ny + wl * nz
    qr = ur * nx + vr * ny + wr * nz
    s = max(abs(ql) + math.sqrt(gamma * pl / rl), abs(qr) + math.sqrt(gamma * pr / rr))
    fl0, fl1, fl2, fl3, fl4 = euler_flux(rl, ul, vl, wl, pl, nx, ny, nz, gamma)
    fr0, fr1, fr2, fr3, fr4 = euler_flux(rr, ur, vr, wr, pr, nx, ny, nz, gamma)
    el = pl / (gamma - 1.0) + 0.5 * rl * (ul * ul + vl * vl + wl * wl)
    er = pr / (gamma - 1.0) + 0.5 * rr * (ur * ur + vr * vr + wr * wr)
    return (
        0.5 * (fl0 + fr0) - 0.5 * s * (rr - rl),
        0.5 * (fl1 + fr1) - 0.5 * s * (rr * ur - rl * ul),
        0.5 * (fl2 + fr2) - 0.5 * s * (rr * vr - rl * vl),
        0.5 * (fl3 + fr3) - 0.5 * s * (rr * wr - rl * wl),
        0.5 * (fl4 + fr4) - 0.5 * s * (er - el),
    )
