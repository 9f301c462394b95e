"""Is a mesh fit to run on? The checks an imported (OpenFOAM, gmsh) mesh must pass first.

A mesh read from a file may be structurally valid (the :class:`~aajet.mesh.core.Mesh`
constructor accepts its connectivity) and still be unusable: non-finite coordinates, cells that
are not closed or have no volume, cells that no face references, no inlet or outlet. Such a
mesh fails much later, inside the solvers, with messages that name no cause ("SVD did not
converge"). :func:`mesh_problems` finds these up front; ``aajet check`` reports them.

Checks, each with the threshold of OpenFOAM's ``checkMesh`` where one exists:

* every point coordinate finite;
* every cell bounded by at least 4 faces (a tetrahedron), every cell index from 0 to
  n_cells − 1 used by some face (owner/neighbour consistent);
* every face area and cell volume positive and finite;
* closedness |Σ_f ±S_f| / Σ_f |S_f| below :data:`aajet.mesh.quality.CLOSEDNESS_THRESHOLD`
  in every cell (the faces of a cell enclose it, with outward orientation);
* every face pyramid (apex at the cell centre, base a face of the cell) of positive volume,
  S_f · (C_f − C_P) > 0 for the owner P and S_f · (C_N − C_f) > 0 for the neighbour N: a
  tangled or inverted cell (a point moved through a face) can keep a positive total volume
  and a zero closedness, and fails only this check (checkMesh's "face pyramids");
* at least one inlet patch and one outlet or opening patch (a through-flow needs both).
"""

from __future__ import annotations

import numpy as np

from aajet.mesh.core import Mesh
from aajet.mesh.quality import CLOSEDNESS_THRESHOLD

#: Problems listed by :func:`mesh_problems` per check before "and N more".
MAX_EXAMPLES = 3


def _examples(indices: np.ndarray) -> str:
    shown = ", ".join(str(int(i)) for i in indices[:MAX_EXAMPLES])
    more = f" and {indices.size - MAX_EXAMPLES} more" if indices.size > MAX_EXAMPLES else ""
    return shown + more


def mesh_problems(mesh: Mesh) -> list[str]:
    """Every reason why ``mesh`` cannot be run on (see the module docstring), in words.

    Parameters
    ----------
    mesh : Mesh
        The mesh, e.g. as read by :func:`aajet.mesh.io.read_openfoam`.

    Returns
    -------
    list of str
        Empty for a usable mesh; otherwise one sentence per failed check, naming the cells,
        faces or points concerned (the first few).
    """
    problems: list[str] = []
    if mesh.n_cells == 0 or mesh.n_faces == 0:
        return ["the mesh has no cells"]
    bad_points = np.flatnonzero(~np.all(np.isfinite(mesh.points), axis=1))
    if bad_points.size:
        problems.append(
            f"{bad_points.size} point(s) with non-finite coordinates (points "
            f"{_examples(bad_points)})"
        )
        return problems  # every geometric quantity below would be NaN
    faces_per_cell = np.diff(mesh.cell_face_offsets)
    unused = np.flatnonzero(faces_per_cell == 0)
    if unused.size:
        problems.append(
            f"{unused.size} cell index(es) used by no face (cells {_examples(unused)}): "
            "owner and neighbour lists do not match"
        )
    thin = np.flatnonzero((faces_per_cell > 0) & (faces_per_cell < 4))
    if thin.size:
        problems.append(
            f"{thin.size} cell(s) with fewer than 4 faces (cells {_examples(thin)}): owner and "
            "neighbour lists do not describe closed cells"
        )
    flat = np.flatnonzero(~(mesh.face_areas > 0.0) | ~np.isfinite(mesh.face_areas))
    if flat.size:
        problems.append(f"{flat.size} face(s) of zero area (faces {_examples(flat)})")
    volumes = mesh.cell_volumes
    negative = np.flatnonzero(~(volumes > 0.0) | ~np.isfinite(volumes))
    if negative.size:
        problems.append(
            f"{negative.size} cell(s) with zero or negative volume (cells {_examples(negative)})"
        )
    problems += _closedness(mesh)
    problems += _face_pyramids(mesh)
    types = {p.type for p in mesh.patches if p.size > 0}
    if "inlet" not in types:
        problems.append(
            "no inlet patch (patches: "
            + ", ".join(f"{p.name} ({p.type})" for p in mesh.patches)
            + "); name the inlet patch inlet* or give it an inlet type"
        )
    if not types & {"outlet", "opening"}:
        problems.append("no outlet or opening patch: the gas has no way out")
    return problems


def _closedness(mesh: Mesh) -> list[str]:
    nc, ni = mesh.n_cells, mesh.n_internal_faces
    own, nei, area = mesh.owner, mesh.neighbour, mesh.face_area_vectors
    closed = np.empty((nc, 3))
    for k in range(3):
        closed[:, k] = np.bincount(own, area[:, k], nc) - np.bincount(nei, area[:ni, k], nc)
    total = np.bincount(own, mesh.face_areas, nc) + np.bincount(nei, mesh.face_areas[:ni], nc)
    closedness = np.linalg.norm(closed, axis=1) / np.maximum(total, 1e-300)
    open_cells = np.flatnonzero(~(closedness < CLOSEDNESS_THRESHOLD))
    if not open_cells.size:
        return []
    worst = float(np.nanmax(closedness)) if np.isfinite(closedness).any() else float("nan")
    return [
        f"{open_cells.size} cell(s) not closed (cells {_examples(open_cells)}; closedness up to "
        f"{worst:.3g} > {CLOSEDNESS_THRESHOLD:g}): faces missing, duplicated or wrongly oriented"
    ]


def _face_pyramids(mesh: Mesh) -> list[str]:
    ni = mesh.n_internal_faces
    area, centre, cells = mesh.face_area_vectors, mesh.face_centres, mesh.cell_centres
    owner = np.einsum("ij,ij->i", area, centre - cells[mesh.owner])
    neighbour = np.einsum("ij,ij->i", area[:ni], cells[mesh.neighbour] - centre[:ni])
    bad = np.zeros(mesh.n_cells, dtype=bool)
    bad[mesh.owner[~(owner > 0.0)]] = True
    bad[mesh.neighbour[~(neighbour > 0.0)]] = True
    tangled = np.flatnonzero(bad)
    if not tangled.size:
        return []
    return [
        f"{tangled.size} cell(s) tangled or inverted (cells {_examples(tangled)}): a face "
        "pyramid from the cell centre of zero or negative volume (checkMesh: face pyramids)"
    ]
