"""Quasi-one-dimensional isentropic nozzle flow with a normal shock in the diverging part.

Anderson, *Modern Compressible Flow*, 3rd ed. (2003), §5.4–5.6: area–Mach relation
A/A* = (1/M) [2/(γ+1) (1 + (γ−1)M²/2)]^{(γ+1)/(2(γ−1))}; normal-shock total pressure ratio
p₀₂/p₀₁ from M₁ (Eq. 3.63 combined with 3.57); across the shock p₀ A* is constant. Given the
exit area ratio and the exit (back) pressure p_e, the exit Mach number follows from
(p_e/p₀₁)(A_e/A*₁) = (p_e/p₀₂)(A_e/A*₂), then p₀₂/p₀₁, then the shock Mach number M₁ and its
area A_s/A*₁.
"""

from __future__ import annotations

import math

from scipy.optimize import brentq


def area_ratio(mach: float, gamma: float = 1.4) -> float:
    """A/A* of isentropic flow at Mach ``mach``."""
    g = gamma
    return (1.0 / mach) * (2.0 / (g + 1.0) * (1.0 + 0.5 * (g - 1.0) * mach**2)) ** (
        (g + 1.0) / (2.0 * (g - 1.0))
    )


def mach_from_area_ratio(ratio: float, supersonic: bool, gamma: float = 1.4) -> float:
    """Mach number with A/A* = ``ratio`` on the subsonic or supersonic branch."""
    if ratio < 1.0:
        raise ValueError(f"A/A* = {ratio} < 1")
    if ratio == 1.0:
        return 1.0
    if supersonic:
        return brentq(lambda m: area_ratio(m, gamma) - ratio, 1.0, 100.0, xtol=1e-14)
    return brentq(lambda m: area_ratio(m, gamma) - ratio, 1e-8, 1.0, xtol=1e-14)


def pressure_ratio(mach: float, gamma: float = 1.4) -> float:
    """p/p₀ = (1 + (γ−1)M²/2)^{−γ/(γ−1)}."""
    return (1.0 + 0.5 * (gamma - 1.0) * mach**2) ** (-gamma / (gamma - 1.0))


def shock_total_pressure_ratio(mach: float, gamma: float = 1.4) -> float:
    """p₀₂/p₀₁ across a normal shock at upstream Mach ``mach``."""
    g = gamma
    m2 = mach * mach
    a = ((g + 1.0) * m2 / ((g - 1.0) * m2 + 2.0)) ** (g / (g - 1.0))
    b = ((g + 1.0) / (2.0 * g * m2 - (g - 1.0))) ** (1.0 / (g - 1.0))
    return a * b


def shock_area_ratio(
    exit_area_ratio: float, back_pressure_ratio: float, gamma: float = 1.4
) -> float:
    """A_shock/A_throat for exit area ratio A_e/A_t and back pressure p_e/p₀₁.

    Raises
    ------
    ValueError
        When the back pressure does not put a normal shock inside the diverging part.
    """
    g = gamma
    m_sub = mach_from_area_ratio(exit_area_ratio, False, g)
    m_sup = mach_from_area_ratio(exit_area_ratio, True, g)
    # (p_e/p₀₁)(A_e/A*₁) = (p_e/p₀₂)(A_e/A*₂), a function of the subsonic exit Mach only
    target = back_pressure_ratio * exit_area_ratio
    # the shock at the exit: p_e is the post-shock pressure of the supersonic exit flow
    p_exit_shock = pressure_ratio(m_sup, g) * (1.0 + 2.0 * g / (g + 1.0) * (m_sup**2 - 1.0))
    if not (p_exit_shock < back_pressure_ratio < pressure_ratio(m_sub, g)):
        raise ValueError(
            f"p_e/p0 = {back_pressure_ratio:.4f} does not give a shock in the diverging part "
            f"(needs {p_exit_shock:.4f} < p_e/p0 < {pressure_ratio(m_sub, g):.4f})"
        )
    m_e = brentq(lambda m: pressure_ratio(m, g) * area_ratio(m, g) - target, 1e-6, 1.0, xtol=1e-14)
    p02_p01 = back_pressure_ratio / pressure_ratio(m_e, g)
    m1 = brentq(lambda m: shock_total_pressure_ratio(m, g) - p02_p01, 1.0 + 1e-12, 50.0, xtol=1e-14)
    return area_ratio(m1, g)


def choked_mass_flow(area: float, p0: float, t0: float, gamma: float, gas_constant: float) -> float:
    """ṁ* = A p₀ √(γ/(R T₀)) (2/(γ+1))^{(γ+1)/(2(γ−1))} [kg/s]."""
    g = gamma
    return (
        area
        * p0
        * math.sqrt(g / (gas_constant * t0))
        * (2.0 / (g + 1.0)) ** ((g + 1.0) / (2.0 * (g - 1.0)))
    )


def exit_pressure_for_shock(exit_area_ratio: float, shock_area: float, gamma: float = 1.4) -> float:
    """Back pressure p_e/p₀₁ that holds a normal shock at A_s/A_t = ``shock_area``."""
    g = gamma
    m1 = mach_from_area_ratio(shock_area, True, g)
    p02_p01 = shock_total_pressure_ratio(m1, g)
    # A*₂ = A*₁ / (p₀₂/p₀₁), so A_e/A*₂ = (A_e/A_t)(p₀₂/p₀₁)
    m_e = mach_from_area_ratio(exit_area_ratio * p02_p01, False, g)
    return p02_p01 * pressure_ratio(m_e, g)
