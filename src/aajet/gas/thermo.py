"""Ideal-gas equation of state and Sutherland viscosity (scalar Numba functions).

p = (γ − 1) ρ (E − ½|u|²), T = p / (ρ R), a = √(γ p / ρ), H = E + p/ρ.
μ(T) = μ_ref (T / T_ref)^{3/2} (T_ref + S) / (T + S) (Sutherland, Phil. Mag. 36 (1893) 507).
"""

from __future__ import annotations

import math

import numba as nb


@nb.njit(cache=True, error_model="numpy")
def sound_speed(rho: float, p: float, gamma: float) -> float:
    """a = √(γ p / ρ) [m/s]."""
    return math.sqrt(gamma * p / rho)


@nb.njit(cache=True, error_model="numpy")
def total_enthalpy(rho: float, ux: float, uy: float, uz: float, p: float, gamma: float) -> float:
    """H = γ/(γ−1) p/ρ + ½|u|² [J/kg]."""
    return gamma / (gamma - 1.0) * p / rho + 0.5 * (ux * ux + uy * uy + uz * uz)


@nb.njit(cache=True, error_model="numpy")
def total_energy(rho: float, ux: float, uy: float, uz: float, p: float, gamma: float) -> float:
    """E = p/((γ−1) ρ) + ½|u|² [J/kg]."""
    return p / ((gamma - 1.0) * rho) + 0.5 * (ux * ux + uy * uy + uz * uz)


@nb.njit(cache=True, error_model="numpy", inline="always")
def sutherland(t: float, mu_ref: float, t_ref: float, s: float) -> float:
    """μ = μ_ref (T/T_ref)^{3/2} (T_ref + S)/(T + S) [Pa s]."""
    x = t / t_ref
    return mu_ref * x * math.sqrt(x) * (t_ref + s) / (t + s)
