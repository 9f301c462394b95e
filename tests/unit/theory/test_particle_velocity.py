"""1-D particle-velocity model against the spec's §4 table, an ODE solver and Eq. 20."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from aajet.theory.particle_velocity import (
    centreline_velocity,
    dallavalle_drag_coefficient,
    radial_profile,
)

P_ATM = 101325.0
ARGS = dict(
    total_temperature=293.15,
    ambient_pressure=P_ATM,
    nozzle_diameter=0.28e-3,
    nozzle_length=7e-3,
    particle_diameter=27e-6,
    particle_density=3950.0,
)


@pytest.mark.parametrize(
    "gauge, v_exit, v_sn, transit_us, v_down",
    [
        (0.43e6, 84, 76, 155, (90, 95, 103)),
        (0.60e6, 93, 85, 139, (99, 104, 113)),
        (0.69e6, 97, 89, 132, (103, 108, 118)),
    ],
)
def test_reproduces_spec_table(gauge, v_exit, v_sn, transit_us, v_down):
    """spec/physics.md §4 table (values rounded to 1 m/s, 1 µs): within 1 %."""
    c = centreline_velocity(gauge + P_ATM, **ARGS)
    assert c.exit_particle_velocity == pytest.approx(v_exit, rel=0.01)
    assert c.nozzle_transit_time * 1e6 == pytest.approx(transit_us, rel=0.01)
    for s, v in zip((0.5e-3, 1e-3, 2e-3), v_down, strict=True):
        assert np.interp(7e-3 + s, c.z, c.particle_velocity) == pytest.approx(v, rel=0.01)
    sn = centreline_velocity(gauge + P_ATM, drag_law="schiller_naumann", **ARGS)
    assert sn.exit_particle_velocity == pytest.approx(v_sn, rel=0.01)
    assert c.exit_gas_velocity == pytest.approx(313.0, rel=0.005)


def test_segment_scheme_converges_to_the_ode():
    """Li's constant-acceleration segments converge to v dv/dz = a(z) (solve_ivp, rtol 1e-10)."""
    c = centreline_velocity(0.6e6 + P_ATM, segments=4000, free_jet_length=1e-9, **ARGS)
    z_noz = c.z[c.z <= 7e-3 + 1e-15]
    u = c.gas_velocity[: z_noz.size]
    rho = c.gas_density[: z_noz.size]
    from aajet.theory.fanno import sutherland_viscosity

    t = 293.15 - u**2 / (2 * 1004.675)  # T = T0 − u²/(2 c_p), c_p = γR/(γ−1)

    def rhs(z, y):
        v = y[0]
        ug, rg, tg = np.interp(z, z_noz, u), np.interp(z, z_noz, rho), np.interp(z, z_noz, t)
        rel = ug - v
        re = rg * 27e-6 * abs(rel) / sutherland_viscosity(tg)
        return [0.75 * dallavalle_drag_coefficient(re) * rg * abs(rel) * rel / (3950.0 * 27e-6) / v]

    sol = solve_ivp(rhs, (0.0, 7e-3), [1.0], rtol=1e-10, atol=1e-10)
    assert c.exit_particle_velocity == pytest.approx(sol.y[0, -1], rel=2e-3)
    coarse = centreline_velocity(0.6e6 + P_ATM, segments=200, free_jet_length=1e-9, **ARGS)
    assert coarse.exit_particle_velocity == pytest.approx(sol.y[0, -1], rel=1e-2)


def test_velocity_rises_with_pressure_and_is_insensitive_to_injection():
    v = [
        centreline_velocity(p + P_ATM, **ARGS).exit_particle_velocity
        for p in (0.43e6, 0.6e6, 0.69e6)
    ]
    assert v[0] < v[1] < v[2]
    fast = centreline_velocity(0.6e6 + P_ATM, injection_velocity=50.0, **ARGS)
    assert fast.exit_particle_velocity == pytest.approx(99.0, rel=0.01)  # spec §4


def test_radial_profile_half_width():
    b0 = 0.14e-3
    assert radial_profile(100.0, np.array([0.0, b0]), 0.0, 0.28e-3)[1] == pytest.approx(
        50.0, rel=1e-12
    )
    b2 = 0.14e-3 + 2e-3 * math.tan(math.radians(6.75))
    assert b2 == pytest.approx(0.377e-3, rel=2e-3)  # spec §4
    assert radial_profile(80.0, np.array([b2]), 2e-3, 0.28e-3)[0] == pytest.approx(40.0, rel=1e-12)


def test_bad_arguments_are_rejected():
    with pytest.raises(ValueError, match="segments"):
        centreline_velocity(0.7e6, segments=50, **ARGS)
    with pytest.raises(ValueError, match="drag_law"):
        centreline_velocity(0.7e6, drag_law="stokes", **ARGS)
