"""Initial guesses of the gas state for steady solves of nozzle flows.

The nozzle (cells with 0 ≤ z < L, the jet axis being z) starts on an isentropic expansion from
the inlet total state: the static pressure falls linearly from p₀ (1 + (γ−1)/2 M_in²)^(−γ/(γ−1))
at the inlet to the sonic pressure p* = p₀ (2/(γ+1))^{γ/(γ−1)} at the exit, and the velocity
follows from p/p₀ (isentropic); everything downstream of the exit starts at the ambient state at
rest. A good guess only shortens the transient: the steady solution does not depend on it.
"""

from __future__ import annotations

import numpy as np


def nozzle_initial_guess(model: object, nozzle_length: float, inlet_mach: float = 0.3) -> None:
    """Set ``model`` (a :class:`~aajet.gas.model.GasModel`) to the guess described above.

    Parameters
    ----------
    nozzle_length : float
        L [m]: cells with z < L are inside the nozzle.
    inlet_mach : float
        Mach number of the guess at the inlet [-].
    """
    p = model.params
    g = p.gamma
    zc = model.stencil.cell_centre[:, 2]
    n = zc.size
    p_in = p.inlet_total_pressure * (1.0 + 0.5 * (g - 1.0) * inlet_mach**2) ** (-g / (g - 1.0))
    p_star = p.inlet_total_pressure * (2.0 / (g + 1.0)) ** (g / (g - 1.0))
    inside = zc < nozzle_length
    s = np.clip(zc / nozzle_length, 0.0, 1.0)
    pressure = np.where(inside, p_in + (p_star - p_in) * s, p.ambient_pressure)
    pressure = np.minimum(pressure, p.inlet_total_pressure)
    ratio = pressure / p.inlet_total_pressure
    mach2 = np.maximum(2.0 / (g - 1.0) * (ratio ** (-(g - 1.0) / g) - 1.0), 0.0)
    temperature = np.where(
        inside, p.total_temperature / (1.0 + 0.5 * (g - 1.0) * mach2), p.ambient_temperature
    )
    speed = np.where(inside, np.sqrt(mach2 * g * p.gas_constant * temperature), 0.0)
    velocity = np.zeros((n, 3))
    velocity[:, 2] = speed
    k = eps = None
    if model.turbulent:
        k_amb = p.ambient_turbulence_kinetic_energy
        k_in = np.maximum(1.5 * (p.inlet_turbulence_intensity * speed) ** 2, k_amb)
        k = np.where(inside, k_in, k_amb)
        eps = np.where(
            inside,
            0.09**0.75 * k**1.5 / p.inlet_length_scale,
            p.ambient_dissipation_rate,
        )
    model.set_primitive(pressure / (p.gas_constant * temperature), velocity, pressure, k, eps)
