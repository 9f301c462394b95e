"""A sphere rolling on a flat wall decelerates at the analytic rate of the rolling torque.

Derivation (sphere of mass m, radius R, I = 2/5 m R², rolling without slip on a horizontal
plane under gravity g, at rest vertically so the elastic normal force is k_n δ_n = m g). Let
v be the centre speed, ω the spin with v = R ω (no slip), F the friction force at the contact
along the motion. The cdt model applies a torque of magnitude M_r = μ_r (k_n δ_n) R* against
ω, with R* = R for a wall; epsd2 saturates at μ_r |F_n| R*, the same value once mobilised.

    m dv/dt = F                      (translation)
    I dω/dt = -R F - μ_r m g R       (rotation about the centre; friction and rolling torque)
    dv/dt = R dω/dt                  (rolling)

Eliminating F: (I/R + m R) dv/dt = -μ_r m g R, so

    dv/dt = -μ_r g / (1 + I/(m R²)) = -(5/7) μ_r g.

The model's lever arm R - δ/2 and normal-force oscillations change this by O(δ/R) ≈ 1e-3.
The plane has two triangles and the sphere starts on their shared diagonal, so the contact
crosses from one triangle to the other. A second case rolls the sphere along a facet of a
faceted tube (the nozzle), across the edges of its axial segments.
"""

import math

import numpy as np
import pytest

from aajet.dem import ParticleModel, ParticleParams
from aajet.dem.materials import Y_STAR
from aajet.dem.wall_shapes import rectangle_walls, tube_walls

R = 1e-3
RHO = 2500.0
G = 9.81
MU_R = 0.05
V0 = 0.05
DT = 1e-5


def _rolling_deceleration(model_name, walls, down, forward):
    """Fitted dv/dt over 10–80 % of the stopping time, divided by -(5/7) μ_r g."""
    p = ParticleParams(diameter=2 * R, density=RHO, youngs_modulus=1e7, wall_youngs_modulus=1e7,
                       wall_poisson_ratio=0.25, restitution=0.5, wall_restitution=0.5,
                       friction=0.5, wall_friction=0.5, rolling_friction=MU_R,
                       wall_rolling_friction=MU_R, rolling_model=model_name,
                       gravity=tuple(G * np.asarray(down)), time_step=DT,
                       max_impact_velocity=1.0)  # fmt: skip
    sim = ParticleModel(p, walls)
    mass = RHO * 4 / 3 * math.pi * R**3
    y_star = sim.table.props[0, 1, Y_STAR]
    delta = (3 * mass * G / (4 * y_star * math.sqrt(R))) ** (2 / 3)  # k_n δ = m g
    return sim, delta, mass


def _run(sim, start, forward, spin_axis, delta):
    sim.insert_particles(
        [start],
        velocity=[V0 * np.asarray(forward)],
        angular_velocity=[V0 / (R - delta / 2) * np.asarray(spin_axis)],
    )
    t_stop = V0 / (5 / 7 * MU_R * G)
    t, v = [], []
    for _ in range(int(0.9 * t_stop / DT)):
        sim.step()
        t.append(sim.time)
        v.append(sim.state.velocity[0] @ forward)
    t, v = np.array(t), np.array(v)
    window = (t > 0.1 * t_stop) & (t < 0.8 * t_stop)
    slope = np.polyfit(t[window], v[window], 1)[0]
    return slope / (-5 / 7 * MU_R * G)


@pytest.mark.parametrize("model_name", ["cdt", "epsd2"])
def test_rolling_on_a_plane(model_name):
    """Deceleration within 2 % of (5/7) μ_r g (measured 1.3e-4)."""
    walls = rectangle_walls([-0.1, -0.05, 0], [0.2, 0, 0], [0, 0.1, 0])
    sim, delta, _ = _rolling_deceleration(model_name, walls, [0, 0, -1], [1, 0, 0])
    ratio = _run(sim, [0.0, 0.0, R - delta], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], delta)
    assert ratio == pytest.approx(1.0, abs=0.02)


def test_rolling_along_a_nozzle_facet():
    """cdt in a faceted tube (gravity towards facet 0), across 8 axial segments: within 2 %."""
    n_facets, radius, length = 16, 5e-3, 0.2
    walls = tube_walls(radius, length, n_facets=n_facets, n_axial=8)
    phi = math.pi / n_facets  # direction of facet 0's outward normal
    down = [math.cos(phi), math.sin(phi), 0.0]
    sim, delta, _ = _rolling_deceleration("cdt", walls, down, [0, 0, 1])
    apothem = radius * math.cos(phi)
    rho = apothem - (R - delta)
    start = [rho * down[0], rho * down[1], 0.01]
    spin = np.cross(down, [0, 0, 1])  # ω with v = ω × (R·down): spin ∥ down × ẑ
    ratio = _run(sim, start, [0.0, 0.0, 1.0], -spin, delta)
    assert ratio == pytest.approx(1.0, abs=0.02)
    assert sim.state.wall_count[0] == 1
