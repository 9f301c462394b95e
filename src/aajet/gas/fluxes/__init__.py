"""Convective (inviscid) flux functions, registered by name.

Config value = registry key = module name: ``ausm_plus_up`` (default), ``hllc``, ``rusanov``.
Numba kernels cannot take Python callables cheaply, so each name maps to an integer id that the
face kernel (:mod:`aajet.gas.face_fluxes`) dispatches on; each scheme's formula lives in its own
module as a scalar njit function with the signature

    flux(ρ_L, u_L, v_L, w_L, p_L, ρ_R, u_R, v_R, w_R, p_R, n_x, n_y, n_z, γ, M_∞)
        → (F_ρ, F_ρu, F_ρv, F_ρw, F_ρE)  per unit face area,

n the unit normal from L to R.
"""

from __future__ import annotations

from aajet.gas.fluxes import ausm_plus_up, hllc, rusanov

#: name → module; the module's ``ID`` is the kernel's dispatch id.
FLUX_MODULES = {m.NAME: m for m in (ausm_plus_up, hllc, rusanov)}
FLUXES: dict[str, int] = {name: m.ID for name, m in FLUX_MODULES.items()}


def flux_id(name: str) -> int:
    """Integer id of a flux scheme; raises ValueError listing the known names."""
    try:
        return FLUXES[name]
    except KeyError:
        raise ValueError(f"unknown flux {name!r}; known: {', '.join(FLUXES)}") from None


__all__ = ["FLUXES", "FLUX_MODULES", "flux_id"]
