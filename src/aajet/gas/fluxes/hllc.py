"""HLLC approximate Riemann solver (Harten–Lax–van Leer–Contact).

Toro, *Riemann Solvers and Numerical Methods for Fluid Dynamics*, 3rd ed. (2009), §10.4,
Eqs. (10.37)–(10.39), with Einfeldt's wave-speed estimates from Roe averages (§10.5.1, 10.52):

    S_L = min(q_L − a_L, q̃ − ã), S_R = max(q_R + a_R, q̃ + ã),
    S* = [p_R − p_L + ρ_L q_L (S_L − q_L) − ρ_R q_R (S_R − q_R)]
         / [ρ_L (S_L − q_L) − ρ_R (S_R − q_R)],
    U*_K = ρ_K (S_K − q_K)/(S_K − S*) [1, u_K + (S* − q_K) n,
           E_K + (S* − q_K)(S* + p_K/(ρ_K (S_K − q_K)))],
    F = F_L (0 ≤ S_L), F_L + S_L (U*_L − U_L) (S_L ≤ 0 ≤ S*),
        F_R + S_R (U*_R − U_R) (S* ≤ 0 ≤ S_R), F_R (S_R ≤ 0).
"""

from __future__ import annotations

import math

import numba as nb

from aajet.gas.fluxes.euler import euler_flux

NAME = "hllc"
ID = 1


@nb.njit(cache=True, error_model="numpy", inline="always")
def flux(
    rl: float, ul: float, vl: float, wl: float, pl: float,
    rr: float, ur: float, vr: float, wr: float, pr: float,
    nx: float, ny: float, nz: float, gamma: float, mach_inf: float,
) -> tuple[float, float, float, float, float]:  # fmt: skip
    """HLLC flux per unit area from left/right primitive states (see module docstring)."""
    ql = ul * nx + vl * ny + wl * nz
    qr = ur * nx + vr * ny + wr * nz
    al = math.sqrt(gamma * pl / rl)
    ar = math.sqrt(gamma * pr / rr)
    el = pl / ((gamma - 1.0) * rl) + 0.5 * (ul * ul + vl * vl + wl * wl)
    er = pr / ((gamma - 1.0) * rr) + 0.5 * (ur * ur + vr * vr + wr * wr)
    hl = el + pl / rl
    hr = er + pr / rr
    # Roe averages
    sl_ = math.sqrt(rl)
    sr_ = math.sqrt(rr)
    inv = 1.0 / (sl_ + sr_)
    ut = (sl_ * ul + sr_ * ur) * inv
    vt = (sl_ * vl + sr_ * vr) * inv
    wt = (sl_ * wl + sr_ * wr) * inv
    ht = (sl_ * hl + sr_ * hr) * inv
    qt = ut * nx + vt * ny + wt * nz
    at2 = (gamma - 1.0) * (ht - 0.5 * (ut * ut + vt * vt + wt * wt))
    at = math.sqrt(max(at2, 1e-300))
    s_l = min(ql - al, qt - at)
    s_r = max(qr + ar, qt + at)
    if s_l >= 0.0:
        return euler_flux(rl, ul, vl, wl, pl, nx, ny, nz, gamma)
    if s_r <= 0.0:
        return euler_flux(rr, ur, vr, wr, pr, nx, ny, nz, gamma)
    dl = rl * (s_l - ql)
    dr = rr * (s_r - qr)
    s_star = (pr - pl + ql * dl - qr * dr) / (dl - dr)
    if s_star >= 0.0:
        f0, f1, f2, f3, f4 = euler_flux(rl, ul, vl, wl, pl, nx, ny, nz, gamma)
        coef = dl / (s_l - s_star)  # ρ*_L
        dq = s_star - ql
        e_star = el + dq * (s_star + pl / dl)
        return (
            f0 + s_l * (coef - rl),
            f1 + s_l * (coef * (ul + dq * nx) - rl * ul),
            f2 + s_l * (coef * (vl + dq * ny) - rl * vl),
            f3 + s_l * (coef * (wl + dq * nz) - rl * wl),
            f4 + s_l * (coef * e_star - rl * el),
        )
    f0, f1, f2, f3, f4 = euler_flux(rr, ur, vr, wr, pr, nx, ny, nz, gamma)
    coef = dr / (s_r - s_star)  # ρ*_R
    dq = s_star - qr
    e_star = er + dq * (s_star + pr / dr)
    return (
        f0 + s_r * (coef - rr),
        f1 + s_r * (coef * (ur + dq * nx) - rr * ur),
        f2 + s_r * (coef * (vr + dq * ny) - rr * vr),
        f3 + s_r * (coef * (wr + dq * nz) - rr * wr),
        f4 + s_r * (coef * e_star - rr * er),
    )
