"""Rolling-friction models, registered by name (config value = registry key = module name).

Numba kernels cannot take Python callables cheaply, so the registry maps a name to an integer
id that the contact kernel dispatches on; each model's formulas live in its own module.
"""

from __future__ import annotations

from aajet.dem.rolling.cdt import cdt_torque
from aajet.dem.rolling.epsd2 import epsd2_torque

ROLLING_NONE = 0
ROLLING_CDT = 1
ROLLING_EPSD2 = 2

#: name → model id used inside the kernels.
ROLLING_MODELS: dict[str, int] = {"none": ROLLING_NONE, "cdt": ROLLING_CDT, "epsd2": ROLLING_EPSD2}


def rolling_model_id(name: str) -> int:
    """Kernel id of rolling model ``name``; ValueError listing the known names if unknown."""
    try:
        return ROLLING_MODELS[name]
    except KeyError:
        raise ValueError(
            f"unknown rolling model {name!r}; known: {', '.join(sorted(ROLLING_MODELS))}"
        ) from None


__all__ = [
    "ROLLING_CDT",
    "ROLLING_EPSD2",
    "ROLLING_MODELS",
    "ROLLING_NONE",
    "cdt_torque",
    "epsd2_torque",
    "rolling_model_id",
]
