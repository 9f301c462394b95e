"""Diameter distributions (aajet.dem.diameters)."""

import math

import numpy as np
import pytest

from aajet.dem.diameters import DiameterDistribution
from aajet.dem.params import ParticleParams


def test_fixed():
    d = DiameterDistribution("fixed", 27e-6)
    assert np.all(d.sample(np.random.default_rng(0), 5) == 27e-6)
    assert d.mean_cube() == pytest.approx(27e-6**3) and d.largest() == 27e-6


@pytest.mark.parametrize("kind", ["normal", "lognormal"])
def test_untruncated_moments(kind):
    """Sample mean and std within 4 standard errors of the parameters (n = 200,000)."""
    mu, sigma = 27e-6, 5e-6
    d = DiameterDistribution(kind, mu, sigma)
    x = d.sample(np.random.default_rng(1), 200_000)
    assert abs(x.mean() - mu) < 4 * sigma / math.sqrt(x.size)
    assert x.std() == pytest.approx(sigma, rel=0.01)
    assert np.mean(x**3) == pytest.approx(d.mean_cube(), rel=0.005)


def test_truncation_and_mean_cube_of_a_truncated_normal():
    d = DiameterDistribution("normal", 27e-6, 5e-6, 25e-6, 30e-6)
    x = d.sample(np.random.default_rng(2), 100_000)
    assert x.min() > 25e-6 and x.max() < 30e-6 and d.largest() == 30e-6
    assert np.mean(x**3) == pytest.approx(d.mean_cube(), rel=1e-3)


def test_from_params_and_errors():
    p = ParticleParams(diameter_distribution="lognormal", diameter_std=3e-6, diameter_max=40e-6)
    d = DiameterDistribution.from_params(p)
    assert d.kind == "lognormal" and d.d_max == 40e-6
    with pytest.raises(ValueError, match="diameter_std > 0"):
        DiameterDistribution("normal", 27e-6)
    with pytest.raises(ValueError, match="fixed, normal, lognormal"):
        DiameterDistribution("uniform", 27e-6, 1e-6)
