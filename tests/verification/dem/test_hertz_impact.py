"""Head-on impacts: restitution and contact duration against analytic references.

References (spec/physics.md §1.2): with the LIGGGHTS Hertz–Mindlin damping
γ_n = -2 sqrt(5/6) β sqrt(S_n m*), a head-on collision returns e_out = e_in exactly, at any
speed; for e = 1 the contact lasts t_c = 2.868 (m*²/(R* Y*² v))^(1/5); the linear
spring–dashpot lasts sqrt(m* (π² + ln²e)/k_n) (paper Eq. 18) and also returns e exactly.
The time step is t_c/1000, so the contact duration is resolved to 0.1 %.
"""

import math

import numpy as np
import pytest

from aajet.dem import ParticleModel, ParticleParams
from aajet.dem.contact import hertz_contact_time, linear_contact_time, linear_normal_stiffness
from aajet.dem.materials import Y_STAR, ContactTable
from aajet.dem.wall_shapes import rectangle_walls

R = 13.5e-6
RHO = 3950.0
MASS = RHO * 4.0 / 3.0 * math.pi * R**3
STEPS_PER_CONTACT = 1000


def _impact(e, v, pair, model="hertz_mindlin"):
    """Return (e_out, measured duration / reference duration)."""
    base = ParticleParams(restitution=e, wall_restitution=e, youngs_modulus=1e8,
                          wall_youngs_modulus=1e8, wall_poisson_ratio=0.25, gravity=(0, 0, 0),
                          max_impact_velocity=v, contact_model=model, characteristic_velocity=v,
                          rolling_model="none")  # fmt: skip
    y_star = ContactTable.from_params(base).props[0, 0, Y_STAR]
    m_star, r_star = (MASS / 2, R / 2) if pair else (MASS, R)
    if model == "hertz_mindlin":
        t_ref = hertz_contact_time(m_star, r_star, y_star, v)
    else:
        t_ref = linear_contact_time(m_star, linear_normal_stiffness(r_star, m_star, y_star, v), e)
    p = ParticleParams(**{**base.__dict__, "time_step": t_ref / STEPS_PER_CONTACT})
    if pair:
        sim = ParticleModel(p)
        sim.insert_particles([[0, 0, 0], [0, 0, 2 * R * 1.0001]],
                             velocity=[[0, 0, v / 2], [0, 0, -v / 2]])  # fmt: skip
    else:
        sim = ParticleModel(p, rectangle_walls([-1e-4, -1e-4, 0], [2e-4, 0, 0], [0, 2e-4, 0]))
        sim.insert_particles([[0.3e-4, 0.1e-4, R * 1.0001]], velocity=[[0, 0, -v]])
    in_contact = 0
    for _ in range(3 * STEPS_PER_CONTACT):
        sim.step()
        nl = sim.neighbors
        touching = nl.pair_active[: nl.n_pairs].any() if pair else sim.state.wall_count[0] > 0
        in_contact += int(touching)
    vz = sim.state.velocity[: sim.n, 2]
    e_out = (vz[1] - vz[0]) / v if pair else vz[0] / v
    return e_out, in_contact * p.time_step / t_ref


@pytest.mark.parametrize("pair", [False, True], ids=["wall", "pair"])
@pytest.mark.parametrize("v", [1.0, 10.0])
@pytest.mark.parametrize("e", [0.3, 0.5, 0.9])
def test_hertz_mindlin_restitution(e, v, pair):
    """|e_out - e_in| < 1e-3 (measured ≤ 2.5e-4 at 1000 steps per contact)."""
    e_out, _ = _impact(e, v, pair)
    assert abs(e_out - e) < 1e-3


@pytest.mark.parametrize("pair", [False, True], ids=["wall", "pair"])
@pytest.mark.parametrize("v", [1.0, 10.0])
def test_hertz_elastic_contact_duration(v, pair):
    """e = 1: duration within 2 % of 2.868 (m*²/(R* Y*² v))^(1/5) (measured ≤ 0.1 %)."""
    e_out, ratio = _impact(1.0, v, pair)
    assert ratio == pytest.approx(1.0, abs=0.02)
    assert e_out == pytest.approx(1.0, abs=1e-6)


@pytest.mark.parametrize("pair", [False, True], ids=["wall", "pair"])
@pytest.mark.parametrize("e", [0.3, 0.9])
def test_linear_spring_dashpot_duration_is_eq18(e, pair):
    """Duration equals paper Eq. 18 within 0.3 % (3 steps), restitution exact to 1e-3."""
    e_out, ratio = _impact(e, 5.0, pair, model="linear_spring_dashpot")
    assert ratio == pytest.approx(1.0, abs=3e-3)
    assert abs(e_out - e) < 1e-3


def test_restitution_is_independent_of_impact_speed():
    """Speed independence of the Hertz–Mindlin damping law: 1 vs 10 m/s agree to 1e-3."""
    a, _ = _impact(0.5, 1.0, False)
    b, _ = _impact(0.5, 10.0, False)
    assert abs(a - b) < 1e-3
    assert np.isfinite(a)
