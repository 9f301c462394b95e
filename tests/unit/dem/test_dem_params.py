"""Parameters and the contact table (aajet.dem.params, aajet.dem.materials)."""

import math

import pytest

from aajet.dem.materials import (
    BETA,
    FRICTION,
    G_STAR,
    RESTITUTION,
    ROLLING_FRICTION,
    Y_STAR,
    ContactTable,
    damping_beta,
)
from aajet.dem.params import InteractionParams, MaterialParams, ParticleParams


def test_defaults_are_the_baseline_case():
    p = ParticleParams()
    assert p.diameter == 27e-6 and p.density == 3950.0 and p.youngs_modulus == 1e9
    assert p.contact_model == "hertz_mindlin" and p.rolling_model == "cdt"
    assert p.added_mass_coefficient == 2.0 and p.time_step == 1e-8
    assert p.gravity == (0.0, 0.0, 9.81)  # +z is down: the jet flows downwards
    assert p.largest_diameter() == 27e-6  # fixed distribution


def test_truncation_defaults_follow_the_config_section():
    p = ParticleParams(diameter_distribution="normal", diameter_std=3e-6)
    assert p.diameter_bounds() == pytest.approx((13.5e-6, 40.5e-6))
    assert p.largest_diameter() == pytest.approx(40.5e-6)
    with pytest.raises(ValueError, match="diameter_min < diameter < diameter_max"):
        ParticleParams(diameter_distribution="normal", diameter_std=3e-6, diameter_max=20e-6)


@pytest.mark.parametrize(
    ("field", "value"),
    [("diameter", 0.0), ("restitution", 0.0), ("restitution", 1.5), ("friction", -0.1),
     ("poisson_ratio", 0.5), ("youngs_modulus", -1.0), ("time_step", 0.0),
     ("diameter_distribution", "weibull")],
)  # fmt: skip
def test_invalid_values_are_refused(field, value):
    with pytest.raises(ValueError, match=field.split("_")[0]):
        ParticleParams(**{field: value})


def test_effective_properties_match_liggghts_formulas():
    """Y* = Y/(2(1-ν²)) and G* = Y/(4(2-ν)(1+ν)) for identical materials (physics.md §1.2)."""
    y, nu = 1e9, 0.25
    table = ContactTable(
        [MaterialParams(y, nu, 3950.0), MaterialParams(6e11, 0.24, 15000.0)],
        {(0, 0): InteractionParams(0.5, 0.4, 0.01), (0, 1): InteractionParams(0.3, 0.6, 0.02)},
        default=InteractionParams(),
    )
    pp = table.props[0, 0]
    assert pp[Y_STAR] == pytest.approx(y / (2 * (1 - nu**2)), rel=1e-14)
    assert pp[G_STAR] == pytest.approx(y / (4 * (2 - nu) * (1 + nu)), rel=1e-14)
    assert pp[BETA] == pytest.approx(math.log(0.5) / math.sqrt(math.log(0.5) ** 2 + math.pi**2))
    pw = table.props[1, 0]  # symmetric
    y_star = 1 / ((1 - nu**2) / y + (1 - 0.24**2) / 6e11)
    assert pw[Y_STAR] == pytest.approx(y_star, rel=1e-14)
    assert (pw[RESTITUTION], pw[FRICTION], pw[ROLLING_FRICTION]) == (0.3, 0.6, 0.02)
    assert damping_beta(1.0) == 0.0


def test_from_params_has_particle_and_wall_materials():
    p = ParticleParams(restitution=0.7, wall_restitution=0.4, wall_friction=0.2)
    table = ContactTable.from_params(p)
    assert table.n_materials == 2
    assert table.props[0, 0, RESTITUTION] == 0.7
    assert table.props[0, 1, RESTITUTION] == 0.4 and table.props[1, 0, FRICTION] == 0.2


def test_missing_interaction_is_an_error():
    with pytest.raises(ValueError, match="no interaction"):
        ContactTable([MaterialParams(), MaterialParams()], {(0, 0): InteractionParams()})
