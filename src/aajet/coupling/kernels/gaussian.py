"""Truncated Gaussian smoothing kernel, the kernel of the earlier semi-resolved method.

With H the support radius, κ the support factor and h = H/κ (h = d for the paper's κ = 3 and
no wall extension), docs/physics.md §2.3 (ASSUMED form, after the SPH Gaussian of Liu & Liu)::

    W(r; H) = exp(−(r/h)²) / (π^{D/2} h^D),   r ≤ H;   W = 0 for r > H
    D = 1: 1/(√π h),   D = 2: 1/(π h²),   D = 3: 1/(π^{3/2} h³)

Source: G. R. Liu, M. B. Liu, *Smoothed Particle Hydrodynamics: a meshfree particle method*,
World Scientific (2003) §3.3; used by Z. Wang, Y. Teng, M. Liu, "A semi-resolved CFD-DEM
approach for particulate flows with kernel based approximation and Hilbert curve based
searching strategy", J. Comput. Phys. 384 (2019) 151–169. The kernel is normalised over all
space; truncated at H = κh it keeps the mass erf(κ) (1-D), 1 − e^{−κ²} (2-D) and
erf(κ) − (2κ/√π) e^{−κ²} (3-D; 0.99956 for κ = 3) and jumps to zero at H (W(H)/W(0) = e^{−κ²}).
"""

from __future__ import annotations

import math

import numba

NAME = "gaussian"
ID = 1

_SQRT_PI = math.sqrt(math.pi)


@numba.njit(cache=True, inline="always")
def normalisation(h, dim):
    """1/(π^{D/2} h^D) [m^-dim] for the smoothing length h [m]."""
    if dim == 1:
        return 1.0 / (_SQRT_PI * h)  # 1/(√π h)
    if dim == 2:
        return 1.0 / (math.pi * h * h)  # 1/(π h²)
    return 1.0 / (math.pi * _SQRT_PI * h * h * h)  # 1/(π^{3/2} h³)


@numba.njit(cache=True, inline="always")
def value(r, support, dim, kappa):
    """W(r; H) [m^-dim]; zero for r > H.

    Parameters
    ----------
    r : float
        Distance from the particle centre [m], ≥ 0.
    support : float
        Support radius H [m].
    dim : int
        Space dimension 1, 2 or 3.
    kappa : float
        Support factor κ = H/h [-].
    """
    if r > support:
        return 0.0
    h = support / kappa
    q = r / h
    return normalisation(h, dim) * math.exp(-q * q)  # exp(−(r/h)²)/(π^{D/2} h^D)


@numba.njit(cache=True, inline="always")
def derivative(r, support, dim, kappa):
    """dW/dr = −(2r/h²) W [m^-(dim+1)]; zero for r > H."""
    if r > support:
        return 0.0
    h = support / kappa
    return -2.0 * r / (h * h) * value(r, support, dim, kappa)


@numba.njit(cache=True, inline="always")
def second_derivative(r, support, dim, kappa):
    """d²W/dr² = (4r²/h⁴ − 2/h²) W [m^-(dim+2)]; zero for r > H."""
    if r > support:
        return 0.0
    h = support / kappa
    h2 = h * h
    return (4.0 * r * r / (h2 * h2) - 2.0 / h2) * value(r, support, dim, kappa)


def truncated_mass(kappa: float, dim: int) -> float:
    """∫ W dV over the ball r ≤ κh of the untruncated kernel [-] (analytic).

    1-D: erf(κ); 2-D: 1 − exp(−κ²); 3-D: erf(κ) − (2κ/√π) exp(−κ²).
    """
    if dim == 1:
        return math.erf(kappa)
    if dim == 2:
        return 1.0 - math.exp(-kappa * kappa)
    return math.erf(kappa) - 2.0 * kappa / _SQRT_PI * math.exp(-kappa * kappa)
