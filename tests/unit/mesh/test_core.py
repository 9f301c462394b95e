"""Mesh data model, geometry and wall distance against analytic references."""

import numpy as np
import pytest

from aajet.mesh import Mesh, MeshError, Patch, box_mesh, mesh_from_cells
from aajet.mesh.build import hexes_from_structured_block, merge_points


def _closedness(mesh: Mesh) -> np.ndarray:
    """|Σ_f ±S_f| / Σ_f |S_f| per cell (0 for a closed cell)."""
    s = np.zeros((mesh.n_cells, 3))
    a = np.zeros(mesh.n_cells)
    ni = mesh.n_internal_faces
    np.add.at(s, mesh.owner, mesh.face_area_vectors)
    np.add.at(s, mesh.neighbour, -mesh.face_area_vectors[:ni])
    np.add.at(a, mesh.owner, mesh.face_areas)
    np.add.at(a, mesh.neighbour, mesh.face_areas[:ni])
    return np.linalg.norm(s, axis=1) / a


def test_box_mesh_geometry_exact():
    m = box_mesh([0.0, -1.0, 2.0], [1.0, 1.0, 5.0], (3, 4, 5))
    assert m.n_cells == 60
    assert m.n_internal_faces == 2 * 4 * 5 + 3 * 3 * 5 + 3 * 4 * 4
    np.testing.assert_allclose(m.volume, 1.0 * 2.0 * 3.0, rtol=1e-14)
    np.testing.assert_allclose(m.cell_volumes, 6.0 / 60, rtol=1e-13)
    np.testing.assert_allclose(m.patch_area("x_min"), 6.0, rtol=1e-14)
    np.testing.assert_allclose(m.patch_area("z_max"), 2.0, rtol=1e-14)
    assert _closedness(m).max() < 1e-14
    # OpenFOAM orientation: internal normals owner → neighbour, boundary normals outward
    ni = m.n_internal_faces
    d = m.cell_centres[m.neighbour] - m.cell_centres[m.owner[:ni]]
    assert np.all(np.einsum("ij,ij->i", d, m.face_area_vectors[:ni]) > 0)
    d = m.face_centres[ni:] - m.cell_centres[m.owner[ni:]]
    assert np.all(np.einsum("ij,ij->i", d, m.face_area_vectors[ni:]) > 0)
    # upper-triangular order
    key = m.owner[:ni] * m.n_cells + m.neighbour
    assert np.all(np.diff(key) > 0)


def test_distorted_hex_mesh_conserves_volume():
    """Moving interior points (warped faces) keeps the total volume exact and every cell closed."""
    rng = np.random.default_rng(1)
    n = 5
    x = np.linspace(0, 1, n + 1)
    X, Y, Z = np.meshgrid(x, x, x, indexing="ij")
    pts = np.stack([X, Y, Z], -1)
    interior = (slice(1, n), slice(1, n), slice(1, n))
    pts[interior] += rng.uniform(-0.08, 0.08, pts[interior].shape)
    points = pts.reshape(-1, 3)
    hexes = hexes_from_structured_block(np.arange(points.shape[0]).reshape(n + 1, n + 1, n + 1))
    m = mesh_from_cells(
        points, {"hexahedron": hexes}, lambda c, nrm: np.full(len(c), "w"), {"w": "wall"}
    )
    np.testing.assert_allclose(m.volume, 1.0, rtol=1e-13)
    assert m.cell_volumes.min() > 0
    assert _closedness(m).max() < 1e-13


def test_affine_mesh_volumes_and_centroids_are_exact():
    """An affine map x → A x + b scales volumes by det A and maps centroids exactly."""
    m = box_mesh([0, 0, 0], [1, 1, 1], (3, 4, 5))
    a = np.array([[1.0, 0.3, 0.1], [0.0, 0.8, -0.2], [0.1, 0.0, 1.2]])
    b = np.array([0.5, -1.0, 2.0])
    pts = m.points @ a.T + b
    mm = Mesh(pts, m.face_offsets, m.face_points, m.owner, m.neighbour, m.patches)
    np.testing.assert_allclose(mm.cell_volumes, m.cell_volumes * np.linalg.det(a), rtol=1e-12)
    np.testing.assert_allclose(mm.cell_centres, m.cell_centres @ a.T + b, rtol=1e-12, atol=1e-14)


def test_tetra_and_wedge_volumes_match_analytic():
    pts = np.array([[0, 0, 0], [2, 0, 0], [0, 3, 0], [0, 0, 4], [2, 0, 4], [0, 3, 4]], float)
    tet = mesh_from_cells(
        pts, {"tetra": np.array([[0, 1, 2, 3]])}, lambda c, n: np.full(len(c), "b"), {"b": "wall"}
    )
    np.testing.assert_allclose(tet.cell_volumes[0], 2 * 3 * 4 / 6, rtol=1e-14)
    np.testing.assert_allclose(tet.cell_centres[0], pts[:4].mean(0), rtol=1e-14)
    wedge = mesh_from_cells(
        pts,
        {"wedge": np.array([[0, 1, 2, 3, 4, 5]])},
        lambda c, n: np.full(len(c), "b"),
        {"b": "wall"},
    )
    np.testing.assert_allclose(wedge.cell_volumes[0], 0.5 * 2 * 3 * 4, rtol=1e-14)
    np.testing.assert_allclose(wedge.cell_centres[0], [2 / 3, 1.0, 2.0], rtol=1e-13)
    assert wedge.n_faces == 5


def test_wall_distance_box_matches_analytic():
    lo, hi = np.array([0.0, 0.0, 0.0]), np.array([1.0, 0.5, 2.0])
    sides = {"z_min": ("in", "inlet"), "z_max": ("out", "outlet")}
    m = box_mesh(lo, hi, (6, 4, 10), sides=sides)
    c = m.cell_centres
    # walls are the four x/y sides only
    exact = np.minimum.reduce([c[:, 0] - lo[0], hi[0] - c[:, 0], c[:, 1] - lo[1], hi[1] - c[:, 1]])
    np.testing.assert_allclose(m.wall_distance, exact, rtol=1e-12, atol=1e-15)
    no_wall = box_mesh(
        lo,
        hi,
        (2, 2, 2),
        sides={
            s: ("open", "opening") for s in ("x_min", "x_max", "y_min", "y_max", "z_min", "z_max")
        },
    )
    assert np.all(np.isinf(no_wall.wall_distance))


def test_boundary_triangles_cover_patches():
    m = box_mesh([0, 0, 0], [1, 2, 3], (2, 3, 4))
    tris, tri_face, tri_patch = m.boundary_triangles()
    area = 0.5 * np.linalg.norm(np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0]), axis=1)
    for i, p in enumerate(m.patches):
        np.testing.assert_allclose(area[tri_patch == i].sum(), m.patch_area(p.name), rtol=1e-13)
    # orientation: triangle normals agree with the face area vectors
    n = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    assert np.all(np.einsum("ij,ij->i", n, m.face_area_vectors[tri_face]) > 0)


def test_cell_faces_csr_lists_every_face_of_every_cell():
    m = box_mesh([0, 0, 0], [1, 1, 1], (3, 3, 3))
    counts = np.diff(m.cell_face_offsets)
    assert np.all(counts == 6)
    for c in (0, 13, 26):
        faces = m.cell_faces[m.cell_face_offsets[c] : m.cell_face_offsets[c + 1]]
        ni = m.n_internal_faces
        owned = m.owner[faces] == c
        neigh = np.zeros_like(owned)
        internal = faces < ni
        neigh[internal] = m.neighbour[faces[internal]] == c
        assert np.all(owned | neigh)


def test_merge_points_joins_coincident_points():
    pts = np.array([[0, 0, 0], [1, 0, 0], [1e-13, 0, 0], [1, 1e-14, 0], [2, 0, 0]], float)
    unique, index = merge_points(pts, 1e-9)
    assert unique.shape[0] == 3
    assert index[0] == index[2] and index[1] == index[3] and len(set(index.tolist())) == 3


@pytest.mark.parametrize(
    "mutate, message",
    [
        (lambda a: a.update(owner=a["owner"][:-1]), "face_offsets"),
        (
            lambda a: a.update(
                patches=[Patch(p.name, "wal", p.start, p.size) for p in a["patches"]]
            ),
            "allowed",
        ),
        (lambda a: a.update(patches=a["patches"][1:]), "starts at face"),
        (lambda a: a.update(patches=a["patches"][:-1]), "cover faces"),
        (
            lambda a: a.update(
                face_points=np.where(a["face_points"] == 0, 10**6, a["face_points"])
            ),
            "out of range",
        ),
    ],
)
def test_inconsistent_mesh_is_rejected(mutate, message):
    m = box_mesh([0, 0, 0], [1, 1, 1], (2, 2, 2))
    args = dict(
        points=m.points,
        face_offsets=m.face_offsets,
        face_points=m.face_points,
        owner=m.owner,
        neighbour=m.neighbour,
        patches=list(m.patches),
    )
    mutate(args)
    with pytest.raises(MeshError, match=message):
        Mesh(**args)
