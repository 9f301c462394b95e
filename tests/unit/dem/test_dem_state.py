"""Structure-of-arrays particle state (aajet.dem.state)."""

import numpy as np
import pytest

from aajet.dem.state import ParticleState


def _add(s, k, first_id, d=1e-3):
    return s.append(np.arange(3 * k, dtype=float).reshape(k, 3), np.ones((k, 3)),
                    np.zeros((k, 3)), np.full(k, d), np.full(k, 2500.0), np.zeros(k, np.int32),
                    np.arange(first_id, first_id + k))  # fmt: skip


def test_mass_inertia_and_growth():
    s = ParticleState(capacity=2)
    _add(s, 5, 0)
    assert s.n == 5 and s.capacity == 8
    m = 2500.0 * np.pi / 6 * 1e-9
    assert s.mass[:5] == pytest.approx(m, rel=1e-14)
    assert s.inertia[:5] == pytest.approx(m * 1e-6 / 10, rel=1e-14)
    assert np.all(s.host_cell[:5] == -1)
    pos = s.position
    _add(s, 3, 5)  # fits: no reallocation
    assert s.position is pos


def test_remove_compacts_in_order():
    s = ParticleState()
    _add(s, 6, 100)
    s.remove(np.array([1, 4]))
    assert s.n == 4 and list(s.ids[:4]) == [100, 102, 103, 105]
    assert s.position[1] == pytest.approx([6.0, 7.0, 8.0])


def test_kinetic_energy_and_state_round_trip():
    s = ParticleState()
    _add(s, 3, 0)
    s.angular_velocity[:3] = [0.0, 0.0, 2.0]
    ke = 1.5 * s.mass[0] * 3 + 0.5 * 3 * s.inertia[0] * 4.0
    assert s.kinetic_energy() == pytest.approx(ke, rel=1e-14)
    t = ParticleState()
    t.load_state_dict(s.state_dict())
    assert t.n == 3 and t.kinetic_energy() == pytest.approx(ke, rel=1e-14)
    assert np.array_equal(t.ids[:3], s.ids[:3])
