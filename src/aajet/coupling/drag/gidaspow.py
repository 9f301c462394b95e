"""Gidaspow drag: Ergun below ε = 0.8, Wen–Yu above.

Interphase momentum-exchange coefficient β_g per unit mixture volume, and the force on one
particle F_A = β_g V_p / (1 − ε) U_r (model A; model B: F_B = F_A/ε)::

    ε < 0.8 (Ergun):   β_g = 150 (1 − ε)² μ / (ε d²) + 1.75 (1 − ε) ρ_g |U_r| / d
    ε ≥ 0.8 (Wen–Yu):  β_g = (3/4) C_d ε (1 − ε) ρ_g |U_r| ε^(−2.65) / d,
                       C_d = 24/Re_ε (1 + 0.15 Re_ε^0.687) for Re_ε < 1000, 0.44 above,
                       Re_ε = ε ρ_g d |U_r| / μ

so per particle  β = V_p [150 (1 − ε) μ/(ε d²) + 1.75 ρ_g |U_r|/d]  (Ergun) and
β = (π/8) C_d ρ_g d² |U_r| ε^(−1.65)  (Wen–Yu), which at ε = 1 is the single-sphere drag.

Source: D. Gidaspow, *Multiphase Flow and Fluidization*, Academic Press (1994) ch. 5;
S. Ergun, Chem. Eng. Prog. 48 (1952) 89–94; C. Y. Wen, Y. H. Yu, Chem. Eng. Prog. Symp. Ser.
62 (1966) 100–111. Implementation reference: CFDEMcoupling ``GidaspowDrag.C`` (which omits the
0.44 plateau). The law is discontinuous at ε = 0.8, as published.
"""

from __future__ import annotations

import math

import numba
import numpy as np

NAME = "gidaspow"
ID = 2

#: Void fraction at which the law switches from Ergun to Wen–Yu.
SWITCH_VOID_FRACTION = 0.8


@numba.njit(cache=True)
def coefficient(u_r, eps, rho, mu, d, model_a=False, stokes_branch=False):
    """Drag coefficient β [kg/s] with F = β U_r (``stokes_branch`` is ignored).

    Parameters
    ----------
    u_r : float
        Slip speed |U_r| [m/s].
    eps : float
        Gas void fraction ε [-].
    rho, mu, d : float
        Gas density [kg/m³], viscosity [Pa s], particle diameter [m].
    model_a : bool
        Return F_A instead of F_B = F_A/ε.
    stokes_branch : bool
        Unused.
    """
    v_p = math.pi / 6.0 * d * d * d
    if eps < SWITCH_VOID_FRACTION:
        # β = V_p [150 (1 − ε) μ/(ε d²) + 1.75 ρ |U_r|/d]            (Ergun, β_g V_p/(1 − ε))
        beta = v_p * (150.0 * (1.0 - eps) * mu / (eps * d * d) + 1.75 * rho * u_r / d)
    else:
        re = eps * rho * d * u_r / mu  # Re_ε = ε ρ d |U_r| / μ
        if re < 1000.0:
            cd_u = 24.0 * mu / (eps * rho * d) * (1.0 + 0.15 * re**0.687)  # C_d |U_r|
        else:
            cd_u = 0.44 * u_r
        beta = 0.125 * math.pi * rho * d * d * cd_u * eps**-1.65  # (π/8) C_d ρ d² |U_r| ε^−1.65
    return beta if model_a else beta / eps  # F_B = F_A / ε


@numba.njit(cache=True)
def force(u_r, eps, rho, mu, d, model_a=False, stokes_branch=False):
    """Drag force F = β U_r [N] for the slip vector ``u_r`` (3,) [m/s]."""
    mag = math.sqrt(u_r[0] * u_r[0] + u_r[1] * u_r[1] + u_r[2] * u_r[2])
    return coefficient(mag, eps, rho, mu, d, model_a, stokes_branch) * np.asarray(u_r)
