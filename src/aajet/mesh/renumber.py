"""Cell renumbering for memory locality (Hilbert curve, reverse Cuthill–McKee).

Cells are permuted, then the faces are rebuilt in OpenFOAM order: internal faces sorted
upper-triangular (by new owner, then new neighbour) with owner < neighbour — a face whose two
cells swap roles is reversed so that its normal still points out of its (new) owner — and
boundary faces kept in their patches, sorted by new owner within each patch. Points, patches
and geometry are unchanged.
"""

from __future__ import annotations

import numpy as np

from aajet.mesh.core import Mesh, MeshError
from aajet.mesh.hilbert import hilbert_order

#: Named cell orders.
CELL_ORDERS: tuple[str, ...] = ("hilbert", "rcm", "identity")


def cell_permutation(mesh: Mesh, order: str | np.ndarray = "hilbert", bits: int = 16) -> np.ndarray:
    """New → old cell map of a renumbering.

    Parameters
    ----------
    mesh : Mesh
        The mesh.
    order : {"hilbert", "rcm", "identity"} or (n_cells,) int array
        ``"hilbert"``: sort cell centres along the 3-D Hilbert curve (:mod:`aajet.mesh.hilbert`);
        ``"rcm"``: reverse Cuthill–McKee on the face graph (scipy); an array is taken as the
        new → old map itself and checked to be a permutation.
    bits : int
        Hilbert grid resolution per axis.

    Returns
    -------
    (n_cells,) int64
        ``new_to_old[i]`` is the old index of new cell i.
    """
    n = mesh.n_cells
    if isinstance(order, str):
        if order == "hilbert":
            return hilbert_order(mesh.cell_centres, bits)
        if order == "identity":
            return np.arange(n, dtype=np.int64)
        if order == "rcm":
            from scipy.sparse import coo_matrix
            from scipy.sparse.csgraph import reverse_cuthill_mckee

            o, nb = mesh.owner[: mesh.n_internal_faces], mesh.neighbour
            graph = coo_matrix((np.ones(2 * o.size), (np.r_[o, nb], np.r_[nb, o])), shape=(n, n))
            return reverse_cuthill_mckee(graph.tocsr(), symmetric_mode=True).astype(np.int64)
        raise ValueError(f"unknown cell order {order!r}; known: {', '.join(CELL_ORDERS)}")
    perm = np.asarray(order, dtype=np.int64).ravel()
    if perm.size != n or not np.array_equal(np.sort(perm), np.arange(n)):
        raise MeshError(f"cell order must be a permutation of 0..{n - 1}")
    return perm


def renumber_cells(mesh: Mesh, order: str | np.ndarray = "hilbert", bits: int = 16) -> Mesh:
    """A copy of ``mesh`` with its cells renumbered.

    Parameters
    ----------
    mesh : Mesh
        The mesh.
    order : str or (n_cells,) int array
        See :func:`cell_permutation` (new → old map for an array).
    bits : int
        Hilbert grid resolution per axis.

    Returns
    -------
    Mesh
        Same points, patches (names, types, ranges) and geometry; cell i of the result is cell
        ``cell_permutation(mesh, order)[i]`` of ``mesh``.
    """
    new_to_old = cell_permutation(mesh, order, bits)
    old_to_new = np.empty_like(new_to_old)
    old_to_new[new_to_old] = np.arange(new_to_old.size, dtype=np.int64)
    ni, nf = mesh.n_internal_faces, mesh.n_faces

    a = old_to_new[mesh.owner[:ni]]
    b = old_to_new[mesh.neighbour]
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    internal = np.lexsort((hi, lo))  # upper-triangular order
    boundary_owner = old_to_new[mesh.owner[ni:]]
    parts = [internal]
    for p in mesh.patches:
        rel = np.arange(p.start - ni, p.start - ni + p.size)
        parts.append(ni + rel[np.argsort(boundary_owner[rel], kind="stable")])
    face_perm = np.concatenate(parts).astype(np.int64)  # new face → old face
    flip = np.zeros(nf, dtype=bool)
    flip[:ni] = a > b
    flip = flip[face_perm]

    owner = np.concatenate([lo[internal], boundary_owner[face_perm[ni:] - ni]])
    neighbour = hi[internal]
    counts = np.diff(mesh.face_offsets)[face_perm]
    offsets = np.zeros(nf + 1, dtype=np.int64)
    np.cumsum(counts, out=offsets[1:])
    rep_counts = np.repeat(counts, counts)
    local = np.arange(offsets[-1], dtype=np.int64) - np.repeat(offsets[:-1], counts)
    # a reversed face keeps its first point: (p0, p1, …, p_{n−1}) → (p0, p_{n−1}, …, p1)
    src_local = np.where(np.repeat(flip, counts), (rep_counts - local) % rep_counts, local)
    face_points = mesh.face_points[np.repeat(mesh.face_offsets[face_perm], counts) + src_local]
    return Mesh(mesh.points, offsets, face_points, owner, neighbour, mesh.patches, name=mesh.name)
