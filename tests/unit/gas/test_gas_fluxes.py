"""Convective flux functions: consistency, wall mirror, upwinding and the registry."""

import numpy as np
import pytest

from aajet.gas.fluxes import FLUX_MODULES, FLUXES, flux_id
from aajet.gas.fluxes.euler import euler_flux

GAMMA = 1.4
STATES = [
    (1.2, 10.0, -5.0, 3.0, 1e5),
    (0.3, 400.0, 20.0, -30.0, 2e4),  # supersonic along x
    (5.0, -80.0, 1.0, 2.0, 6e5),
    (1.0, 0.0, 0.0, 0.0, 1.0),
]
NORMALS = [(1.0, 0.0, 0.0), (0.0, 0.6, 0.8), (-1 / np.sqrt(3),) * 3]


@pytest.mark.parametrize("name", sorted(FLUXES))
@pytest.mark.parametrize("state", STATES)
@pytest.mark.parametrize("normal", NORMALS)
def test_consistency_with_the_euler_flux(name, state, normal):
    # F(W, W) = F_exact(W)·n for every consistent numerical flux (to round-off)
    f = FLUX_MODULES[name].flux(*state, *state, *normal, GAMMA, 1.0)
    exact = euler_flux(*state, *normal, GAMMA)
    scale = np.abs(exact).max() + state[4]
    np.testing.assert_allclose(f, exact, rtol=0, atol=1e-12 * scale)


@pytest.mark.parametrize("name", sorted(FLUXES))
def test_mirror_state_gives_zero_mass_and_energy_flux(name):
    # a wall: the right state is the left one with the normal velocity reversed
    n = np.array([0.0, 0.6, 0.8])
    r, u, p = 1.1, np.array([30.0, 50.0, 20.0]), 9e4  # u·n = 46 m/s towards the wall
    ur = u - 2.0 * (u @ n) * n
    f = FLUX_MODULES[name].flux(r, *u, p, r, *ur, p, *n, GAMMA, 1.0)
    assert abs(f[0]) < 1e-12 * r * np.linalg.norm(u)
    assert abs(f[4]) < 1e-9 * p * np.linalg.norm(u)
    # the momentum flux is normal to the wall and compressive (flow into the wall → p* > p)
    mom = np.array(f[1:4])
    np.testing.assert_allclose(np.cross(mom, n), 0.0, atol=1e-9 * p)
    assert mom @ n > p


@pytest.mark.parametrize("name", sorted(FLUXES))
def test_supersonic_flow_is_fully_upwind(name):
    if name == "rusanov":
        pytest.skip("Rusanov is not upwind: it adds central dissipation at all Mach numbers")
    left = (1.0, 800.0, 0.0, 0.0, 1e5)  # M ≈ 2.4
    right = (0.5, 750.0, 0.0, 0.0, 0.6e5)
    f = FLUX_MODULES[name].flux(*left, *right, 1.0, 0.0, 0.0, GAMMA, 1.0)
    np.testing.assert_allclose(f, euler_flux(*left, 1.0, 0.0, 0.0, GAMMA), rtol=1e-13)


@pytest.mark.parametrize("name", sorted(FLUXES))
def test_stationary_contact_is_preserved(name):
    # u = 0, equal pressures, different densities: mass flux zero, momentum flux = p n
    if name == "rusanov":
        pytest.skip("Rusanov diffuses contacts by design")
    f = FLUX_MODULES[name].flux(1.0, 0, 0, 0, 1e5, 0.2, 0, 0, 0, 1e5, 1.0, 0.0, 0.0, GAMMA, 1.0)
    np.testing.assert_allclose(f, (0.0, 1e5, 0.0, 0.0, 0.0), atol=1e-9)


def test_registry_names_are_module_names_and_unknown_fails():
    assert set(FLUXES) == {"ausm_plus_up", "hllc", "rusanov"}
    assert len(set(FLUXES.values())) == 3
    for name, module in FLUX_MODULES.items():
        assert module.__name__.endswith("." + name)
    with pytest.raises(ValueError, match="ausm_plus_up, hllc, rusanov"):
        flux_id("roe")
