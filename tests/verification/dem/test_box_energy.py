"""1,000 particles in a closed box: energy conservation (e = 1, μ = 0) and settling (e < 1).

Elastic case: Hertz contacts without damping or friction conserve the mechanical energy
E = KE + Σ U_el, U_el = (8/15) Y* sqrt(R*) δ^(5/2), up to the O(Δt²) error of velocity
Verlet; the kinetic energy alone dips while contacts store energy. Checked: the kinetic
energy at the end (and averaged over the last 1,000 steps) is within 0.5 % of the start,
and E stays within 0.5 % of E(0) at every sample. Δt = 0.2 Rayleigh times (the largest the
solver accepts, ≈ 23 steps per contact at the fastest impacts).

Dissipative case: e = 0.3, μ = 0.5 under gravity. After 0.08 s (20,000 steps) the bed is
at rest (kinetic energy < 1 % of N m g d), in equilibrium (|Σ F| < 5 % of the weight), and
every particle is inside the box with an overlap below 1 % of its radius; none was lost.
"""

import math

import numpy as np
from scipy.spatial import cKDTree

from aajet.dem import ParticleModel, ParticleParams
from aajet.dem.materials import Y_STAR
from aajet.dem.wall_shapes import box_walls

D = 1e-3
RHO = 2500.0


def _elastic_energy(sim, lower, upper):
    """Σ (8/15) Y* sqrt(R*) δ^(5/2) over particle pairs and the six box walls [J]."""
    n = sim.n
    x = sim.state.position[:n]
    r = 0.5 * D
    y_pp = sim.table.props[0, 0, Y_STAR]
    y_pw = sim.table.props[0, 1, Y_STAR]
    pairs = cKDTree(x).query_pairs(D, output_type="ndarray")
    u = 0.0
    if len(pairs):
        delta = D - np.linalg.norm(x[pairs[:, 0]] - x[pairs[:, 1]], axis=1)
        u += np.sum(8 / 15 * y_pp * math.sqrt(r / 2) * np.maximum(delta, 0) ** 2.5)
    for gap in (x - lower, upper - x):
        u += np.sum(8 / 15 * y_pw * math.sqrt(r) * np.maximum(r - gap, 0) ** 2.5)
    return u


def test_elastic_gas_conserves_energy():
    rng = np.random.default_rng(1)
    n_side, spacing = 10, 2.0 * D
    side = n_side * spacing
    p = ParticleParams(diameter=D, density=RHO, youngs_modulus=8e9, wall_youngs_modulus=8e9,
                       wall_poisson_ratio=0.25, restitution=1.0, wall_restitution=1.0,
                       friction=0.0, wall_friction=0.0, rolling_friction=0.0,
                       wall_rolling_friction=0.0, rolling_model="none", gravity=(0, 0, 0),
                       time_step=3.0e-7, max_impact_velocity=3.0)  # fmt: skip
    lower, upper = np.zeros(3), np.full(3, side)
    sim = ParticleModel(p, box_walls(lower, upper))
    g = (np.arange(n_side) + 0.5) * spacing
    x = np.stack(np.meshgrid(g, g, g, indexing="ij"), -1).reshape(-1, 3)
    x += rng.uniform(-0.2, 0.2, x.shape) * D
    sim.insert_particles(x, velocity=rng.normal(0.0, 1.0, x.shape))
    ke0 = sim.kinetic_energy()
    e0 = ke0 + _elastic_energy(sim, lower, upper)
    ke_tail, worst = [], 0.0
    for k in range(100):
        sim.run(100)
        ke = sim.kinetic_energy()
        worst = max(worst, abs(ke + _elastic_energy(sim, lower, upper) - e0) / e0)
        if k >= 90:
            ke_tail.append(ke)
    assert sim.n == 1000 and sim.step_count == 10_000
    assert abs(sim.kinetic_energy() / ke0 - 1.0) < 5e-3
    assert abs(np.mean(ke_tail) / ke0 - 1.0) < 5e-3
    assert worst < 5e-3


def test_dissipative_particles_settle_into_a_bed():
    rng = np.random.default_rng(2)
    n_side, spacing = 10, 1.1 * D
    width, height = 11 * D, 16 * D
    p = ParticleParams(diameter=D, density=RHO, youngs_modulus=3e7, wall_youngs_modulus=3e7,
                       wall_poisson_ratio=0.25, restitution=0.3, wall_restitution=0.3,
                       friction=0.5, wall_friction=0.5, rolling_friction=0.01,
                       wall_rolling_friction=0.01, gravity=(0, 0, -9.81), time_step=4e-6,
                       max_impact_velocity=1.0)  # fmt: skip
    upper = np.array([width, width, height])
    sim = ParticleModel(p, box_walls([0, 0, 0], upper))
    g = (np.arange(n_side) + 0.5) * spacing
    x = np.stack(np.meshgrid(g, g, 1.2 * g, indexing="ij"), -1).reshape(-1, 3)
    x[:, :2] += rng.uniform(-0.04, 0.04, (x.shape[0], 2)) * D
    sim.insert_particles(x, velocity=rng.normal(0.0, 0.05, x.shape))
    sim.run(20_000)
    n = sim.n
    mass = sim.state.mass[0]
    weight = n * mass * 9.81
    assert n == 1000 and sim.n_removed == 0
    assert sim.kinetic_energy() < 0.01 * weight * D
    assert np.linalg.norm(sim.state.force[:n].sum(axis=0)) < 0.05 * weight
    xs = sim.state.position[:n]
    r = 0.5 * D
    assert xs.min() >= 0.99 * r
    assert np.all(upper - xs.max(axis=0) >= 0.99 * r)
    assert xs[:, 2].max() < 10 * D  # a bed, not a suspension: 10 layers of 1,000 spheres
