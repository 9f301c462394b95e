"""Converging–diverging nozzle (O-grid, inviscid, slip walls) against quasi-1D theory.

Reference: isentropic quasi-1D flow with a normal shock (Anderson, Modern Compressible Flow,
§5.4–5.6), :mod:`aajet.gas.reference.quasi1d_nozzle`. Geometry: throat radius r_t, inlet
1.5 r_t, exit area ratio A_e/A_t = 1.5, converging length 4 r_t, diverging length 10 r_t (wall
half-angle ≤ 2°, so quasi-1D flow is a good model).
"""

import numpy as np
import pytest
from scipy.optimize import brentq

from aajet.gas import GasModel, GasParams
from aajet.gas.reference.quasi1d_nozzle import (
    choked_mass_flow,
    exit_pressure_for_shock,
    mach_from_area_ratio,
    shock_area_ratio,
)
from aajet.mesh.profiles import RadiusProfile

R_T = 1e-3
L_CONV, L_DIV = 4 * R_T, 10 * R_T
EXIT_AREA_RATIO = 1.5
P0, T0 = 2e5, 300.0
#: acceptance: shock within 5 % of the throat-to-exit length; mass flow within 1 %
SHOCK_TOLERANCE = 0.05
MASS_FLOW_TOLERANCE = 0.01


def _profile() -> RadiusProfile:
    return RadiusProfile.converging_diverging(
        3 * R_T, 2 * R_T, 2 * np.sqrt(EXIT_AREA_RATIO) * R_T, L_CONV + L_DIV,
        L_CONV / (L_CONV + L_DIV),
    )  # fmt: skip


def _layer_mean_pressure(model: GasModel) -> tuple[np.ndarray, np.ndarray]:
    zc = model.stencil.cell_centre[:, 2]
    layers = np.round(zc / (1e-9 * R_T)).astype(np.int64)
    keys, inverse = np.unique(layers, return_inverse=True)
    vol = model.stencil.volume
    pm = np.bincount(inverse, vol * model.pressure) / np.bincount(inverse, vol)
    z = np.bincount(inverse, vol * zc) / np.bincount(inverse, vol)
    return z, pm


def _shock_position(z: np.ndarray, pm: np.ndarray) -> float:
    """Where the layer-mean pressure crosses the mean of its pre-shock minimum and the
    post-shock maximum (linear interpolation)."""
    i_min = int(np.argmin(pm))
    i_max = i_min + int(np.argmax(pm[i_min:]))
    mid = 0.5 * (pm[i_min] + pm[i_max])
    j = i_min + int(np.argmax(pm[i_min : i_max + 1] > mid))
    return float(z[j - 1] + (mid - pm[j - 1]) / (pm[j] - pm[j - 1]) * (z[j] - z[j - 1]))


@pytest.mark.parametrize(
    ("flux", "solver"),
    [("ausm_plus_up", "implicit"), ("ausm_plus_up", "explicit"), ("hllc", "implicit")],
)
def test_normal_shock_position_and_choked_mass_flow(nozzle_only, flux, solver, record_property):
    profile = _profile()
    mesh, unit_area = nozzle_only(profile, 4, 2, 56)
    z_target = L_CONV + 0.5 * L_DIV
    p_back = P0 * exit_pressure_for_shock(EXIT_AREA_RATIO, float(profile(z_target) / R_T) ** 2)
    params = GasParams(
        viscous=False, turbulence="laminar", flux=flux, inlet_total_pressure=P0,
        total_temperature=T0, ambient_pressure=p_back, ambient_temperature=T0,
    )  # fmt: skip
    model = GasModel(mesh, params)
    # initial state: isentropic subsonic–supersonic with a jump to the back pressure at
    # 0.4 L_div past the throat (not the reference position)
    zc = model.stencil.cell_centre[:, 2]
    z_jump = L_CONV + 0.4 * L_DIV
    area = (profile(zc) / R_T) ** 2
    sup = (zc > L_CONV) & (zc < z_jump)
    mach = np.array([mach_from_area_ratio(a, s) for a, s in zip(area, sup, strict=True)])
    mach[zc >= z_jump] = 0.5
    t = T0 / (1.0 + 0.2 * mach**2)
    p = np.where(zc >= z_jump, p_back, P0 * (1.0 + 0.2 * mach**2) ** -3.5)
    u = np.zeros((mesh.n_cells, 3))
    u[:, 2] = mach * np.sqrt(1.4 * 287.05 * t)
    model.set_primitive(p / (287.05 * t), u, p)
    limits = {"max_iterations": 2500} if solver == "explicit" else {}
    result = model.solve_steady(solver=solver, tolerance=1e-5, **limits)
    record_property("iterations", result.iterations)
    assert result.solver == solver  # the implicit solve converged by itself (no fallback)

    a_shock = shock_area_ratio(EXIT_AREA_RATIO, p_back / P0)
    z_ref = brentq(lambda z: float(profile(z) / R_T) ** 2 - a_shock, L_CONV, L_CONV + L_DIV)
    z_shock = _shock_position(*_layer_mean_pressure(model))
    # measured (56 layers, 48 cells per section): −0.5 % of L_div (AUSM+-up)
    record_property("shock_error_over_l_div", (z_shock - z_ref) / L_DIV)
    assert abs(z_shock - z_ref) / L_DIV < SHOCK_TOLERANCE
    mdot = -model.mass_flow_rates()["inlet"]
    m_star = choked_mass_flow(unit_area * R_T**2, P0, T0, 1.4, 287.05)
    # measured −0.09 % (AUSM+-up)
    record_property("mass_flow_error", mdot / m_star - 1.0)
    record_property("imbalance", result.imbalance)
    assert abs(mdot / m_star - 1.0) < MASS_FLOW_TOLERANCE
    assert result.imbalance < 2e-3
