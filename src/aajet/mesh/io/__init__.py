"""Mesh file I/O: OpenFOAM polyMesh, gmsh, and VTK XML for ParaView."""

from aajet.mesh.io.gmsh import read_gmsh
from aajet.mesh.io.openfoam import read_openfoam, write_openfoam
from aajet.mesh.io.vtu import write_boundary_vtp, write_pvd, write_vtu

__all__ = [
    "read_gmsh",
    "read_openfoam",
    "write_boundary_vtp",
    "write_openfoam",
    "write_pvd",
    "write_vtu",
]
