"""Injection in a running nozzle: counts, particle balance and reproducibility.

Reference: the injector inserts ṁ t / m_p particles over any interval t, to ±1 (fractional
accumulator). Run: the default 27 µm alumina at the paper's highest flow, 0.09 g/s
(0.022 particles per 10 ns step, physics.md §7), raised 20× so that 4,000 steps see ≈ 1,800
insertions, into a 0.28 mm × 2 mm tube at 100 m/s with an open outlet.
"""

import math

import numpy as np

from aajet.dem import ParticleModel, ParticleParams
from aajet.dem.wall_shapes import tube_walls

MDOT = 20 * 0.09e-3


def _run(seed, n_steps=4000):
    p = ParticleParams(mass_flow_rate=MDOT, injection_velocity=100.0, seed=seed)
    walls = tube_walls(0.14e-3, 2e-3, n_facets=24, n_axial=6)
    sim = ParticleModel(p, walls)
    sim.add_default_injector()
    counts = [0]
    for _ in range(n_steps):
        sim.step()
        counts.append(sim.n_injected)
        assert sim.n_injected == sim.n + sim.n_removed == sim.n + len(sim.removed)
    return sim, np.array(counts)


def test_counts_over_random_intervals_and_balance():
    sim, counts = _run(11)
    m_p = 3950.0 * math.pi / 6 * 27e-6**3
    rate = MDOT / m_p * sim.dt  # particles per step
    rng = np.random.default_rng(0)
    for _ in range(2000):
        a, b = np.sort(rng.integers(0, counts.size, 2))
        assert abs((counts[b] - counts[a]) - rate * (b - a)) <= 1.0 + 1e-9
    assert sim.n_removed > 100  # particles do leave through the outlet
    assert set(sim.removed.to_dict()["patch_name"]) == {"outlet"}
    assert sim.injectors[0].pending == 0


def test_fixed_seed_reproduces_the_run():
    a, ca = _run(3, 2500)
    b, cb = _run(3, 2500)
    assert np.array_equal(ca, cb)
    assert np.array_equal(a.state.position[: a.n], b.state.position[: b.n])
    assert a.n_removed > 0
    assert np.array_equal(a.removed.to_dict()["position"], b.removed.to_dict()["position"])
