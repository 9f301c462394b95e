"""Time-step limits (aajet.dem.timestep)."""

import math

import pytest

from aajet.dem import ParticleModel, ParticleParams
from aajet.dem.timestep import (
    SAFE_TIME_STEP_FRACTION,
    check_time_step,
    rayleigh_time,
    time_step_limits,
)


def test_rayleigh_time_matches_the_spec_values():
    """physics.md §1.2: 4.6e-7 s for Y = 1e8 Pa and 1.45e-7 s for 1e9 Pa (d = 27 µm)."""
    for y, ref in ((1e8, 4.6e-7), (1e9, 1.45e-7)):
        p = ParticleParams(youngs_modulus=y)
        assert rayleigh_time(13.5e-6, p.particle_material()) == pytest.approx(ref, rel=0.01)


def test_contact_time_limits_default_case():
    p = ParticleParams()
    lim = time_step_limits(p)
    m = 3950 * math.pi / 6 * 27e-6**3
    y_star = 1e9 / (2 * (1 - 0.25**2))
    t_pp = 2.868 * ((m / 2) ** 2 / (13.5e-6 / 2 * y_star**2 * 100.0)) ** 0.2
    assert lim.contact_particle == pytest.approx(t_pp, rel=1e-12)
    assert lim.limit == pytest.approx(SAFE_TIME_STEP_FRACTION * lim.rayleigh)
    assert p.time_step < lim.limit  # the default 1e-8 s is accepted


def test_too_large_time_step_is_refused_with_an_explanation():
    p = ParticleParams(time_step=5e-8)
    with pytest.raises(ValueError) as err:
        ParticleModel(p)
    msg = str(err.value)
    assert "5e-08" in msg and "Rayleigh time 1.453e-07" in msg and "time_step ≤ 2.91e-08" in msg
    check_time_step(2e-8, time_step_limits(p))  # accepted
    ParticleModel(p, check_time_step=False)  # the check can be switched off


def test_linear_model_uses_eq18():
    p = ParticleParams(contact_model="linear_spring_dashpot", linear_normal_stiffness=850.0,
                       restitution=0.5, youngs_modulus=1e8)  # fmt: skip
    lim = time_step_limits(p)
    m = 3950 * math.pi / 6 * 27e-6**3
    ref = math.sqrt(m / 2 * (math.pi**2 + math.log(0.5) ** 2) / 850.0)
    assert lim.contact_particle == pytest.approx(ref, rel=1e-12)
