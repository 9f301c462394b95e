"""Beetstra, van der Hoef & Kuipers (2007) drag for mono-disperse arrays of spheres.

Lattice-Boltzmann fit, Eq. 16 of the paper, with φ = 1 − ε and Re = ε ρ_g d |U_r| / μ
(superficial-velocity Reynolds number)::

    F(φ, Re) = 10 φ/ε² + ε² (1 + 1.5 √φ)
               + [0.413 Re / (24 ε²)] [1/ε + 3 ε φ + 8.4 Re^(−0.343)]
                 / [1 + 10^(3φ) Re^(−(1 + 4φ)/2)]
    F_A = 3π μ d ε F(φ, Re) U_r,       F_B = F_A / ε

At φ = 0 this is Beetstra's single-sphere law F = 1 + (0.413 Re/24)(1 + 8.4 Re^−0.343)
/ (1 + Re^−1/2), i.e. C_d = 24 F / Re.

Source: R. Beetstra, M. A. van der Hoef, J. A. M. Kuipers, "Drag force of intermediate
Reynolds number flow past mono- and bidisperse arrays of spheres", AIChE J. 53 (2007)
489–501. Implementation reference (normalisation 3πμdε, model B /ε): CFDEMcoupling-PFM
``BeetstraDrag.C``.
"""

from __future__ import annotations

import math

import numba
import numpy as np

NAME = "beetstra"
ID = 3


@numba.njit(cache=True)
def normalised_drag(eps, re):
    """Beetstra's F(φ, Re), the drag normalised by the Stokes drag 3πμ d ε |U_r| [-]."""
    phi = max(1.0 - eps, 0.0)
    f = 10.0 * phi / (eps * eps) + eps * eps * (1.0 + 1.5 * math.sqrt(phi))
    if re > 0.0:
        num = 0.413 * re / (24.0 * eps * eps) * (1.0 / eps + 3.0 * eps * phi + 8.4 * re**-0.343)
        den = 1.0 + 10.0 ** (3.0 * phi) * re ** (-0.5 * (1.0 + 4.0 * phi))
        f += num / den
    return f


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
    beta = 3.0 * math.pi * mu * d * eps * normalised_drag(eps, re)  # β_A = 3π μ d ε F
    return beta if model_a else beta / eps  # F_B = F_A / ε


@numba.njit(cache=True)
def force(u_r, eps, rho, mu, d, model_a=False, stokes_branch=False):
    """Drag force F = β U_r [N] for the slip vector ``u_r`` (3,) [m/s]."""
    mag = math.sqrt(u_r[0] * u_r[0] + u_r[1] * u_r[1] + u_r[2] * u_r[2])
    return coefficient(mag, eps, rho, mu, d, model_a, stokes_branch) * np.asarray(u_r)
