"""``laminar``: no turbulence model, μ_t = 0 and no k, ε equations."""

from __future__ import annotations

NAME = "laminar"
ID = 0
N_EQUATIONS = 0
