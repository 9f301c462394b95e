"""Venkatakrishnan limiter (Venkatakrishnan 1995, Eq. 5)."""

import numpy as np
import pytest

from aajet.gas.limiters import LIMITERS, limiter_id, venkatakrishnan


@pytest.mark.parametrize("y", [0.0, 0.1, 0.5, 1.0, 1.5, 2.0, 10.0])
def test_closed_form_without_threshold(y):
    # with ε = 0, φ(y) = (y² + 2y)/(y² + y + 2), y = Δ₊/Δ₋
    expected = (y * y + 2 * y) / (y * y + y + 2)
    assert venkatakrishnan(1.0, y, 0.0) == pytest.approx(expected, rel=1e-14)


def test_limited_face_value_stays_within_neighbour_bounds():
    # φ Δ₋ ≤ Δ₊ for ε = 0 (no new extrema), for both signs
    for dm in np.linspace(-3.0, 3.0, 61):
        if dm == 0.0:
            continue
        for frac in np.linspace(0.0, 4.0, 41):
            dp = np.sign(dm) * frac
            phi = venkatakrishnan(dm, dp, 0.0)
            assert 0.0 <= phi <= 1.0 + 1e-12 or frac > abs(dm)
            assert abs(phi * dm) <= abs(dp) + 1e-12


def test_threshold_switches_the_limiter_off_for_small_jumps():
    # |Δ| ≪ ε → φ → 1 (smooth extrema keep second order)
    assert venkatakrishnan(1e-6, 0.0, 1e-6) == pytest.approx(1.0, abs=1e-5)


def test_registry():
    assert LIMITERS == {"none": 0, "venkatakrishnan": 1}
    with pytest.raises(ValueError, match="none, venkatakrishnan"):
        limiter_id("minmod")


def test_kernel_equals_the_per_face_minimum():
    # the kernel evaluates φ only at the extreme face increments; it must equal
    # ψ_c = min(1, min_f φ_f) evaluated face by face
    from aajet.gas.limiters import limiter_venkatakrishnan

    rng = np.random.default_rng(4)
    n, nv, per_cell = 50, 3, 6
    w = rng.normal(size=(n, nv))
    grad = rng.normal(size=(n, nv, 3))
    w_min = w - rng.uniform(0, 1, (n, nv))
    w_max = w + rng.uniform(0, 1, (n, nv))
    offsets = np.arange(0, n * per_cell + 1, per_cell)
    r_cf = rng.normal(scale=0.5, size=(n * per_cell, 3))
    eps2_scale = rng.uniform(0, 0.1, n)
    range2 = rng.uniform(0.5, 2.0, nv)
    psi = np.zeros((n, nv))
    limiter_venkatakrishnan(w, grad, w_min, w_max, offsets, r_cf, eps2_scale, range2, psi)
    for c in range(n):
        for v in range(nv):
            phi = 1.0
            for j in range(offsets[c], offsets[c + 1]):
                dm = grad[c, v] @ r_cf[j]
                if dm != 0.0:
                    dp = (w_max if dm > 0 else w_min)[c, v] - w[c, v]
                    phi = min(phi, venkatakrishnan(dm, dp, eps2_scale[c] * range2[v]))
            assert psi[c, v] == pytest.approx(phi, rel=1e-14, abs=1e-15)
