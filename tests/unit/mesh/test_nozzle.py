"""Nozzle O-grid meshes against analytic volumes, areas and the paper's cell count.

References: bore volume ∫πr²dz (analytic, :mod:`aajet.mesh.profiles`), free-jet volume W²L_j
(box) or πW²L_j/4 (cylinder), patch areas of the same solids. Zhu et al. (2021) §4.1: 57,744
cells at 25×25×40 µm.
"""

import math
import time
from types import SimpleNamespace

import numpy as np
import pytest

from aajet.mesh.nozzle import (
    NOZZLE_PATCHES,
    NozzleMeshSpec,
    nozzle_mesh,
    nozzle_mesh_from_config,
    nozzle_spec_from_config,
    ogrid_counts,
)
from aajet.mesh.profiles import RadiusProfile
from aajet.mesh.quality import quality_report

PAPER_CELLS = 57_744
D, L, LJ, W = 0.28e-3, 7e-3, 0.5e-3, 1.4e-3


def _polygon_factor(n_sides: int) -> float:
    """Area of the inscribed regular n-gon over the circle's area: sin(2π/n)/(2π/n)."""
    return math.sin(2 * math.pi / n_sides) / (2 * math.pi / n_sides)


def _check_valid(mesh):
    q = quality_report(mesh)
    assert q.max_closedness < 1e-12
    assert q.negative_volumes == 0
    assert q.ok
    return q


@pytest.fixture(scope="module")
def default_mesh():
    t0 = time.perf_counter()
    mesh = nozzle_mesh()
    print(f"default nozzle mesh: {mesh.n_cells} cells in {time.perf_counter() - t0:.2f} s")
    return mesh


def test_default_counts_follow_the_cell_size():
    c = ogrid_counts(NozzleMeshSpec())
    # 4N ≥ 2πR/25 µm = 35.2, frame (0.7 − 0.168) mm / 25 µm = 21.3, 7 mm / 40 µm, ⌈12.5⌉
    assert (c.n, c.m, c.m2, c.k_x, c.k_y, c.n_z_nozzle, c.n_z_jet) == (9, 1, 2, 21, 21, 175, 13)


def test_default_mesh_matches_the_paper(default_mesh):
    m = default_mesh
    assert [p.name for p in m.patches] == list(NOZZLE_PATCHES)
    assert [p.type for p in m.patches] == list(NOZZLE_PATCHES.values())
    assert abs(m.n_cells / PAPER_CELLS - 1) < 0.10  # 55,692 cells: −3.6 %
    exact = math.pi * (D / 2) ** 2 * L + W * W * LJ
    assert abs(m.volume / exact - 1) < 5e-3
    assert abs(m.patch_area("nozzle_wall") / (math.pi * D * L) - 1) < 1e-2
    assert abs(m.patch_area("inlet") / (math.pi * (D / 2) ** 2) - 1) < 1e-2
    assert abs(m.patch_area("exit_wall") / (W * W - math.pi * (D / 2) ** 2) - 1) < 1e-2
    np.testing.assert_allclose(m.patch_area("free_jet_outlet"), W * W, rtol=1e-12)
    np.testing.assert_allclose(m.patch_area("free_jet_side"), 4 * W * LJ, rtol=1e-12)
    q = _check_valid(m)
    assert q.max_non_orthogonality < 25.0  # 18.9°
    assert q.max_skewness < 1.0  # 0.44


def test_default_mesh_is_exact_for_its_polygonal_section(default_mesh):
    """The bore is a 36-gon prism: volume and wall area equal the polygon's to round-off."""
    m = default_mesh
    nozzle = m.cell_centres[:, 2] < L
    n_sides = 4 * ogrid_counts(NozzleMeshSpec()).n
    area = math.pi * (D / 2) ** 2 * _polygon_factor(n_sides)
    np.testing.assert_allclose(m.cell_volumes[nozzle].sum(), area * L, rtol=1e-12)
    np.testing.assert_allclose(m.cell_volumes[~nozzle].sum(), W * W * LJ, rtol=1e-12)
    perimeter = n_sides * D * math.sin(math.pi / n_sides)
    np.testing.assert_allclose(m.patch_area("nozzle_wall"), perimeter * L, rtol=1e-12)
    # the nozzle exit conforms: the only boundary faces at z = L are the exit wall
    at_exit = np.abs(m.face_centres[m.n_internal_faces :, 2] - L) < 1e-12
    assert np.count_nonzero(at_exit) == m.patch("exit_wall").size


def test_converging_diverging_nozzle_volume():
    profile = RadiusProfile.converging_diverging(0.5e-3, 0.2e-3, 0.3e-3, L, 0.4)
    spec = NozzleMeshSpec(profile=profile, cell_size=(25e-6, 25e-6, 50e-6))
    m = nozzle_mesh(spec)
    assert abs(m.volume / spec.analytic_volume() - 1) < 5e-3
    # bore alone, against the polygon-corrected volume of revolution
    n_sides = 4 * ogrid_counts(spec).n
    bore = m.cell_volumes[m.cell_centres[:, 2] < L].sum()
    assert abs(bore / (profile.volume() * _polygon_factor(n_sides)) - 1) < 1e-3
    assert abs(m.patch_area("nozzle_wall") / profile.wall_area() - 1) < 1e-2
    assert abs(m.patch_area("inlet") / (math.pi * 0.25e-3**2) - 1) < 1e-2
    _check_valid(m)


def test_converging_nozzle():
    profile = RadiusProfile.converging(0.4e-3, D, L)
    spec = NozzleMeshSpec(profile=profile, cell_size=(25e-6, 25e-6, 50e-6))
    m = nozzle_mesh(spec)
    assert abs(m.volume / spec.analytic_volume() - 1) < 5e-3
    assert abs(m.patch_area("inlet") / (math.pi * 0.2e-3**2) - 1) < 1e-2
    assert abs(m.patch_area("nozzle_wall") / profile.wall_area() - 1) < 1e-2
    assert abs(m.patch_area("exit_wall") / (W * W - math.pi * (D / 2) ** 2) - 1) < 1e-2
    _check_valid(m)


def test_cylindrical_free_jet():
    spec = NozzleMeshSpec(free_jet_shape="cylinder", cell_size=(25e-6, 25e-6, 50e-6))
    m = nozzle_mesh(spec)
    disk = math.pi * W * W / 4
    assert abs(m.volume / spec.analytic_volume() - 1) < 5e-3
    assert abs(m.patch_area("free_jet_outlet") / disk - 1) < 1e-2
    assert abs(m.patch_area("free_jet_side") / (math.pi * W * LJ) - 1) < 1e-2
    assert abs(m.patch_area("exit_wall") / (disk - math.pi * (D / 2) ** 2) - 1) < 1e-2
    q = _check_valid(m)
    assert q.max_non_orthogonality < 30.0  # 22°


def test_anisotropic_transverse_cells():
    spec = NozzleMeshSpec(cell_size=(25e-6, 40e-6, 100e-6))
    c = ogrid_counts(spec)
    assert c.k_x == round((0.7e-3 - 0.168e-3) / 25e-6) and c.k_y == round(0.532e-3 / 40e-6)
    m = nozzle_mesh(spec)
    assert abs(m.volume / spec.analytic_volume() - 1) < 5e-3
    _check_valid(m)


def test_spec_from_config_section():
    section = SimpleNamespace(
        generator="converging_diverging_nozzle",
        nozzle_diameter=0.3e-3,
        inlet_diameter=0.5e-3,
        throat_diameter=0.2e-3,
        throat_position=0.25,
        nozzle_length=5e-3,
        free_jet_length=1e-3,
        free_jet_width=2e-3,
        free_jet_shape="cylinder",
        cell_size=[30e-6, 30e-6, 60e-6],
        ogrid_core_fraction=0.6,
        renumber="none",
        path="",
        scale=1.0,
    )
    spec = nozzle_spec_from_config(section)
    assert spec.profile == RadiusProfile.converging_diverging(0.5e-3, 0.2e-3, 0.3e-3, 5e-3, 0.25)
    assert (spec.free_jet_length, spec.free_jet_width) == (1e-3, 2e-3)
    assert spec.free_jet_shape == "cylinder"
    assert spec.cell_size == (30e-6, 30e-6, 60e-6) and spec.ogrid_core_fraction == 0.6


def test_config_defaults_give_the_paper_mesh():
    """A section with only the generator falls back to the paper's geometry."""
    m = nozzle_mesh_from_config(SimpleNamespace(generator="cylindrical_nozzle"))
    assert abs(m.n_cells / PAPER_CELLS - 1) < 0.10


@pytest.mark.parametrize(
    ("section", "message"),
    [
        (SimpleNamespace(generator="gmsh"), "not a built-in"),
        (SimpleNamespace(generator="converging_nozzle"), "mesh.inlet_diameter"),
        (
            SimpleNamespace(generator="converging_diverging_nozzle", inlet_diameter=0.5e-3),
            "mesh.throat_diameter",
        ),
        (SimpleNamespace(free_jet_width=0.3e-3), "free_jet_width"),
    ],
)
def test_bad_config_is_rejected(section, message):
    with pytest.raises(ValueError, match=message):
        nozzle_spec_from_config(section)


def test_wall_distance_of_the_default_mesh(default_mesh):
    """Exact distances to the 36-gon bore and to the exit-wall plane z = L."""
    m = default_mesh
    c = m.cell_centres
    y = m.wall_distance
    n_sides = 4 * ogrid_counts(NozzleMeshSpec()).n
    # bore, far from the exit wall: min over the edge lines of R cos(π/n) − p·n_k
    mid = (c[:, 2] > 1e-3) & (c[:, 2] < 6e-3)
    phi = -math.pi / 4 + (np.arange(n_sides) + 0.5) * 2 * math.pi / n_sides
    normals = np.stack([np.cos(phi), np.sin(phi)], axis=1)
    apothem = D / 2 * math.cos(math.pi / n_sides)
    exact = (apothem - c[mid, :2] @ normals.T).min(axis=1)
    np.testing.assert_allclose(y[mid], exact, rtol=1e-12, atol=1e-18)
    # free jet outside the bore's footprint: the foot point lies on the exit wall
    outside = (c[:, 2] > L) & ((c[:, :2] @ normals.T).max(axis=1) > apothem + 1e-9)
    np.testing.assert_allclose(y[outside], c[outside, 2] - L, rtol=1e-12)
