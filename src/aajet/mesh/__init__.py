"""Unstructured finite-volume meshes in OpenFOAM's data model, meshers, I/O and search."""

from aajet.mesh.box import BOX_SIDES, box_mesh
from aajet.mesh.build import merge_points, mesh_from_cells
from aajet.mesh.core import PATCH_TYPES, Mesh, MeshError, Patch
from aajet.mesh.factory import build_mesh
from aajet.mesh.nozzle import NozzleMeshSpec, nozzle_mesh, nozzle_mesh_from_config
from aajet.mesh.profiles import RadiusProfile
from aajet.mesh.quality import QualityReport, quality_report
from aajet.mesh.statistics import mesh_statistics

__all__ = [
    "BOX_SIDES",
    "PATCH_TYPES",
    "Mesh",
    "MeshError",
    "NozzleMeshSpec",
    "Patch",
    "QualityReport",
    "RadiusProfile",
    "box_mesh",
    "build_mesh",
    "merge_points",
    "mesh_from_cells",
    "mesh_statistics",
    "nozzle_mesh",
    "nozzle_mesh_from_config",
    "quality_report",
]
