"""The paper's nozzle (0.28 mm × 7 mm, free jet 0.5 mm × 1.4 mm): choked air mass flow against
the Fanno-line values of physics.md §6, choking, and the under-expanded free jet.

Reference (physics.md §6, DERIVED, gauge pressures, T₀ = 293.15 K, p_amb = 101.325 kPa):
ṁ_air = 0.062 / 0.083 / 0.094 g/s at 0.43 / 0.60 / 0.69 MPa (isentropic entry, smooth-pipe
Fanno friction; an upper estimate without entry losses). Acceptance: within 7 %; lowering the
ambient pressure by 20 % changes ṁ by less than 0.5 %; centreline Mach > 1.3 within 0.5 mm
of the exit at 0.60 MPa.

The normal suite runs a coarse mesh (70 × 70 × 110 µm, 4,208 cells, 2,000 local-time-stepping
iterations, ~30 s); the default mesh (25 × 25 × 40 µm, 55,692 cells) runs in the slow tests
(hours on 2 cores).
"""

from __future__ import annotations

import numpy as np
import pytest

from aajet.gas import GasModel, GasParams
from aajet.gas.diagnostics import centerline, exit_plane
from aajet.gas.initial import nozzle_initial_guess
from aajet.mesh.nozzle import NozzleMeshSpec, nozzle_mesh

P_AMB = 101325.0
FANNO = {0.43e6: 0.062e-3, 0.60e6: 0.083e-3, 0.69e6: 0.094e-3}  # kg/s, physics.md §6
MASS_FLOW_TOLERANCE = 0.07
CHOKE_TOLERANCE = 0.005
L_NOZZLE = 7e-3
R_EXIT = 0.14e-3


def _solve(spec: NozzleMeshSpec, gauge: float, ambient: float, iterations: int | None = None):
    """The steady state by the default (implicit) solver and its own iteration limits, or
    ``iterations`` explicit local-time-stepping iterations."""
    mesh = nozzle_mesh(spec)
    params = GasParams(inlet_total_pressure=gauge + P_AMB, ambient_pressure=ambient)
    model = GasModel(mesh, params)
    nozzle_initial_guess(model, spec.nozzle_length)
    if iterations is None:
        return model, model.solve_steady()
    return model, model.solve_steady(solver="explicit", max_iterations=iterations)


def _report(model: GasModel, record) -> dict[str, float]:
    flows = model.mass_flow_rates()
    plane = exit_plane(model, L_NOZZLE, R_EXIT)
    z = np.linspace(L_NOZZLE, L_NOZZLE + 0.5e-3, 51)
    cl = centerline(model, z)
    out = {
        "air_mass_flow_rate": -flows["inlet"],
        "exit_mach_area_mean": plane["mach_area_mean"],
        "exit_mach_mass_mean": plane["mach_mass_mean"],
        "exit_mach_axis": float(plane["profile"]["Mach"][0]),
        "max_centerline_mach_free_jet": float(cl["Mach"].max()),
    }
    for key, value in out.items():
        record(key, value)
    return out


COARSE = NozzleMeshSpec(cell_size=(70e-6, 70e-6, 110e-6))


def test_coarse_nozzle_choked_mass_flow_and_free_jet(record_property):
    # measured on this mesh: ṁ = 0.0814 g/s (−1.9 % from Fanno), −0.05 % at −20 % ambient,
    # centreline Mach up to 2.27 in the first 0.5 mm
    gauge = 0.60e6
    model, result = _solve(COARSE, gauge, P_AMB)
    rep = _report(model, record_property)
    assert np.isfinite(result.residual)
    fanno = FANNO[gauge]
    assert abs(rep["air_mass_flow_rate"] / fanno - 1.0) < MASS_FLOW_TOLERANCE
    # under-expanded free jet: M > 1.3 on the axis within 0.5 mm of the exit
    assert rep["max_centerline_mach_free_jet"] > 1.3
    # choked: the same iterations with a 20 % lower ambient pressure
    # (explicit: on this 2-cells-per-radius mesh the free jet at the lower ambient pressure does
    # not settle, and the implicit iteration carries its unsteadiness into the nozzle)
    low, _ = _solve(COARSE, gauge, 0.8 * P_AMB, 2000)
    m_low = -low.mass_flow_rates()["inlet"]
    record_property("air_mass_flow_rate_low_ambient", m_low)
    assert abs(m_low / rep["air_mass_flow_rate"] - 1.0) < CHOKE_TOLERANCE


@pytest.fixture(scope="module")
def default_mesh_060():
    """Steady state at 0.60 MPa on the default mesh from the standard initial guess."""
    spec = NozzleMeshSpec()
    model, result = _solve(spec, 0.60e6, P_AMB)
    return spec, model.get_state(), result


def _restart(spec, state, gauge: float, ambient: float, iterations: int):
    params = GasParams(inlet_total_pressure=gauge + P_AMB, ambient_pressure=ambient)
    model = GasModel(nozzle_mesh(spec), params)
    model.set_state(state)
    return model, model.solve_steady(max_iterations=iterations)


@pytest.mark.slow
@pytest.mark.parametrize("gauge", sorted(FANNO))
def test_default_mesh_mass_flow_against_fanno(default_mesh_060, gauge, record_property):
    # 0.43 and 0.69 MPa restart from the 0.60 MPa solution (the steady state does not depend
    # on the initial state)
    spec, state, result = default_mesh_060
    if gauge == 0.60e6:
        model = GasModel(nozzle_mesh(spec), GasParams(inlet_total_pressure=gauge + P_AMB))
        model.set_state(state)
        model.evaluate_residual()
    else:
        model, result = _restart(spec, state, gauge, P_AMB, 8000)
    rep = _report(model, record_property)
    record_property("converged", result.converged)
    record_property("iterations", result.iterations)
    record_property("wall_time_s", result.wall_time_s)
    assert abs(rep["air_mass_flow_rate"] / FANNO[gauge] - 1.0) < MASS_FLOW_TOLERANCE
    if gauge == 0.60e6:
        assert rep["max_centerline_mach_free_jet"] > 1.3


@pytest.mark.slow
def test_default_mesh_choked(default_mesh_060):
    spec, state, _ = default_mesh_060
    base = GasModel(nozzle_mesh(spec), GasParams(inlet_total_pressure=0.60e6 + P_AMB))
    base.set_state(state)
    base.evaluate_residual()
    low, _ = _restart(spec, state, 0.60e6, 0.8 * P_AMB, 5000)
    m0 = -base.mass_flow_rates()["inlet"]
    m1 = -low.mass_flow_rates()["inlet"]
    assert abs(m1 / m0 - 1.0) < CHOKE_TOLERANCE
