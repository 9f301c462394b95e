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
