"""VTK cell connectivity of a face-based polyhedral mesh.

Hexahedra and tetrahedra get their native VTK types (point order of the VTK file-format
documentation: the base 0-1-2(-3) is counter-clockwise seen from the opposite point(s)); every
other cell becomes a ``VTK_POLYHEDRON`` described by its outward-oriented faces. The kernel runs
once per mesh; the result is cached.
"""

from __future__ import annotations

import weakref

import numba as nb
import numpy as np

from aajet.mesh.core import Mesh

VTK_TETRA = 10
VTK_HEXAHEDRON = 12
VTK_POLYHEDRON = 42


@nb.njit(cache=True)
def _outward_face(c, f, owner, face_offsets, face_points):
    """Point list of face f oriented out of cell c (OpenFOAM reversal keeps the first point)."""
    s = face_offsets[f]
    n = face_offsets[f + 1] - s
    out = np.empty(n, dtype=np.int64)
    if owner[f] == c:
        for k in range(n):
            out[k] = face_points[s + k]
    else:
        out[0] = face_points[s]
        for k in range(1, n):
            out[k] = face_points[s + n - k]
    return out


@nb.njit(cache=True)
def _hex_or_tet(c, cfo, cf, owner, face_offsets, face_points, conn):
    """Fill conn with the VTK hex (8) or tet (4) point order of cell c; return 12, 10 or 42."""
    nf = cfo[c + 1] - cfo[c]
    n_tri = 0
    n_quad = 0
    for k in range(cfo[c], cfo[c + 1]):
        m = face_offsets[cf[k] + 1] - face_offsets[cf[k]]
        n_tri += m == 3
        n_quad += m == 4
    f0 = cf[cfo[c]]
    o = _outward_face(c, f0, owner, face_offsets, face_points)
    if nf == 4 and n_tri == 4:
        # base (o0, o2, o1) has its right-handed normal pointing into the cell, at the apex
        conn[0], conn[1], conn[2] = o[0], o[2], o[1]
        f1 = cf[cfo[c] + 1]
        for k in range(face_offsets[f1], face_offsets[f1 + 1]):
            p = face_points[k]
            if p != o[0] and p != o[1] and p != o[2]:
                conn[3] = p
        return VTK_TETRA
    if not (nf == 6 and n_quad == 6):
        return VTK_POLYHEDRON
    conn[0], conn[1], conn[2], conn[3] = o[0], o[3], o[2], o[1]
    for i in range(4):
        b = conn[i]
        partner = -1
        for k in range(cfo[c] + 1, cfo[c + 1]):
            g = cf[k]
            s = face_offsets[g]
            for j in range(4):
                u = face_points[s + j]
                v = face_points[s + (j + 1) % 4]
                q = -1
                if u == b:
                    q = v
                elif v == b:
                    q = u
                if q >= 0 and q != conn[0] and q != conn[1] and q != conn[2] and q != conn[3]:
                    partner = q
        if partner < 0:
            return VTK_POLYHEDRON
        conn[4 + i] = partner
    for i in range(8):
        for j in range(i + 1, 8):
            if conn[i] == conn[j]:
                return VTK_POLYHEDRON
    return VTK_HEXAHEDRON


@nb.njit(cache=True)
def _vtk_cells(cfo, cf, owner, face_offsets, face_points):
    n_cells = cfo.shape[0] - 1
    types = np.empty(n_cells, dtype=np.uint8)
    conn_len = np.zeros(n_cells + 1, dtype=np.int64)
    face_len = np.zeros(n_cells + 1, dtype=np.int64)
    tmp = np.empty(8, dtype=np.int64)
    # pass 1: types and sizes
    for c in range(n_cells):
        t = _hex_or_tet(c, cfo, cf, owner, face_offsets, face_points, tmp)
        types[c] = t
        if t == VTK_HEXAHEDRON:
            conn_len[c + 1] = 8
        elif t == VTK_TETRA:
            conn_len[c + 1] = 4
        else:
            total = 1
            n_unique = 0
            for k in range(cfo[c], cfo[c + 1]):
                total += 1 + face_offsets[cf[k] + 1] - face_offsets[cf[k]]
            seen = np.empty(total, dtype=np.int64)
            for k in range(cfo[c], cfo[c + 1]):
                for j in range(face_offsets[cf[k]], face_offsets[cf[k] + 1]):
                    p = face_points[j]
                    new = True
                    for q in range(n_unique):
                        if seen[q] == p:
                            new = False
                            break
                    if new:
                        seen[n_unique] = p
                        n_unique += 1
            conn_len[c + 1] = n_unique
            face_len[c + 1] = total
    conn_off = np.cumsum(conn_len)
    face_off = np.cumsum(face_len)
    conn = np.empty(conn_off[-1], dtype=np.int64)
    faces = np.empty(face_off[-1], dtype=np.int64)
    # pass 2: fill
    for c in range(n_cells):
        s = conn_off[c]
        if types[c] != VTK_POLYHEDRON:
            _hex_or_tet(c, cfo, cf, owner, face_offsets, face_points, tmp)
            for k in range(conn_off[c + 1] - s):
                conn[s + k] = tmp[k]
            continue
        n_unique = 0
        w = face_off[c]
        faces[w] = cfo[c + 1] - cfo[c]
        w += 1
        for k in range(cfo[c], cfo[c + 1]):
            fpts = _outward_face(c, cf[k], owner, face_offsets, face_points)
            faces[w] = fpts.shape[0]
            w += 1
            for p in fpts:
                faces[w] = p
                w += 1
                new = True
                for q in range(n_unique):
                    if conn[s + q] == p:
                        new = False
                        break
                if new:
                    conn[s + n_unique] = p
                    n_unique += 1
    return types, conn, conn_off[1:].copy(), faces, face_off


_CACHE: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def vtk_cells(mesh: Mesh) -> dict[str, np.ndarray]:
    """VTK ``Cells`` arrays of ``mesh`` (cached per mesh).

    Returns
    -------
    dict
        ``types`` (n_cells,) uint8; ``connectivity`` and ``offsets`` (end offsets) int64; when
        any cell is a polyhedron also ``faces`` (per polyhedron: n_faces, then n_points and the
        points of each outward face) and ``faceoffsets`` (end offset into ``faces`` per cell,
        −1 for non-polyhedral cells), as in VTK's XML UnstructuredGrid format.
    """
    if mesh in _CACHE:
        return _CACHE[mesh]
    types, conn, offsets, faces, face_off = _vtk_cells(
        mesh.cell_face_offsets, mesh.cell_faces, mesh.owner, mesh.face_offsets, mesh.face_points
    )
    out = {"connectivity": conn, "offsets": offsets, "types": types}
    poly = types == VTK_POLYHEDRON
    if np.any(poly):
        out["faces"] = faces
        out["faceoffsets"] = np.where(poly, face_off[1:], -1).astype(np.int64)
    _CACHE[mesh] = out
    return out
