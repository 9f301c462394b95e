"""Read gmsh ``.msh`` meshes (formats 2.2, 4.0, 4.1 through meshio).

Volume elements (tetrahedra, hexahedra, prisms, pyramids; first order) become cells; the
boundary faces take the name of the physical group of the surface element (triangle or quad)
lying on them. Cell orientation is normalised here, because gmsh and VTK number prisms
differently and meshio passes first-order elements through unchanged.
"""

from __future__ import annotations

import logging
import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

from aajet.mesh.build import mesh_from_cells
from aajet.mesh.core import PATCH_TYPES, Mesh, MeshError
from aajet.mesh.geometry import face_centres_and_areas
from aajet.mesh.io.patch_types import patch_type_from_name

logger = logging.getLogger(__name__)

#: Volume element types read, by meshio name.
VOLUME_TYPES: tuple[str, ...] = ("tetra", "hexahedron", "wedge", "pyramid")
#: Surface element types that carry boundary patch names.
SURFACE_TYPES: tuple[str, ...] = ("triangle", "quad")
#: Name of the patch that collects boundary faces without a physical surface group.
DEFAULT_PATCH = "defaultFaces"

# (point triple whose right-handed normal must point into the cell, reference point set inside,
#  permutation that mirrors a wrongly oriented cell)
_ORIENTATION: dict[str, tuple[tuple[int, int, int], tuple[int, ...], tuple[int, ...]]] = {
    "tetra": ((0, 1, 2), (3,), (0, 2, 1, 3)),
    "hexahedron": ((0, 1, 2), (4, 5, 6, 7), (4, 5, 6, 7, 0, 1, 2, 3)),
    "wedge": ((0, 1, 2), (3, 4, 5), (0, 2, 1, 3, 5, 4)),
    "pyramid": ((0, 1, 2), (4,), (0, 3, 2, 1, 4)),
}


def _orient(shape: str, points: np.ndarray, conn: np.ndarray) -> np.ndarray:
    """Mirror the cells whose base normal points out of the cell (templates of build.py)."""
    tri, ref, perm = _ORIENTATION[shape]
    p0, p1, p2 = (points[conn[:, k]] for k in tri)
    normal = np.cross(p1 - p0, p2 - p0)
    base = points[conn[:, list(tri)]].mean(axis=1)
    top = points[conn[:, list(ref)]].mean(axis=1)
    flip = np.einsum("ij,ij->i", normal, top - base) < 0.0
    if np.any(flip):
        conn = conn.copy()
        conn[flip] = conn[flip][:, list(perm)]
    return conn


def _group_names(msh) -> dict[int, str]:
    """Physical tag → name of the 2-D physical groups."""
    names = {}
    for gname, data in (msh.field_data or {}).items():
        data = np.asarray(data).ravel()
        if data.size >= 2 and int(data[1]) == 2:
            names[int(data[0])] = gname
    return names


def read_gmsh(
    path: str | os.PathLike,
    patch_types: Mapping[str, str] | None = None,
    name: str | None = None,
) -> Mesh:
    """Read a gmsh mesh into a :class:`~aajet.mesh.core.Mesh`.

    Parameters
    ----------
    path : path-like
        ``.msh`` file (any format meshio reads; units are taken as metres).
    patch_types : mapping group name → type, optional
        aajet patch type of physical surface groups; other groups get the type their name
        suggests (``inlet*``, ``outlet*``, ``wall*``, ``opening*``, ``symmetry*``), else wall.
    name : str, optional
        Label of the mesh (default: the file stem).

    Returns
    -------
    Mesh
        Patches in ascending physical-tag order, then ``defaultFaces`` (type wall) holding the
        boundary faces no physical surface covers (a warning is logged if there are any).

    Raises
    ------
    MeshError
        If the file has no supported volume cells, or higher-order cells only.
    """
    import meshio

    path = Path(path)
    try:
        msh = meshio.read(path)
    except Exception as exc:  # meshio raises many kinds of errors
        raise MeshError(f"{path}: cannot read gmsh file: {exc}") from exc
    points = np.ascontiguousarray(msh.points, dtype=np.float64)
    if points.ndim != 2 or points.shape[0] == 0:
        raise MeshError(f"{path}: no nodes")
    if points.shape[1] == 2:
        raise MeshError(f"{path}: 2-D mesh; aajet needs 3-D volume cells")
    bad = np.flatnonzero(~np.all(np.isfinite(points), axis=1))
    if bad.size:
        raise MeshError(
            f"{path}: {bad.size} node(s) with non-finite coordinates (first: node index "
            f"{int(bad[0])}, {points[bad[0]].tolist()})"
        )
    physical = msh.cell_data.get("gmsh:physical")
    names = _group_names(msh)

    volume: dict[str, list[np.ndarray]] = {}
    surf_faces: list[np.ndarray] = []
    surf_tags: list[np.ndarray] = []
    skipped = set()
    for k, block in enumerate(msh.cells):
        if block.type in VOLUME_TYPES:
            volume.setdefault(block.type, []).append(np.asarray(block.data, dtype=np.int64))
        elif block.type in SURFACE_TYPES:
            tags = (
                np.asarray(physical[k], dtype=np.int64)
                if physical is not None
                else np.zeros(len(block.data), dtype=np.int64)
            )
            padded = np.full((len(block.data), 4), -1, dtype=np.int64)
            padded[:, : block.data.shape[1]] = block.data
            surf_faces.append(padded)
            surf_tags.append(tags)
        elif block.type not in ("vertex", "line"):
            skipped.add(block.type)
    if skipped:
        logger.warning("%s: ignoring elements of type %s", path, ", ".join(sorted(skipped)))
    if not volume:
        raise MeshError(
            f"{path}: no volume cells of type {', '.join(VOLUME_TYPES)} "
            f"(found {sorted({b.type for b in msh.cells})})"
        )

    # keep only the points that volume cells use
    cells = {shape: np.concatenate(blocks) for shape, blocks in volume.items()}
    used = np.unique(np.concatenate([c.ravel() for c in cells.values()]))
    new_index = np.full(points.shape[0], -1, dtype=np.int64)
    new_index[used] = np.arange(used.size)
    points = points[used]
    cells = {s: _orient(s, points, new_index[c]) for s, c in cells.items()}

    # surface elements → centres (same formula as the mesh faces) → patch name
    if surf_faces:
        sf = np.concatenate(surf_faces)
        st = np.concatenate(surf_tags)
        keep = np.all((sf < 0) | (new_index[np.maximum(sf, 0)] >= 0), axis=1)
        sf, st = sf[keep], st[keep]
        sf = np.where(sf < 0, -1, new_index[np.maximum(sf, 0)])
        counts = (sf >= 0).sum(axis=1)
        off = np.zeros(sf.shape[0] + 1, dtype=np.int64)
        np.cumsum(counts, out=off[1:])
        surf_centres, surf_area = face_centres_and_areas(points, off, sf[sf >= 0])
        surf_size = np.sqrt(np.linalg.norm(surf_area, axis=1))
    else:
        st = np.zeros(0, dtype=np.int64)
        surf_centres = np.zeros((0, 3))
        surf_size = np.zeros(0)
    tag_name = {t: names.get(t, f"group{t}") for t in np.unique(st[st > 0]).tolist()}
    order = [tag_name[t] for t in sorted(tag_name)]
    tree = cKDTree(surf_centres) if surf_centres.shape[0] else None
    unmatched = [0]

    def classify(centres: np.ndarray, normals: np.ndarray) -> np.ndarray:
        out = np.full(centres.shape[0], DEFAULT_PATCH, dtype=object)
        if tree is not None:
            dist, idx = tree.query(centres)
            hit = dist <= 1e-6 * surf_size[idx]
            tags = st[idx]
            for t, gname in tag_name.items():
                out[hit & (tags == t)] = gname
        unmatched[0] = int(np.count_nonzero(out == DEFAULT_PATCH))
        return out

    overrides = dict(patch_types or {})
    types = {}
    for gname in [*order, DEFAULT_PATCH]:
        t = overrides.get(gname) or (
            "wall" if gname == DEFAULT_PATCH else patch_type_from_name(gname, default="wall")
        )
        if t not in PATCH_TYPES:
            raise MeshError(f"patch_types[{gname!r}] = {t!r}; allowed: {', '.join(PATCH_TYPES)}")
        types[gname] = t
    mesh = mesh_from_cells(points, cells, classify, types, name=name or path.stem)
    if unmatched[0]:
        logger.warning(
            "%s: %d boundary faces lie on no physical surface; they form patch %r (wall)",
            path,
            unmatched[0],
            DEFAULT_PATCH,
        )
    if np.any(mesh.cell_volumes <= 0.0):
        raise MeshError(f"{path}: {np.count_nonzero(mesh.cell_volumes <= 0)} cells have volume ≤ 0")
    logger.info("read gmsh mesh %s: %r", path, mesh)
    return mesh
