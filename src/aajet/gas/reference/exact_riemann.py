"""Exact solution of the Riemann problem of the 1-D Euler equations (ideal gas).

Toro, *Riemann Solvers and Numerical Methods for Fluid Dynamics*, 3rd ed. (2009), ch. 4:
the star pressure p* is the root of f(p) = f_L(p) + f_R(p) + (u_R − u_L) (Eqs. 4.5–4.7),
found by Newton iteration from the PVRS guess (Eq. 4.46); the solution is sampled along
x/t (§4.5, Fig. 4.14).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class RiemannState:
    """Primitive state (ρ [kg/m³], u [m/s], p [Pa])."""

    rho: float
    u: float
    p: float


def _f_k(p: float, s: RiemannState, gamma: float) -> tuple[float, float]:
    """f_K(p) and f_K'(p) of Toro Eq. 4.6–4.7 and 4.37."""
    a = math.sqrt(gamma * s.p / s.rho)
    if p > s.p:  # shock
        ak = 2.0 / ((gamma + 1.0) * s.rho)
        bk = (gamma - 1.0) / (gamma + 1.0) * s.p
        root = math.sqrt(ak / (p + bk))
        return (p - s.p) * root, root * (1.0 - 0.5 * (p - s.p) / (bk + p))
    # rarefaction
    e = (gamma - 1.0) / (2.0 * gamma)
    ratio = p / s.p
    f = 2.0 * a / (gamma - 1.0) * (ratio**e - 1.0)
    df = 1.0 / (s.rho * a) * ratio ** (-(gamma + 1.0) / (2.0 * gamma))
    return f, df


def star_state(left: RiemannState, right: RiemannState, gamma: float) -> tuple[float, float]:
    """(p*, u*) of the Riemann problem (Toro §4.3.1)."""
    al = math.sqrt(gamma * left.p / left.rho)
    ar = math.sqrt(gamma * right.p / right.rho)
    if 2.0 * (al + ar) / (gamma - 1.0) <= right.u - left.u:
        raise ValueError("vacuum is generated; not supported")
    # PVRS initial guess (Eq. 4.46)
    p = 0.5 * (left.p + right.p) - 0.125 * (right.u - left.u) * (left.rho + right.rho) * (al + ar)
    p = max(p, 1e-8 * min(left.p, right.p))
    for _ in range(100):
        fl, dfl = _f_k(p, left, gamma)
        fr, dfr = _f_k(p, right, gamma)
        p_new = p - (fl + fr + right.u - left.u) / (dfl + dfr)
        p_new = max(p_new, 1e-12 * p)
        if abs(p_new - p) <= 1e-14 * 0.5 * (p_new + p):
            p = p_new
            break
        p = p_new
    fl, _ = _f_k(p, left, gamma)
    fr, _ = _f_k(p, right, gamma)
    return p, 0.5 * (left.u + right.u) + 0.5 * (fr - fl)


def sample(
    left: RiemannState, right: RiemannState, gamma: float, xi: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(ρ, u, p) at the similarity coordinates ξ = (x − x₀)/t [m/s] (Toro §4.5)."""
    g = gamma
    p_s, u_s = star_state(left, right, g)
    xi = np.asarray(xi, dtype=float)
    rho = np.empty_like(xi)
    u = np.empty_like(xi)
    p = np.empty_like(xi)
    gm = (g - 1.0) / (g + 1.0)
    for i, s in np.ndenumerate(xi):
        if s <= u_s:  # left of the contact
            st, sign = left, 1.0
        else:
            st, sign = right, -1.0
        a = math.sqrt(g * st.p / st.rho)
        # wave speeds measured towards the outside of the fan: left waves move with u − a
        side = s if sign > 0 else -s
        u_k = st.u if sign > 0 else -st.u
        u_star = u_s if sign > 0 else -u_s
        if p_s > st.p:  # shock
            ratio = p_s / st.p
            shock = u_k - a * math.sqrt((g + 1.0) / (2.0 * g) * ratio + (g - 1.0) / (2.0 * g))
            if side <= shock:
                rho[i], u[i], p[i] = st.rho, st.u, st.p
            else:
                rho[i] = st.rho * (ratio + gm) / (gm * ratio + 1.0)
                u[i], p[i] = u_s, p_s
        else:  # rarefaction
            a_star = a * (p_s / st.p) ** ((g - 1.0) / (2.0 * g))
            head = u_k - a
            tail = u_star - a_star
            if side <= head:
                rho[i], u[i], p[i] = st.rho, st.u, st.p
            elif side >= tail:
                rho[i] = st.rho * (p_s / st.p) ** (1.0 / g)
                u[i], p[i] = u_s, p_s
            else:  # inside the fan (Toro Eq. 4.56, mirrored for the right)
                c = 2.0 / (g + 1.0) + gm / a * (u_k - side)
                rho[i] = st.rho * c ** (2.0 / (g - 1.0))
                ufan = 2.0 / (g + 1.0) * (a + (g - 1.0) / 2.0 * u_k + side)
                u[i] = ufan if sign > 0 else -ufan
                p[i] = st.p * c ** (2.0 * g / (g - 1.0))
    return rho, u, p


def cell_averages(
    left: RiemannState,
    right: RiemannState,
    gamma: float,
    edges: np.ndarray,
    x0: float,
    t: float,
    n_sub: int = 64,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Cell averages of (ρ, u, p) over the cells [edges[i], edges[i+1]] at time t (midpoint
    quadrature with ``n_sub`` points per cell)."""
    edges = np.asarray(edges, dtype=float)
    frac = (np.arange(n_sub) + 0.5) / n_sub
    x = edges[:-1, None] + (edges[1:] - edges[:-1])[:, None] * frac[None, :]
    rho, u, p = sample(left, right, gamma, (x - x0) / t)
    return rho.mean(axis=1), u.mean(axis=1), p.mean(axis=1)
