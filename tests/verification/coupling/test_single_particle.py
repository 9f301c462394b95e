"""One particle accelerated by a uniform gas stream vs the ODE solution (scipy ``solve_ivp``).

A 50 × 2 × 2-cell duct of 1 mm cells (total-pressure inlet, ambient outlet, slip sides, Euler)
carries a uniform M = 0.1 stream (34.3 m/s). One 27 µm alumina particle (C_A = 2, no gravity)
starts at rest; the cells are ~10⁶ particle volumes, so the stream stays uniform to 0.05 % and
the check is the force + integrator path::

    (ρ_p + C_A ρ_g) V_p du/dt = F_drag(u_g − u; ε̃, ρ_g, μ, d)      (paper Eq. 3, Eqs. 11–13)

integrated by ``solve_ivp`` (DOP853, rtol 1e-10) with the gas values the model interpolated.
Tolerance 1 % (acceptance). The stiff case (τ_p = 0.07 µs, Δt = 0.7 µs) shows why
``implicit_drag`` exists: the explicit force overshoots, the exponential one does not.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from aajet.coupling import CoupledModel, CouplingParams, drag_forces, drag_law_id
from aajet.dem import ParticleModel, ParticleParams, walls_from_mesh
from aajet.gas import GasModel, GasParams
from aajet.mesh.box import box_mesh

TOLERANCE = 0.01
DX = 1e-3
D = 27e-6
SIDES = {
    "x_min": ("inlet", "inlet"), "x_max": ("outlet", "outlet"),
    "y_min": ("side", "symmetry"), "y_max": ("side", "symmetry"),
    "z_min": ("side", "symmetry"), "z_max": ("side", "symmetry"),
}  # fmt: skip


@pytest.fixture(scope="module")
def stream():
    """Mesh and the steady uniform stream (gas state)."""
    mesh = box_mesh([0.0, 0.0, 0.0], [50 * DX, 2 * DX, 2 * DX], (50, 2, 2), sides=SIDES)
    mach, p_a, t0 = 0.1, 101325.0, 293.15
    params = GasParams(
        viscous=False, turbulence="laminar", inlet_total_pressure=p_a * (1 + 0.2 * mach**2) ** 3.5
    )
    gas = GasModel(mesh, params)
    t = t0 / (1.0 + 0.2 * mach**2)
    gas.set_uniform(p_a, t, (mach * np.sqrt(1.4 * params.gas_constant * t), 0.0, 0.0))
    gas.solve_steady(max_iterations=1000, tolerance=1e-9)
    u = gas.velocity[:, 0]
    assert np.ptp(u) < 1e-6 * u.mean()
    return mesh, params, gas.get_state()


def run(stream, duration, implicit, density=3950.0, added_mass=2.0, dt_dem=1e-7, **coupling):
    mesh, params, state = stream
    gas = GasModel(mesh, params)
    gas.set_state(state)
    pp = ParticleParams(
        density=density, added_mass_coefficient=added_mass, gravity=(0.0, 0.0, 0.0),
        time_step=dt_dem, mass_flow_rate=0.0,
    )  # fmt: skip
    dem = ParticleModel(pp, walls=walls_from_mesh(mesh), check_time_step=False)
    dem.insert_particles(np.array([[2.5 * DX, DX, DX]]))
    model = CoupledModel(
        mesh, gas, dem,
        CouplingParams(**{"coupling_interval": 100, "implicit_drag": implicit, **coupling}),
    )  # fmt: skip
    t, u, u_gas = [0.0], [0.0], []
    while model.time < duration * (1.0 - 1e-12):
        model.step()
        t.append(model.time)
        u.append(float(dem.state.velocity[0, 0]))
        u_gas.append(model.gas_velocity_at_particles[0, 0])
    rho, mu = float(gas.density.mean()), float(gas.viscosity.mean())
    return np.array(t), np.array(u), float(np.mean(u_gas)), model, rho, mu, pp


def ode(t, u_gas, eps, rho, mu, pp, method="DOP853"):
    """Reference u(t) of (ρ_p + C_A ρ_g) V du/dt = F_drag(u_g − u)."""
    v_p = np.pi / 6.0 * D**3
    m_eff = (pp.density + pp.added_mass_coefficient * rho) * v_p
    law = drag_law_id("di_felice")

    def rhs(_, y):
        f, _ = drag_forces(law, np.array([[u_gas - y[0], 0.0, 0.0]]), eps, rho, mu, D)
        return [f[0, 0] / m_eff]

    sol = solve_ivp(rhs, (0.0, t[-1]), [0.0], method=method, rtol=1e-10, atol=1e-12,
                    dense_output=True)  # fmt: skip
    return sol.sol(t)[0]


@pytest.mark.parametrize("implicit", [False, True])
def test_particle_follows_ode(stream, implicit):
    # measured: max relative error 6.7e-4 (explicit), 5.1e-4 (implicit) over 1 ms
    t, u, u_gas, model, rho, mu, pp = run(stream, 1e-3, implicit)
    assert model.n_sub == 7 and model.gas_substeps == 1
    reference = ode(t, u_gas, model.void_fraction_at_particles[0], rho, mu, pp)
    error = np.abs(u[1:] - reference[1:]) / reference[1:]
    assert u[-1] > 0.3 * u_gas  # well into the acceleration (τ_p ≈ 2 ms)
    assert error.max() < TOLERANCE, error.max()


def test_particle_follows_ode_with_quasi_steady_gas(stream):
    # the steady stream with the quasi-steady gas: 20 DEM steps (2 µs, 3× the gas CFL step)
    # per coupled step, the gas relaxed toward the filtered sources every 2 µs
    t, u, u_gas, model, rho, mu, pp = run(
        stream, 1e-3, False, coupling_interval=20, gas_stepping="quasi_steady",
        gas_update_interval=2e-6,
    )
    assert model.n_sub == 20 and model.relaxation is not None
    assert model.n_sub * model.particles.dt > model.gas.stable_time_step()
    reference = ode(t, u_gas, model.void_fraction_at_particles[0], rho, mu, pp)
    error = np.abs(u[1:] - reference[1:]) / reference[1:]
    assert u[-1] > 0.3 * u_gas
    assert error.max() < TOLERANCE, error.max()


def test_stiff_particle_needs_implicit_drag(stream):
    # τ_p = m/β ≈ 0.07 µs against Δt = 0.7 µs: explicit drag overshoots u_g tenfold in one
    # step; the exponential (implicit) force relaxes onto the ODE solution (measured: within
    # 5.9e-3 u_g, at the first step, where β linearised at the full slip relaxes a bit fast)
    t, u, u_gas, model, rho, mu, pp = run(stream, 2e-6, True, density=0.1, added_mass=0.0)
    reference = ode(t, u_gas, model.void_fraction_at_particles[0], rho, mu, pp, "Radau")
    assert np.abs(u - reference).max() < TOLERANCE * u_gas, np.abs(u - reference).max()
    _, u_explicit, _, explicit, *_ = run(stream, 0.7e-6, False, density=0.1, added_mass=0.0)
    assert explicit.n_stiff == 1
    assert u_explicit[-1] > 2.0 * u_gas
