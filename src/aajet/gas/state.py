"""Layout of the gas state and the conserved → primitive conversion.

Conserved state per cell (``q``, shape (n_cells, n_var)), all multiplied by the gas volume
fraction ε: ε(ρ, ρu_x, ρu_y, ρu_z, ρE) and, with k–ε, ε(ρk, ρε_t); E excludes k.
Primitive state (``w``): (ρ, u_x, u_y, u_z, p) and (k, ε_t).
"""

from __future__ import annotations

import numba as nb
import numpy as np

from aajet.gas.thermo import sutherland

#: Indices of the variables in the state arrays (same slots for q and w).
RHO, UX, UY, UZ, P, K, EPS = 0, 1, 2, 3, 4, 5, 6
#: Conserved-state names of the same slots.
MX, MY, MZ, ENERGY = 1, 2, 3, 4
N_FLOW = 5


@nb.njit(cache=True, error_model="numpy", inline="always")
def primitive_of_cell(
    q: np.ndarray, void: np.ndarray, c: int, gamma: float, gas_constant: float,
    mu_ref: float, t_ref: float, s_suth: float, rho_floor: float, p_floor: float,
    k_floor: float, eps_floor: float, w: np.ndarray, temperature: np.ndarray, mu: np.ndarray,
    n_floored: np.ndarray,
) -> None:  # fmt: skip
    """Primitives of cell c from q (see :func:`conserved_to_primitive`)."""
    nv = q.shape[1]
    flag = 0
    rho = q[c, 0] / void[c]
    if rho < rho_floor:
        rho = rho_floor
        flag = 1
    inv = 1.0 / (rho * void[c])
    ux = q[c, 1] * inv
    uy = q[c, 2] * inv
    uz = q[c, 3] * inv
    p = (gamma - 1.0) * (q[c, 4] / void[c] - 0.5 * rho * (ux * ux + uy * uy + uz * uz))
    if p < p_floor:
        p = p_floor
        flag = 1
    w[c, 0] = rho
    w[c, 1] = ux
    w[c, 2] = uy
    w[c, 3] = uz
    w[c, 4] = p
    if nv > 5:
        k = q[c, 5] * inv
        e = q[c, 6] * inv
        w[c, 5] = k if k > k_floor else k_floor
        w[c, 6] = e if e > eps_floor else eps_floor
    t = p / (rho * gas_constant)
    temperature[c] = t
    mu[c] = sutherland(t, mu_ref, t_ref, s_suth)
    n_floored[c] = flag


@nb.njit(cache=True, parallel=True, error_model="numpy")
def conserved_to_primitive(
    q: np.ndarray,
    void: np.ndarray,
    gamma: float,
    gas_constant: float,
    mu_ref: float,
    t_ref: float,
    s_suth: float,
    rho_floor: float,
    p_floor: float,
    k_floor: float,
    eps_floor: float,
    w: np.ndarray,
    temperature: np.ndarray,
    mu: np.ndarray,
    n_floored: np.ndarray,
) -> None:
    """Fill ``w``, T [K] and μ [Pa s] from ``q`` and the void fraction ε.

    ρ = q₀/ε, u = q₁..₃/q₀, p = (γ−1)(q₄ − ½|q₁..₃|²/q₀)/ε, k = q₅/q₀, ε_t = q₆/q₀. Values
    below the floors are raised to them and counted in ``n_floored[cell]`` (1 or 0).
    """
    for c in nb.prange(q.shape[0]):
        primitive_of_cell(
            q, void, c, gamma, gas_constant, mu_ref, t_ref, s_suth, rho_floor, p_floor,
            k_floor, eps_floor, w, temperature, mu, n_floored,
        )  # fmt: skip


@nb.njit(cache=True, parallel=True, error_model="numpy")
def primitive_to_conserved(w: np.ndarray, void: np.ndarray, gamma: float, q: np.ndarray) -> None:
    """Fill ``q`` = ε(ρ, ρu, ρE, ρk, ρε_t) from ``w``."""
    n = w.shape[0]
    nv = w.shape[1]
    for c in nb.prange(n):
        rho = w[c, 0]
        ux, uy, uz, p = w[c, 1], w[c, 2], w[c, 3], w[c, 4]
        er = void[c] * rho
        q[c, 0] = er
        q[c, 1] = er * ux
        q[c, 2] = er * uy
        q[c, 3] = er * uz
        q[c, 4] = void[c] * (p / (gamma - 1.0) + 0.5 * rho * (ux * ux + uy * uy + uz * uz))
        for v in range(5, nv):
            q[c, v] = er * w[c, v]
