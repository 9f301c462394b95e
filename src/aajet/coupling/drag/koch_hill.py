"""Koch–Hill drag (lattice-Boltzmann fits of Hill, Koch & Ladd 2001).

With φ = 1 − ε and Re = ε ρ_g d |U_r| / μ (diameter-based; Koch & Hill use the radius, hence
the factor 0.5 below)::

    F0 = [1 + 3 √(φ/2) + (135/64) φ ln φ + 16.14 φ] / [1 + 0.681 φ − 8.48 φ² + 8.16 φ³]
                                                               for φ < 0.4
    F0 = 10 φ / ε³                                             for φ ≥ 0.4
    F3 = 0.0673 + 0.212 φ + 0.0232 / ε⁵
    F_A = 3π μ d ε² (F0 + 0.5 F3 Re) U_r,     F_B = F_A / ε

i.e. β_g = 18 μ ε² φ (F0 + 0.5 F3 Re)/d² per unit mixture volume. At ε = 1 (F0 = 1,
F3 = 0.0905) it reduces to 3π μ d (1 + 0.04525 Re), the dilute limit of the fit — Stokes drag
as Re → 0 (the fit is not a single-sphere law at finite Re).

Source: D. L. Koch, R. J. Hill, "Inertial effects in suspension and porous-media flows",
Annu. Rev. Fluid Mech. 33 (2001) 619–647; R. J. Hill, D. L. Koch, A. J. C. Ladd,
J. Fluid Mech. 448 (2001) 213–241 and 243–278; S. Benyahia, M. Syamlal, T. J. O'Brien, Powder
Technol. 162 (2006) 166–174. Implementation reference: CFDEMcoupling ``KochHillDrag.C``
(van Buijtenen et al., Chem. Eng. Sci. 66 (2011) 2368).
"""

from __future__ import annotations

import math

import numba
import numpy as np

NAME = "koch_hill"
ID = 4


@numba.njit(cache=True)
def normalised_drag(eps, re):
    """F0 + 0.5 F3 Re of the Koch–Hill fit [-]."""
    phi = max(1.0 - eps, 0.0)
    if phi < 0.4:
        log_term = (135.0 / 64.0) * phi * math.log(phi) if phi > 0.0 else 0.0  # φ ln φ → 0
        f0 = (1.0 + 3.0 * math.sqrt(0.5 * phi) + log_term + 16.14 * phi) / (
            1.0 + 0.681 * phi - 8.48 * phi * phi + 8.16 * phi * phi * phi
        )
    else:
        f0 = 10.0 * phi / (eps * eps * eps)  # F0 = 10 φ / ε³
    f3 = 0.0673 + 0.212 * phi + 0.0232 / eps**5  # F3 = 0.0673 + 0.212 φ + 0.0232/ε⁵
    return f0 + 0.5 * f3 * re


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
    re = eps * rho * d * u_r / mu  # Re = ε ρ d |U_r| / μ
    beta = 3.0 * math.pi * mu * d * eps * eps * normalised_drag(eps, re)  # 3πμd ε² (F0+F3 Re/2)
    return beta if model_a else beta / eps  # F_B = F_A / ε


@numba.njit(cache=True)
def force(u_r, eps, rho, mu, d, model_a=False, stokes_branch=False):
    """Drag force F = β U_r [N] for the slip vector ``u_r`` (3,) [m/s]."""
    mag = math.sqrt(u_r[0] * u_r[0] + u_r[1] * u_r[1] + u_r[2] * u_r[2])
    return coefficient(mag, eps, rho, mu, d, model_a, stokes_branch) * np.asarray(u_r)
