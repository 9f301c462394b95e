"""Neighbourhood N_i: brute-force equality, wall extension, walls not crossed."""

from __future__ import annotations

import numpy as np
import pytest

from aajet.coupling.neighbourhood import NeighbourhoodSearch, find_neighbourhoods, support_radius
from aajet.mesh import box_mesh, mesh_from_cells
from aajet.mesh.build import hexes_from_structured_block
from aajet.mesh.nozzle import NozzleMeshSpec, nozzle_mesh
from aajet.mesh.profiles import RadiusProfile
from aajet.mesh.search import locate_points, radius_search

D = 27e-6  # particle diameter [m]
KAPPA = 3.0
H0 = KAPPA * D
V_TARGET = 4.0 / 3.0 * np.pi * H0**3


@pytest.fixture(scope="module")
def box():
    h = 25e-6
    return box_mesh([0.0, 0.0, 0.0], [16 * h, 16 * h, 16 * h], [16, 16, 16])


@pytest.fixture(scope="module")
def nozzle():
    spec = NozzleMeshSpec(
        profile=RadiusProfile(length=1.0e-3), free_jet_length=0.2e-3, free_jet_width=0.6e-3
    )
    return nozzle_mesh(spec)


def brute_force(mesh, point, radius):
    dist = np.linalg.norm(mesh.cell_centres - point, axis=1)
    return np.flatnonzero(dist <= radius), dist


def assert_rows_equal_brute_force(mesh, points, nbh):
    for i, x in enumerate(points):
        row = nbh.cells[nbh.offsets[i] : nbh.offsets[i + 1]]
        ref, dist = brute_force(mesh, x, nbh.radius[i])
        np.testing.assert_array_equal(row, ref)
        np.testing.assert_allclose(
            nbh.distances[nbh.offsets[i] : nbh.offsets[i + 1]], dist[ref], rtol=1e-14
        )
        assert nbh.volume[i] == pytest.approx(mesh.cell_volumes[ref].sum(), rel=1e-12)


def test_support_radius():
    np.testing.assert_allclose(support_radius([27e-6, 10e-6], 3.0), [81e-6, 30e-6])


def test_equals_brute_force_in_a_box(box):
    rng = np.random.default_rng(3)
    points = rng.uniform(0.0, 400e-6, (300, 3))
    host = locate_points(box, points)
    nbh = find_neighbourhoods(box, points, host, D)
    assert nbh.n_particles == 300
    assert np.all(nbh.radius >= H0 - 1e-18) and np.all(nbh.radius <= 2 * H0 + 1e-18)
    assert_rows_equal_brute_force(box, points, nbh)
    # the radius is the first 0.05 d increment that reaches V_t, or the cap
    k = np.round((nbh.radius - H0) / (0.05 * D))
    on_grid = np.isclose(nbh.radius, H0 + k * 0.05 * D, rtol=1e-12) | np.isclose(
        nbh.radius, 2 * H0, rtol=1e-12
    )
    assert np.all(on_grid)
    assert np.all((nbh.volume >= V_TARGET) | nbh.capped)
    # one increment less would not have reached the target (first increment that does)
    grown = nbh.radius > H0 + 1e-12
    for i in np.flatnonzero(grown & ~nbh.capped)[:50]:
        ref, _ = brute_force(box, points[i], nbh.radius[i] - 0.05 * D)
        assert box.cell_volumes[ref].sum() < V_TARGET


def test_without_extension_equals_radius_search(box):
    rng = np.random.default_rng(4)
    points = rng.uniform(100e-6, 300e-6, (200, 3))
    host = locate_points(box, points)
    nbh = find_neighbourhoods(box, points, host, D, cap_factor=1.0)
    np.testing.assert_array_equal(nbh.radius, H0)
    offsets, cells = radius_search(box, points, H0)
    np.testing.assert_array_equal(nbh.offsets, offsets)
    np.testing.assert_array_equal(nbh.cells, cells)


def test_equals_brute_force_in_the_nozzle_bore(nozzle):
    rng = np.random.default_rng(5)
    n = 200
    r = 135e-6 * np.sqrt(rng.uniform(0.0, 1.0, n))
    theta = rng.uniform(0.0, 2.0 * np.pi, n)
    points = np.c_[r * np.cos(theta), r * np.sin(theta), rng.uniform(0.2e-3, 0.8e-3, n)]
    host = locate_points(nozzle, points)
    assert np.all(host >= 0)
    nbh = find_neighbourhoods(nozzle, points, host, D)
    assert_rows_equal_brute_force(nozzle, points, nbh)


def test_wall_extension_reaches_the_target_volume(nozzle):
    """Particles at wall distances 0 … κd: V(H) ≥ 4π(κd)³/3, H growing towards the wall."""
    delta = np.linspace(1e-6, H0, 25)  # nominal distance from the bore wall r = 140 µm
    theta = np.linspace(0.0, 2.0 * np.pi, 25, endpoint=False)
    r = 140e-6 - delta
    points = np.c_[r * np.cos(theta), r * np.sin(theta), np.full(25, 0.5e-3)]
    host = locate_points(nozzle, points)
    assert np.all(host >= 0)
    nbh = find_neighbourhoods(nozzle, points, host, D)
    assert not np.any(nbh.capped)
    assert np.all(nbh.volume >= V_TARGET)
    assert nbh.radius[0] > 1.2 * H0  # at the wall about half the ball is outside
    assert np.all(nbh.radius[delta > H0 - 1e-9] < 1.1 * H0)
    assert_rows_equal_brute_force(nozzle, points, nbh)


def test_thin_tube_hits_the_cap():
    spec = NozzleMeshSpec(
        profile=RadiusProfile(length=0.6e-3, exit_diameter=80e-6),
        free_jet_length=0.1e-3,
        free_jet_width=0.2e-3,
        cell_size=(10e-6, 10e-6, 20e-6),
    )
    mesh = nozzle_mesh(spec)
    points = np.array([[0.0, 0.0, 0.3e-3], [20e-6, 0.0, 0.3e-3]])
    host = locate_points(mesh, points)
    nbh = find_neighbourhoods(mesh, points, host, D, cap_factor=2.0)
    assert np.all(nbh.capped)
    np.testing.assert_allclose(nbh.radius, 2.0 * H0, rtol=1e-14)
    assert np.all(nbh.volume < V_TARGET)
    assert_rows_equal_brute_force(mesh, points, nbh)


def baffle_mesh(n: int = 8, a: float = 200e-6):
    """Two cubes of side a that touch at x = a but share no points: a wall on both sides."""
    g = np.linspace(0.0, a, n + 1)
    blocks, hexes, base = [], [], 0
    for x0 in (0.0, a):
        X, Y, Z = np.meshgrid(x0 + g, g, g, indexing="ij")
        pts = np.stack([X, Y, Z], axis=-1).reshape(-1, 3)
        index = base + np.arange(pts.shape[0]).reshape(n + 1, n + 1, n + 1)
        hexes.append(hexes_from_structured_block(index))
        blocks.append(pts)
        base += pts.shape[0]
    points = np.concatenate(blocks)

    def classify(centres, normals):
        return np.full(centres.shape[0], "walls", dtype=object)

    return mesh_from_cells(
        points, {"hexahedron": np.concatenate(hexes)}, classify, {"walls": "wall"}
    )


def test_support_does_not_cross_a_wall():
    a = 200e-6
    mesh = baffle_mesh(8, a)
    points = np.array([[a - 5e-6, 0.5 * a, 0.5 * a], [a + 30e-6, 0.4 * a, 0.6 * a]])
    host = locate_points(mesh, points)
    nbh = find_neighbourhoods(mesh, points, host, D)
    x = mesh.cell_centres[:, 0]
    left = nbh.cells[nbh.offsets[0] : nbh.offsets[1]]
    right = nbh.cells[nbh.offsets[1] : nbh.offsets[2]]
    assert np.all(x[left] < a) and np.all(x[right] > a)
    # brute force would have taken cells across the baffle
    assert np.any(x[brute_force(mesh, points[0], H0)[0]] > a)
    assert nbh.radius[0] > H0
    for i, side in enumerate((x < a, x > a)):
        ref, _ = brute_force(mesh, points[i], nbh.radius[i])
        row = nbh.cells[nbh.offsets[i] : nbh.offsets[i + 1]]
        np.testing.assert_array_equal(row, ref[side[ref]])


def test_host_cell_handling(box):
    points = np.array([[200e-6, 200e-6, 200e-6], [1.0, 1.0, 1.0]])
    host = np.array([locate_points(box, points[:1])[0], -1])
    nbh = find_neighbourhoods(box, points, host, D, kappa=0.1)  # H smaller than the cell
    assert nbh.offsets.tolist() == [0, 1, 1]
    assert nbh.cells[0] == host[0]
    with pytest.raises(ValueError, match="cap_factor"):
        find_neighbourhoods(box, points, host, D, cap_factor=0.5)
    with pytest.raises(ValueError, match="host"):
        find_neighbourhoods(box, points, host[:1], D)


def test_slab_grows_and_results_repeat(box):
    search = NeighbourhoodSearch(box)
    rng = np.random.default_rng(8)
    points = rng.uniform(0.0, 400e-6, (50, 3))
    host = locate_points(box, points)
    small = search.find(points[:5], host[:5], 10e-6)
    big = search.find(points, host, 40e-6)  # outgrows the slab: searched twice
    again = search.find(points, host, 40e-6)
    np.testing.assert_array_equal(big.cells, again.cells)
    np.testing.assert_array_equal(big.radius, again.radius)
    assert np.diff(big.offsets).max() > 256 > np.diff(small.offsets).max()
