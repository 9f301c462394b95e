"""Mesh quality metrics against hand-computed values on boxes, sheared and skewed cells."""

import json
import math

import numpy as np
import pytest

from aajet.mesh import box_mesh, mesh_from_cells
from aajet.mesh.build import hexes_from_structured_block
from aajet.mesh.quality import quality_report
from aajet.mesh.statistics import mesh_statistics


def _all_wall(centres, normals):
    return np.full(centres.shape[0], "walls", dtype=object)


def _structured(points: np.ndarray):
    """Hex mesh of a structured (ni+1, nj+1, nk+1, 3) point block, one wall patch."""
    index = np.arange(np.prod(points.shape[:3])).reshape(points.shape[:3])
    hexes = hexes_from_structured_block(index)
    cells = {"hexahedron": hexes}
    return mesh_from_cells(points.reshape(-1, 3), cells, _all_wall, {"walls": "wall"})


def test_box_mesh_is_perfect():
    m = box_mesh([0, 0, 0], [3.0, 8.0, 24.0], (3, 4, 6))  # cells 1 × 2 × 4
    q = quality_report(m)
    assert q.max_closedness < 1e-15
    assert q.max_non_orthogonality < 1e-12 and q.max_boundary_non_orthogonality < 1e-12
    assert q.max_skewness < 1e-12 and q.max_skewness_pn < 1e-12
    assert q.negative_volumes == 0 and q.ok
    # A_x = 2·(2·4) = 16, A_y = 2·(1·4) = 8, A_z = 2·(1·2) = 4: max/min = 4 > (28/6)/8^(2/3)
    np.testing.assert_allclose(q.aspect_ratio, 4.0, rtol=1e-13)
    cube = quality_report(box_mesh([0, 0, 0], [1, 1, 1], (2, 2, 2)))
    np.testing.assert_allclose(cube.aspect_ratio, 1.0, rtol=1e-13)


@pytest.mark.parametrize("angle_deg", [10.0, 30.0, 60.0])
def test_sheared_box_non_orthogonality(angle_deg):
    """x → x + y tan α: parallelepiped cells; faces normal to x and y are α off d, z faces 0."""
    s = math.tan(math.radians(angle_deg))
    x = np.linspace(0, 1, 5)
    X, Y, Z = np.meshgrid(x, x, np.linspace(0, 0.5, 3), indexing="ij")
    m = _structured(np.stack([X + s * Y, Y, Z], axis=-1))
    q = quality_report(m)
    ni = m.n_internal_faces
    normal_z = np.abs(m.face_area_vectors[:, 2]) > 0.5 * m.face_areas
    np.testing.assert_allclose(q.non_orthogonality[:ni][~normal_z[:ni]], angle_deg, atol=1e-9)
    np.testing.assert_allclose(q.non_orthogonality[:ni][normal_z[:ni]], 0.0, atol=1e-9)
    np.testing.assert_allclose(q.max_boundary_non_orthogonality, angle_deg, atol=1e-9)
    # internal faces: d passes through the face centres, no skewness
    assert q.skewness[:ni].max() < 1e-9 and q.max_closedness < 1e-14
    # boundary faces y = const: the centre is sΔy/2 off the normal through C_P; OpenFOAM divides
    # by the half-width Δx/2 of the face along x → skewness = s = tan α (Δx = Δy)
    n = m.face_area_vectors[ni:] / m.face_areas[ni:, None]
    y_faces = np.abs(np.abs(n[:, 1]) - 1.0) < 1e-12
    np.testing.assert_allclose(q.skewness[ni:][y_faces], s, rtol=1e-9)
    # faces x − s·y = const: offset (Δx/2) sin α over the half-length (Δy/2)/cos α of the face
    x_faces = np.abs(n[:, 2]) < 1e-12
    x_faces &= ~y_faces
    sa, ca = math.sin(math.radians(angle_deg)), math.cos(math.radians(angle_deg))
    np.testing.assert_allclose(q.skewness[ni:][x_faces], sa * ca, rtol=1e-9)
    np.testing.assert_allclose(q.cell_non_orthogonality, angle_deg, atol=1e-9)
    assert q.ok == (angle_deg < 70)


def test_skewed_neighbour():
    """Cell B = [1,2]×[0,1]×[0,1] with its far face shifted by δ in y.

    C_A = (0.5, 0.5, 0.5), C_B = (1.5, 0.5 + δ/2, 0.5): the line C_A–C_B crosses x = 1 at
    y = 0.5 + δ/4, so |s_v| = δ/4, |s_v|/|d| = (δ/4)/√(1 + δ²/4); OpenFOAM divides by the face
    extent 0.5 along y instead: δ/2. Non-orthogonality atan(δ/2).
    """
    delta = 0.4
    X, Y, Z = np.meshgrid([0.0, 1.0, 2.0], [0.0, 1.0], [0.0, 1.0], indexing="ij")
    Y = Y + delta * (X == 2.0)
    m = _structured(np.stack([X, Y, Z], axis=-1))
    q = quality_report(m)
    assert m.n_internal_faces == 1
    np.testing.assert_allclose(q.skewness[0], delta / 2, rtol=1e-12)
    pn = delta / 4 / math.sqrt(1 + delta**2 / 4)
    np.testing.assert_allclose(q.skewness_pn[0], pn, rtol=1e-12)
    angle = math.degrees(math.atan(delta / 2))
    np.testing.assert_allclose(q.non_orthogonality[0], angle, rtol=1e-12)


def test_inverted_cells_fail():
    m = box_mesh([0, 0, 0], [1, 1, 1], (2, 2, 2))
    pts = m.points * np.array([-1.0, 1.0, 1.0])  # mirror without reordering: inside out
    from aajet.mesh.core import Mesh

    bad = Mesh(pts, m.face_offsets, m.face_points, m.owner, m.neighbour, m.patches)
    q = quality_report(bad)
    assert q.negative_volumes == 8 and not q.ok


def test_cell_data_and_statistics():
    m = box_mesh([0, 0, 0], [2.0, 1.0, 1.0], (4, 2, 2))
    q = quality_report(m)
    for name, values in q.cell_data().items():
        assert values.shape == (m.n_cells,), name
    stats = mesh_statistics(m, q)
    json.dumps(stats)  # built-in types only
    for key in (
        "cells", "faces", "points", "internal_faces", "patches", "volume", "min_cell_volume",
        "max_cell_volume", "max_closedness_error", "max_non_orthogonality_deg",
        "mean_non_orthogonality_deg", "max_skewness", "negative_volumes", "bounding_box",
    ):  # fmt: skip
        assert key in stats, key
    assert (stats["cells"], stats["internal_faces"]) == (16, 3 * 2 * 2 + 4 * 1 * 2 + 4 * 2 * 1)
    assert stats["patches"]["x_max"] == {"type": "wall", "faces": 4, "area": 1.0}
    np.testing.assert_allclose(stats["volume"], 2.0, rtol=1e-14)
    assert stats["bounding_box"] == [[0.0, 0.0, 0.0], [2.0, 1.0, 1.0]]
