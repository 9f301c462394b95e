"""Viscous stress and heat flux operators against analytic divergences (manufactured fields).

The viscous part of the residual is isolated as R(viscous) − R(inviscid) on the same state.
Meshes: uniform hexes, and the same sheared by x' = x + 0.4 y so that the y-faces are not
orthogonal to the centre-to-centre vectors d = (0.4 h, h, 0) (the correction is then needed:
∂φ/∂n ≈ Δφ/|d| alone would underestimate ∂u_x/∂y by 1 − 1/√1.16 = 7 %).
"""

import numpy as np
import pytest

from aajet.gas import GasModel, GasParams
from aajet.mesh.box import box_mesh
from aajet.mesh.core import Mesh

H = 1e-3
SHEAR = 0.4
MU_REF, T_REF, S_SUTH = 1.716e-5, 273.15, 110.4


def sutherland(t):
    """μ(T) = μ_ref (T/T_ref)^{3/2} (T_ref + S)/(T + S) [Pa s] (Sutherland 1893)."""
    return MU_REF * (t / T_REF) ** 1.5 * (T_REF + S_SUTH) / (t + S_SUTH)


def _mesh(sheared: bool, n: int = 8) -> Mesh:
    base = box_mesh([0, 0, 0], [H, H, H], (n, n, 3))
    if not sheared:
        return base
    pts = base.points.copy()
    pts[:, 0] += SHEAR * pts[:, 1]
    return Mesh(pts, base.face_offsets, base.face_points, base.owner, base.neighbour, base.patches)


def _viscous_residual(mesh: Mesh, rho, u, p) -> tuple[np.ndarray, np.ndarray]:
    out = []
    for viscous in (True, False):
        m = GasModel(mesh, GasParams(turbulence="laminar", viscous=viscous))
        m.set_primitive(rho, u, p)
        out.append(m.evaluate_residual().copy())
    return out[0] - out[1], m.stencil.cell_centre


def _interior(x: np.ndarray, n: int = 8) -> np.ndarray:
    # two cells away from the x and y walls, the middle layer in z
    y = x[:, 1]
    xi = x[:, 0] - SHEAR * y * (np.ptp(x[:, 0]) > 1.05 * H * (1 - 1 / n))
    return (
        (y > 2 * H / n) & (y < H - 2 * H / n) & (xi > 2 * H / n) & (xi < H - 2 * H / n)
        & (x[:, 2] > H / 3) & (x[:, 2] < 2 * H / 3)
    )  # fmt: skip


@pytest.mark.parametrize("sheared", [False, True])
def test_quadratic_shear_flow_momentum_exact(sheared):
    # u_x = U (y/H)²: ∇·τ = (μ u_x'', 0, 0) = (2 μ U / H², 0, 0), exact for the scheme
    mesh = _mesh(sheared)
    n = mesh.n_cells
    U, p, t = 50.0, 1e5, 300.0
    x = mesh.cell_centres
    u = np.zeros((n, 3))
    u[:, 0] = U * (x[:, 1] / H) ** 2
    r, xc = _viscous_residual(mesh, np.full(n, p / (287.05 * t)), u, np.full(n, p))
    inside = _interior(xc)
    mu = sutherland(t)
    expected = 2.0 * mu * U / H**2
    np.testing.assert_allclose(r[inside, 1], expected, rtol=1e-8)
    np.testing.assert_allclose(r[inside, 2:4], 0.0, atol=1e-8 * expected)


@pytest.mark.parametrize("sheared", [False, True])
def test_linear_shear_flow_viscous_work_exact(sheared):
    # u_x = U y/H: τ_xy = μ U/H, ∇·(τ·u) = μ U²/H², no net force
    mesh = _mesh(sheared)
    n = mesh.n_cells
    U, p, t = 50.0, 1e5, 300.0
    u = np.zeros((n, 3))
    u[:, 0] = U * mesh.cell_centres[:, 1] / H
    r, xc = _viscous_residual(mesh, np.full(n, p / (287.05 * t)), u, np.full(n, p))
    inside = _interior(xc)
    mu = sutherland(t)
    np.testing.assert_allclose(r[inside, 4], mu * U**2 / H**2, rtol=1e-8)
    np.testing.assert_allclose(r[inside, 1:4], 0.0, atol=1e-6 * mu * U / H**2)


@pytest.mark.parametrize("sheared", [False, True])
def test_heat_conduction_with_sutherland_conductivity(sheared):
    # T = T₀ + ΔT (y/H)², uniform p, at rest: R_E = ∇·(κ∇T), κ = c_p μ(T)/Pr,
    # = κ T'' + κ'(T) T'². Second order: the face conductivity is the mean of the cells'.
    # Measured relative error 0.2 % (uniform) and 0.2 % (sheared) at 8 cells across.
    mesh = _mesh(sheared)
    n = mesh.n_cells
    t0, dt_, p = 300.0, 60.0, 1e5
    y = mesh.cell_centres[:, 1]
    t = t0 + dt_ * (y / H) ** 2
    r, xc = _viscous_residual(mesh, p / (287.05 * t), np.zeros((n, 3)), np.full(n, p))
    inside = _interior(xc)
    cp = 1.4 * 287.05 / 0.4
    mu = sutherland(t)
    dmu_dt = mu * (1.5 / t - 1.0 / (t + S_SUTH))
    d1 = 2 * dt_ * y / H**2
    d2 = 2 * dt_ / H**2
    expected = cp / 0.71 * (mu * d2 + dmu_dt * d1 * d1)
    np.testing.assert_allclose(r[inside, 4], expected[inside], rtol=0.01)
    np.testing.assert_allclose(r[inside, 0:4], 0.0, atol=1e-9)
