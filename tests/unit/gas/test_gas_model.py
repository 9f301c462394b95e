"""GasModel: state conversion, coupling hooks, checkpoints and the residual of known fields."""

import numpy as np
import pytest

from aajet.gas import GasModel, GasParams
from aajet.mesh.box import box_mesh

L = 1e-3


def _box(n=(6, 5, 4), **kw):
    return GasModel(box_mesh([0, 0, 0], [L, L, L], n), GasParams(**kw))


def test_primitive_conserved_round_trip_with_void_fraction():
    m = _box()
    n = m.stencil.n_cells
    rng = np.random.default_rng(0)
    m.set_void_fraction(rng.uniform(0.6, 1.0, n))
    rho, u, p = rng.uniform(1, 5, n), rng.normal(0, 50, (n, 3)), rng.uniform(1e5, 5e5, n)
    k, eps = rng.uniform(1, 10, n), rng.uniform(1e4, 1e6, n)
    m.set_primitive(rho, u, p, k, eps)
    np.testing.assert_allclose(m.density, rho, rtol=1e-14)
    np.testing.assert_allclose(m.velocity, u, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(m.pressure, p, rtol=1e-12)
    np.testing.assert_allclose(m.k, k, rtol=1e-13)
    np.testing.assert_allclose(m.epsilon, eps, rtol=1e-13)
    np.testing.assert_allclose(m.temperature, p / (rho * 287.05), rtol=1e-12)
    # q = ε (ρ, ρu, ρE, ρk, ρε)
    np.testing.assert_allclose(m.q[:, 0], m.void_fraction * rho, rtol=1e-14)
    np.testing.assert_allclose(m.q[:, 5], m.void_fraction * rho * k, rtol=1e-14)
    # Sutherland μ(T)
    t = m.temperature
    mu = 1.716e-5 * (t / 273.15) ** 1.5 * (273.15 + 110.4) / (t + 110.4)
    np.testing.assert_allclose(m.viscosity, mu, rtol=1e-13)


@pytest.mark.parametrize("model", ["model_a", "model_b"])
def test_uniform_pressure_with_nonuniform_void_fraction_stays_at_rest(model):
    # well-balanced pressure term: ∇·(ε p I) − p∇ε = 0 exactly for uniform p
    m = _box(pressure_term=model, turbulence="laminar")
    x = m.stencil.cell_centre / L
    void = 0.8 + 0.15 * np.sin(3 * x[:, 0]) * np.cos(2 * x[:, 1])
    m.set_void_fraction(void, keep="primitive")
    for _ in range(20):
        m.step()
    assert np.abs(m.velocity).max() < 1e-9
    np.testing.assert_allclose(m.pressure, 101325.0, rtol=1e-12)


def test_void_fraction_change_keeps_gas_mass():
    # coupled runs: particles taking up volume compress the gas, the gas mass is unchanged
    m = _box(turbulence="laminar")
    vol = m.stencil.volume
    mass0 = m.q[:, 0] @ vol
    rho0 = m.density.copy()
    x = m.stencil.cell_centre / L
    void = 0.9 + 0.05 * np.cos(4 * x[:, 2])
    m.set_void_fraction(void)
    assert m.q[:, 0] @ vol == pytest.approx(mass0, rel=1e-15)
    np.testing.assert_allclose(m.density, rho0 / void, rtol=1e-14)
    np.testing.assert_array_equal(m.void_fraction, void)
    with pytest.raises(ValueError):
        m.void_fraction[0] = 0.5  # read-only view; use set_void_fraction
    with pytest.raises(ValueError, match="in \\(0, 1\\]"):
        m.set_void_fraction(np.zeros(m.stencil.n_cells))


def test_sources_enter_the_residual():
    m = _box(turbulence="laminar")
    n = m.stencil.n_cells
    m.momentum_source[:] = (1e3, -2e3, 5e2)  # N/m³
    m.energy_source[:] = 7e6  # W/m³
    r = m.evaluate_residual()
    # uniform state at rest: only the sources remain
    np.testing.assert_allclose(r[:, 1:4], np.broadcast_to([1e3, -2e3, 5e2], (n, 3)), atol=1e-6)
    np.testing.assert_allclose(r[:, 4], 7e6, rtol=1e-12)
    np.testing.assert_allclose(r[:, 0], 0.0, atol=1e-9)
    # total energy grows by Σ S_e V Δt exactly in a closed adiabatic box
    vol = m.stencil.volume
    e0 = m.q[:, 4] @ vol
    dt = m.step()
    assert (m.q[:, 4] @ vol - e0) == pytest.approx(7e6 * vol.sum() * dt, rel=1e-10)


def test_model_b_pressure_gradient_force_with_void_fraction():
    # model B: −∇p; with a linear pressure field at rest the momentum residual is −∇p for any
    # ε (model A: −ε∇p), away from the walls
    for model, factor in (("model_b", None), ("model_a", "eps")):
        m = _box(n=(8, 6, 6), pressure_term=model, turbulence="laminar", viscous=False)
        x = m.stencil.cell_centre
        void = 0.7 + 0.2 * x[:, 1] / L
        m.set_void_fraction(void)
        gp = 2e7  # Pa/m along x
        p = 1e5 + gp * x[:, 0]
        m.set_primitive(np.full(len(p), 1.2), np.zeros((len(p), 3)), p)
        r = m.evaluate_residual()
        # two cells from the x walls (zero normal gradient there spoils the linear field)
        interior = (x[:, 0] > 2 * L / 8) & (x[:, 0] < L - 2 * L / 8)
        expected = np.full(len(p), -gp) if factor is None else -gp * void
        # per unit volume of mixture: R(ε ρ u) = −∇p (B) or −ε∇p (A)
        np.testing.assert_allclose(r[interior, 1], expected[interior], rtol=1e-9)


def test_state_round_trip():
    m = _box()
    m.set_uniform(2e5, 300.0, (10.0, 0.0, 0.0))
    m.step()
    state = m.get_state()
    other = _box()
    other.set_state(state)
    np.testing.assert_array_equal(other.q, m.q)
    assert other.time == m.time and other.iteration == m.iteration
    with pytest.raises(ValueError, match="shape"):
        _box(n=(2, 2, 2)).set_state(state)


def test_time_step_is_acoustic_cfl():
    # cube h, at rest: Δt = CFL V / (½ Σ_f a A_f) = CFL h / (3 a), viscous term included
    m = _box(n=(4, 4, 4), viscous=False, turbulence="laminar")
    h = L / 4
    a = np.sqrt(1.4 * 287.05 * 293.15)
    assert m.stable_time_step() == pytest.approx(0.8 * h / (3 * a), rel=1e-12)


def test_pressure_gradient_of_the_current_state():
    # linear pressure field: the least-squares gradient is exact away from the walls
    m = _box(n=(6, 6, 6), turbulence="laminar")
    x = m.stencil.cell_centre
    g = np.array([3e6, -1e6, 2e6])
    m.set_primitive(np.full(len(x), 1.2), np.zeros((len(x), 3)), 2e5 + x @ g)
    inner = np.all((x > L / 6) & (x < L - L / 6), axis=1)
    np.testing.assert_allclose(m.pressure_gradient[inner], np.broadcast_to(g, (inner.sum(), 3)),
                               rtol=1e-10)  # fmt: skip
