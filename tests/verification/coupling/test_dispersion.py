"""Discrete random walk: Taylor dispersion of tracers in homogeneous isotropic turbulence.

For tracers the model's Lagrangian velocity autocorrelation integrates to T_L = C_L k/ε, so
σ²(t) = 2 u′² T_L [t − T_L (1 − e^{−t/T_L})] for exponential eddy lifetimes and
σ² = u′² τ_e t = 2 D t at multiples of the constant lifetime τ_e = 2 T_L; D = u′² T_L,
u′² = 2k/3 (Taylor 1921).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from aajet.coupling.dispersion import (
    C_L,
    C_MU,
    RandomWalkState,
    lagrangian_time_scale,
    random_walk_step,
    taylor_diffusivity,
)

K = 10.0  # turbulent kinetic energy [m²/s²]
EPS = 1000.0  # dissipation rate [m²/s³]
T_L = C_L * K / EPS  # 1.5 ms
D_TAYLOR = 2.0 / 3.0 * K * T_L  # 0.01 m²/s


def spread(random_lifetime: bool, n: int = 20000, n_steps: int = 1000, seed: int = 7):
    rng = np.random.default_rng(seed)
    state = RandomWalkState.new(n)
    x = np.zeros((n, 3))
    dt = T_L / 20.0
    for _ in range(n_steps):
        x += (
            random_walk_step(state, K, EPS, 0.0, 0.0, dt, rng, random_lifetime=random_lifetime) * dt
        )
    return x, n_steps * dt


def test_time_scales():
    assert lagrangian_time_scale(K, EPS) == pytest.approx(1.5e-3, rel=1e-15)
    assert taylor_diffusivity(K, EPS) == pytest.approx(0.01, rel=1e-14)


@pytest.mark.parametrize("random_lifetime", [False, True])
def test_tracers_spread_with_the_taylor_coefficient(random_lifetime):
    x, t = spread(random_lifetime)
    sigma2 = x.var(axis=0)  # per component
    if random_lifetime:
        expected = 2.0 * D_TAYLOR * (t - T_L * (1.0 - math.exp(-t / T_L)))
    else:
        expected = 2.0 * D_TAYLOR * t  # t = 25 τ_e exactly
    # statistical error of a variance from 20 000 samples ≈ √(2/N) = 1 %
    np.testing.assert_allclose(sigma2 / expected, 1.0, atol=0.10)
    assert abs(sigma2.mean() / expected - 1.0) < 0.04
    # long-time limit σ² → 2 D t (t = 50 T_L)
    assert sigma2.mean() / (2.0 * D_TAYLOR * t) == pytest.approx(1.0, abs=0.10)


def test_fluctuation_statistics_and_reproducibility():
    n = 40000
    state = RandomWalkState.new(n)
    u = random_walk_step(state, K, EPS, 0.0, 0.0, 1e-5, np.random.default_rng(1)).copy()
    np.testing.assert_allclose(u.var(axis=0) / (2.0 * K / 3.0), 1.0, atol=0.03)
    assert np.all(np.abs(u.mean(axis=0)) < 4.0 * math.sqrt(2 * K / 3 / n))
    np.testing.assert_allclose(state.time_left, 2.0 * T_L - 1e-5, rtol=1e-12)
    again = random_walk_step(
        RandomWalkState.new(n), K, EPS, 0.0, 0.0, 1e-5, np.random.default_rng(1)
    )
    np.testing.assert_array_equal(u, again)
    other = random_walk_step(
        RandomWalkState.new(n), K, EPS, 0.0, 0.0, 1e-5, np.random.default_rng(2)
    )
    assert not np.array_equal(u, other)
    # the fluctuation is held until the eddy ends
    held = random_walk_step(state, K, EPS, 0.0, 0.0, 1e-5, np.random.default_rng(3))
    np.testing.assert_array_equal(held, u)


def test_eddy_crossing_time_limits_the_interaction():
    tau_p, slip = 1e-3, 50.0
    l_e = C_MU**0.75 * K**1.5 / EPS  # 5.2 mm
    assert l_e < tau_p * slip
    t_cross = -tau_p * math.log(1.0 - l_e / (tau_p * slip))
    assert t_cross < 2.0 * T_L
    state = RandomWalkState.new(3)
    random_walk_step(
        state, K, EPS, np.array([slip, 1.0, slip]), np.array([tau_p, tau_p, 0.0]), 0.0,
        np.random.default_rng(0),
    )  # fmt: skip
    np.testing.assert_allclose(state.time_left, [t_cross, 2.0 * T_L, 2.0 * T_L], rtol=1e-12)


def test_laminar_cells_give_no_fluctuation():
    state = RandomWalkState.new(2)
    u = random_walk_step(
        state, np.array([0.0, K]), np.array([0.0, EPS]), 0.0, 0.0, 1e-6, np.random.default_rng(0)
    )
    assert np.all(u[0] == 0.0) and np.any(u[1] != 0.0)
    grown = state.resize(np.array([1]), 2)
    assert grown.fluctuation.shape == (3, 3) and np.all(grown.time_left[1:] == 0.0)
