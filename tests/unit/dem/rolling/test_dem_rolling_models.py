"""Rolling friction models (aajet.dem.rolling)."""

import math

import numpy as np
import pytest

from aajet.dem.rolling import ROLLING_MODELS, cdt_torque, epsd2_torque, rolling_model_id


def test_registry_and_unknown_name():
    assert set(ROLLING_MODELS) == {"none", "cdt", "epsd2"}
    with pytest.raises(ValueError, match="cdt, epsd2, none"):
        rolling_model_id("sds")


def test_cdt_torque_is_constant_along_the_tangential_rotation():
    """T_r = μ_r k_n δ R* ω/|ω| with the torsion part removed (rolling_model_cdt.h)."""
    f_el, r, mu_r = 2e-4, 1e-3, 0.05
    tx, ty, tz = cdt_torque(0.0, 3.0, 4.0, 0.0, 0.0, 1.0, f_el, r, mu_r)
    mag = mu_r * f_el * r
    assert (tx, ty, tz) == pytest.approx((0.0, mag * 3 / 5, 0.0), rel=1e-14, abs=1e-30)
    assert cdt_torque(0.0, 0.0, 0.0, 0.0, 0.0, 1.0, f_el, r, mu_r) == (0.0, 0.0, 0.0)


def test_epsd2_spring_builds_up_then_saturates():
    """k_r = k_t R*², M_r += k_r Δt ω_t, |M_r| ≤ μ_r |F_n| R* (rolling_model_epsd2.h)."""
    hist = np.zeros(6)
    k_t, f_n, r, mu_r, dt = 100.0, 1e-3, 1e-3, 0.1, 1e-6
    m = epsd2_torque(hist, 0.0, 2.0, 0.0, 0.0, 0.0, 1.0, k_t, f_n, r, mu_r, dt)
    assert m[1] == pytest.approx(k_t * r * r * dt * 2.0, rel=1e-14)
    for _ in range(10000):
        m = epsd2_torque(hist, 0.0, 2.0, 5.0, 0.0, 0.0, 1.0, k_t, f_n, r, mu_r, dt)
    assert math.hypot(*m) == pytest.approx(mu_r * f_n * r, rel=1e-14)
    assert m[2] == 0.0 and hist[5] == 0.0
