"""Finite-volume stencil of a mesh: the plain arrays every gas kernel reads.

Built once from a :class:`~aajet.mesh.core.Mesh`:

* unit face normals n_f (owner → neighbour, outward on the boundary) and areas A_f;
* reconstruction vectors r_o = x_f − x_o, r_n = x_f − x_n;
* the centre-to-centre vector d (internal: x_n − x_o; boundary: x_f − x_o) and d·n for the
  non-orthogonally corrected face gradient ∇φ_f = ∇̄φ + n [(φ_N − φ_P) − ∇̄φ·d] / (d·n),
  whose normal component is ∂φ/∂n = (φ_N − φ_P)/(d·n) + ∇̄φ·t with t = n − d/(d·n);
* the cell → faces CSR with, per entry, the face's sign (+1 owner), the "other" value slot
  (neighbour cell, or −1 − b for boundary face b) and the least-squares weight vectors.

Least squares (inverse-distance weighted, e.g. Blazek, *Computational Fluid Dynamics:
Principles and Applications*, 3rd ed., §5.3.3): with w_j = 1/|d_j|² over the neighbours j
(boundary faces count as neighbours at their face centres), M = Σ w_j d_j d_jᵀ and
∇φ_c = Σ_j (M⁻¹ w_j d_j)(φ_j − φ_c); the vectors M⁻¹ w_j d_j are stored.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np

from aajet.gas.gradients import gauss_gradient
from aajet.mesh.core import Mesh

logger = logging.getLogger(__name__)


@dataclass(frozen=True, eq=False)
class Stencil:
    """Geometry and connectivity arrays of the gas discretisation (see module docstring).

    Attributes
    ----------
    n_cells, n_faces, n_internal, n_boundary : int
    owner, neighbour : int64 arrays
    normal : (n_faces, 3) unit normals
    area : (n_faces,) [m²]
    face_centre : (n_faces, 3) [m]
    r_owner : (n_faces, 3) x_f − x_owner [m]
    r_neighbour : (n_internal, 3) x_f − x_neighbour [m]
    d_vec : (n_faces, 3) [m]
    d_dot_n : (n_faces,) [m]
    inv_dn : (n_faces,) 1/(d·n) [1/m]
    t_vec : (n_faces, 3) n − d/(d·n), so that ∂φ/∂n|_f = (φ_N − φ_P)/(d·n) + ∇̄φ·t [-]
    volume, h : (n_cells,) cell volume [m³] and V^{1/3} [m]
    cell_centre : (n_cells, 3) [m]
    cf_offsets, cf_faces, cf_sign, cf_other : cell → faces CSR (see module docstring)
    lsq_weights : (len(cf_faces), 3) [1/m]
    r_cf : (len(cf_faces), 3) x_f − x_c of every cell–face entry [m]
    bface_cell : (n_boundary,) owner cell of every boundary face
    length_ref : float
        Largest extent of the mesh's bounding box [m].
    """

    n_cells: int
    n_faces: int
    n_internal: int
    n_boundary: int
    owner: np.ndarray
    neighbour: np.ndarray
    normal: np.ndarray
    area: np.ndarray
    face_centre: np.ndarray
    r_owner: np.ndarray
    r_neighbour: np.ndarray
    d_vec: np.ndarray
    d_dot_n: np.ndarray
    inv_dn: np.ndarray
    t_vec: np.ndarray
    volume: np.ndarray
    h: np.ndarray
    cell_centre: np.ndarray
    cf_offsets: np.ndarray
    cf_faces: np.ndarray
    cf_sign: np.ndarray
    cf_other: np.ndarray
    lsq_weights: np.ndarray
    r_cf: np.ndarray
    bface_cell: np.ndarray
    length_ref: float

    @classmethod
    def from_mesh(cls, mesh: Mesh) -> Stencil:
        """Precompute the stencil of ``mesh``."""
        nf, ni, n = mesh.n_faces, mesh.n_internal_faces, mesh.n_cells
        owner = np.ascontiguousarray(mesh.owner, dtype=np.int64)
        neighbour = np.ascontiguousarray(mesh.neighbour, dtype=np.int64)
        area = np.ascontiguousarray(mesh.face_areas, dtype=np.float64)
        normal = np.ascontiguousarray(mesh.face_area_vectors / area[:, None])
        xf = np.ascontiguousarray(mesh.face_centres)
        xc = np.ascontiguousarray(mesh.cell_centres)
        r_owner = np.ascontiguousarray(xf - xc[owner])
        r_neighbour = np.ascontiguousarray(xf[:ni] - xc[neighbour])
        d_vec = np.empty((nf, 3))
        d_vec[:ni] = xc[neighbour] - xc[owner[:ni]]
        d_vec[ni:] = r_owner[ni:]
        d_dot_n = np.einsum("ij,ij->i", d_vec, normal)
        if np.any(d_dot_n <= 0.0):
            bad = int(np.argmin(d_dot_n))
            raise ValueError(f"face {bad}: centre-to-centre vector not along the face normal")

        offsets = np.ascontiguousarray(mesh.cell_face_offsets, dtype=np.int64)
        faces = np.ascontiguousarray(mesh.cell_faces, dtype=np.int64)
        cell_of_entry = np.repeat(np.arange(n), np.diff(offsets))
        is_owner = owner[faces] == cell_of_entry
        sign = np.where(is_owner, 1.0, -1.0)
        other = np.empty(faces.size, dtype=np.int64)
        internal = faces < ni
        other[internal] = np.where(
            is_owner[internal], neighbour[faces[internal] % max(ni, 1)], owner[faces[internal]]
        )
        other[~internal] = -1 - (faces[~internal] - ni)
        # d_j from the cell centre to the neighbour centre or the boundary face centre
        target = np.where(internal[:, None], xc[np.maximum(other, 0)], xf[faces])
        d = target - xc[cell_of_entry]
        wgt = 1.0 / np.einsum("ij,ij->i", d, d)
        outer = wgt[:, None, None] * d[:, :, None] * d[:, None, :]
        m = np.zeros((n, 3, 3))
        np.add.at(m, cell_of_entry, outer)
        cond = np.linalg.cond(m)
        if np.any(~np.isfinite(cond)) or np.any(cond > 1e12):
            raise ValueError("least-squares gradient matrix singular for some cells")
        minv = np.linalg.inv(m)
        lsq = np.einsum("kij,kj->ki", minv[cell_of_entry], wgt[:, None] * d)

        lower = mesh.points.min(axis=0)
        upper = mesh.points.max(axis=0)
        volume = np.ascontiguousarray(mesh.cell_volumes, dtype=np.float64)
        stencil = cls(
            n_cells=n,
            n_faces=nf,
            n_internal=ni,
            n_boundary=nf - ni,
            owner=owner,
            neighbour=neighbour,
            normal=normal,
            area=area,
            face_centre=xf,
            r_owner=r_owner,
            r_neighbour=r_neighbour,
            d_vec=np.ascontiguousarray(d_vec),
            d_dot_n=np.ascontiguousarray(d_dot_n),
            inv_dn=np.ascontiguousarray(1.0 / d_dot_n),
            t_vec=np.ascontiguousarray(normal - d_vec / d_dot_n[:, None]),
            volume=volume,
            h=np.cbrt(volume),
            cell_centre=xc,
            cf_offsets=offsets,
            cf_faces=faces,
            cf_sign=np.ascontiguousarray(sign),
            cf_other=other,
            lsq_weights=np.ascontiguousarray(lsq),
            r_cf=np.ascontiguousarray(xf[faces] - xc[cell_of_entry]),
            bface_cell=np.ascontiguousarray(owner[ni:]),
            length_ref=float(np.max(upper - lower)),
        )
        logger.debug("stencil of %s: max LSQ condition number %.3g", mesh.name, float(cond.max()))
        return stencil

    def gauss_gradient(self, face_values: np.ndarray) -> np.ndarray:
        """(1/V_c) Σ_f s_cf φ_f S_f per cell (n_cells, 3) from one value per face."""
        g = np.empty((self.n_cells, 3))
        gauss_gradient(
            np.ascontiguousarray(face_values, dtype=np.float64), self.area, self.normal,
            self.cf_offsets, self.cf_faces, self.cf_sign, self.volume, g,
        )  # fmt: skip
        return g
