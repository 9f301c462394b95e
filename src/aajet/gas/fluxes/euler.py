"""Exact Euler flux through a face: F(W)·n = (ρq, ρuq + p n, ρHq), q = u·n."""

from __future__ import annotations

import numba as nb


@nb.njit(cache=True, error_model="numpy", inline="always")
def euler_flux(
    rho: float, ux: float, uy: float, uz: float, p: float,
    nx: float, ny: float, nz: float, gamma: float,
) -> tuple[float, float, float, float, float]:  # fmt: skip
    """(ρq, ρu_x q + p n_x, ρu_y q + p n_y, ρu_z q + p n_z, (ρE + p) q) per unit area."""
    q = ux * nx + uy * ny + uz * nz
    m = rho * q
    rho_e = p / (gamma - 1.0) + 0.5 * rho * (ux * ux + uy * uy + uz * uz)
    return m, m * ux + p * nx, m * uy + p * ny, m * uz + p * nz, (rho_e + p) * q
