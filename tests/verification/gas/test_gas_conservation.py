"""Discrete conservation: closed box (mass, energy to round-off) and steady through-flow."""

import numpy as np
import pytest

from aajet.gas import GasModel, GasParams
from aajet.gas.reference.quasi1d_nozzle import mach_from_area_ratio
from aajet.mesh.box import box_mesh
from aajet.mesh.profiles import RadiusProfile

#: acceptance: total mass and energy constant to 1e-12 relative over 1000 steps
BOX_TOLERANCE = 1e-12
#: acceptance: inlet and outflow mass flow rates agree to 1e-4 at steady state
FLOW_TOLERANCE = 1e-4


def _smooth_field(x: np.ndarray, rng: np.random.Generator, amplitude: float) -> np.ndarray:
    f = np.zeros(x.shape[0])
    for _ in range(4):
        k = rng.integers(1, 3, size=3)
        phase = rng.uniform(0.0, 2.0 * np.pi, 3)
        f += amplitude * rng.uniform(-1.0, 1.0) * np.prod(np.sin(np.pi * k * x + phase), axis=1)
    return f


@pytest.mark.parametrize("case", ["inviscid", "k_epsilon"])
def test_closed_box_conserves_mass_and_energy(case, record_property):
    # 8³ box of walls (slip when inviscid; no-slip, adiabatic, wall functions with k–ε);
    # measured drift 5e-14 (inviscid) and 5e-14 (k–ε) over 1000 SSP-RK3 steps
    length = 1e-3
    mesh = box_mesh([0, 0, 0], [length] * 3, (8, 8, 8))
    turbulent = case == "k_epsilon"
    params = GasParams(viscous=turbulent, turbulence="k_epsilon" if turbulent else "laminar")
    model = GasModel(mesh, params)
    x = model.stencil.cell_centre / length
    rng = np.random.default_rng(1)
    rho = 1.2 * (1.0 + _smooth_field(x, rng, 0.1))
    p = 1e5 * (1.0 + _smooth_field(x, rng, 0.1))
    u = np.stack([_smooth_field(x, rng, 30.0) for _ in range(3)], axis=1)
    extra = {}
    if turbulent:
        extra = {
            "k": 16.0 + 10.0 * _smooth_field(x, rng, 0.5),
            "epsilon": 1.6e5 + 1e5 * _smooth_field(x, rng, 0.5),
        }
    model.set_primitive(rho, u, p, **extra)
    vol = model.stencil.volume
    u_initial = model.velocity.copy()
    mass0 = float(model.q[:, 0] @ vol)
    energy0 = float(model.q[:, 4] @ vol)
    for _ in range(1000):
        model.step()
    record_property("mass_drift", abs(float(model.q[:, 0] @ vol) / mass0 - 1.0))
    record_property("energy_drift", abs(float(model.q[:, 4] @ vol) / energy0 - 1.0))
    assert abs(float(model.q[:, 0] @ vol) / mass0 - 1.0) < BOX_TOLERANCE
    assert abs(float(model.q[:, 4] @ vol) / energy0 - 1.0) < BOX_TOLERANCE
    # the flow did evolve
    assert np.abs(model.velocity - u_initial).max() > 0.1 * np.abs(u_initial).max()


def _cd_nozzle_model(nozzle_only) -> GasModel:
    """Inviscid converging–diverging nozzle (supersonic exit) at its quasi-1-D solution."""
    rt = 1e-3
    profile = RadiusProfile.converging_diverging(
        3 * rt, 2 * rt, 2 * np.sqrt(1.5) * rt, 14 * rt, 4 / 14
    )
    mesh, _ = nozzle_only(profile, 4, 2, 56)
    p0, t0 = 2e5, 300.0
    params = GasParams(
        viscous=False, turbulence="laminar", inlet_total_pressure=p0, total_temperature=t0,
        ambient_pressure=0.1 * p0, ambient_temperature=t0,
    )  # fmt: skip
    model = GasModel(mesh, params)
    zc = model.stencil.cell_centre[:, 2]
    area = (profile(zc) / rt) ** 2
    mach = np.array([mach_from_area_ratio(a, z > 4 * rt) for a, z in zip(area, zc, strict=True)])
    t = t0 / (1.0 + 0.2 * mach**2)
    p = p0 * (1.0 + 0.2 * mach**2) ** -3.5
    u = np.zeros((mesh.n_cells, 3))
    u[:, 2] = mach * np.sqrt(1.4 * 287.05 * t)
    model.set_primitive(p / (287.05 * t), u, p)
    return model


def test_steady_through_flow_mass_balance(nozzle_only, record_property):
    # measured imbalance < 1e-5 after ~900 local-time-stepping iterations
    model = _cd_nozzle_model(nozzle_only)
    result = model.solve_steady(
        solver="explicit",
        max_iterations=3000, tolerance=1e-5, mass_flow_tolerance=1e-5, mass_flow_change=0.0
    )
    assert result.converged and result.criterion == "residual"
    flows = model.mass_flow_rates()
    inflow = -flows["inlet"]
    outflow = flows["outlet"] + flows["wall"]
    assert abs(flows["wall"]) == 0.0
    record_property("imbalance", abs(outflow - inflow) / inflow)
    record_property("iterations", result.iterations)
    assert abs(outflow - inflow) / inflow < FLOW_TOLERANCE


def test_mass_flow_plateau_criterion(nozzle_only, record_property):
    # an unreachable residual tolerance: the solve stops on the mass-flow test (measured: at
    # iteration 647), and the mass flow it stops at is that of a run 1,500 iterations longer
    # to 1.6e-6 (asserted: 1e-4, ten times the window's allowed change)
    window, change = 200, 1e-5
    model = _cd_nozzle_model(nozzle_only)
    result = model.solve_steady(
        solver="explicit",
        max_iterations=3000, tolerance=1e-14, mass_flow_tolerance=1e-4,
        mass_flow_window=window, mass_flow_change=change,
    )  # fmt: skip
    assert result.converged and result.criterion == "mass_flow"
    assert result.mass_flow_change < change
    assert result.iterations >= window
    recent = result.history[-window:, 3]
    assert (recent.max() - recent.min()) / recent[-1] == pytest.approx(
        result.mass_flow_change, rel=1e-12
    )
    stopped = -model.mass_flow_rates()["inlet"]
    longer = model.solve_steady(
        solver="explicit",
        max_iterations=1500, tolerance=1e-14, mass_flow_change=0.0
    )  # fmt: skip
    assert not longer.converged
    final = -model.mass_flow_rates()["inlet"]
    record_property("iterations", result.iterations)
    record_property("drift_after_stop", abs(final - stopped) / final)
    assert abs(final - stopped) / final < 10 * change


def test_mass_flow_window_rejects_too_short(nozzle_only):
    model = _cd_nozzle_model(nozzle_only)
    with pytest.raises(ValueError, match="mass_flow_window"):
        model.solve_steady(solver="explicit", max_iterations=5, mass_flow_window=1)
