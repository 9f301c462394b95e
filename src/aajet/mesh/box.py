"""Structured hexahedral box meshes (verification cases: shock tubes, closed boxes, beds)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from aajet.mesh.build import hexes_from_structured_block, mesh_from_cells
from aajet.mesh.core import Mesh

#: Names of the six sides of a box, in the order x−, x+, y−, y+, z−, z+.
BOX_SIDES: tuple[str, ...] = ("x_min", "x_max", "y_min", "y_max", "z_min", "z_max")


def box_mesh(
    lower: Sequence[float],
    upper: Sequence[float],
    shape: Sequence[int],
    sides: Mapping[str, tuple[str, str]] | None = None,
    name: str = "box",
) -> Mesh:
    """A uniform Cartesian hex mesh of the box [lower, upper].

    Parameters
    ----------
    lower, upper : (3,) float
        Opposite corners [m].
    shape : (3,) int
        Cells along x, y, z.
    sides : mapping side → (patch name, patch type), optional
        Patch of each side in :data:`BOX_SIDES`; sides may share a patch name (then they must
        share the type). Default: every side is its own ``wall`` patch named after the side.
    name : str
        Label of the mesh.

    Returns
    -------
    Mesh
    """
    lower = np.asarray(lower, dtype=np.float64)
    upper = np.asarray(upper, dtype=np.float64)
    nx, ny, nz = (int(s) for s in shape)
    if min(nx, ny, nz) < 1 or np.any(upper <= lower):
        raise ValueError(
            f"box_mesh: need shape ≥ 1 and upper > lower, got {shape}, {lower}, {upper}"
        )
    side_map = {s: (s, "wall") for s in BOX_SIDES}
    if sides:
        unknown = set(sides) - set(BOX_SIDES)
        if unknown:
            raise ValueError(f"box_mesh: unknown sides {sorted(unknown)}; known: {BOX_SIDES}")
        side_map.update(sides)
    x = np.linspace(lower[0], upper[0], nx + 1)
    y = np.linspace(lower[1], upper[1], ny + 1)
    z = np.linspace(lower[2], upper[2], nz + 1)
    X, Y, Z = np.meshgrid(x, y, z, indexing="ij")
    points = np.stack([X, Y, Z], axis=-1).reshape(-1, 3)
    index = np.arange(points.shape[0]).reshape(nx + 1, ny + 1, nz + 1)
    hexes = hexes_from_structured_block(index)
    tol = 1e-9 * float(np.max(upper - lower))

    def classify(centres: np.ndarray, normals: np.ndarray) -> np.ndarray:
        out = np.empty(centres.shape[0], dtype=object)
        for axis in range(3):
            lo = np.abs(centres[:, axis] - lower[axis]) < tol
            hi = np.abs(centres[:, axis] - upper[axis]) < tol
            out[lo] = side_map[BOX_SIDES[2 * axis]][0]
            out[hi] = side_map[BOX_SIDES[2 * axis + 1]][0]
        return out

    patch_types: dict[str, str] = {}
    for side in BOX_SIDES:
        pname, ptype = side_map[side]
        if patch_types.setdefault(pname, ptype) != ptype:
            raise ValueError(f"box_mesh: patch {pname!r} given two types")
    return mesh_from_cells(points, {"hexahedron": hexes}, classify, patch_types, name=name)
