"""Fanno nozzle model against gas-tables values and the spec's §6 table."""

import math

import pytest

from aajet.theory.fanno import (
    colebrook_smooth,
    fanno_nozzle,
    fanno_parameter,
    fanno_pressure_ratio,
    sutherland_viscosity,
)

P_ATM = 101325.0


def test_fanno_functions_match_gas_tables():
    # Shapiro / NACA 1135 Fanno tables, γ = 1.4: M = 0.5 → 4 f_F L*/D = f_D L*/D = 1.06906,
    # p/p* = 2.13809; M = 1 → 0 and 1.
    assert fanno_parameter(0.5) == pytest.approx(1.06906, rel=1e-5)
    assert fanno_pressure_ratio(0.5) == pytest.approx(2.13809, rel=1e-5)
    assert fanno_parameter(1.0) == pytest.approx(0.0, abs=1e-15)
    assert fanno_pressure_ratio(1.0) == pytest.approx(1.0, rel=1e-15)


def test_colebrook_and_sutherland_reference_values():
    # Moody chart smooth pipe: Re = 1e5 → f_D = 0.0180 (Colebrook); laminar 64/Re
    assert colebrook_smooth(1e5) == pytest.approx(0.01799, rel=2e-3)
    assert colebrook_smooth(1000.0) == pytest.approx(0.064, rel=1e-12)
    # air at 300 K: 1.846e-5 Pa s (White, Viscous Fluid Flow, Sutherland fit)
    assert sutherland_viscosity(300.0) == pytest.approx(1.846e-5, rel=2e-3)


@pytest.mark.parametrize(
    "gauge, mdot, p_exit, v_jet",
    [
        (0.43e6, 0.062e-3, 0.226e6, 446.0),
        (0.60e6, 0.083e-3, 0.302e6, 479.0),
        (0.69e6, 0.094e-3, 0.342e6, 492.0),
    ],
)
def test_paper_nozzle_reproduces_spec_table(gauge, mdot, p_exit, v_jet):
    """spec/physics.md §6 (independent derivation): ṁ within 1 %, choked, M_exit = 1."""
    r = fanno_nozzle(gauge + P_ATM, 293.15, P_ATM, 0.28e-3, 7e-3)
    assert r.choked
    assert r.exit_mach == pytest.approx(1.0, abs=1e-12)
    assert r.mass_flow_rate == pytest.approx(mdot, rel=0.01)
    assert r.exit_pressure == pytest.approx(p_exit, rel=0.01)
    assert r.exit_velocity == pytest.approx(313.0, rel=0.005)
    assert r.jet_velocity == pytest.approx(v_jet, rel=0.01)
    # friction lowers the flow below the frictionless choked value
    assert r.mass_flow_rate < r.isentropic_mass_flow_rate


def test_unchoked_nozzle_exits_at_ambient_pressure():
    r = fanno_nozzle(1.5e5, 293.15, P_ATM, 0.28e-3, 7e-3)
    assert not r.choked
    assert r.exit_mach < 1.0
    assert r.exit_pressure == pytest.approx(P_ATM, rel=1e-9)
    # mass conservation between entry and exit: ρ u identical
    g, R = 1.4, 287.05
    rho_u_exit = r.exit_density * r.exit_velocity
    assert rho_u_exit == pytest.approx(r.mass_flux, rel=1e-9)
    t_in = 293.15 / (1 + 0.2 * r.inlet_mach**2)
    assert r.inlet_pressure / (R * t_in) * r.inlet_mach * math.sqrt(g * R * t_in) == pytest.approx(
        r.mass_flux, rel=1e-9
    )


def test_choked_flow_independent_of_back_pressure():
    a = fanno_nozzle(0.7e6, 293.15, P_ATM, 0.28e-3, 7e-3)
    b = fanno_nozzle(0.7e6, 293.15, 0.8 * P_ATM, 0.28e-3, 7e-3)
    assert a.mass_flow_rate == pytest.approx(b.mass_flow_rate, rel=1e-12)


def test_rejects_total_pressure_below_ambient():
    with pytest.raises(ValueError, match="must exceed"):
        fanno_nozzle(9e4, 293.15, P_ATM, 0.28e-3, 7e-3)
