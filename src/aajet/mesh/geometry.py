"""Finite-volume geometry of polyhedral meshes (face centres and areas, cell centres and volumes).

The algorithms follow OpenFOAM's ``primitiveMeshFaceCentresAndAreas.C`` and
``primitiveMeshCellCentresAndVols.C`` (decomposition of faces into triangles around the point
average, and of cells into pyramids around the average of their face centres), so a mesh
written by :mod:`aajet.mesh.io` has the same geometry in OpenFOAM.

All kernels take plain arrays (CSR connectivity) and are compiled with Numba.
"""

from __future__ import annotations

import numba as nb
import numpy as np


@nb.njit(cache=True)
def face_centres_and_areas(
    points: np.ndarray, face_offsets: np.ndarray, face_points: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Face centres [m] and face area vectors [m²] of every face.

    Parameters
    ----------
    points : (n_points, 3) float64
        Point coordinates [m].
    face_offsets : (n_faces + 1,) int64
        CSR offsets of the face → point lists.
    face_points : (face_offsets[-1],) int64
        Point indices of every face, ordered so that the right-hand rule gives the face normal.

    Returns
    -------
    centres : (n_faces, 3) float64
        Area-weighted centroids of the faces [m].
    area_vectors : (n_faces, 3) float64
        S_f = Σ_t ½ (p_{t+1} − p_t) × (c̄ − p_t) over the triangles t of the face [m²].
    """
    n_faces = face_offsets.shape[0] - 1
    centres = np.zeros((n_faces, 3))
    areas = np.zeros((n_faces, 3))
    for f in range(n_faces):
        start = face_offsets[f]
        n = face_offsets[f + 1] - start
        # point average c̄ = (1/n) Σ p_i
        cbar = np.zeros(3)
        for i in range(n):
            cbar += points[face_points[start + i]]
        cbar /= n
        if n == 3:
            p0 = points[face_points[start]]
            p1 = points[face_points[start + 1]]
            p2 = points[face_points[start + 2]]
            centres[f] = cbar
            areas[f] = 0.5 * np.cross(p1 - p0, p2 - p0)
            continue
        sum_n = np.zeros(3)
        sum_a = 0.0
        sum_ac = np.zeros(3)
        for i in range(n):
            pa = points[face_points[start + i]]
            pb = points[face_points[start + (i + 1) % n]]
            # triangle (p_i, p_{i+1}, c̄): centroid ×3 and area vector ×2
            c = pa + pb + cbar
            nrm = np.cross(pb - pa, cbar - pa)
            a = np.sqrt(nrm[0] ** 2 + nrm[1] ** 2 + nrm[2] ** 2)
            sum_n += nrm
            sum_a += a
            sum_ac += a * c
        if sum_a > 1e-300:
            centres[f] = sum_ac / (3.0 * sum_a)
        else:
            centres[f] = cbar
        areas[f] = 0.5 * sum_n
    return centres, areas


@nb.njit(cache=True)
def cell_centres_and_volumes(
    n_cells: int,
    owner: np.ndarray,
    neighbour: np.ndarray,
    face_centres: np.ndarray,
    face_areas: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Cell centroids [m] and volumes [m³] by pyramid decomposition.

    For every face f of cell c with outward area vector S_f (sign flipped for the neighbour),
    the pyramid from the estimated centre c_est (average of the cell's face centres) to the
    face has 3·V = S_f · (C_f − c_est) and centroid ¾ C_f + ¼ c_est; the cell centroid is the
    volume-weighted average of the pyramid centroids and V_c = Σ V_pyr.
    """
    n_faces = owner.shape[0]
    n_internal = neighbour.shape[0]
    c_est = np.zeros((n_cells, 3))
    n_cell_faces = np.zeros(n_cells)
    for f in range(n_faces):
        c_est[owner[f]] += face_centres[f]
        n_cell_faces[owner[f]] += 1.0
    for f in range(n_internal):
        c_est[neighbour[f]] += face_centres[f]
        n_cell_faces[neighbour[f]] += 1.0
    for c in range(n_cells):
        c_est[c] /= max(n_cell_faces[c], 1.0)
    vol3 = np.zeros(n_cells)
    centre_sum = np.zeros((n_cells, 3))
    for f in range(n_faces):
        o = owner[f]
        # 3 V_pyr = S_f · (C_f − c_est,o)
        pyr3 = np.dot(face_areas[f], face_centres[f] - c_est[o])
        centre_sum[o] += pyr3 * (0.75 * face_centres[f] + 0.25 * c_est[o])
        vol3[o] += pyr3
    for f in range(n_internal):
        nb_ = neighbour[f]
        pyr3 = np.dot(face_areas[f], c_est[nb_] - face_centres[f])
        centre_sum[nb_] += pyr3 * (0.75 * face_centres[f] + 0.25 * c_est[nb_])
        vol3[nb_] += pyr3
    centres = np.empty((n_cells, 3))
    volumes = np.empty(n_cells)
    for c in range(n_cells):
        if abs(vol3[c]) > 1e-300:
            centres[c] = centre_sum[c] / vol3[c]
        else:
            centres[c] = c_est[c]
        volumes[c] = vol3[c] / 3.0
    return centres, volumes


def cell_faces_csr(
    n_cells: int, owner: np.ndarray, neighbour: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Cell → faces connectivity in CSR form.

    Returns
    -------
    offsets : (n_cells + 1,) int64
    faces : (2·n_internal + n_boundary,) int64
        Face indices of each cell, ascending within a cell. A face is an outflow face of the cell
        when the cell is its owner (``owner[face] == cell``).
    """
    n_faces = owner.shape[0]
    n_internal = neighbour.shape[0]
    cells = np.concatenate([owner, neighbour]).astype(np.int64)
    faces = np.concatenate([np.arange(n_faces), np.arange(n_internal)]).astype(np.int64)
    order = np.lexsort((faces, cells))
    counts = np.bincount(cells, minlength=n_cells)
    offsets = np.zeros(n_cells + 1, dtype=np.int64)
    np.cumsum(counts, out=offsets[1:])
    return offsets, faces[order]
