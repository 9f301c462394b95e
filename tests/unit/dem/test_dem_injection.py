"""Mass-flow injection (aajet.dem.injection)."""

import math

import numpy as np
import pytest

from aajet.dem import DiameterDistribution, MassFlowInjector, ParticleModel, ParticleParams
from aajet.dem.wall_shapes import tube_walls


def _model(seed=7, mdot=0.04e-3, speed=5.0):
    p = ParticleParams(mass_flow_rate=mdot, injection_velocity=speed, seed=seed)
    walls = tube_walls(0.14e-3, 7e-3, n_facets=24, n_axial=10)
    model = ParticleModel(p, walls)
    model.add_injector(MassFlowInjector.from_params(p, walls))
    return model


def test_new_particles_sit_inside_touching_the_patch_moving_inwards():
    """At insertion: centre one radius inside the inlet, velocity +z, no overlap (1e-12)."""
    model = _model(mdot=1e-3, speed=50.0)  # ≈ 0.25 particles per step
    apothem = 0.14e-3 * math.cos(math.pi / 24)
    s = model.state
    for _ in range(300):
        first = model.next_id
        model.step()
        new = np.nonzero(s.ids[: model.n] >= first)[0]
        for i in new:
            r = s.radius[i]
            assert s.position[i, 2] == pytest.approx(r, rel=1e-8)
            assert np.array_equal(s.velocity[i], [0.0, 0.0, 50.0])
            assert math.hypot(*s.position[i, :2]) + r <= apothem * (1 + 1e-12)
            gap = np.linalg.norm(s.position[: model.n] - s.position[i], axis=1)
            gap[i] = np.inf
            assert np.all(gap >= 2 * r * (1 - 1e-12))
    assert model.n > 50


def test_accumulator_is_exact_to_one_particle():
    inj = MassFlowInjector(np.array([[[0, 0, 0], [1, 0, 0], [0, 1, 0]]], float), 0.04e-3, 1.0,
                           DiameterDistribution("fixed", 27e-6), 3950.0)  # fmt: skip
    m_p = 3950.0 * math.pi / 6 * 27e-6**3
    rng = np.random.default_rng(0)
    total, t = 0, 0.0
    for dt in rng.uniform(1e-9, 3e-6, 5000):
        total += inj.due(dt)
        t += dt
        assert abs(total - 0.04e-3 * t / m_p) < 1.0
