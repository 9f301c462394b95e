"""Turbulence models, registered by name: ``k_epsilon`` (standard, with wall functions) and
``laminar``. Config value = registry key = module name; ``ID`` is the kernel dispatch id and
``N_EQUATIONS`` the number of transported turbulence variables.
"""

from __future__ import annotations

from aajet.gas.turbulence import k_epsilon, laminar

TURBULENCE_MODULES = {m.NAME: m for m in (laminar, k_epsilon)}
TURBULENCE_MODELS: dict[str, int] = {name: m.ID for name, m in TURBULENCE_MODULES.items()}


def turbulence_id(name: str) -> int:
    """Integer id of a turbulence model; raises ValueError listing the known names."""
    try:
        return TURBULENCE_MODELS[name]
    except KeyError:
        known = ", ".join(TURBULENCE_MODELS)
        raise ValueError(f"unknown turbulence model {name!r}; known: {known}") from None


__all__ = ["TURBULENCE_MODELS", "TURBULENCE_MODULES", "turbulence_id"]
