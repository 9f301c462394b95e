"""The unstructured finite-volume mesh in OpenFOAM's data model.

Conventions (as OpenFOAM ``polyMesh``):

* ``points`` (n_points, 3) [m]; faces are point lists (CSR ``face_offsets``/``face_points``)
  ordered so that the right-hand rule gives a normal pointing out of the owner cell;
* ``owner[f]`` is the cell a face belongs to, ``neighbour[f]`` (internal faces only) the cell
  on the other side; internal faces come first, in upper-triangular order (sorted by owner,
  then neighbour), and ``owner < neighbour``;
* boundary faces follow, grouped by patch; a patch is a contiguous range ``start … start+size``
  with a type among :data:`PATCH_TYPES`.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from aajet.mesh.geometry import cell_centres_and_volumes, cell_faces_csr, face_centres_and_areas

logger = logging.getLogger(__name__)

#: Boundary patch types understood by the solvers.
PATCH_TYPES: tuple[str, ...] = ("inlet", "outlet", "wall", "opening", "symmetry")


class MeshError(ValueError):
    """An inconsistent mesh (connectivity, patches or geometry)."""


@dataclass(frozen=True)
class Patch:
    """A named group of contiguous boundary faces.

    Attributes
    ----------
    name : str
        Patch name, e.g. ``"nozzle_wall"``.
    type : str
        One of :data:`PATCH_TYPES`.
    start : int
        Index of the first face of the patch.
    size : int
        Number of faces.
    """

    name: str
    type: str
    start: int
    size: int

    @property
    def faces(self) -> np.ndarray:
        """Face indices of the patch (int64)."""
        return np.arange(self.start, self.start + self.size, dtype=np.int64)


def _readonly(array: np.ndarray, dtype: type) -> np.ndarray:
    out = np.ascontiguousarray(array, dtype=dtype)
    if out is array:
        out = out.copy()
    out.setflags(write=False)
    return out


class Mesh:
    """Polyhedral finite-volume mesh with its geometry.

    Parameters
    ----------
    points : (n_points, 3) array_like
        Point coordinates [m].
    face_offsets, face_points : array_like of int
        CSR face → point connectivity.
    owner : (n_faces,) array_like of int
        Owner cell of every face.
    neighbour : (n_internal_faces,) array_like of int
        Neighbour cell of every internal face.
    patches : sequence of Patch
        Boundary patches, contiguous, covering every boundary face in order.
    name : str
        A label used in logs and file headers.

    Raises
    ------
    MeshError
        When the connectivity or patch layout is inconsistent.
    """

    def __init__(
        self,
        points: np.ndarray,
        face_offsets: np.ndarray,
        face_points: np.ndarray,
        owner: np.ndarray,
        neighbour: np.ndarray,
        patches: tuple[Patch, ...] | list[Patch],
        name: str = "mesh",
    ) -> None:
        self.name = name
        self.points = _readonly(points, np.float64)
        self.face_offsets = _readonly(face_offsets, np.int64)
        self.face_points = _readonly(face_points, np.int64)
        self.owner = _readonly(owner, np.int64)
        self.neighbour = _readonly(neighbour, np.int64)
        self.patches = tuple(patches)
        self._validate()
        centres, areas = face_centres_and_areas(self.points, self.face_offsets, self.face_points)
        self.face_centres = _readonly(centres, np.float64)
        self.face_area_vectors = _readonly(areas, np.float64)
        self.face_areas = _readonly(np.linalg.norm(areas, axis=1), np.float64)
        cc, vol = cell_centres_and_volumes(
            self.n_cells, self.owner, self.neighbour, self.face_centres, self.face_area_vectors
        )
        self.cell_centres = _readonly(cc, np.float64)
        self.cell_volumes = _readonly(vol, np.float64)
        off, cf = cell_faces_csr(self.n_cells, self.owner, self.neighbour)
        self.cell_face_offsets = _readonly(off, np.int64)
        self.cell_faces = _readonly(cf, np.int64)

    # ------------------------------------------------------------------ sizes
    @property
    def n_points(self) -> int:
        """Number of points."""
        return int(self.points.shape[0])

    @property
    def n_faces(self) -> int:
        """Number of faces (internal + boundary)."""
        return int(self.owner.shape[0])

    @property
    def n_internal_faces(self) -> int:
        """Number of internal faces."""
        return int(self.neighbour.shape[0])

    @cached_property
    def n_cells(self) -> int:
        """Number of cells: 1 + the largest owner or neighbour index (as OpenFOAM's polyMesh).

        A cell may own no face at all (every face internal, every neighbour numbered lower),
        so the neighbours count too.
        """
        if not self.owner.size:
            return 0
        top = int(self.owner.max())
        if self.neighbour.size:
            top = max(top, int(self.neighbour.max()))
        return top + 1

    @property
    def volume(self) -> float:
        """Total volume of the domain [m³]."""
        return float(self.cell_volumes.sum())

    # --------------------------------------------------------------- patches
    def patch(self, name: str) -> Patch:
        """The patch called ``name``; raises KeyError listing the known names."""
        for p in self.patches:
            if p.name == name:
                return p
        raise KeyError(f"no patch {name!r}; patches are {[p.name for p in self.patches]}")

    def patch_area(self, name: str) -> float:
        """Total area of a patch [m²]."""
        p = self.patch(name)
        return float(self.face_areas[p.start : p.start + p.size].sum())

    @cached_property
    def face_patch(self) -> np.ndarray:
        """Patch index of every boundary face, −1 for internal faces, (n_faces,) int64."""
        fp = np.full(self.n_faces, -1, dtype=np.int64)
        for i, p in enumerate(self.patches):
            fp[p.start : p.start + p.size] = i
        fp.setflags(write=False)
        return fp

    def faces_of_type(self, *types: str) -> np.ndarray:
        """Indices of the boundary faces whose patch type is among ``types``."""
        parts = [p.faces for p in self.patches if p.type in types]
        return np.concatenate(parts) if parts else np.zeros(0, dtype=np.int64)

    def face_point_list(self, face: int) -> np.ndarray:
        """Point indices of one face (a view)."""
        return self.face_points[self.face_offsets[face] : self.face_offsets[face + 1]]

    def boundary_triangles(
        self, faces: np.ndarray | None = None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Fan triangulation of boundary faces around their face centres.

        Each n-gon face becomes n triangles (p_i, p_{i+1}, C_f), oriented like the face (normal
        out of the domain), so the triangles cover the face exactly even when it is warped.

        Parameters
        ----------
        faces : (k,) int array, optional
            Boundary faces to triangulate; all boundary faces by default.

        Returns
        -------
        triangles : (n_tri, 3, 3) float64
            Vertex coordinates [m].
        tri_face : (n_tri,) int64
            Face each triangle comes from.
        tri_patch : (n_tri,) int64
            Patch index (into :attr:`patches`) of each triangle.
        """
        if faces is None:
            faces = np.arange(self.n_internal_faces, self.n_faces, dtype=np.int64)
        faces = np.asarray(faces, dtype=np.int64)
        counts = self.face_offsets[faces + 1] - self.face_offsets[faces]
        tri_face = np.repeat(faces, counts)
        starts = np.repeat(self.face_offsets[faces], counts)
        local = np.arange(tri_face.size) - np.repeat(np.cumsum(counts) - counts, counts)
        nxt = (local + 1) % np.repeat(counts, counts)
        triangles = np.empty((tri_face.size, 3, 3))
        triangles[:, 0] = self.points[self.face_points[starts + local]]
        triangles[:, 1] = self.points[self.face_points[starts + nxt]]
        triangles[:, 2] = self.face_centres[tri_face]
        return triangles, tri_face, self.face_patch[tri_face].copy()

    # ------------------------------------------------------------- wall distance
    @cached_property
    def wall_distance(self) -> np.ndarray:
        """Distance of every cell centre to the nearest face of a ``wall`` patch [m].

        Exact point-to-triangle distance over the fan triangulation of the wall faces
        (see :mod:`aajet.mesh.wall_distance`); +inf when the mesh has no wall.
        """
        from aajet.mesh.wall_distance import distance_to_triangles

        faces = self.faces_of_type("wall")
        if faces.size == 0:
            d = np.full(self.n_cells, np.inf)
        else:
            tris, _, _ = self.boundary_triangles(faces)
            d = distance_to_triangles(self.cell_centres, tris)
        d.setflags(write=False)
        return d

    # -------------------------------------------------------------- validation
    def _validate(self) -> None:
        nf = self.owner.shape[0]
        ni = self.neighbour.shape[0]
        if self.points.ndim != 2 or self.points.shape[1] != 3:
            raise MeshError(f"points must have shape (n, 3), got {self.points.shape}")
        if self.face_offsets.shape[0] != nf + 1:
            raise MeshError(
                f"face_offsets has {self.face_offsets.shape[0]} entries, "
                f"expected n_faces+1 = {nf + 1}"
            )
        if self.face_offsets[0] != 0 or self.face_offsets[-1] != self.face_points.shape[0]:
            raise MeshError("face_offsets must start at 0 and end at len(face_points)")
        if np.any(np.diff(self.face_offsets) < 3):
            bad = int(np.argmax(np.diff(self.face_offsets) < 3))
            raise MeshError(f"face {bad} has fewer than 3 points")
        if self.face_points.size and (
            self.face_points.min() < 0 or self.face_points.max() >= self.points.shape[0]
        ):
            raise MeshError("face_points refers to a point index out of range")
        if ni > nf:
            raise MeshError(f"{ni} neighbours for only {nf} faces")
        if nf and self.owner.min() < 0:
            raise MeshError("negative owner index")
        if ni and self.neighbour.min() < 0:
            raise MeshError("negative neighbour index")
        top = max(int(self.owner.max(initial=-1)), int(self.neighbour.max(initial=-1)))
        if top >= nf:  # a closed cell has at least 4 faces, a face at most 2 cells
            raise MeshError(
                f"cell index {top} out of range: a mesh of {nf} faces has fewer than {nf} cells"
            )
        if ni and np.any(self.owner[:ni] >= self.neighbour):
            bad = int(np.argmax(self.owner[:ni] >= self.neighbour))
            raise MeshError(f"internal face {bad}: owner must be lower than neighbour")
        expected = ni
        for p in self.patches:
            if p.type not in PATCH_TYPES:
                raise MeshError(
                    f"patch {p.name!r} has type {p.type!r}; allowed: {', '.join(PATCH_TYPES)}"
                )
            if p.start != expected:
                raise MeshError(
                    f"patch {p.name!r} starts at face {p.start}, expected {expected} "
                    "(patches must be contiguous and follow the internal faces)"
                )
            expected += p.size
        if expected != nf:
            raise MeshError(f"patches cover faces up to {expected}, but the mesh has {nf} faces")
        names = [p.name for p in self.patches]
        if len(set(names)) != len(names):
            raise MeshError(f"duplicate patch names in {names}")

    def __repr__(self) -> str:
        patches = ", ".join(f"{p.name}:{p.type}[{p.size}]" for p in self.patches)
        return (
            f"Mesh({self.name!r}, cells={self.n_cells}, faces={self.n_faces}, "
            f"points={self.n_points}, patches=({patches}))"
        )
