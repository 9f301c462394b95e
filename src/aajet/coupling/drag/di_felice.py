"""Di Felice (1994) drag with the Dallavalle single-sphere drag coefficient.

Zhu et al. 2021 Eqs. 11–13, as implemented in CFDEMcoupling ``DiFeliceDrag.C``
(docs/physics.md §1.3)::

    Re_p = ε ρ_g d |U_r| / μ
    C_d  = (0.63 + 4.8 / √Re_p)²                      (Dallavalle; all Re_p by default)
    C_d  = 24 / Re_p  for Re_p ≤ 1                     (``stokes_branch``: the paper's Eq. 12)
    χ    = 3.7 − 0.65 exp[−(1.5 − log₁₀ Re_p)² / 2]
    F    = (1/8) C_d ρ_g π d² |U_r| U_r ε^(1−χ)        (model B, the default)
    F    = (1/8) C_d ρ_g π d² |U_r| U_r ε^(2−χ)        (model A: F_A = ε F_B)

Source: R. Di Felice, "The voidage function for fluid-particle interaction systems",
Int. J. Multiphase Flow 20 (1994) 153–159; J. M. DallaValle, *Micromeritics* (1948).
With model B the gas momentum equation carries −∇p (not −ε∇p) and the pressure-gradient force
on the particle is part of this closure (spec §1.1). The piecewise Stokes branch is
discontinuous at Re_p = 1 (24 vs 29.6).
"""

from __future__ import annotations

import math

import numba
import numpy as np

NAME = "di_felice"
ID = 0


@numba.njit(cache=True, inline="always")
def chi(re):
    """Voidage exponent χ(Re_p) = 3.7 − 0.65 exp[−(1.5 − log₁₀ Re_p)²/2] [-]; 3.7 at Re_p = 0."""
    if re <= 0.0:
        return 3.7
    t = 1.5 - math.log10(re)
    return 3.7 - 0.65 * math.exp(-0.5 * t * t)


@numba.njit(cache=True)
def coefficient(u_r, eps, rho, mu, d, model_a=False, stokes_branch=False):
    """Drag coefficient β [kg/s] with F = β U_r.

    Parameters
    ----------
    u_r : float
        Slip speed |U_r| = |U_g − U_p| [m/s].
    eps : float
        Gas void fraction ε (Eq. 17 ε̃ in the semi-resolved scheme) [-].
    rho : float
        Gas density ρ_g [kg/m³].
    mu : float
        Gas dynamic viscosity μ [Pa s].
    d : float
        Particle diameter [m].
    model_a : bool
        Use the model-A exponent 2 − χ instead of model B's 1 − χ.
    stokes_branch : bool
        Use C_d = 24/Re_p for Re_p ≤ 1.
    """
    re = eps * rho * d * u_r / mu  # Re_p = ε ρ d |U_r| / μ
    if stokes_branch and re <= 1.0:
        cd_u = 24.0 * mu / (eps * rho * d)  # C_d |U_r| = (24/Re_p) |U_r|
    else:
        s = 0.63 * math.sqrt(u_r) + 4.8 * math.sqrt(mu / (eps * rho * d))
        cd_u = s * s  # C_d |U_r| = (0.63 + 4.8/√Re_p)² |U_r|
    x = chi(re)
    exponent = 2.0 - x if model_a else 1.0 - x
    return 0.125 * math.pi * rho * d * d * cd_u * eps**exponent  # β = C_d ρ π d² |U_r| ε^(1−χ)/8


@numba.njit(cache=True)
def force(u_r, eps, rho, mu, d, model_a=False, stokes_branch=False):
    """Drag force F = β U_r [N] for the slip vector ``u_r`` (3,) [m/s]; see :func:`coefficient`."""
    mag = math.sqrt(u_r[0] * u_r[0] + u_r[1] * u_r[1] + u_r[2] * u_r[2])
    return coefficient(mag, eps, rho, mu, d, model_a, stokes_branch) * np.asarray(u_r)
