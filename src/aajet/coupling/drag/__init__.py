"""Drag laws, registered by name (config value = registry key = module name).

``di_felice`` (default; Zhu et al. 2021 Eqs. 11–13), ``schiller_naumann``, ``gidaspow``,
``beetstra`` and ``koch_hill``. Every law is a scalar njit function with the signature

    coefficient(|U_r|, ε, ρ_g, μ, d, model_a, stokes_branch) → β [kg/s],   F = β U_r

(``stokes_branch`` only affects ``di_felice``), plus ``force(U_r, …)`` for one slip vector.
Numba kernels cannot take Python callables cheaply, so a name maps to an integer id that
:func:`drag_coefficient` dispatches on. All laws use the same model-A/model-B convention:
F_A is the drag alone (the gas momentum equation then carries −ε∇p and the particle also feels
−V_p∇p, :func:`aajet.coupling.forces.pressure_gradient_force`); model B (the default, spec
§1.1/§1.3) returns F_B = F_A/ε, which includes the pressure-gradient part (Zhou, Kuang, Chu &
Yu 2010, J. Fluid Mech. 661:482; CFDEMcoupling ``modelType B``).
"""

from __future__ import annotations

import numba as nb
import numpy as np

from aajet.coupling.drag import beetstra, di_felice, gidaspow, koch_hill, schiller_naumann

#: name → module; the module's ``ID`` is the dispatch id.
DRAG_MODULES = {m.NAME: m for m in (di_felice, schiller_naumann, gidaspow, beetstra, koch_hill)}
#: name → dispatch id.
DRAG_LAWS: dict[str, int] = {name: m.ID for name, m in DRAG_MODULES.items()}

_DI_FELICE = di_felice.ID
_SCHILLER_NAUMANN = schiller_naumann.ID
_GIDASPOW = gidaspow.ID
_BEETSTRA = beetstra.ID


def drag_law_id(name: str) -> int:
    """Dispatch id of drag law ``name``; ValueError listing the known names if unknown."""
    try:
        return DRAG_LAWS[name]
    except KeyError:
        raise ValueError(f"unknown drag law {name!r}; known: {', '.join(DRAG_LAWS)}") from None


@nb.njit(cache=True)
def drag_coefficient(law, u_r, eps, rho, mu, d, model_a, stokes_branch):
    """β [kg/s] of drag law ``law`` (id) for slip speed ``u_r`` [m/s]; see the module doc."""
    if law == _DI_FELICE:
        return di_felice.coefficient(u_r, eps, rho, mu, d, model_a, stokes_branch)
    if law == _SCHILLER_NAUMANN:
        return schiller_naumann.coefficient(u_r, eps, rho, mu, d, model_a, stokes_branch)
    if law == _GIDASPOW:
        return gidaspow.coefficient(u_r, eps, rho, mu, d, model_a, stokes_branch)
    if law == _BEETSTRA:
        return beetstra.coefficient(u_r, eps, rho, mu, d, model_a, stokes_branch)
    return koch_hill.coefficient(u_r, eps, rho, mu, d, model_a, stokes_branch)


@nb.njit(cache=True, parallel=True)
def _drag_forces(law, u_rel, eps, rho, mu, d, model_a, stokes_branch):
    n = u_rel.shape[0]
    force = np.zeros((n, 3))
    beta = np.zeros(n)
    for i in nb.prange(n):
        mag = np.sqrt(u_rel[i, 0] ** 2 + u_rel[i, 1] ** 2 + u_rel[i, 2] ** 2)
        b = drag_coefficient(law, mag, eps[i], rho[i], mu[i], d[i], model_a, stokes_branch)
        beta[i] = b
        for a in range(3):
            force[i, a] = b * u_rel[i, a]  # F = β U_r
    return force, beta


def drag_forces(
    law: int,
    u_rel: np.ndarray,
    eps: np.ndarray | float,
    rho: np.ndarray | float,
    mu: np.ndarray | float,
    d: np.ndarray | float,
    model_a: bool = False,
    stokes_branch: bool = False,
) -> tuple[np.ndarray, np.ndarray]:
    """Drag force and coefficient of every particle.

    Parameters
    ----------
    law : int
        Drag-law id (:func:`drag_law_id`).
    u_rel : (n, 3) float64
        Slip velocity Ũ_r = U_g(x_p) − U_p [m/s] (Zhu et al. 2021 Eq. 16).
    eps : float or (n,) float64
        Gas void fraction seen by each particle (Eq. 17 ε̃) [-], > 0.
    rho : float or (n,) float64
        Gas density at the particle [kg/m³].
    mu : float or (n,) float64
        Gas dynamic viscosity at the particle [Pa s].
    d : float or (n,) float64
        Particle diameter [m].
    model_a : bool
        Model-A drag (F_A) instead of model B (F_B = F_A/ε).
    stokes_branch : bool
        Di Felice only: C_d = 24/Re_p for Re_p ≤ 1.

    Returns
    -------
    force : (n, 3) float64
        F_i = β_i Ũ_r,i [N], the fluid force on each particle.
    beta : (n,) float64
        β_i [kg/s], for a semi-implicit treatment of the drag.
    """
    u_rel = np.ascontiguousarray(u_rel, dtype=np.float64).reshape(-1, 3)
    n = u_rel.shape[0]

    def col(x: np.ndarray | float) -> np.ndarray:
        return np.ascontiguousarray(np.broadcast_to(np.asarray(x, dtype=np.float64), (n,)))

    return _drag_forces(
        int(law), u_rel, col(eps), col(rho), col(mu), col(d), bool(model_a), bool(stokes_branch)
    )


__all__ = ["DRAG_LAWS", "DRAG_MODULES", "drag_coefficient", "drag_forces", "drag_law_id"]
