"""Tangential spring with history and Coulomb limit (Mindlin no-slip / Cundall–Strack).

LIGGGHTS ``src/tangential_model_history.h``::

    ξ += v_t Δt;  ξ -= (ξ·n) n                      (keep the spring in the tangent plane)
    if k_t|ξ| > μ_s|F_n|:  F_t = -μ_s|F_n| ξ/|ξ|,  ξ = -F_t/k_t   (sliding, no damping)
    else:                  F_t = -k_t ξ - γ_t v_t                  (sticking)

One addition: in the sticking branch the damped force is also capped at μ_s|F_n| (LIGGGHTS lets
the damping part exceed it), so |F_t| ≤ μ_s|F_n| holds at every step; the spring is left as is.
In gross sliding the force is exactly μ_s|F_n|, so the rigid-body impulse ratio is kept.
"""

from __future__ import annotations

import math

import numba


@numba.njit(cache=True, inline="always")
def tangential_history_force(hist, vtx, vty, vtz, nx, ny, nz, k_t, gamma_t, f_limit, dt):
    """Update the tangential spring ``hist[0:3]`` and return the tangential force on i [N].

    Parameters
    ----------
    hist : (≥3,) float array
        Tangential displacement ξ [m] (updated in place).
    vtx, vty, vtz : float
        Tangential relative velocity of i with respect to j at the contact [m/s].
    nx, ny, nz : float
        Unit contact normal.
    k_t, gamma_t : float
        Tangential stiffness [N/m] and damping [kg/s].
    f_limit : float
        Coulomb bound μ_s |F_n| [N].
    dt : float
        Time step [s].
    """
    sx = hist[0] + vtx * dt  # ξ += v_t Δt
    sy = hist[1] + vty * dt
    sz = hist[2] + vtz * dt
    sn = sx * nx + sy * ny + sz * nz  # ξ -= (ξ·n) n
    sx -= sn * nx
    sy -= sn * ny
    sz -= sn * nz
    s_mag = math.sqrt(sx * sx + sy * sy + sz * sz)
    if k_t * s_mag > f_limit:  # sliding: F_t = -μ_s|F_n| ξ/|ξ|, ξ = -F_t/k_t
        scale = f_limit / (k_t * s_mag)
        sx *= scale
        sy *= scale
        sz *= scale
        fx, fy, fz = -k_t * sx, -k_t * sy, -k_t * sz
    else:  # sticking: F_t = -k_t ξ - γ_t v_t, capped at μ_s|F_n|
        fx = -k_t * sx - gamma_t * vtx
        fy = -k_t * sy - gamma_t * vty
        fz = -k_t * sz - gamma_t * vtz
        f_mag = math.sqrt(fx * fx + fy * fy + fz * fz)
        if f_mag > f_limit:
            c = f_limit / f_mag
            fx *= c
            fy *= c
            fz *= c
    hist[0] = sx
    hist[1] = sy
    hist[2] = sz
    return fx, fy, fz
