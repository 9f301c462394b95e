"""Shared builders of the gas verification tests: 1-D strips and a nozzle-only O-grid."""

from __future__ import annotations

import numpy as np
import pytest

from aajet.mesh.box import box_mesh
from aajet.mesh.build import mesh_from_cells
from aajet.mesh.core import Mesh
from aajet.mesh.ogrid import nozzle_section
from aajet.mesh.profiles import RadiusProfile

STRIP_SIDES = {
    "x_min": ("ends", "wall"),
    "x_max": ("ends", "wall"),
    "y_min": ("sides", "symmetry"),
    "y_max": ("sides", "symmetry"),
    "z_min": ("sides", "symmetry"),
    "z_max": ("sides", "symmetry"),
}


def strip_mesh(n: int, length: float = 1.0) -> Mesh:
    """n cubic hex cells along x in [0, length], closed (slip) ends, symmetry sides."""
    h = length / n
    return box_mesh([0.0, 0.0, 0.0], [length, h, h], (n, 1, 1), sides=STRIP_SIDES, name="strip")


def nozzle_only_mesh(profile: RadiusProfile, n: int, m: int, nz: int) -> tuple[Mesh, float]:
    """O-grid hex mesh of a nozzle bore without a free jet (patches inlet, wall, outlet).

    Uses the nozzle mesher's unit cross-section (:func:`aajet.mesh.ogrid.nozzle_section`)
    scaled by r(z) on ``nz`` uniform layers. Returns the mesh and the area of the unit section
    (the discrete cross-section area is that times r²).
    """
    sec = nozzle_section(n, m, 0.7, 0.35)
    length = profile.length
    z = np.linspace(0.0, length, nz + 1)
    r = profile(z)
    pts = np.empty((nz + 1, sec.n_points, 3))
    pts[..., :2] = r[:, None, None] * sec.points[None]
    pts[..., 2] = z[:, None]
    index = np.arange((nz + 1) * sec.n_points).reshape(nz + 1, sec.n_points)
    hexes = np.concatenate([index[:-1][:, sec.quads], index[1:][:, sec.quads]], axis=-1)
    tol = 1e-6 * length

    def classify(centres: np.ndarray, normals: np.ndarray) -> np.ndarray:
        out = np.full(centres.shape[0], "wall", dtype=object)
        out[np.abs(centres[:, 2]) < tol] = "inlet"
        out[np.abs(centres[:, 2] - length) < tol] = "outlet"
        return out

    mesh = mesh_from_cells(
        pts.reshape(-1, 3),
        {"hexahedron": hexes.reshape(-1, 8)},
        classify,
        {"inlet": "inlet", "wall": "wall", "outlet": "outlet"},
        name="nozzle_only",
    )
    return mesh, float(sec.quad_areas().sum())


@pytest.fixture
def strip():
    """Factory fixture: ``strip(n)`` → strip mesh."""
    return strip_mesh


@pytest.fixture
def nozzle_only():
    """Factory fixture: ``nozzle_only(profile, n, m, nz)`` → (mesh, unit section area)."""
    return nozzle_only_mesh
