"""Normal/tangential contact models, registered by name (config value = key = module name).

Numba kernels cannot take Python callables cheaply, so the registry maps a name to an integer
id that :func:`aajet.dem.contact.force.resolve_contact` dispatches on; each model's formulas
live in its own module.
"""

from __future__ import annotations

from aajet.dem.contact.hertz_mindlin import hertz_contact_time, hertz_mindlin_coefficients
from aajet.dem.contact.linear_spring_dashpot import (
    linear_contact_time,
    linear_normal_stiffness,
    linear_spring_dashpot_coefficients,
)

HERTZ_MINDLIN = 0
LINEAR_SPRING_DASHPOT = 1

#: name → model id used inside the kernels.
CONTACT_MODELS: dict[str, int] = {
    "hertz_mindlin": HERTZ_MINDLIN,
    "linear_spring_dashpot": LINEAR_SPRING_DASHPOT,
}


def contact_model_id(name: str) -> int:
    """Kernel id of contact model ``name``; ValueError listing the known names if unknown."""
    try:
        return CONTACT_MODELS[name]
    except KeyError:
        raise ValueError(
            f"unknown contact model {name!r}; known: {', '.join(sorted(CONTACT_MODELS))}"
        ) from None


__all__ = [
    "CONTACT_MODELS",
    "HERTZ_MINDLIN",
    "LINEAR_SPRING_DASHPOT",
    "contact_model_id",
    "hertz_contact_time",
    "hertz_mindlin_coefficients",
    "linear_contact_time",
    "linear_normal_stiffness",
    "linear_spring_dashpot_coefficients",
]
