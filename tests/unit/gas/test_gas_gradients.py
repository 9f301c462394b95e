"""Least-squares gradients and the non-orthogonally corrected face gradient are exact for
linear fields on a distorted mesh."""

import numpy as np
import pytest

from aajet.gas.face_fluxes import _normal_derivative
from aajet.gas.gradients import lsq_gradients
from aajet.gas.stencil import Stencil
from aajet.mesh.box import box_mesh
from aajet.mesh.core import Mesh


def distorted_box(seed: int = 3) -> Mesh:
    base = box_mesh([0, 0, 0], [1, 1, 1], (5, 4, 3))
    rng = np.random.default_rng(seed)
    pts = base.points.copy()
    interior = np.all((pts > 1e-9) & (pts < 1 - 1e-9), axis=1)
    pts[interior] += rng.uniform(-0.06, 0.06, size=(interior.sum(), 3))
    return Mesh(pts, base.face_offsets, base.face_points, base.owner, base.neighbour, base.patches)


def test_lsq_gradient_exact_for_linear_fields():
    mesh = distorted_box()
    st = Stencil.from_mesh(mesh)
    a = np.array([[2.0, -1.0, 0.5], [0.0, 3.0, -2.0]])
    w = st.cell_centre @ a.T + np.array([1.0, -4.0])
    w_face = st.face_centre[st.n_internal :] @ a.T + np.array([1.0, -4.0])
    grad = np.zeros((st.n_cells, 2, 3))
    wmin, wmax = np.zeros((st.n_cells, 2)), np.zeros((st.n_cells, 2))
    lsq_gradients(w, w_face, st.cf_offsets, st.cf_other, st.lsq_weights, grad, wmin, wmax)
    np.testing.assert_allclose(grad, np.broadcast_to(a, grad.shape), atol=1e-12)
    assert np.all(wmin <= w) and np.all(wmax >= w)


def test_corrected_normal_derivative_exact_for_linear_fields():
    # ∂φ/∂n = (φ_N − φ_P)/(d·n) + ∇̄φ·t is exact for a linear field with its exact gradient,
    # on internal and boundary faces of a distorted mesh; on a face with d ∥ n it does not
    # depend on the cell gradients at all (t = 0)
    mesh = distorted_box()
    st = Stencil.from_mesh(mesh)
    g = np.array([0.7, -1.3, 2.1])
    phi = st.cell_centre @ g
    phi_face = st.face_centre @ g
    for f in range(st.n_faces):
        o = st.owner[f]
        other = phi[st.neighbour[f]] if f < st.n_internal else phi_face[f]
        dn = _normal_derivative(other - phi[o], *g, st.inv_dn[f], *st.t_vec[f])
        assert dn == pytest.approx(g @ st.normal[f], abs=1e-12)
    # uniform mesh: every t vanishes (orthogonal), so wrong gradients do not matter
    st_u = Stencil.from_mesh(box_mesh([0, 0, 0], [1, 1, 1], (3, 3, 3)))
    assert np.abs(st_u.t_vec).max() < 1e-12
    # distorted mesh: t ≠ 0 (the correction is active)
    assert np.abs(st.t_vec).max() > 1e-2


def test_cell_sweep_equals_the_separate_kernels():
    # the fused cell sweep (gradients, limiter, μ_t with the realisability shortcut, ∇T) gives
    # the separate kernels' numbers to the last bit, on a random turbulent state
    from aajet.gas.gradients import cell_gradients, temperature_gradient
    from aajet.gas.limiters import limiter_venkatakrishnan
    from aajet.gas.turbulence.k_epsilon import eddy_viscosity

    mesh = distorted_box()
    st = Stencil.from_mesh(mesh)
    rng = np.random.default_rng(5)
    n, nb_ = st.n_cells, st.area.shape[0] - st.n_internal
    w = np.column_stack([
        rng.uniform(1.0, 2.0, n), rng.normal(0.0, 50.0, (n, 3)), rng.uniform(1e5, 2e5, n),
        rng.uniform(1.0, 100.0, n), rng.uniform(1e3, 1e6, n),
    ])  # fmt: skip
    w_face = w[st.bface_cell] * rng.uniform(0.9, 1.1, (nb_, 7))
    eps2 = rng.uniform(1e-4, 1e-2, n)
    range2 = (w.max(axis=0) - w.min(axis=0)) ** 2
    fused = {k: np.zeros(s) for k, s in
             [("grad", (n, 7, 3)), ("lo", (n, 7)), ("hi", (n, 7)), ("psi", (n, 7)),
              ("mu_t", n), ("grad_t", (n, 3))]}  # fmt: skip
    cell_gradients(
        w, w_face, st.cf_offsets, st.cf_other, st.lsq_weights, st.r_cf, eps2, range2, True,
        True, True, True, 287.05, fused["grad"], fused["lo"], fused["hi"], fused["psi"],
        fused["mu_t"], fused["grad_t"],
    )  # fmt: skip
    sep = {k: np.zeros_like(v) for k, v in fused.items()}
    lsq_gradients(w, w_face, st.cf_offsets, st.cf_other, st.lsq_weights, sep["grad"],
                  sep["lo"], sep["hi"])  # fmt: skip
    limiter_venkatakrishnan(w, sep["grad"], sep["lo"], sep["hi"], st.cf_offsets, st.r_cf, eps2,
                            range2, sep["psi"])  # fmt: skip
    eddy_viscosity(w, sep["grad"], True, sep["mu_t"])
    temperature_gradient(w, sep["grad"], 287.05, sep["grad_t"])
    for key in fused:
        np.testing.assert_array_equal(fused[key], sep[key], err_msg=key)
    assert np.any(fused["psi"] < 1.0)  # the limiter acts somewhere


def test_realisability_shortcut_matches_the_eigenvalue_bound():
    # where the shortcut skips the eigenvalue, the bound ρk/(3λ_max) would not have acted
    from aajet.gas.turbulence.k_epsilon import C_MU, cell_eddy_viscosity, strain_invariants

    rng = np.random.default_rng(11)
    acted = 0
    for _ in range(2000):
        g = np.zeros((7, 3))
        g[1:4] = rng.normal(0.0, 10.0 ** rng.uniform(2, 6), (3, 3))
        rho, k, e = 1.2, 10.0 ** rng.uniform(-1, 3), 10.0 ** rng.uniform(2, 8)
        mt = rho * C_MU * k * k / e
        _, _, lam = strain_invariants(g)
        reference = min(mt, rho * k / (3.0 * lam)) if lam > 0.0 else mt
        acted += reference < mt
        assert cell_eddy_viscosity(rho, k, e, g, True) == reference
    assert 100 < acted < 1900  # both branches exercised
