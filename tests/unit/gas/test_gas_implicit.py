"""Implicit gas solver pieces: the first-order Jacobian against finite differences of the
residual, the Euler flux Jacobian, the symmetric Gauss–Seidel preconditioner against the dense
LU-SGS product, GMRES against a direct solve, the CFL ramp and the matrix restore."""

from __future__ import annotations

import numpy as np
import pytest

from aajet.gas import GasModel, GasParams
from aajet.gas.block_matrix import flow_gauss_seidel, flow_product
from aajet.gas.fluxes.euler import euler_flux
from aajet.gas.gmres import Gmres
from aajet.gas.implicit import CflRamp, ImplicitStepper
from aajet.gas.jacobian import euler_jacobian
from aajet.mesh.box import box_mesh

SIDES = {
    "x_min": ("inlet", "inlet"),
    "x_max": ("outlet", "outlet"),
    "y_min": ("walls", "wall"),
    "y_max": ("walls", "wall"),
    "z_min": ("walls", "wall"),
    "z_max": ("walls", "wall"),
}


def _duct(first_order: bool = True, **changes) -> GasModel:
    """A 6 × 3 × 3 Euler duct, total-pressure inlet to a pressure outlet, mid-way to its
    steady state (so that every boundary condition is active and the state is not uniform)."""
    mesh = box_mesh([0.0, 0.0, 0.0], [6e-3, 3e-3, 3e-3], (6, 3, 3), sides=SIDES)
    values = {
        "viscous": False, "turbulence": "laminar", "inlet_total_pressure": 1.6e5,
        "ambient_pressure": 1.0e5, "reconstruction": "first_order" if first_order else "linear",
    }  # fmt: skip
    values.update(changes)
    model = GasModel(mesh, GasParams(**values))
    for _ in range(60):
        model.step()
    return model


def _fd_product(model: GasModel, v: np.ndarray, h: float) -> np.ndarray:
    """−V (R(q + h v) − R(q))/h of the flow variables."""
    q0 = model.q.copy()
    model._update_primitives()
    r0 = model.evaluate_residual()[:, :5].copy()
    model.q[:] = q0 + h * v
    model._update_primitives()
    r1 = model.evaluate_residual()[:, :5].copy()
    model.q[:] = q0
    model._update_primitives()
    model.evaluate_residual()
    return -(r1 - r0) * model.stencil.volume[:, None] / h


def test_first_order_jacobian_is_the_derivative_of_the_residual():
    # the assembled matrix at V/Δτ → 0 times v against finite differences of the first-order
    # residual (boundary conditions included); measured relative error ≈ 1e-6 (the
    # finite-difference steps of both)
    model = _duct()
    st = ImplicitStepper(model)
    st.residual()
    st.assemble(1e30)
    s = model.stencil
    rng = np.random.default_rng(3)
    v = rng.normal(size=(s.n_cells, 5)) * np.sqrt(np.mean(model.q[:, :5] ** 2, axis=0))
    y = np.zeros_like(v)
    flow_product(st.diag, st.jac_l, st.jac_r, s.cf_offsets, s.cf_faces, s.cf_sign, s.cf_other,
                 np.ascontiguousarray(v), y)  # fmt: skip
    fd = _fd_product(model, v, 1e-6)
    error = np.linalg.norm(y - fd, axis=0) / np.linalg.norm(fd, axis=0)
    assert error.max() < 1e-4, error


def test_euler_flux_jacobian_is_exact():
    rho, u, v, w, p, n = 1.3, 120.0, -40.0, 15.0, 2.1e5, np.array([0.6, 0.0, 0.8])
    jac = np.zeros((5, 5))
    euler_jacobian(rho, u, v, w, p, n[0], n[1], n[2], 1.4, jac, 1.0)
    q = np.array([rho, rho * u, rho * v, rho * w, p / 0.4 + 0.5 * rho * (u * u + v * v + w * w)])

    def flux(q):
        r = q[0]
        uu, vv, ww = q[1] / r, q[2] / r, q[3] / r
        pp = 0.4 * (q[4] - 0.5 * r * (uu * uu + vv * vv + ww * ww))
        return np.array(euler_flux(r, uu, vv, ww, pp, n[0], n[1], n[2], 1.4))

    fd = np.zeros((5, 5))
    for j in range(5):
        h = 1e-6 * max(abs(q[j]), 1.0)
        dq = np.zeros(5)
        dq[j] = h
        fd[:, j] = (flux(q + dq) - flux(q - dq)) / (2 * h)
    np.testing.assert_allclose(jac, fd, rtol=1e-6, atol=1e-6 * np.abs(fd).max())


def test_gauss_seidel_applies_the_inverse_lu_sgs_product():
    # P = (D + L) D⁻¹ (D + U) built densely from the block product, against the sweeps
    model = _duct()
    st = ImplicitStepper(model)
    st.residual()
    st.assemble(20.0)
    s = model.stencil
    csr = (s.cf_offsets, s.cf_faces, s.cf_sign, s.cf_other)
    n = s.n_cells * 5
    a = np.zeros((n, n))
    for k in range(n):
        e = np.zeros((s.n_cells, 5))
        e.flat[k] = 1.0
        y = np.zeros_like(e)
        flow_product(st.diag, st.jac_l, st.jac_r, *csr, e, y)
        a[:, k] = y.ravel()
    cell = np.arange(n) // 5
    d = np.where(cell[:, None] == cell[None, :], a, 0.0)
    lower = np.where(cell[:, None] > cell[None, :], a, 0.0)
    upper = np.where(cell[:, None] < cell[None, :], a, 0.0)
    p = (d + lower) @ np.linalg.solve(d, d + upper)
    r = np.random.default_rng(0).normal(size=(s.n_cells, 5))
    z = np.zeros_like(r)
    flow_gauss_seidel(st.diag_inv, st.jac_l, st.jac_r, *csr, r, z)
    np.testing.assert_allclose(z.ravel(), np.linalg.solve(p, r.ravel()), rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("restart", [5, 60])
def test_gmres_solves_a_nonsymmetric_system(restart):
    rng = np.random.default_rng(1)
    n = 60
    a = np.eye(n) * 4.0 + rng.normal(size=(n, n)) * 0.3
    b = rng.normal(size=n)
    diag = np.diag(a).copy()
    x = np.zeros(n)
    res = Gmres(n, restart).solve(
        lambda v, out: np.dot(a, v, out=out), lambda r, out: np.divide(r, diag, out=out), b, x,
        rtol=1e-10, max_iterations=500,
    )  # fmt: skip
    assert res.converged and res.relative_residual <= 1e-10
    np.testing.assert_allclose(x, np.linalg.solve(a, b), rtol=1e-8)
    assert np.linalg.norm(b - a @ x) / np.linalg.norm(b) < 1e-9  # the true residual


def test_cfl_ramp_grows_then_settles_below_a_stall():
    ramp = CflRamp(cfl_start=10.0, cfl_max=100.0, cfl_min=5.0, growth=2.0, patience=3)
    assert ramp.update(1.0, 0.0) == 20.0
    assert ramp.update(0.5, 0.0) == 40.0
    assert ramp.update(0.25, 0.0) == 80.0
    for _ in range(2):
        assert ramp.update(0.3, 0.0) == 80.0  # no new best: hold
    assert ramp.update(0.3, 0.0) == 40.0  # stalled three times: cut, ceiling lowered
    assert ramp.update(0.1, 0.0) == 40.0  # a new best cannot exceed the learnt ceiling
    assert ramp.update(10.0, 0.0) == 20.0  # a jump cuts at once
    # patience (3) iterations at the ceiling (20) without a cut raise it again by 1/cut (2)
    assert [ramp.update(r, 0.0) for r in (0.09, 0.08, 0.07)] == [20.0, 20.0, 40.0]
    restored = CflRamp(cfl_start=10.0, cfl_max=100.0, cfl_min=5.0, growth=2.0, patience=3)
    restored.set_state(ramp.state())
    assert restored.update(0.06, 0.0) == ramp.update(0.06, 0.0) == 40.0  # the new ceiling
    with pytest.raises(ValueError, match="cfl_min"):
        CflRamp(cfl_start=1.0, cfl_min=2.0)


def test_restored_matrix_equals_the_assembled_one():
    model = _duct(first_order=False)
    st = ImplicitStepper(model)
    st.iterate(20.0)  # assembles, records the state, updates q
    saved = (st.jac_l.copy(), st.jac_r.copy(), st.diag.copy(), model.q.copy())
    other = ImplicitStepper(model)
    other.restore_assembly(st.assembly)
    np.testing.assert_array_equal(other.jac_l, saved[0])
    np.testing.assert_array_equal(other.jac_r, saved[1])
    np.testing.assert_array_equal(other.diag, saved[2])
    np.testing.assert_array_equal(model.q, saved[3])  # the model's state untouched
