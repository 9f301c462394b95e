"""gmsh reader: hex, tet and prism boxes written with meshio, and a hand-written 4.1 file."""

from __future__ import annotations

import itertools
import logging

import meshio
import numpy as np
import pytest

from aajet.mesh import BOX_SIDES, MeshError, mesh_from_cells
from aajet.mesh.build import hexes_from_structured_block
from aajet.mesh.io import read_gmsh

LOWER = np.array([0.0, 0.0, 0.0])
UPPER = np.array([0.3e-3, 0.2e-3, 0.5e-3])
SHAPE = (3, 2, 5)
GROUPS = {"inlet": 1, "outlet_top": 2, "wall_sides": 3, "symmetry_y": 4}
SIDE_GROUP = {  # side → physical group (x_max deliberately has none)
    "z_min": "inlet",
    "z_max": "outlet_top",
    "x_min": "wall_sides",
    "y_min": "symmetry_y",
    "y_max": "symmetry_y",
}


def grid():
    axes = [np.linspace(LOWER[a], UPPER[a], SHAPE[a] + 1) for a in range(3)]
    X, Y, Z = np.meshgrid(*axes, indexing="ij")
    pts = np.stack([X, Y, Z], -1).reshape(-1, 3)
    return pts, np.arange(pts.shape[0]).reshape(*(s + 1 for s in SHAPE))


def hex_cells():
    pts, index = grid()
    return pts, {"hexahedron": hexes_from_structured_block(index)}


def tet_cells():
    """Kuhn/Freudenthal split: 6 tets per cube along the main diagonal (conformal)."""
    pts, index = grid()
    tets = []
    for i, j, k in itertools.product(*(range(s) for s in SHAPE)):
        corner = {
            (dx, dy, dz): index[i + dx, j + dy, k + dz]
            for dx in (0, 1)
            for dy in (0, 1)
            for dz in (0, 1)
        }
        for perm in itertools.permutations(range(3)):
            path = [np.zeros(3, int)]
            for a in perm:
                step = path[-1].copy()
                step[a] = 1
                path.append(step)
            tets.append([corner[tuple(p)] for p in path])
    tets = np.array(tets)
    a, b, c, d = (pts[tets[:, q]] for q in range(4))
    neg = np.einsum("ij,ij->i", np.cross(b - a, c - a), d - a) < 0
    tets[neg] = tets[neg][:, [0, 2, 1, 3]]  # positive orientation (VTK/gmsh)
    return pts, {"tetra": tets}


def wedge_cells():
    """Each hex split into two prisms (triangles in the x-y plane), gmsh orientation."""
    pts, cells = hex_cells()
    h = cells["hexahedron"]
    w1 = h[:, [0, 1, 2, 4, 5, 6]]
    w2 = h[:, [0, 2, 3, 4, 6, 7]]
    return pts, {"wedge": np.vstack([w1, w2])}


def side_of(centres):
    tol = 1e-9 * UPPER.max()
    out = np.empty(centres.shape[0], dtype=object)
    for a in range(3):
        out[np.abs(centres[:, a] - LOWER[a]) < tol] = BOX_SIDES[2 * a]
        out[np.abs(centres[:, a] - UPPER[a]) < tol] = BOX_SIDES[2 * a + 1]
    return out


def write_msh(path, pts, cells, flip_half=False):
    """Volume cells + boundary surface elements with physical groups, as gmsh 2.2."""
    ref = mesh_from_cells(
        pts, cells, lambda c, n: side_of(c), {s: "wall" for s in BOX_SIDES}, name="ref"
    )
    blocks, phys, geo = [], [], []
    for p in ref.patches:
        tag = GROUPS.get(SIDE_GROUP.get(p.name, ""), 0)
        faces = [ref.face_point_list(f) for f in p.faces]
        for n, kind in ((3, "triangle"), (4, "quad")):
            sel = np.array([f for f in faces if f.size == n])
            if sel.size:
                blocks.append((kind, sel))
                phys.append(np.full(len(sel), tag))
                geo.append(np.full(len(sel), 1 + BOX_SIDES.index(p.name)))
    rng = np.random.default_rng(0)
    for kind, conn in cells.items():
        conn = conn.copy()
        if flip_half:  # mirrored cells (inverted orientation) must be repaired by the reader
            flip = rng.random(len(conn)) < 0.5
            perm = {
                "tetra": [0, 2, 1, 3],
                "hexahedron": [4, 5, 6, 7, 0, 1, 2, 3],
                "wedge": [0, 2, 1, 3, 5, 4],
            }
            conn[flip] = conn[flip][:, perm[kind]]
        blocks.append((kind, conn))
        phys.append(np.full(len(conn), 10))
        geo.append(np.full(len(conn), 1))
    fields = {name: np.array([tag, 2]) for name, tag in GROUPS.items()}
    fields["fluid"] = np.array([10, 3])
    extra = np.vstack([pts, [[1.0, 1.0, 1.0]]])  # an unused point
    msh = meshio.Mesh(
        extra, blocks, cell_data={"gmsh:physical": phys, "gmsh:geometrical": geo}, field_data=fields
    )
    meshio.write(path, msh, file_format="gmsh22", binary=False)
    return ref


def check_box(m, n_cells):
    area = {
        "x": (UPPER[1] - LOWER[1]) * (UPPER[2] - LOWER[2]),
        "y": (UPPER[0] - LOWER[0]) * (UPPER[2] - LOWER[2]),
        "z": (UPPER[0] - LOWER[0]) * (UPPER[1] - LOWER[1]),
    }
    assert m.n_cells == n_cells
    assert m.volume == pytest.approx(np.prod(UPPER - LOWER), rel=1e-12)
    assert np.all(m.cell_volumes > 0)
    assert [p.name for p in m.patches] == [
        "inlet",
        "outlet_top",
        "wall_sides",
        "symmetry_y",
        "defaultFaces",
    ]
    types = {p.name: p.type for p in m.patches}
    assert types == {
        "inlet": "inlet",
        "outlet_top": "outlet",
        "wall_sides": "wall",
        "symmetry_y": "symmetry",
        "defaultFaces": "wall",
    }
    assert m.patch_area("inlet") == pytest.approx(area["z"], rel=1e-12)
    assert m.patch_area("symmetry_y") == pytest.approx(2 * area["y"], rel=1e-12)
    assert m.patch_area("defaultFaces") == pytest.approx(area["x"], rel=1e-12)
    # closed cells: Σ_f s_f S_f = 0 in every cell; closed domain: Σ_boundary S_f = 0
    s = np.zeros((m.n_cells, 3))
    np.add.at(s, m.owner, m.face_area_vectors)
    np.subtract.at(s, m.neighbour, m.face_area_vectors[: m.n_internal_faces])
    assert np.abs(s).max() < 1e-12 * m.face_areas.max()
    assert np.abs(m.face_area_vectors[m.n_internal_faces :].sum(0)).max() < 1e-12 * area["z"]
    assert m.n_points == n_points_used(m)


def n_points_used(m):
    return np.unique(m.face_points).size


@pytest.mark.parametrize(
    "cells, n_cells",
    [(hex_cells, 30), (tet_cells, 180), (wedge_cells, 60)],
    ids=["hex", "tet", "wedge"],
)
@pytest.mark.parametrize("flip", [False, True], ids=["oriented", "mirrored"])
def test_read_gmsh_box(tmp_path, caplog, cells, n_cells, flip):
    pts, c = cells()
    write_msh(tmp_path / "box.msh", pts, c, flip_half=flip)
    with caplog.at_level(logging.WARNING, logger="aajet.mesh.io.gmsh"):
        m = read_gmsh(tmp_path / "box.msh")
    check_box(m, n_cells)
    assert "defaultFaces" in caplog.text
    assert m.name == "box"


def test_patch_types_override(tmp_path):
    pts, c = hex_cells()
    write_msh(tmp_path / "b.msh", pts, c)
    m = read_gmsh(
        tmp_path / "b.msh", patch_types={"wall_sides": "opening", "defaultFaces": "outlet"}
    )
    assert m.patch("wall_sides").type == "opening"
    assert m.patch("defaultFaces").type == "outlet"
    with pytest.raises(MeshError, match="allowed"):
        read_gmsh(tmp_path / "b.msh", patch_types={"inlet": "pressureInlet"})


GMSH41 = """$MeshFormat
4.1 0 8
$EndMeshFormat
$PhysicalNames
3
2 1 "inlet"
2 2 "outlet_top"
3 3 "fluid"
$EndPhysicalNames
$Entities
0 0 2 1
1 0 0 0 1 1 0 1 1 0
2 0 0 1 1 1 1 1 2 0
1 0 0 0 1 1 1 1 3 2 1 2
$EndEntities
$Nodes
1 8 1 8
3 1 0 8
1
2
3
4
5
6
7
8
0 0 0
1 0 0
1 1 0
0 1 0
0 0 1
1 0 1
1 1 1
0 1 1
$EndNodes
$Elements
3 3 1 3
2 1 3 1
1 1 4 3 2
2 2 3 1
2 5 6 7 8
3 1 5 1
3 1 2 3 4 5 6 7 8
$EndElements
"""


def test_read_handwritten_gmsh41(tmp_path):
    (tmp_path / "cube.msh").write_text(GMSH41)
    m = read_gmsh(tmp_path / "cube.msh")
    assert m.n_cells == 1 and m.volume == pytest.approx(1.0)
    assert {p.name: (p.type, p.size) for p in m.patches} == {
        "inlet": ("inlet", 1),
        "outlet_top": ("outlet", 1),
        "defaultFaces": ("wall", 4),
    }
    inlet = m.patch("inlet").start
    np.testing.assert_allclose(m.face_area_vectors[inlet], [0, 0, -1])  # out of the domain


def test_errors(tmp_path):
    surf = meshio.Mesh(np.eye(3), [("triangle", np.array([[0, 1, 2]]))])
    meshio.write(tmp_path / "s.msh", surf, file_format="gmsh22", binary=False)
    with pytest.raises(MeshError, match="no volume cells"):
        read_gmsh(tmp_path / "s.msh")
    (tmp_path / "bad.msh").write_text("$MeshFormat\nrubbish\n")
    with pytest.raises(MeshError, match="bad.msh"):
        read_gmsh(tmp_path / "bad.msh")
