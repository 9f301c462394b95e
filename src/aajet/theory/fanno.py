"""One-dimensional adiabatic flow with friction (Fanno flow) through a straight nozzle.

The nozzle is fed isentropically from the stagnation state (p₀, T₀) to the entry Mach number
M₁, then follows the Fanno line over its length L with the Darcy friction factor of a smooth
pipe (Colebrook) at Re = G d/μ. It is choked when the sonic exit pressure p* is at least the
ambient pressure. This is the model of ``docs/physics.md`` §6 (entry losses and particle loading
ignored, so the air mass flow is an upper estimate); the fully expanded jet follows from the
exit total pressure.

References
----------
Shapiro, *The Dynamics and Thermodynamics of Compressible Fluid Flow*, Vol. 1 (1953), ch. 6.
Colebrook, J. Inst. Civ. Eng. 11 (1939) 133–156 (smooth-pipe form).
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

from scipy.optimize import brentq

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class FannoResult:
    """Fanno-flow solution of a straight nozzle (all SI, pressures absolute).

    Attributes
    ----------
    choked : bool
        True when the exit is sonic (p* ≥ ambient).
    mass_flow_rate : float
        Air mass flow rate ṁ [kg/s].
    mass_flux : float
        G = ṁ/A [kg/(m² s)].
    friction_factor : float
        Darcy friction factor f_D [-].
    reynolds : float
        Re = G d/μ [-].
    inlet_mach, inlet_pressure, inlet_temperature : float
        State after the isentropic entry [-, Pa, K].
    exit_mach, exit_pressure, exit_temperature, exit_velocity, exit_density : float
        State at the nozzle exit [-, Pa, K, m/s, kg/m³].
    exit_total_pressure : float
        Stagnation pressure at the exit p₀e [Pa].
    jet_mach, jet_velocity : float
        Fully expanded jet Mach number and velocity from p₀e to ambient [-, m/s].
    isentropic_mass_flow_rate : float
        Choked mass flow of a frictionless nozzle of the same area [kg/s].
    """

    choked: bool
    mass_flow_rate: float
    mass_flux: float
    friction_factor: float
    reynolds: float
    inlet_mach: float
    inlet_pressure: float
    inlet_temperature: float
    exit_mach: float
    exit_pressure: float
    exit_temperature: float
    exit_velocity: float
    exit_density: float
    exit_total_pressure: float
    jet_mach: float
    jet_velocity: float
    isentropic_mass_flow_rate: float


def fanno_parameter(mach: float, gamma: float = 1.4) -> float:
    """f L*/D to reach M = 1 from Mach ``mach``.

    f L*/D = (1 − M²)/(γ M²) + (γ+1)/(2γ) ln[(γ+1) M² / (2 + (γ−1) M²)]
    """
    m2 = mach * mach
    return (1.0 - m2) / (gamma * m2) + (gamma + 1.0) / (2.0 * gamma) * math.log(
        (gamma + 1.0) * m2 / (2.0 + (gamma - 1.0) * m2)
    )


def fanno_pressure_ratio(mach: float, gamma: float = 1.4) -> float:
    """p/p* on the Fanno line: p/p* = M⁻¹ [(γ+1)/(2 + (γ−1) M²)]^½."""
    return math.sqrt((gamma + 1.0) / (2.0 + (gamma - 1.0) * mach * mach)) / mach


def isentropic_mass_flux(
    p0: float, t0: float, mach: float, gamma: float, gas_constant: float
) -> float:
    """G = p₀ √(γ/(R T₀)) M (1 + (γ−1)M²/2)^(−(γ+1)/(2(γ−1))) [kg/(m² s)]."""
    return (
        p0
        * math.sqrt(gamma / (gas_constant * t0))
        * mach
        * (1.0 + 0.5 * (gamma - 1.0) * mach * mach) ** (-(gamma + 1.0) / (2.0 * (gamma - 1.0)))
    )


def colebrook_smooth(reynolds: float) -> float:
    """Darcy friction factor of a smooth pipe: 1/√f = −2 log₁₀(2.51/(Re √f)) (turbulent).

    Below Re = 2300 the laminar value 64/Re is returned.
    """
    if reynolds < 2300.0:
        return 64.0 / reynolds
    f = 0.02
    for _ in range(50):
        f_new = (-2.0 * math.log10(2.51 / (reynolds * math.sqrt(f)))) ** -2
        if abs(f_new - f) < 1e-14:
            break
        f = f_new
    return f_new


def sutherland_viscosity(
    temperature: float, mu_ref: float = 1.716e-5, t_ref: float = 273.15, s: float = 110.4
) -> float:
    """μ(T) = μ_ref (T/T_ref)^{3/2} (T_ref + S)/(T + S) [Pa s]."""
    return mu_ref * (temperature / t_ref) ** 1.5 * (t_ref + s) / (temperature + s)


def fanno_nozzle(
    total_pressure: float,
    total_temperature: float,
    ambient_pressure: float,
    diameter: float,
    length: float,
    gamma: float = 1.4,
    gas_constant: float = 287.05,
    friction_factor: float | None = None,
) -> FannoResult:
    """Solve the Fanno nozzle: isentropic entry, friction over the length, choked or not.

    Parameters
    ----------
    total_pressure : float
        Absolute stagnation pressure p₀ upstream [Pa].
    total_temperature : float
        Stagnation temperature T₀ [K].
    ambient_pressure : float
        Absolute back pressure [Pa].
    diameter, length : float
        Nozzle diameter and length [m].
    gamma, gas_constant : float
        Ideal-gas constants [-, J/(kg K)].
    friction_factor : float, optional
        Fixed Darcy friction factor; by default Colebrook (smooth) at the flow's Reynolds number,
        with μ from Sutherland at the mean of the inlet and exit static temperatures.

    Returns
    -------
    FannoResult
    """
    if total_pressure <= ambient_pressure:
        raise ValueError(
            f"total pressure {total_pressure} Pa must exceed the ambient pressure "
            f"{ambient_pressure} Pa"
        )
    g = gamma
    area = 0.25 * math.pi * diameter**2
    four_l_over_d = length / diameter  # Darcy f: f_D L/D

    def static_ratio(m: float) -> float:  # T/T0 and p/p0 isentropic
        return 1.0 + 0.5 * (g - 1.0) * m * m

    def solve(f: float) -> tuple[bool, float, float]:
        fld = f * four_l_over_d
        # choked: entry Mach with fL*/D(M1) = f L/D
        m1 = brentq(lambda m: fanno_parameter(m, g) - fld, 1e-6, 1.0 - 1e-12, xtol=1e-15)
        p1 = total_pressure * static_ratio(m1) ** (-g / (g - 1.0))
        p_star = p1 / fanno_pressure_ratio(m1, g)
        if p_star >= ambient_pressure:
            return True, m1, 1.0

        # subsonic exit at ambient pressure: fL*/D(M1) − fL*/D(M2) = fL/D and p2 = p_amb
        def exit_mismatch(m1_: float) -> float:
            target = fanno_parameter(m1_, g) - fld
            m2 = brentq(lambda m: fanno_parameter(m, g) - target, m1_, 1.0, xtol=1e-15)
            p1_ = total_pressure * static_ratio(m1_) ** (-g / (g - 1.0))
            p2 = p1_ / fanno_pressure_ratio(m1_, g) * fanno_pressure_ratio(m2, g)
            return p2 - ambient_pressure

        m1 = brentq(exit_mismatch, 1e-6, m1 * (1.0 - 1e-12), xtol=1e-15)
        target = fanno_parameter(m1, g) - fld
        m2 = brentq(lambda m: fanno_parameter(m, g) - target, m1, 1.0, xtol=1e-15)
        return False, m1, m2

    f = friction_factor if friction_factor is not None else 0.025
    for _ in range(100):
        choked, m1, m2 = solve(f)
        t1 = total_temperature / static_ratio(m1)
        t2 = total_temperature / static_ratio(m2)
        mass_flux = isentropic_mass_flux(total_pressure, total_temperature, m1, g, gas_constant)
        mu = sutherland_viscosity(0.5 * (t1 + t2))
        reynolds = mass_flux * diameter / mu
        if friction_factor is not None:
            break
        f_new = colebrook_smooth(reynolds)
        if abs(f_new - f) < 1e-13 * f:
            f = f_new
            break
        f = f_new
    choked, m1, m2 = solve(f)
    p1 = total_pressure * static_ratio(m1) ** (-g / (g - 1.0))
    p2 = p1 / fanno_pressure_ratio(m1, g) * fanno_pressure_ratio(m2, g)
    t2 = total_temperature / static_ratio(m2)
    u2 = m2 * math.sqrt(g * gas_constant * t2)
    rho2 = p2 / (gas_constant * t2)
    p0e = p2 * static_ratio(m2) ** (g / (g - 1.0))
    # fully expanded jet from p0e to ambient (isentropic, same T0)
    ratio = max(p0e / ambient_pressure, 1.0)
    mj = math.sqrt(2.0 / (g - 1.0) * (ratio ** ((g - 1.0) / g) - 1.0))
    tj = total_temperature / static_ratio(mj)
    vj = mj * math.sqrt(g * gas_constant * tj)
    mdot_isen = area * isentropic_mass_flux(total_pressure, total_temperature, 1.0, g, gas_constant)
    result = FannoResult(
        choked=choked,
        mass_flow_rate=mass_flux * area,
        mass_flux=mass_flux,
        friction_factor=f,
        reynolds=reynolds,
        inlet_mach=m1,
        inlet_pressure=p1,
        inlet_temperature=total_temperature / static_ratio(m1),
        exit_mach=m2,
        exit_pressure=p2,
        exit_temperature=t2,
        exit_velocity=u2,
        exit_density=rho2,
        exit_total_pressure=p0e,
        jet_mach=mj,
        jet_velocity=vj,
        isentropic_mass_flow_rate=mdot_isen,
    )
    logger.debug("Fanno nozzle: %s", result)
    return result
