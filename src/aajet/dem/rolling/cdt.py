"""Constant directional torque (CDT) rolling friction, LIGGGHTS ``src/rolling_model_cdt.h``.

Goniva et al., Particuology 10 (2012) 582 (paper ref. [48])::

    T_r = μ_r (k_n δ_n) R* ω_rel / |ω_rel|,   normal (torsion) component removed,
    ω_rel = ω_i - ω_j;  torque on i: -T_r, on j: +T_r.
"""

from __future__ import annotations

import math

import numba


@numba.njit(cache=True, inline="always")
def cdt_torque(wx, wy, wz, nx, ny, nz, f_elastic, r_star, mu_r):
    """Rolling-resistance torque T_r [N m]; the torque on particle i is -T_r.

    Parameters
    ----------
    wx, wy, wz : float
        Relative angular velocity ω_i - ω_j [rad/s].
    nx, ny, nz : float
        Unit contact normal.
    f_elastic : float
        Elastic normal force k_n δ_n [N].
    r_star : float
        Effective radius [m].
    mu_r : float
        Rolling friction coefficient [-].
    """
    wmag = math.sqrt(wx * wx + wy * wy + wz * wz)
    if wmag == 0.0:
        return 0.0, 0.0, 0.0
    s = mu_r * f_elastic * r_star / wmag  # T_r = μ_r k_n δ_n R* ω/|ω|
    tx, ty, tz = s * wx, s * wy, s * wz
    tn = tx * nx + ty * ny + tz * nz  # remove the torsion part
    return tx - tn * nx, ty - tn * ny, tz - tn * nz
