"""Unstructured finite-volume meshes in OpenFOAM's data model, meshers, I/O and search."""

from aajet.mesh.box import BOX_SIDES, box_mesh
from aajet.mesh.build import mesh_from_cells, merge_points
from aajet.mesh.core import PATCH_TYPES, Mesh, MeshError, Patch

__all__ = [
    "BOX_SIDES",
    "PATCH_TYPES",
    "Mesh",
    "MeshError",
    "Patch",
    "box_mesh",
    "merge_points",
    "mesh_from_cells",
]
