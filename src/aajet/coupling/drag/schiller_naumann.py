"""Schiller–Naumann single-sphere drag (no voidage function).

::

    Re_p = ρ_g d |U_r| / μ
    C_d  = 24/Re_p (1 + 0.15 Re_p^0.687)   for Re_p < 1000;   C_d = 0.44 above
    F_A  = (π/8) C_d ρ_g d² |U_r| U_r,      F_B = F_A / ε

Source: L. Schiller, A. Naumann, "Über die grundlegenden Berechnungen bei der
Schwerkraftaufbereitung", Z. Ver. Dtsch. Ing. 77 (1933) 318–320; the 0.44 Newton plateau as
in C. Crowe, M. Sommerfeld, Y. Tsuji, *Multiphase Flows with Droplets and Particles* (1998)
§4.2. The force is the single-sphere drag; model B divides it by ε like every law here
(F_B = F_A/ε, Zhou, Kuang, Chu & Yu 2010, J. Fluid Mech. 661:482), which is exact at ε = 1.
"""

from __future__ import annotations

import math

import numba
import numpy as np

NAME = "schiller_naumann"
ID = 1


@numba.njit(cache=True, inline="always")
def drag_coefficient_speed(re, u_r, rho, mu, d):
    """C_d |U_r| [m/s] of the Schiller–Naumann law at Re_p = ρ d |U_r|/μ (finite at Re_p = 0)."""
    if re < 1000.0:
        return 24.0 * mu / (rho * d) * (1.0 + 0.15 * re**0.687)  # 24/Re (1 + 0.15 Re^0.687) |U_r|
    return 0.44 * u_r  # C_d = 0.44


@numba.njit(cache=True)
def coefficient(u_r, eps, rho, mu, d, model_a=False, stokes_branch=False):
    """Drag coefficient β [kg/s] with F = β U_r (``stokes_branch`` is ignored).

    Parameters
    ----------
    u_r : float
        Slip speed |U_r| [m/s].
    eps : float
        Gas void fraction [-] (only the model-B factor 1/ε).
    rho, mu, d : float
        Gas density [kg/m³], viscosity [Pa s], particle diameter [m].
    model_a : bool
        Return F_A instead of F_B = F_A/ε.
    stokes_branch : bool
        Unused.
    """
    re = rho * d * u_r / mu  # Re_p = ρ d |U_r| / μ
    beta = 0.125 * math.pi * rho * d * d * drag_coefficient_speed(re, u_r, rho, mu, d)
    return beta if model_a else beta / eps  # F_B = F_A / ε


@numba.njit(cache=True)
def force(u_r, eps, rho, mu, d, model_a=False, stokes_branch=False):
    """Drag force F = β U_r [N] for the slip vector ``u_r`` (3,) [m/s]."""
    mag = math.sqrt(u_r[0] * u_r[0] + u_r[1] * u_r[1] + u_r[2] * u_r[2])
    return coefficient(mag, eps, rho, mu, d, model_a, stokes_branch) * np.asarray(u_r)
