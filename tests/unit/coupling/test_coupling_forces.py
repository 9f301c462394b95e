"""Pressure-gradient, Saffman–Mei and Magnus forces against their published limits."""

from __future__ import annotations

import math

import numpy as np
import pytest

from aajet.coupling.forces import magnus_lift, pressure_gradient_force, saffman_mei_lift

RHO, MU, D = 5.0, 1.8e-5, 27e-6
NU = MU / RHO


def test_pressure_gradient_force():
    grad_p = np.array([[0.0, 0.0, -4e7], [1e6, 2e6, 0.0]])  # Pa/m
    f = pressure_gradient_force(grad_p, D)
    v_p = math.pi / 6.0 * D**3
    np.testing.assert_allclose(f, -v_p * grad_p, rtol=1e-15)
    assert f[0, 2] == pytest.approx(4.1e-7, rel=0.01)  # spec §1.1: V_p|∇p| ≈ 4e-7 N


def test_saffman_limit_and_direction():
    """Re_p → 0: F = 1.615 μ d² |U_r| √(|ω|/ν) (Saffman 1965/68), towards the faster gas."""
    shear = 2.0e3  # u_g = (G y, 0, 0): ω = (0, 0, −G)
    u = 1e-4 * MU / (RHO * D)  # Re_p = 1e-4
    f = saffman_mei_lift(np.array([[u, 0.0, 0.0]]), np.array([[0.0, 0.0, -shear]]), RHO, MU, D)
    expected = 1.615 * MU * D**2 * u * math.sqrt(shear / NU)
    assert f[0, 1] == pytest.approx(expected, rel=1e-4)
    assert f[0, 0] == 0.0 and f[0, 2] == 0.0
    # a leading particle (U_r = −x) is pushed the other way
    g = saffman_mei_lift(np.array([[-u, 0.0, 0.0]]), np.array([[0.0, 0.0, -shear]]), RHO, MU, D)
    assert g[0, 1] == pytest.approx(-expected, rel=1e-4)


@pytest.mark.parametrize("re_p", [5.0, 100.0])
def test_mei_correction_by_hand(re_p):
    shear = 1.0e5
    u = re_p * MU / (RHO * D)
    re_w = RHO * shear * D**2 / MU
    beta = 0.5 * re_w / re_p
    if re_p <= 40.0:
        ratio = (1 - 0.3314 * math.sqrt(beta)) * math.exp(-0.1 * re_p) + 0.3314 * math.sqrt(beta)
    else:
        ratio = 0.0524 * math.sqrt(beta * re_p)
    saffman = 1.615 * MU * D**2 * u * math.sqrt(shear / NU)
    f = saffman_mei_lift(np.array([[u, 0.0, 0.0]]), np.array([[0.0, 0.0, -shear]]), RHO, MU, D)
    assert f[0, 1] == pytest.approx(ratio * saffman, rel=1e-12)


def test_magnus_rubinow_keller_limit_and_direction():
    """Re → 0: F = (π/8) ρ d³ (U_r × Ω) (Rubinow & Keller 1961), Ω = ω_p − ω/2."""
    u = 1e-6 * MU / (RHO * D)  # particle moving +x through still gas: U_r = −x
    spin = 1e-6 * MU / (RHO * D * D)  # Re_Ω = 1e-6
    f = magnus_lift(np.array([[-u, 0.0, 0.0]]), np.zeros((1, 3)), np.array([[0.0, 0.0, spin]]),
                    RHO, MU, D)  # fmt: skip
    expected = math.pi / 8.0 * RHO * D**3 * u * spin
    assert f[0, 1] == pytest.approx(expected, rel=1e-5)  # lift towards +y
    # the gas vorticity enters through Ω = ω_p − ω/2
    g = magnus_lift(np.array([[-u, 0.0, 0.0]]), np.array([[0.0, 0.0, -2 * spin]]),
                    np.zeros((1, 3)), RHO, MU, D)  # fmt: skip
    np.testing.assert_allclose(g, f, rtol=1e-12)


def test_magnus_coefficient_by_hand():
    u, spin = 50.0, 2.0e5
    re_p = RHO * D * u / MU
    re_o = RHO * spin * D**2 / MU
    c_lr = 0.45 + (re_o / re_p - 0.45) * math.exp(-0.05684 * re_o**0.4 * re_p**0.3)
    f = magnus_lift(np.array([[0.0, 0.0, u]]), np.zeros((1, 3)), np.array([[spin, 0.0, 0.0]]),
                    RHO, MU, D)  # fmt: skip
    # U_r × Ω = (0, 0, u) × (Ω, 0, 0) = (0, uΩ, 0)
    assert f[0, 1] == pytest.approx(math.pi / 8 * c_lr * RHO * D**2 * u * u, rel=1e-12)


def test_no_slip_or_no_rotation_gives_no_lift():
    z = np.zeros((2, 3))
    ones = np.ones((2, 3))
    assert not saffman_mei_lift(z, ones, RHO, MU, D).any()
    assert not saffman_mei_lift(ones, z, RHO, MU, D).any()
    assert not magnus_lift(ones, z, z, RHO, MU, D).any()
