"""k–ε model pieces and standard wall functions against their defining relations."""

import math

import numpy as np
import pytest

from aajet.gas.turbulence import TURBULENCE_MODELS, turbulence_id
from aajet.gas.turbulence.k_epsilon import (
    C1,
    C2,
    C_MU,
    SIGMA_EPS,
    SIGMA_K,
    sources,
    strain_invariants,
)
from aajet.gas.turbulence.wall_functions import E_LOG, KAPPA, YPLUS_LAM, wall_function_update


def test_openfoam_constants():
    # physics.md §1.4 (OpenFOAM kEpsilon.C, nutWallFunction)
    assert (C_MU, C1, C2, SIGMA_K, SIGMA_EPS) == (0.09, 1.44, 1.92, 1.0, 1.3)
    assert (KAPPA, E_LOG) == (0.41, 9.8)


def test_laminar_sublayer_limit():
    # y⁺_lam solves y⁺ = ln(E y⁺)/κ → 11.53 (physics.md §1.4)
    assert YPLUS_LAM == pytest.approx(11.53, abs=0.005)
    assert YPLUS_LAM == pytest.approx(math.log(E_LOG * YPLUS_LAM) / KAPPA, rel=1e-12)


def _grad(l):
    g = np.zeros((7, 3))
    g[1:4] = l
    return g


def test_strain_invariants_simple_shear_and_eigenvalue():
    s = 300.0
    two_dd, div, lam = strain_invariants(_grad(np.array([[0, s, 0], [0, 0, 0], [0, 0, 0.0]])))
    assert two_dd == pytest.approx(s * s)  # G = μ_t (∂u/∂y)²
    assert div == 0.0
    assert lam == pytest.approx(0.5 * s)  # eigenvalues of S: ±s/2, 0
    # axisymmetric strain diag(2, −1, −1) a: largest deviatoric eigenvalue 2a
    a = 50.0
    _, div, lam = strain_invariants(_grad(np.diag([2 * a, -a, -a])))
    assert div == pytest.approx(0.0, abs=1e-12) and lam == pytest.approx(2 * a)
    # random symmetric matrix against numpy
    rng = np.random.default_rng(0)
    m = rng.normal(size=(3, 3))
    _, div, lam = strain_invariants(_grad(m))
    sym = 0.5 * (m + m.T)
    dev = sym - np.trace(sym) / 3 * np.eye(3)
    assert lam == pytest.approx(np.linalg.eigvalsh(dev).max(), rel=1e-10)
    assert div == pytest.approx(np.trace(m))


def test_sources_equilibrium_and_destruction():
    rho, k, eps, mu_t = 1.2, 10.0, 1e4, 1e-3
    g = _grad(np.array([[0, 1e3, 0], [0, 0, 0], [0, 0, 0.0]]))
    s_k, s_e, d_k, d_e = sources(rho, k, eps, mu_t, g, 0.9, -1.0)
    prod = mu_t * 1e6
    assert s_k == pytest.approx(0.9 * prod)  # ε_g G
    assert s_e == pytest.approx(0.9 * C1 * prod * eps / k)
    assert d_k == pytest.approx(eps / k)  # −ε_gρε = −d_k q_k
    assert d_e == pytest.approx(C2 * eps / k)
    # production override (wall cells)
    s_k2, *_ = sources(rho, k, eps, mu_t, g, 1.0, 5.0)
    assert s_k2 == pytest.approx(5.0)


def test_wall_function_log_law_shear():
    # a wall cell in the log layer: u_P/u_τ = ln(E y⁺)/κ with u_τ = C_μ^¼ k^½ must give
    # τ_w = (μ + μ_t,w) u_P / y = ρ u_τ²
    rho, mu, y = 4.0, 1.8e-5, 12e-6
    u_tau = 14.0
    k = u_tau**2 / math.sqrt(C_MU)
    nu = mu / rho
    yp = u_tau * y / nu
    u_p = u_tau * math.log(E_LOG * yp) / KAPPA
    w = np.array([[rho, 0.0, 0.0, u_p, 3e5, k, 1e8]])
    normal = np.array([[1.0, 0.0, 0.0]])
    mu_t_wall, y_plus_wall, prod = np.zeros(1), np.zeros(1), np.zeros(1)
    wall_function_update(w, np.array([mu]), np.array([0]), np.array([0, 1]), np.array([0]),
                         np.array([y]), normal, 0, mu_t_wall, y_plus_wall, prod)  # fmt: skip
    assert y_plus_wall[0] == pytest.approx(yp, rel=1e-12)
    tau_w = (mu + mu_t_wall[0]) * u_p / y
    assert tau_w == pytest.approx(rho * u_tau**2, rel=1e-12)
    # G_P = τ_w u_τ/(κ y) in the log layer
    assert prod[0] == pytest.approx(rho * u_tau**3 / (KAPPA * y), rel=1e-12)


def test_registry():
    assert TURBULENCE_MODELS == {"laminar": 0, "k_epsilon": 1}
    with pytest.raises(ValueError, match="laminar, k_epsilon"):
        turbulence_id("k_omega_sst")
