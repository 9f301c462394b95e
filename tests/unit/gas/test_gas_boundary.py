"""Boundary states against the isentropic relations and the characteristic choices."""

import numpy as np
import pytest

from aajet.gas.boundary import BOUNDARY_CONDITIONS, BOUNDARY_MODULES, boundary_id
from aajet.gas.turbulence.k_epsilon import C_MU

G, R = 1.4, 287.05
N = np.array([0.0, 0.0, -1.0])  # outward normal of an inlet at z = 0


def _apply(name, wc, data, normal=N):
    ghost = np.zeros(wc.size)
    face = np.zeros(wc.size)
    BOUNDARY_MODULES[name].apply(np.asarray(wc, float), *normal, np.asarray(data, float), G, R,
                                 ghost, face)  # fmt: skip
    return ghost, face


def test_total_pressure_inlet_is_isentropic_and_normal():
    p0, t0, intensity, length = 7.0e5, 293.15, 0.05, 2e-5
    wc = np.array([6.0, 1.0, 2.0, 150.0, 5.6e5, 10.0, 1e6])
    ghost, face = _apply("total_pressure_inlet", wc, (p0, t0, intensity, length))
    rho, u, p, k, eps = face[0], face[1:4], face[4], face[5], face[6]
    speed = np.linalg.norm(u)
    # the outgoing Riemann invariant R⁺ = u·n + 2a/(γ−1) is taken from the interior
    a_b, a_c = np.sqrt(G * p / rho), np.sqrt(G * wc[4] / wc[0])
    assert u @ N + 2 * a_b / (G - 1) == pytest.approx(wc[1:4] @ N + 2 * a_c / (G - 1), rel=1e-12)
    np.testing.assert_allclose(u / speed, -N, atol=1e-15)  # flow normal to the patch, inwards
    t = p / (rho * R)
    # total temperature and total pressure recovered
    assert t + speed**2 / (2 * G * R / (G - 1)) == pytest.approx(t0, rel=1e-13)
    mach2 = speed**2 / (G * R * t)
    assert p * (1 + 0.5 * (G - 1) * mach2) ** (G / (G - 1)) == pytest.approx(p0, rel=1e-12)
    assert k == pytest.approx(1.5 * (intensity * speed) ** 2, rel=1e-13)
    assert eps == pytest.approx(C_MU**0.75 * k**1.5 / length, rel=1e-13)
    np.testing.assert_array_equal(ghost, face)


def test_total_pressure_inlet_stagnates_instead_of_reversing():
    # interior flowing out through the inlet: the boundary is the stagnation state (p0, T0)
    wc = np.array([6.0, 0.0, 0.0, -80.0, 8e5])  # u·n = +80 m/s (outwards)
    _, face = _apply("total_pressure_inlet", wc, (7e5, 300.0, 0.05, 1e-5))
    assert face[4] == pytest.approx(7e5) and np.all(face[1:4] == 0.0)
    assert face[4] / (face[0] * R) == pytest.approx(300.0)


def test_total_pressure_inlet_is_smooth_near_stagnation():
    # the inflow speed changes by a bounded amount for a small interior pressure change
    # (static-pressure extrapolation would give dV/dp → ∞ at V → 0)
    p0, t0 = 1e5, 300.0
    rho = p0 / (R * t0)
    speeds = []
    for p in (p0 * (1 - 1e-6), p0 * (1 - 2e-6)):
        _, face = _apply("total_pressure_inlet", np.array([rho, 0, 0, 0, p]), (p0, t0, 0.05, 1e-5))
        speeds.append(np.linalg.norm(face[1:4]))
    # linear response: doubling the pressure deficit doubles V (with p extrapolation and
    # Bernoulli V ∝ √Δp the ratio would be √2)
    assert speeds[0] > 0.0
    assert speeds[1] / speeds[0] == pytest.approx(2.0, rel=1e-3)


@pytest.mark.parametrize("name", ["pressure_outlet", "opening"])
def test_outflow_subsonic_sets_ambient_pressure_supersonic_extrapolates(name):
    n = np.array([1.0, 0.0, 0.0])
    data = (1e5, 293.15, 0.01, 1.0)
    sub = np.array([1.2, 100.0, 5.0, 0.0, 1.3e5])
    _, face = _apply(name, sub, data, n)
    assert face[4] == 1e5
    # isentropic from the interior, tangential velocity kept, outgoing invariant R⁺ kept
    assert face[4] / face[0] ** G == pytest.approx(sub[4] / sub[0] ** G, rel=1e-12)
    assert face[2] == sub[2] and face[3] == sub[3]
    a_b, a_c = np.sqrt(G * face[4] / face[0]), np.sqrt(G * sub[4] / sub[0])
    assert face[1] + 2 * a_b / (G - 1) == pytest.approx(sub[1] + 2 * a_c / (G - 1), rel=1e-12)
    sup = np.array([1.2, 500.0, 5.0, 0.0, 1.3e5])  # a = 389 m/s
    _, face = _apply(name, sup, data, n)
    np.testing.assert_array_equal(face, sup)


def test_opening_inflow_at_ambient_total_pressure():
    n = np.array([1.0, 0.0, 0.0])
    p_amb, t_amb = 1e5, 293.15
    wc = np.array([0.97e5 / (R * 292.0), -20.0, 3.0, 0.0, 0.97e5, 5.0, 7.0])
    _, face = _apply("opening", wc, (p_amb, t_amb, 0.02, 3.0), n)
    rho, u, p = face[0], face[1:4], face[4]
    t = p / (rho * R)
    mach2 = (u @ u) / (G * R * t)
    assert p * (1 + 0.5 * (G - 1) * mach2) ** (G / (G - 1)) == pytest.approx(p_amb, rel=1e-12)
    assert t * (1 + 0.5 * (G - 1) * mach2) == pytest.approx(t_amb, rel=1e-12)
    assert u[0] < 0 and u[1] == 0.0 and u[2] == 0.0
    assert face[5] == 0.02 and face[6] == 3.0


def test_pressure_outlet_backflow_enters_at_ambient_state():
    n = np.array([1.0, 0.0, 0.0])
    wc = np.array([1.1, -20.0, 3.0, 0.0, 0.99e5, 5.0, 7.0])
    _, face = _apply("pressure_outlet", wc, (1e5, 300.0, 0.02, 3.0), n)
    assert face[4] == 1e5 and face[0] == pytest.approx(1e5 / (R * 300.0))
    np.testing.assert_array_equal(face[1:4], [-20.0, 0.0, 0.0])


def test_walls_face_values():
    n = np.array([0.0, 1.0, 0.0])
    wc = np.array([1.0, 3.0, 4.0, 5.0, 1e5])
    _, slip = _apply("slip", wc, (0, 0, 0, 0), n)
    np.testing.assert_array_equal(slip, [1.0, 3.0, 0.0, 5.0, 1e5])
    _, wall = _apply("wall", wc, (1, 0, 0, 0), n)
    np.testing.assert_array_equal(wall, [1.0, 0.0, 0.0, 0.0, 1e5])
    _, inviscid_wall = _apply("wall", wc, (0, 0, 0, 0), n)
    np.testing.assert_array_equal(inviscid_wall, slip)


def test_registry():
    assert set(BOUNDARY_CONDITIONS) == {
        "total_pressure_inlet", "pressure_outlet", "opening", "wall", "slip"
    }  # fmt: skip
    for name, module in BOUNDARY_MODULES.items():
        assert module.__name__.endswith("." + name)
    with pytest.raises(ValueError, match="known: slip, wall, total_pressure_inlet"):
        boundary_id("farfield")
