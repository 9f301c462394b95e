"""Weights, interpolation, deposition and void fraction on hand-made CSR stencils."""

from __future__ import annotations

import numpy as np
import pytest

from aajet.coupling.deposit import deposit, drag_work_source, momentum_source, scatter
from aajet.coupling.interpolate import interpolate
from aajet.coupling.kernels import (
    DOUBLE_COSINE,
    GAUSSIAN,
    HOST_CELL,
    double_cosine,
    gaussian,
    host_cell_stencil,
)
from aajet.coupling.void_fraction import (
    cell_void_fraction,
    host_solid_volume,
    particle_void_fraction,
    particle_volume,
)
from aajet.coupling.weights import kernel_weights

# two particles: row 0 = cells (0, 1, 2), row 1 = cells (2, 3); 4 cells
OFFSETS = np.array([0, 3, 5])
CELLS = np.array([0, 1, 2, 2, 3])
DIST = np.array([0.1, 0.5, 0.9, 0.2, 1.0])  # [m], H = 1 m
RADIUS = np.array([1.0, 1.0])
VOLUMES = np.array([1.0, 2.0, 0.5, 4.0])


@pytest.mark.parametrize("kid, module", [(DOUBLE_COSINE, double_cosine), (GAUSSIAN, gaussian)])
def test_weights_formula(kid, module):
    w = kernel_weights(OFFSETS, CELLS, DIST, RADIUS, VOLUMES, kid, 3.0)
    args = (3, 3.0) if kid == GAUSSIAN else (3,)
    raw = np.array([module.value(r, 1.0, *args) for r in DIST]) * VOLUMES[CELLS]
    np.testing.assert_allclose(w[:3], raw[:3] / raw[:3].sum(), rtol=1e-14)
    np.testing.assert_allclose(w[3:], raw[3:] / raw[3:].sum(), rtol=1e-14)
    if kid == DOUBLE_COSINE:
        assert w[4] == 0.0  # W(H) = 0


def test_weights_fallback_and_host_cell():
    # only a cell at r = H: Σ W ΔV = 0 → volume weights
    w = kernel_weights(np.array([0, 2]), np.array([0, 3]), np.array([1.0, 1.0]), np.array([1.0]),
                       VOLUMES, DOUBLE_COSINE)  # fmt: skip
    np.testing.assert_allclose(w, [0.2, 0.8])
    offsets, cells, ones = host_cell_stencil(np.array([3, -1, 1]))
    assert offsets.tolist() == [0, 1, 1, 2] and cells.tolist() == [3, 1]
    np.testing.assert_array_equal(kernel_weights(offsets, cells, None, None, VOLUMES, HOST_CELL), 1)
    with pytest.raises(ValueError, match="one-cell rows"):
        kernel_weights(OFFSETS, CELLS, DIST, RADIUS, VOLUMES, HOST_CELL)


def test_interpolate_scalar_vector_and_empty_rows():
    w = np.array([0.5, 0.25, 0.25, 1.0, 0.0])
    field = np.array([1.0, 2.0, 3.0, 4.0])
    np.testing.assert_allclose(interpolate(OFFSETS, CELLS, w, field), [1.75, 3.0])
    vec = np.c_[field, -field, 2 * field]
    out = interpolate(OFFSETS, CELLS, w, vec)
    assert out.shape == (2, 3)
    np.testing.assert_allclose(out, [[1.75, -1.75, 3.5], [3.0, -3.0, 6.0]])
    empty = interpolate(np.array([0, 0, 5]), CELLS, w, field)
    assert empty[0] == 0.0


def test_deposit_by_hand():
    w = np.array([0.5, 0.25, 0.25, 0.6, 0.4])
    np.testing.assert_allclose(scatter(OFFSETS, CELLS, w, np.array([4.0, 10.0]), 4),
                               [2.0, 1.0, 7.0, 4.0])  # fmt: skip
    np.testing.assert_allclose(deposit(OFFSETS, CELLS, w, np.array([4.0, 10.0]), VOLUMES),
                               [2.0, 0.5, 14.0, 1.0])  # fmt: skip
    forces = np.array([[4.0, 0.0, 0.0], [0.0, 10.0, 0.0]])
    src = momentum_source(OFFSETS, CELLS, w, forces, VOLUMES)
    np.testing.assert_allclose(src[:, 0], [2.0, 0.5, 2.0, 0.0])
    np.testing.assert_allclose(src[:, 1], [0.0, 0.0, 12.0, 1.0])
    u_p = np.array([[2.0, 5.0, 0.0], [0.0, -1.0, 0.0]])  # F·u = 8, −10
    np.testing.assert_allclose(drag_work_source(OFFSETS, CELLS, w, forces, u_p, VOLUMES),
                               [4.0, 1.0, (2.0 - 6.0) / 0.5, -1.0])  # fmt: skip


def test_void_fraction_by_hand():
    v_p = particle_volume(np.array([1.0, 1.0]))
    assert v_p[0] == pytest.approx(np.pi / 6.0)
    solid = host_solid_volume(np.array([2, 2, -1]), np.array([0.1, 0.2, 5.0]), 4)
    np.testing.assert_allclose(solid, [0.0, 0.0, 0.3, 0.0])
    eps, n = cell_void_fraction(np.array([0.0, 1.5, 0.35, 0.0]), VOLUMES, 0.4)
    np.testing.assert_allclose(eps, [1.0, 0.4, 0.4, 1.0])  # 0.25 and 0.3: clipped
    assert n == 2
    # Eq. 17: row 0 → 1 − 0.3/3.5, row 1 → 1 − 0.3/4.5
    eps_p, n_p = particle_void_fraction(OFFSETS, CELLS, solid, VOLUMES)
    np.testing.assert_allclose(eps_p, [1 - 0.3 / 3.5, 1 - 0.3 / 4.5], rtol=1e-15)
    assert n_p == 0
    eps_p, n_p = particle_void_fraction(OFFSETS, CELLS, solid * 8.0, VOLUMES, 0.4)
    assert n_p == 1 and eps_p[0] == 0.4


def test_no_particles():
    offsets = np.zeros(1, dtype=np.int64)
    cells = np.zeros(0, dtype=np.int64)
    w = kernel_weights(offsets, cells, np.zeros(0), np.zeros(0), VOLUMES, DOUBLE_COSINE)
    assert w.shape == (0,)
    assert interpolate(offsets, cells, w, VOLUMES).shape == (0,)
    assert interpolate(offsets, cells, w, np.ones((4, 3))).shape == (0, 3)
    src = momentum_source(offsets, cells, w, np.zeros((0, 3)), VOLUMES)
    assert src.shape == (4, 3) and not src.any()
    eps, n = particle_void_fraction(offsets, cells, np.zeros(4), VOLUMES)
    assert eps.shape == (0,) and n == 0
