"""Contact model registry and per-contact formulas (aajet.dem.contact)."""

import math

import numpy as np
import pytest

from aajet.dem.contact import (
    CONTACT_MODELS,
    contact_model_id,
    hertz_mindlin_coefficients,
    linear_contact_time,
    linear_normal_stiffness,
    linear_spring_dashpot_coefficients,
)
from aajet.dem.contact.tangential import tangential_history_force


def test_registry_names_are_module_names_and_unknown_lists_them():
    assert set(CONTACT_MODELS) == {"hertz_mindlin", "linear_spring_dashpot"}
    with pytest.raises(ValueError, match="hertz_mindlin, linear_spring_dashpot"):
        contact_model_id("jkr")


def test_hertz_mindlin_coefficients():
    """LIGGGHTS normal_model_hertz.h: k_n = 4/3 Y* sqrt(R*δ), S_t = 8 G* sqrt(R*δ) ..."""
    delta, r, m, y, g, beta = 1e-7, 6.75e-6, 2e-11, 5.3e8, 2.1e8, -0.2
    f_el, k_n, gamma_n, k_t, gamma_t = hertz_mindlin_coefficients(delta, r, m, y, g, beta)
    sq = math.sqrt(r * delta)
    assert k_n == pytest.approx(4 / 3 * y * sq, rel=1e-14)
    assert f_el == pytest.approx(4 / 3 * y * math.sqrt(r) * delta**1.5, rel=1e-14)
    assert k_t == pytest.approx(8 * g * sq, rel=1e-14)
    assert gamma_n == pytest.approx(-2 * math.sqrt(5 / 6) * beta * math.sqrt(2 * y * sq * m))
    assert gamma_t == pytest.approx(-2 * math.sqrt(5 / 6) * beta * math.sqrt(8 * g * sq * m))


def test_linear_spring_dashpot_coefficients_and_eq18():
    r, m, y, v = 13.5e-6, 4e-11, 5.3e8, 10.0
    e = 0.5
    beta = math.log(e) / math.sqrt(math.log(e) ** 2 + math.pi**2)
    k_ref = 16 / 15 * math.sqrt(r) * y * (15 * m * v**2 / (16 * math.sqrt(r) * y)) ** 0.2
    assert linear_normal_stiffness(r, m, y, v) == pytest.approx(k_ref, rel=1e-14)
    f_el, k_n, gamma_n, k_t, gamma_t = linear_spring_dashpot_coefficients(
        1e-8, r, m, y, beta, 0.0, v, 2 / 7
    )
    assert k_n == pytest.approx(k_ref) and k_t == pytest.approx(2 / 7 * k_ref)
    # LIGGGHTS normal_model_hooke.h: γ_n = sqrt(4 m k / (1 + (π/ln e)²))
    assert gamma_n == pytest.approx(math.sqrt(4 * m * k_n / (1 + (math.pi / math.log(e)) ** 2)))
    assert gamma_t == gamma_n and f_el == pytest.approx(k_n * 1e-8)
    _, k_given, *_ = linear_spring_dashpot_coefficients(1e-8, r, m, y, beta, 900.0, v, 1.0)
    assert k_given == 900.0
    # paper Eq. 18 for the spec's example: k_n ≈ 800-920 N/m gives 5e-7 s for e = 0.9...0.3
    t = linear_contact_time(4.07e-11 / 2, 850.0, 0.5)
    assert t == pytest.approx(math.sqrt(4.07e-11 / 2 * (math.pi**2 + math.log(0.5) ** 2) / 850))
    assert 4.5e-7 < t < 5.5e-7


def test_tangential_spring_sticks_then_slides_at_the_coulomb_bound():
    hist = np.zeros(6)
    n = (0.0, 0.0, 1.0)
    k_t, gamma_t, dt, limit = 100.0, 1e-3, 1e-6, 1e-3
    # sticking: F = -k_t ξ - γ_t v_t with ξ = v_t Δt
    fx, fy, fz = tangential_history_force(hist, 1.0, 0.0, 0.0, *n, k_t, gamma_t, 1.0, dt)
    assert fx == pytest.approx(-k_t * dt - gamma_t) and fy == fz == 0.0
    assert hist[0] == pytest.approx(dt)
    # sliding: |F_t| = μ|F_n| along -ξ, spring reset to -F_t/k_t
    hist[:3] = (5e-5, 0.0, 0.0)
    fx, fy, fz = tangential_history_force(hist, 1.0, 0.0, 0.0, *n, k_t, gamma_t, limit, dt)
    assert fx == pytest.approx(-limit, rel=1e-14)
    assert hist[0] == pytest.approx(limit / k_t, rel=1e-14)
    # sticking spring but large damping: total capped at the bound
    hist[:3] = 0.0
    fx, fy, fz = tangential_history_force(hist, 10.0, 0.0, 0.0, *n, k_t, 1.0, 0.5, dt)
    assert math.hypot(fx, fy, fz) == pytest.approx(0.5, rel=1e-14)
    # the normal component of ξ is removed
    hist[:3] = (0.0, 0.0, 1e-5)
    tangential_history_force(hist, 0.0, 0.0, 0.0, *n, k_t, gamma_t, 1.0, dt)
    assert hist[2] == 0.0
