"""Nozzle radius profiles against their defining formulas and numerical quadrature."""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from aajet.mesh.profiles import RadiusProfile

L = 7e-3


def _quad_volume(profile: RadiusProfile) -> float:
    breaks = [profile.throat_position * L] if profile.kind == "converging_diverging" else None
    value, _ = quad(lambda z: math.pi * float(profile(z)) ** 2, 0.0, L, points=breaks, limit=200)
    return value


def test_cylindrical_profile_volume_and_area():
    p = RadiusProfile.cylindrical(0.28e-3, L)
    np.testing.assert_allclose(p(np.linspace(0, L, 7)), 0.14e-3, rtol=0, atol=0)
    np.testing.assert_allclose(p.volume(), math.pi * 0.14e-3**2 * L, rtol=1e-15)
    np.testing.assert_allclose(p.wall_area(), math.pi * 0.28e-3 * L, rtol=1e-12)


def test_converging_profile_is_a_frustum():
    p = RadiusProfile.converging(0.5e-3, 0.28e-3, L)
    np.testing.assert_allclose(p([0.0, 0.5 * L, L]), [0.25e-3, 0.195e-3, 0.14e-3], rtol=1e-14)
    np.testing.assert_allclose(p.volume(), _quad_volume(p), rtol=1e-10)
    slant = math.hypot(L, 0.25e-3 - 0.14e-3)
    np.testing.assert_allclose(p.wall_area(), math.pi * (0.25e-3 + 0.14e-3) * slant, rtol=1e-10)
    assert p.max_radius == 0.25e-3 and p.throat_radius == 0.14e-3


@pytest.mark.parametrize("s_t", [0.3, 0.5, 0.8])
def test_converging_diverging_profile(s_t):
    p = RadiusProfile.converging_diverging(0.6e-3, 0.2e-3, 0.4e-3, L, s_t)
    z_t = s_t * L
    np.testing.assert_allclose(p([0.0, z_t, L]), [0.3e-3, 0.1e-3, 0.2e-3], rtol=1e-14)
    # C¹: zero slope at inlet, throat and exit (central differences, h = L·1e-6)
    h = 1e-6 * L
    for z in (h, z_t, L - h):
        slope = (p(z + h) - p(z - h)) / (2 * h)
        assert abs(slope) < 1e-5
    z = np.linspace(0, L, 2001)
    assert p(z).min() >= 0.1e-3 - 1e-18
    np.testing.assert_allclose(p.volume(), _quad_volume(p), rtol=1e-10)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"kind": "bell"},
        {"length": 0.0},
        {"kind": "converging_diverging", "throat_diameter": None},
        {"kind": "converging_diverging", "throat_diameter": 0.5e-3, "inlet_diameter": 0.6e-3},
        {"kind": "converging_diverging", "throat_diameter": 0.1e-3, "throat_position": 1.0},
    ],
)
def test_invalid_profiles_are_rejected(kwargs):
    with pytest.raises(ValueError):
        RadiusProfile(**kwargs)
