"""Elastic–plastic spring–dashpot rolling friction, variant 2 (LIGGGHTS
``src/rolling_model_epsd2.h``; Iwashita & Oda 1998 without the dashpot)::

    k_r = k_t R*²
    M_r ← M_r + k_r Δt ω_t,        ω_t = tangential part of ω_i - ω_j
    |M_r| ≤ μ_r |F_n| R*           (fully mobilised torque)
    torque on i: -M_r, on j: +M_r.

The stored torque is also projected onto the current tangent plane (LIGGGHTS does not), so a
contact that rotates never accumulates a torsional component.
"""

from __future__ import annotations

import math

import numba


@numba.njit(cache=True, inline="always")
def epsd2_torque(hist, wx, wy, wz, nx, ny, nz, k_t, f_normal_abs, r_star, mu_r, dt):
    """Update the rolling spring torque ``hist[3:6]`` and return it [N m] (torque on i: -M_r).

    Parameters
    ----------
    hist : (6,) float array
        Contact history; entries 3–5 hold M_r [N m] (updated in place).
    wx, wy, wz : float
        Relative angular velocity ω_i - ω_j [rad/s].
    nx, ny, nz : float
        Unit contact normal.
    k_t : float
        Tangential stiffness of the contact [N/m].
    f_normal_abs : float
        |F_n| [N].
    r_star : float
        Effective radius [m].
    mu_r : float
        Rolling friction coefficient [-].
    dt : float
        Time step [s].
    """
    wn = wx * nx + wy * ny + wz * nz
    k_r = k_t * r_star * r_star  # k_r = k_t R*²
    mx = hist[3] + k_r * dt * (wx - wn * nx)  # M_r += k_r Δt ω_t
    my = hist[4] + k_r * dt * (wy - wn * ny)
    mz = hist[5] + k_r * dt * (wz - wn * nz)
    mn = mx * nx + my * ny + mz * nz
    mx -= mn * nx
    my -= mn * ny
    mz -= mn * nz
    mmag = math.sqrt(mx * mx + my * my + mz * mz)
    m_max = mu_r * f_normal_abs * r_star  # |M_r| ≤ μ_r |F_n| R*
    if mmag > m_max:
        s = m_max / mmag
        mx *= s
        my *= s
        mz *= s
    hist[3] = mx
    hist[4] = my
    hist[5] = mz
    return mx, my, mz
