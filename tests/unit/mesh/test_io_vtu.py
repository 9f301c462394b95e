"""VTK XML writers: files parse back (meshio, xml.etree) with the right cells and fields."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import meshio
import numpy as np
import pytest

from aajet.mesh import box_mesh, mesh_from_cells
from aajet.mesh.io import write_boundary_vtp, write_pvd, write_vtu


def mixed_mesh():
    """A hexahedron with a prism on one side and a pyramid below it, sharing faces."""
    pts = np.array(
        [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1],
         [2, 0, 0], [2, 0, 1], [0.5, 0.5, -1]],
        dtype=float,
    )  # fmt: skip
    cells = {
        "hexahedron": np.array([[0, 1, 2, 3, 4, 5, 6, 7]]),
        "wedge": np.array([[1, 8, 2, 5, 9, 6]]),
        "pyramid": np.array([[0, 3, 2, 1, 10]]),
    }
    return mesh_from_cells(
        pts * 1e-4, cells, lambda c, n: np.full(len(c), "wall", dtype=object), {"wall": "wall"}
    )


def tet_mesh():
    pts = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]], dtype=float)
    cells = {"tetra": np.array([[0, 1, 2, 3], [1, 2, 3, 4]])}  # positively oriented
    return mesh_from_cells(
        pts, cells, lambda c, n: np.full(len(c), "w", dtype=object), {"w": "wall"}
    )


def native_cell_volumes(points, conn, offsets, types):
    """Volumes of VTK hexahedra/tetrahedra from their VTK point order (must be > 0)."""
    vols = []
    start = 0
    for end, t in zip(offsets, types, strict=True):
        p = points[conn[start:end]]
        start = end
        if t == 10:
            vols.append(np.dot(np.cross(p[1] - p[0], p[2] - p[0]), p[3] - p[0]) / 6)
        elif t == 12:  # 6 tets of the Kuhn split along the 0–6 diagonal
            v = 0.0
            for a, b in ((1, 2), (2, 3), (3, 7), (7, 4), (4, 5), (5, 1)):
                v += np.dot(np.cross(p[a] - p[0], p[b] - p[0]), p[6] - p[0]) / 6
            vols.append(v)
    return np.array(vols)


@pytest.mark.parametrize("encoding", ["zlib", "ascii"])
def test_hex_vtu_roundtrip(tmp_path, encoding):
    m = box_mesh([0, 0, 0], [3e-4, 2e-4, 5e-4], [3, 2, 5])
    rng = np.random.default_rng(0)
    cd = {"p": rng.random(m.n_cells), "U": rng.random((m.n_cells, 3)), "flag": m.cell_volumes > 0}
    pd = {"phi": rng.random(m.n_points)}
    write_vtu(m, tmp_path / "f.vtu", cell_data=cd, point_data=pd, encoding=encoding)
    r = meshio.read(tmp_path / "f.vtu")
    assert [(c.type, len(c.data)) for c in r.cells] == [("hexahedron", m.n_cells)]
    assert np.array_equal(r.cell_data["p"][0], cd["p"])  # exact in both encodings
    assert np.array_equal(r.cell_data["U"][0], cd["U"])
    assert np.array_equal(r.point_data["phi"], pd["phi"])
    assert np.array_equal(r.points, m.points)
    conn = r.cells[0].data
    vol = native_cell_volumes(
        r.points, conn.ravel(), 8 * np.arange(1, m.n_cells + 1), [12] * m.n_cells
    )
    np.testing.assert_allclose(vol, m.cell_volumes, rtol=1e-12)
    np.testing.assert_allclose(r.points[conn].mean(axis=1), m.cell_centres, rtol=1e-12)
    assert not list(tmp_path.glob(".*tmp"))


def test_hex_order_after_renumbering(tmp_path, vtk_parser):
    """Hex reconstruction from faces holds when owners/neighbours were swapped and faces flipped."""
    from aajet.mesh.renumber import renumber_cells

    m = box_mesh([0, 0, 0], [4e-4, 3e-4, 2e-4], [4, 3, 2])
    m = renumber_cells(m, np.random.default_rng(1).permutation(m.n_cells))
    write_vtu(m, tmp_path / "r.vtu")
    _, a = vtk_parser(tmp_path / "r.vtu")
    assert np.all(a["Cells/types"] == 12)
    vol = native_cell_volumes(
        m.points, a["Cells/connectivity"], a["Cells/offsets"], a["Cells/types"]
    )
    np.testing.assert_allclose(vol, m.cell_volumes, rtol=1e-12)


def test_tet_vtu(tmp_path, vtk_parser):
    m = tet_mesh()
    write_vtu(m, tmp_path / "t.vtu", cell_data={"v": m.cell_volumes})
    _, a = vtk_parser(tmp_path / "t.vtu")
    assert np.array_equal(a["Cells/types"], [10, 10])
    vol = native_cell_volumes(
        m.points, a["Cells/connectivity"], a["Cells/offsets"], a["Cells/types"]
    )
    np.testing.assert_allclose(vol, m.cell_volumes, rtol=1e-12)
    assert np.array_equal(a["CellData/v"], m.cell_volumes)


def test_polyhedra_in_mixed_mesh(tmp_path, vtk_parser):
    m = mixed_mesh()
    assert m.n_cells == 3
    write_vtu(m, tmp_path / "m.vtu", cell_data={"id": np.arange(3)})
    root, a = vtk_parser(tmp_path / "m.vtu")
    piece = root.find("UnstructuredGrid/Piece")
    assert piece.get("NumberOfCells") == "3" and piece.get("NumberOfPoints") == "11"
    types = a["Cells/types"]
    assert sorted(types.tolist()) == [12, 42, 42]
    fo = a["Cells/faceoffsets"]
    assert np.all((fo == -1) == (types != 42))
    faces = a["Cells/faces"]
    start = 0
    for c in np.flatnonzero(types == 42):
        # decode the polyhedron and compare with the mesh cell: volume by the divergence theorem
        stream = faces[start : fo[c]]
        start = fo[c]
        n_faces, k, vol = stream[0], 1, 0.0
        assert n_faces == m.cell_face_offsets[c + 1] - m.cell_face_offsets[c]
        for _ in range(n_faces):
            n = stream[k]
            p = m.points[stream[k + 1 : k + 1 + n]]
            k += 1 + n
            for i in range(1, n - 1):  # V = Σ (p0 · (p_i × p_{i+1})) / 6 over outward triangles
                vol += np.dot(p[0], np.cross(p[i], p[i + 1])) / 6
        assert k == stream.size
        assert vol == pytest.approx(m.cell_volumes[c], rel=1e-12)
    assert np.array_equal(a["CellData/id"], np.arange(3))


def test_boundary_vtp(tmp_path, vtk_parser):
    sides = {"z_min": ("inlet", "inlet"), "z_max": ("outlet", "outlet")}
    m = box_mesh([0, 0, 0], [1, 1, 2], [2, 2, 3], sides=sides)
    nb = m.n_faces - m.n_internal_faces
    write_boundary_vtp(
        m, tmp_path / "b.vtp", face_data={"area": m.face_areas[m.n_internal_faces :]}
    )
    root, a = vtk_parser(tmp_path / "b.vtp")
    assert root.find("PolyData/Piece").get("NumberOfPolys") == str(nb)
    counts = np.bincount(a["CellData/patch_id"], minlength=len(m.patches))
    assert counts.tolist() == [p.size for p in m.patches]
    assert np.array_equal(a["CellData/face_id"], np.arange(m.n_internal_faces, m.n_faces))
    assert np.array_equal(a["CellData/area"], m.face_areas[m.n_internal_faces :])
    # the polygons are the boundary faces: same points in the same order
    pts, conn, off = a["Points/None"], a["Polys/connectivity"], a["Polys/offsets"]
    f = m.n_internal_faces + 5
    poly = pts[conn[off[4] : off[5]]]
    assert np.array_equal(poly, m.points[m.face_point_list(f)])
    assert pts.shape[0] == np.unique(m.face_points[m.face_offsets[m.n_internal_faces] :]).size


def test_pvd(tmp_path):
    files = [(0.0, "fields/f_0.vtu"), (1e-6, tmp_path / "fields" / "f_1.vtu")]
    write_pvd(tmp_path / "fields.pvd", files)
    root = ET.parse(tmp_path / "fields.pvd").getroot()
    assert root.get("type") == "Collection"
    ds = root.findall("Collection/DataSet")
    assert [(float(d.get("timestep")), d.get("file")) for d in ds] == [
        (0.0, "fields/f_0.vtu"),
        (1e-6, "fields/f_1.vtu"),
    ]


def test_bad_field_shape(tmp_path):
    m = box_mesh([0, 0, 0], [1, 1, 1], [2, 2, 2])
    with pytest.raises(ValueError, match="cell_data 'p'"):
        write_vtu(m, tmp_path / "x.vtu", cell_data={"p": np.zeros(3)})
    with pytest.raises(ValueError, match="encoding"):
        write_vtu(m, tmp_path / "x.vtu", encoding="raw")
    assert not (tmp_path / "x.vtu").exists()
