"""Conservation of the particle → gas transfer with the interpolation weights.

Σ_j F_p,j ΔV_j = Σ_i F_i, Σ_j q_j ΔV_j = Σ_i F_i·u_p,i and Σ_j (1 − ε_j) ΔV_j = Σ_i V_p,i to
round-off (spec/physics.md §2.6), on a nozzle + free-jet mesh with wall-extended supports.
"""

from __future__ import annotations

import numpy as np
import pytest

from aajet.coupling.deposit import drag_work_source, momentum_source
from aajet.coupling.kernels import host_cell_stencil, kernel_id
from aajet.coupling.neighbourhood import find_neighbourhoods
from aajet.coupling.void_fraction import (
    cell_void_fraction,
    host_solid_volume,
    kernel_solid_volume,
    particle_void_fraction,
    particle_volume,
)
from aajet.coupling.weights import neighbourhood_weights
from aajet.mesh.nozzle import NozzleMeshSpec, nozzle_mesh
from aajet.mesh.profiles import RadiusProfile
from aajet.mesh.search import locate_points

D = 27e-6


@pytest.fixture(scope="module")
def mesh():
    spec = NozzleMeshSpec(
        profile=RadiusProfile(length=1.0e-3), free_jet_length=0.2e-3, free_jet_width=0.6e-3
    )
    return nozzle_mesh(spec)


@pytest.fixture(scope="module")
def particles(mesh):
    rng = np.random.default_rng(21)
    n = 300
    r = 138e-6 * np.sqrt(rng.uniform(0.0, 1.0, n))  # up to 2 µm from the wall
    theta = rng.uniform(0.0, 2.0 * np.pi, n)
    z = rng.uniform(0.01e-3, 1.15e-3, n)  # inlet to free jet
    r = np.where(z > 1.0e-3, 2.0 * r, r)
    x = np.c_[r * np.cos(theta), r * np.sin(theta), z]
    host = locate_points(mesh, x)
    keep = host >= 0
    return x[keep], host[keep]


def stencil(mesh, particles, kernel):
    x, host = particles
    if kernel == "host_cell":
        return host_cell_stencil(host)
    nbh = find_neighbourhoods(mesh, x, host, D)
    assert np.any(nbh.radius > 3.0 * D)  # the wall extension is active for some particles
    return nbh.offsets, nbh.cells, neighbourhood_weights(nbh, mesh.cell_volumes, kernel_id(kernel))


@pytest.mark.parametrize("kernel", ["double_cosine", "gaussian", "host_cell"])
def test_momentum_and_energy_are_conserved(mesh, particles, kernel):
    offsets, cells, w = stencil(mesh, particles, kernel)
    n = offsets.shape[0] - 1
    rng = np.random.default_rng(5)
    forces = rng.normal(0.0, 3e-5, (n, 3)) + np.array([0.0, 0.0, 5e-5])  # N
    u_p = rng.normal(0.0, 50.0, (n, 3)) + np.array([0.0, 0.0, 200.0])  # m/s
    np.testing.assert_allclose(np.add.reduceat(w, offsets[:-1]), 1.0, rtol=1e-14)
    source = momentum_source(offsets, cells, w, forces, mesh.cell_volumes)
    total = (source * mesh.cell_volumes[:, None]).sum(axis=0)
    scale = np.abs(forces).sum(axis=0)
    assert np.all(np.abs(total - forces.sum(axis=0)) <= 1e-12 * scale)
    work = drag_work_source(offsets, cells, w, forces, u_p, mesh.cell_volumes)
    power = np.einsum("ij,ij->i", forces, u_p)
    assert abs((work * mesh.cell_volumes).sum() - power.sum()) <= 1e-12 * np.abs(power).sum()


@pytest.mark.parametrize("kernel", ["double_cosine", "gaussian", "host_cell"])
def test_solid_volume_is_conserved(mesh, particles, kernel):
    offsets, cells, w = stencil(mesh, particles, kernel)
    n = offsets.shape[0] - 1
    v_p = particle_volume(np.full(n, D))
    solid = kernel_solid_volume(offsets, cells, w, v_p, mesh.n_cells)
    eps, n_clipped = cell_void_fraction(solid, mesh.cell_volumes, 0.4)
    if kernel == "host_cell":  # 27 µm grains in ~25 µm cells: host cells of two grains clip
        raw = 1.0 - solid / mesh.cell_volumes
        assert n_clipped == np.count_nonzero(raw < 0.4)
        ok = raw >= 0.4
        assert ((1.0 - eps[ok]) * mesh.cell_volumes[ok]).sum() == pytest.approx(
            solid[ok].sum(), rel=1e-12
        )
        return
    assert n_clipped == 0
    total = ((1.0 - eps) * mesh.cell_volumes).sum()
    assert abs(total - v_p.sum()) <= 1e-12 * v_p.sum()


def test_clipping_is_counted(mesh):
    """40 grains packed around one point: the cells there clip at ε_min and are counted."""
    rng = np.random.default_rng(9)
    x = np.array([0.0, 0.0, 0.5e-3]) + rng.normal(0.0, 8e-6, (40, 3))
    host = locate_points(mesh, x)
    nbh = find_neighbourhoods(mesh, x, host, D)
    w = neighbourhood_weights(nbh, mesh.cell_volumes, kernel_id("double_cosine"))
    v_p = particle_volume(np.full(40, D))
    solid = kernel_solid_volume(nbh.offsets, nbh.cells, w, v_p, mesh.n_cells)
    eps, n_clipped = cell_void_fraction(solid, mesh.cell_volumes, 0.4)
    expected = np.count_nonzero(1.0 - solid / mesh.cell_volumes < 0.4)
    assert n_clipped == expected > 0
    assert eps.min() == 0.4
    # Eq. 17 over the neighbourhoods with particle-centre assignment, written out
    host_solid = host_solid_volume(host, v_p, mesh.n_cells)
    eps_p, clipped_p = particle_void_fraction(
        nbh.offsets, nbh.cells, host_solid, mesh.cell_volumes, 0.4
    )
    for i in range(40):
        row = nbh.cells[nbh.offsets[i] : nbh.offsets[i + 1]]
        inside = np.isin(host, row)  # particles whose centre is in a cell of N_i
        raw = 1.0 - v_p[inside].sum() / mesh.cell_volumes[row].sum()
        assert eps_p[i] == pytest.approx(max(raw, 0.4), rel=1e-13)
    assert clipped_p == 0 and eps_p.min() < 0.9
