"""Assemble a :class:`~aajet.mesh.core.Mesh` from cell-to-point connectivity.

Used by the built-in meshers (box, nozzle O-grid) and by the gmsh reader: cells are given by
their point lists in OpenFOAM's ordering of each cell shape (the same as VTK's for hexahedra,
tetrahedra and pyramids; a wedge's base (0, 1, 2) is counter-clockwise seen from its top
(3, 4, 5), the mirror of VTK's wedge); faces are generated from
per-shape templates (outward-oriented), shared faces are found by sorting, internal faces are
put in OpenFOAM's upper-triangular order and boundary faces are grouped by patch with a
user-supplied classifier.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence

import numpy as np
from scipy.spatial import cKDTree

from aajet.mesh.core import Mesh, MeshError, Patch

#: Outward-oriented face templates (OpenFOAM cellModels point order; see the module docstring).
FACE_TEMPLATES: dict[str, tuple[tuple[int, ...], ...]] = {
    "hexahedron": (
        (0, 4, 7, 3),
        (1, 2, 6, 5),
        (0, 1, 5, 4),
        (3, 7, 6, 2),
        (0, 3, 2, 1),
        (4, 5, 6, 7),
    ),
    "tetra": ((0, 2, 1), (0, 1, 3), (1, 2, 3), (0, 3, 2)),
    "wedge": ((0, 2, 1), (3, 4, 5), (0, 1, 4, 3), (1, 2, 5, 4), (0, 3, 5, 2)),
    "pyramid": ((0, 3, 2, 1), (0, 1, 4), (1, 2, 4), (2, 3, 4), (0, 4, 3)),
}

#: classifier(face_centres (n,3), unit_normals (n,3)) → patch name of each boundary face
BoundaryClassifier = Callable[[np.ndarray, np.ndarray], np.ndarray]


def merge_points(points: np.ndarray, tol: float) -> tuple[np.ndarray, np.ndarray]:
    """Merge points closer than ``tol`` [m].

    Returns
    -------
    unique : (k, 3) float64
        The kept points (first occurrence of each cluster).
    index : (n,) int64
        For every input point, its index in ``unique``.
    """
    points = np.asarray(points, dtype=np.float64)
    tree = cKDTree(points)
    pairs = tree.query_pairs(tol, output_type="ndarray")
    rep = np.arange(points.shape[0], dtype=np.int64)
    if pairs.size:
        # union-find with path halving over the pairs (small: only coincident block points)
        for a, b in pairs:
            ra, rb = a, b
            while rep[ra] != ra:
                rep[ra] = rep[rep[ra]]
                ra = rep[ra]
            while rep[rb] != rb:
                rep[rb] = rep[rep[rb]]
                rb = rep[rb]
            if ra != rb:
                rep[max(ra, rb)] = min(ra, rb)
        for i in range(rep.size):
            r = i
            while rep[r] != r:
                r = rep[r]
            rep[i] = r
    roots, index = np.unique(rep, return_inverse=True)
    return points[roots], index.astype(np.int64)


def mesh_from_cells(
    points: np.ndarray,
    cells: Mapping[str, np.ndarray],
    classify: BoundaryClassifier,
    patch_types: Mapping[str, str],
    patch_order: Sequence[str] | None = None,
    name: str = "mesh",
) -> Mesh:
    """Build a Mesh from cells given by point lists.

    Parameters
    ----------
    points : (n_points, 3) float64
        Point coordinates [m].
    cells : mapping shape → (n, k) int array
        Cells of each shape in :data:`FACE_TEMPLATES`, in OpenFOAM point order. Cell indices are
        assigned in the mapping's iteration order.
    classify : callable
        Returns the patch name of each boundary face from its centre and outward unit normal.
    patch_types : mapping patch name → type
        Type (inlet, outlet, wall, opening, symmetry) of every patch ``classify`` may return.
    patch_order : sequence of str, optional
        Order of the patches in the mesh; defaults to the order of ``patch_types``. Patches with
        no face are dropped.
    name : str
        Label of the mesh.

    Raises
    ------
    MeshError
        If a face is shared by more than two cells, or the classifier returns an unknown name.
    """
    points = np.ascontiguousarray(points, dtype=np.float64)
    keys_l, faces_l, cell_l = [], [], []
    first_cell = 0
    for shape, conn in cells.items():
        conn = np.asarray(conn, dtype=np.int64)
        if conn.size == 0:
            continue
        if shape not in FACE_TEMPLATES:
            raise MeshError(f"unknown cell shape {shape!r}; known: {sorted(FACE_TEMPLATES)}")
        n = conn.shape[0]
        for tmpl in FACE_TEMPLATES[shape]:
            f = conn[:, list(tmpl)]
            padded = np.full((n, 4), -1, dtype=np.int64)
            padded[:, : f.shape[1]] = f
            faces_l.append(padded)
            key = np.sort(np.where(padded < 0, np.iinfo(np.int64).max, padded), axis=1)
            keys_l.append(key)
            cell_l.append(np.arange(first_cell, first_cell + n, dtype=np.int64))
        first_cell += n
    faces = np.concatenate(faces_l)
    keys = np.concatenate(keys_l)
    face_cell = np.concatenate(cell_l)
    # group identical faces: lexicographic sort of the sorted point keys
    order = np.lexsort(keys.T[::-1])
    keys_s = keys[order]
    same_as_next = np.all(keys_s[1:] == keys_s[:-1], axis=1)
    if np.any(same_as_next[1:] & same_as_next[:-1]):
        raise MeshError("a face is shared by more than two cells (non-manifold mesh)")
    first = np.ones(order.size, dtype=bool)
    first[1:] = ~same_as_next
    pair_a = np.flatnonzero(first[:-1] & same_as_next)  # positions in sorted order
    internal_a, internal_b = order[pair_a], order[pair_a + 1]
    is_boundary = np.ones(order.size, dtype=bool)
    is_boundary[pair_a] = False
    is_boundary[pair_a + 1] = False
    boundary = order[is_boundary]

    # internal faces: owner = lower cell, orientation from the owner's copy
    ca, cb = face_cell[internal_a], face_cell[internal_b]
    if np.any(ca == cb):
        raise MeshError("a cell contains the same face twice")
    own_is_a = ca < cb
    int_owner = np.where(own_is_a, ca, cb)
    int_neigh = np.where(own_is_a, cb, ca)
    int_faces = np.where(own_is_a[:, None], faces[internal_a], faces[internal_b])
    o = np.lexsort((int_neigh, int_owner))
    int_owner, int_neigh, int_faces = int_owner[o], int_neigh[o], int_faces[o]

    # boundary faces: classify by centre and normal
    b_faces = faces[boundary]
    b_owner = face_cell[boundary]
    nverts = (b_faces >= 0).sum(axis=1)
    tmp_off = np.zeros(b_faces.shape[0] + 1, dtype=np.int64)
    np.cumsum(nverts, out=tmp_off[1:])
    from aajet.mesh.geometry import face_centres_and_areas

    bc, ba = face_centres_and_areas(points, tmp_off, b_faces[b_faces >= 0])
    normals = ba / np.linalg.norm(ba, axis=1)[:, None]
    names = np.asarray(classify(bc, normals))
    order_names = list(patch_order) if patch_order is not None else list(patch_types)
    unknown = sorted(set(names.tolist()) - set(order_names))
    if unknown:
        raise MeshError(f"boundary classifier returned unknown patch names {unknown}")
    pid = (
        np.array([order_names.index(n) for n in names.tolist()], dtype=np.int64)
        if names.size
        else np.zeros(0, np.int64)
    )
    ob = np.lexsort((b_owner, pid))
    b_faces, b_owner, pid = b_faces[ob], b_owner[ob], pid[ob]

    all_faces = np.concatenate([int_faces, b_faces])
    counts = (all_faces >= 0).sum(axis=1)
    face_offsets = np.zeros(all_faces.shape[0] + 1, dtype=np.int64)
    np.cumsum(counts, out=face_offsets[1:])
    face_points = all_faces[all_faces >= 0]
    owner = np.concatenate([int_owner, b_owner])
    patches = []
    start = int_owner.size
    for i, pname in enumerate(order_names):
        size = int(np.count_nonzero(pid == i))
        if size:
            patches.append(Patch(pname, patch_types[pname], start, size))
            start += size
    return Mesh(points, face_offsets, face_points, owner, int_neigh, patches, name=name)


def hexes_from_structured_block(index: np.ndarray) -> np.ndarray:
    """Hexahedra of a structured block of point indices.

    Parameters
    ----------
    index : (ni+1, nj+1, nk+1) int array
        Global point index of each block node; (i, j, k) must be right-handed in space.

    Returns
    -------
    (ni·nj·nk, 8) int64
        Hex cells in VTK order, k slowest, then j, then i.
    """
    i0 = index[:-1, :-1, :-1]
    i1 = index[1:, :-1, :-1]
    i2 = index[1:, 1:, :-1]
    i3 = index[:-1, 1:, :-1]
    i4 = index[:-1, :-1, 1:]
    i5 = index[1:, :-1, 1:]
    i6 = index[1:, 1:, 1:]
    i7 = index[:-1, 1:, 1:]
    hexes = np.stack([i0, i1, i2, i3, i4, i5, i6, i7], axis=-1)
    return hexes.transpose(2, 1, 0, 3).reshape(-1, 8).astype(np.int64)
