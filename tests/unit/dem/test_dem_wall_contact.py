"""Particle–wall contacts: one contact per geometric feature (aajet.dem.wall_contact).

Every check compares the force of a resting sphere with the Hertz force of a single contact,
F = (4/3) Y* sqrt(R) δ^(3/2), to 1e-9 relative.
"""

import math

import numpy as np
import pytest

from aajet.dem import ParticleModel, ParticleParams
from aajet.dem.materials import Y_STAR
from aajet.dem.wall_shapes import box_walls, rectangle_walls, tube_walls
from aajet.dem.walls import WallGeometry

R = 0.5e-3
PARAMS = ParticleParams(diameter=2 * R, density=2500.0, youngs_modulus=1e7,
                        wall_youngs_modulus=1e7, gravity=(0.0, 0.0, 0.0), time_step=1e-6,
                        max_impact_velocity=1.0, rolling_model="none")  # fmt: skip


def _force(walls, position):
    model = ParticleModel(PARAMS, walls)
    model.insert_particles([position])
    model.evaluate_forces()
    return model, model.state.force[0].copy()


def _hertz(model, overlap):
    y_star = model.table.props[0, 1, Y_STAR]
    return 4.0 / 3.0 * y_star * math.sqrt(R) * overlap**1.5


def test_one_contact_anywhere_on_a_two_triangle_plane():
    """Across the shared diagonal, on it, and at a corner vertex: the same single contact."""
    walls = rectangle_walls([0, 0, 0], [4e-3, 0, 0], [0, 4e-3, 0])
    delta = 1e-6
    for s in np.linspace(1.0e-3, 3.0e-3, 41):  # line crossing the diagonal x = y
        model, f = _force(walls, [s, 2e-3, R - delta])
        assert model.state.wall_count[0] == 1
        assert f[2] == pytest.approx(_hertz(model, delta), rel=1e-9)
        assert abs(f[0]) + abs(f[1]) < 1e-12 * f[2]


def test_fan_triangulated_face_from_a_mesh_gives_one_contact():
    """A quad split into 4 triangles around its centre (Mesh.boundary_triangles)."""
    c = np.array([1e-3, 1e-3, 0.0])
    corners = np.array([[0, 0, 0], [2e-3, 0, 0], [2e-3, 2e-3, 0], [0, 2e-3, 0]], float)
    tri = np.array([[corners[k], corners[(k + 1) % 4], c] for k in range(4)])
    walls = WallGeometry(tri[:, [0, 2, 1]], np.zeros(4, np.int32), ["wall"], [True])
    delta = 2e-6
    for x, y in [(1e-3, 1e-3), (1.3e-3, 1e-3), (1.0e-3, 0.6e-3), (1.2e-3, 1.2e-3)]:
        model, f = _force(walls, [x, y, R - delta])
        assert model.state.wall_count[0] == 1
        assert f[2] == pytest.approx(_hertz(model, delta), rel=1e-9)


def test_inside_a_box_corner_three_contacts():
    walls = box_walls([0, 0, 0], [5e-3, 5e-3, 5e-3])
    delta = 1e-6
    model, f = _force(walls, [R - delta, R - delta, R - delta])
    assert model.state.wall_count[0] == 3
    assert f == pytest.approx([_hertz(model, delta)] * 3, rel=1e-9)


def test_outside_a_convex_edge_and_vertex_one_contact():
    """Sphere outside a box, over an edge (45°) and over a corner (diagonal)."""
    walls = box_walls([0, 0, 0], [5e-3, 5e-3, 5e-3])
    delta = 1e-6
    h = R - delta
    model, f = _force(walls, [-h / math.sqrt(2), 2e-3, -h / math.sqrt(2)])  # edge y-axis
    assert model.state.wall_count[0] == 1
    expected = _hertz(model, delta) * np.array([-1, 0, -1]) / math.sqrt(2)
    assert f == pytest.approx(expected, rel=1e-9, abs=1e-12 * abs(expected).max())
    model, f = _force(walls, [-h / math.sqrt(3)] * 3)  # corner at the origin
    assert model.state.wall_count[0] == 1
    assert f == pytest.approx([-_hertz(model, delta) / math.sqrt(3)] * 3, rel=1e-9)


def test_in_the_crease_of_a_faceted_tube_two_contacts():
    """Touching two adjacent facets: two face contacts, the shared edge adds nothing."""
    n_facets, radius = 12, 3e-3
    walls = tube_walls(radius, 6e-3, n_facets=n_facets, n_axial=3)
    apothem = radius * math.cos(math.pi / n_facets)
    delta = 1e-6
    # centre on the bisector of facets 0 and 1 (through vertex 1 at angle 2π/12)
    phi = 2 * math.pi / n_facets
    half = math.pi / n_facets  # angle between a facet normal and the bisector
    dist = (R - delta) / math.cos(half)  # from the facet planes' intersection line
    rho = radius * 1.0 - dist
    model, f = _force(walls, [rho * math.cos(phi), rho * math.sin(phi), 3e-3])
    assert model.state.wall_count[0] == 2
    overlap = R - (apothem - rho * math.cos(half))
    radial = -2 * _hertz(model, overlap) * math.cos(half)
    assert f @ [math.cos(phi), math.sin(phi), 0.0] == pytest.approx(radial, rel=1e-9)
    assert f[2] == pytest.approx(0.0, abs=1e-12 * abs(radial))


def test_shallow_crease_contacts_are_merged():
    """Facets 10° apart (36-gon, as the default nozzle bore): one contact along the bisector
    with the overlap of either facet; with merging off (0°) the two facet contacts return."""
    n_facets, radius = 36, 3e-3
    walls = tube_walls(radius, 6e-3, n_facets=n_facets, n_axial=3)
    half = math.pi / n_facets
    phi = 2 * math.pi / n_facets  # through vertex 1, between facets 0 and 1
    delta = 1e-6
    rho = radius - (R - delta) / math.cos(half)
    centre = [rho * math.cos(phi), rho * math.sin(phi), 3e-3]
    model, f = _force(walls, centre)
    assert model.state.wall_count[0] == 1
    assert model.state.wall_normal[0, 0] == pytest.approx(
        [-math.cos(phi), -math.sin(phi), 0.0], abs=1e-12
    )
    assert np.linalg.norm(f) == pytest.approx(_hertz(model, delta), rel=1e-9)
    sep = ParticleModel(ParticleParams(**{**PARAMS.__dict__, "wall_merge_angle": 0.0}), walls)
    sep.insert_particles([centre])
    sep.evaluate_forces()
    assert sep.state.wall_count[0] == 2
    radial = -2 * _hertz(model, delta) * math.cos(half)
    assert sep.state.force[0] @ [math.cos(phi), math.sin(phi), 0.0] == pytest.approx(radial)


def test_no_contact_with_open_patches():
    walls = tube_walls(3e-3, 6e-3, n_facets=12, n_axial=3)
    model, f = _force(walls, [0.0, 0.0, R * 0.5])  # overlapping the open inlet cap
    assert model.state.wall_count[0] == 0 and np.all(f == 0.0)
