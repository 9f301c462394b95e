"""AUSM+-up flux for all speeds.

Liou, "A sequel to AUSM, Part II: AUSM+-up for all speeds", J. Comput. Phys. 214 (2006)
137–170, Eqs. (18)–(26) with the interface sound speed of Eq. (28)–(30):

    a_½ = min(ã_L, ã_R), ã_L = a*_L²/max(a*_L, q_L), ã_R = a*_R²/max(a*_R, −q_R),
    a*² = 2(γ−1)/(γ+1) H,
    M̄² = (q_L² + q_R²)/(2 a_½²), M_o² = min(1, max(M̄², M_∞²)), f_a = M_o (2 − M_o),
    M_½ = M₄⁺(M_L) + M₄⁻(M_R) − (K_p/f_a) max(1 − σ M̄², 0) (p_R − p_L)/(ρ_½ a_½²),
    ṁ = a_½ M_½ ρ_{L if M_½ > 0 else R},
    p_½ = P₅⁺(M_L) p_L + P₅⁻(M_R) p_R − K_u P₅⁺ P₅⁻ (ρ_L + ρ_R)(f_a a_½)(q_R − q_L),
    F = ṁ (1, u, H)_upwind + p_½ (0, n, 0),

with K_p = 0.25, K_u = 0.75, σ = 1, β = 1/8, α = (3/16)(−4 + 5 f_a²).
"""

from __future__ import annotations

import math

import numba as nb

NAME = "ausm_plus_up"
ID = 0

K_P = 0.25
K_U = 0.75
SIGMA = 1.0
BETA = 0.125


@nb.njit(cache=True, error_model="numpy", inline="always")
def flux(
    rl: float, ul: float, vl: float, wl: float, pl: float,
    rr: float, ur: float, vr: float, wr: float, pr: float,
    nx: float, ny: float, nz: float, gamma: float, mach_inf: float,
) -> tuple[float, float, float, float, float]:  # fmt: skip
    """AUSM+-up flux per unit area from left/right primitive states (see module docstring)."""
    ql = ul * nx + vl * ny + wl * nz
    qr = ur * nx + vr * ny + wr * nz
    gm = gamma / (gamma - 1.0)
    hl = gm * pl / rl + 0.5 * (ul * ul + vl * vl + wl * wl)
    hr = gm * pr / rr + 0.5 * (ur * ur + vr * vr + wr * wr)
    # critical sound speeds a*² = 2(γ−1)/(γ+1) H and ã (Liou 2006, Eq. 30)
    cst = 2.0 * (gamma - 1.0) / (gamma + 1.0)
    asl2 = cst * hl
    asr2 = cst * hr
    atl = asl2 / max(math.sqrt(asl2), ql)
    atr = asr2 / max(math.sqrt(asr2), -qr)
    a_half = min(atl, atr)
    inv_a = 1.0 / a_half
    ml = ql * inv_a
    mr = qr * inv_a
    mbar2 = 0.5 * (ql * ql + qr * qr) * inv_a * inv_a
    if mach_inf >= 1.0:
        fa = 1.0  # M_o = 1
    else:
        mo = math.sqrt(min(1.0, max(mbar2, mach_inf * mach_inf)))
        fa = mo * (2.0 - mo)
    alpha = 0.1875 * (-4.0 + 5.0 * fa * fa)
    rho_half = 0.5 * (rl + rr)
    # left: M₄⁺ and P₅⁺
    if abs(ml) >= 1.0:
        m4p = 0.5 * (ml + abs(ml))
        p5p = m4p / ml
    else:
        m2p = 0.25 * (ml + 1.0) ** 2
        m2m = -0.25 * (ml - 1.0) ** 2
        m4p = m2p * (1.0 - 16.0 * BETA * m2m)
        p5p = m2p * ((2.0 - ml) - 16.0 * alpha * ml * m2m)
    # right: M₄⁻ and P₅⁻
    if abs(mr) >= 1.0:
        m4m = 0.5 * (mr - abs(mr))
        p5m = m4m / mr
    else:
        m2p = 0.25 * (mr + 1.0) ** 2
        m2m = -0.25 * (mr - 1.0) ** 2
        m4m = m2m * (1.0 + 16.0 * BETA * m2p)
        p5m = m2m * ((-2.0 - mr) + 16.0 * alpha * mr * m2p)
    # pressure diffusion M_p and interface Mach number
    mp = 0.0
    if mbar2 < 1.0 / SIGMA:
        mp = -K_P / fa * (1.0 - SIGMA * mbar2) * (pr - pl) * inv_a * inv_a / rho_half
    m_half = m4p + m4m + mp
    # velocity diffusion p_u and interface pressure
    pu = -K_U * p5p * p5m * (rl + rr) * (fa * a_half) * (qr - ql)
    p_half = p5p * pl + p5m * pr + pu
    if m_half > 0.0:
        mdot = a_half * m_half * rl
        return (
            mdot,
            mdot * ul + p_half * nx,
            mdot * vl + p_half * ny,
            mdot * wl + p_half * nz,
            mdot * hl,
        )
    mdot = a_half * m_half * rr
    return (
        mdot,
        mdot * ur + p_half * nx,
        mdot * vr + p_half * ny,
        mdot * wr + p_half * nz,
        mdot * hr,
    )
