"""Fluid forces on the particles besides drag: pressure gradient, shear lift, Magnus lift.

All three are off by default (``[coupling]`` ``lift = "none"``, ``magnus = false``; the
pressure-gradient force only with model-A drag). Inputs are the gas quantities interpolated to
the particles with the kernel weights (:mod:`aajet.coupling.interpolate`); U_r = U_g − U_p.

Pressure gradient (model A only; with model B it is part of the drag closure, spec §1.1)::

    F_p = −V_p ∇p,   V_p = π d³/6

Saffman lift with Mei's correction (P. G. Saffman, J. Fluid Mech. 22 (1965) 385 and 31 (1968)
624; R. Mei, Int. J. Multiphase Flow 18 (1992) 145–147; in the form of C. Crowe, M.
Sommerfeld, Y. Tsuji, *Multiphase Flows with Droplets and Particles* (1998) §4.6 and OpenFOAM's
``SaffmanMeiLiftForce``), with ω = ∇ × U_g::

    Re_p = ρ d |U_r|/μ,   Re_ω = ρ |ω| d²/μ,   β = Re_ω / (2 Re_p),   α = 0.3314 √β
    C_ld = 6.46 [(1 − α) exp(−0.1 Re_p) + α]        Re_p ≤ 40
    C_ld = 6.46 · 0.0524 √(β Re_p)                    Re_p > 40
    F_L  = ρ V_p · 3 C_ld / (2π √Re_ω) · (U_r × ω)

(as Re_p → 0 this is Saffman's 1.615 μ d² |U_r| √(|ω|/ν), pushing a lagging particle towards
the faster gas). Magnus lift (S. I. Rubinow, J. B. Keller, J. Fluid Mech. 11 (1961) 447–459;
lift coefficient of C. Oesterlé, T. Bui Dinh, Exp. Fluids 25 (1998) 16–22), with the particle
spin relative to the gas Ω = ω_p − ω/2::

    Re_Ω = ρ |Ω| d²/μ,   C_LR = 0.45 + (Re_Ω/Re_p − 0.45) exp(−0.05684 Re_Ω^0.4 Re_p^0.3)
    F_M  = (π/8) C_LR ρ d² |U_r| (U_r × Ω)/|Ω|

which reduces to Rubinow–Keller's (π/8) ρ d³ (U_r × Ω) as Re_p → 0.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np


def _col(x: np.ndarray | float, n: int) -> np.ndarray:
    return np.ascontiguousarray(np.broadcast_to(np.asarray(x, dtype=np.float64), (n,)))


def _vec(x: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(np.asarray(x, dtype=np.float64).reshape(-1, 3))


def pressure_gradient_force(grad_p: np.ndarray, d: np.ndarray | float) -> np.ndarray:
    """F_p = −V_p ∇p [N], V_p = π d³/6 (use with model-A drag only).

    Parameters
    ----------
    grad_p : (n, 3) float64
        Gas pressure gradient at the particles [Pa/m].
    d : float or (n,) float64
        Particle diameters [m].
    """
    grad_p = _vec(grad_p)
    v_p = np.pi / 6.0 * _col(d, grad_p.shape[0]) ** 3  # V_p = π d³/6
    return -v_p[:, None] * grad_p  # F = −V_p ∇p


@nb.njit(cache=True, inline="always")
def _cross(a, b):
    return a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]


@nb.njit(cache=True, parallel=True)
def _saffman_mei(u_rel, vort, rho, mu, d):
    n = u_rel.shape[0]
    out = np.zeros((n, 3))
    for i in nb.prange(n):
        ur = math.sqrt(u_rel[i, 0] ** 2 + u_rel[i, 1] ** 2 + u_rel[i, 2] ** 2)
        w = math.sqrt(vort[i, 0] ** 2 + vort[i, 1] ** 2 + vort[i, 2] ** 2)
        if ur <= 0.0 or w <= 0.0:
            continue
        re_p = rho[i] * d[i] * ur / mu[i]  # Re_p = ρ d |U_r|/μ
        re_w = rho[i] * w * d[i] * d[i] / mu[i]  # Re_ω = ρ |ω| d²/μ
        beta = 0.5 * re_w / re_p  # β = Re_ω/(2 Re_p)
        if re_p <= 40.0:
            alpha = 0.3314 * math.sqrt(beta)
            c_ld = 6.46 * ((1.0 - alpha) * math.exp(-0.1 * re_p) + alpha)  # Mei (1992)
        else:
            c_ld = 6.46 * 0.0524 * math.sqrt(beta * re_p)
        v_p = math.pi / 6.0 * d[i] ** 3
        coef = rho[i] * v_p * 3.0 * c_ld / (2.0 * math.pi * math.sqrt(re_w))
        c0, c1, c2 = _cross(u_rel[i], vort[i])
        out[i, 0] = coef * c0  # F_L = ρ V_p 3 C_ld/(2π √Re_ω) (U_r × ω)
        out[i, 1] = coef * c1
        out[i, 2] = coef * c2
    return out


def saffman_mei_lift(
    u_rel: np.ndarray,
    vorticity: np.ndarray,
    rho: np.ndarray | float,
    mu: np.ndarray | float,
    d: np.ndarray | float,
) -> np.ndarray:
    """Saffman–Mei shear-lift force [N] (module docstring).

    Parameters
    ----------
    u_rel : (n, 3) float64
        Slip velocity U_r = U_g − U_p [m/s].
    vorticity : (n, 3) float64
        Gas vorticity ω = ∇ × U_g at the particles [1/s].
    rho, mu : float or (n,) float64
        Gas density [kg/m³] and dynamic viscosity [Pa s].
    d : float or (n,) float64
        Particle diameters [m].

    Returns
    -------
    (n, 3) float64
        F_L [N]; zero where U_r = 0 or ω = 0.
    """
    u_rel = _vec(u_rel)
    n = u_rel.shape[0]
    return _saffman_mei(u_rel, _vec(vorticity), _col(rho, n), _col(mu, n), _col(d, n))


@nb.njit(cache=True, parallel=True)
def _magnus(u_rel, spin, rho, mu, d):
    n = u_rel.shape[0]
    out = np.zeros((n, 3))
    for i in nb.prange(n):
        ur = math.sqrt(u_rel[i, 0] ** 2 + u_rel[i, 1] ** 2 + u_rel[i, 2] ** 2)
        om = math.sqrt(spin[i, 0] ** 2 + spin[i, 1] ** 2 + spin[i, 2] ** 2)
        if ur <= 0.0 or om <= 0.0:
            continue
        re_p = rho[i] * d[i] * ur / mu[i]  # Re_p = ρ d |U_r|/μ
        re_o = rho[i] * om * d[i] * d[i] / mu[i]  # Re_Ω = ρ |Ω| d²/μ
        # C_LR = 0.45 + (Re_Ω/Re_p − 0.45) exp(−0.05684 Re_Ω^0.4 Re_p^0.3)  (Oesterlé–Bui Dinh)
        c_lr = 0.45 + (re_o / re_p - 0.45) * math.exp(-0.05684 * re_o**0.4 * re_p**0.3)
        coef = 0.125 * math.pi * c_lr * rho[i] * d[i] * d[i] * ur / om
        c0, c1, c2 = _cross(u_rel[i], spin[i])
        out[i, 0] = coef * c0  # F_M = (π/8) C_LR ρ d² |U_r| (U_r × Ω)/|Ω|
        out[i, 1] = coef * c1
        out[i, 2] = coef * c2
    return out


def magnus_lift(
    u_rel: np.ndarray,
    vorticity: np.ndarray,
    particle_angular_velocity: np.ndarray,
    rho: np.ndarray | float,
    mu: np.ndarray | float,
    d: np.ndarray | float,
) -> np.ndarray:
    """Magnus (rotation) lift force [N] (module docstring).

    Parameters
    ----------
    u_rel : (n, 3) float64
        Slip velocity U_r = U_g − U_p [m/s].
    vorticity : (n, 3) float64
        Gas vorticity ω = ∇ × U_g at the particles [1/s].
    particle_angular_velocity : (n, 3) float64
        Particle spin ω_p [rad/s].
    rho, mu : float or (n,) float64
        Gas density [kg/m³] and dynamic viscosity [Pa s].
    d : float or (n,) float64
        Particle diameters [m].

    Returns
    -------
    (n, 3) float64
        F_M [N]; zero where U_r = 0 or Ω = ω_p − ω/2 = 0.
    """
    u_rel = _vec(u_rel)
    n = u_rel.shape[0]
    spin = np.ascontiguousarray(_vec(particle_angular_velocity) - 0.5 * _vec(vorticity))  # Ω
    return _magnus(u_rel, spin, _col(rho, n), _col(mu, n), _col(d, n))
