"""Read and write OpenFOAM ``constant/polyMesh`` (ASCII).

The files are ``points`` (vectorField), ``faces`` (faceList, or faceCompactList on reading),
``owner`` and ``neighbour`` (labelList) and ``boundary`` (polyBoundaryMesh), as described in the
OpenFOAM User Guide, section "Mesh description". :class:`~aajet.mesh.core.Mesh` already follows
OpenFOAM's conventions, so writing is a dump and reading a parse plus patch-type mapping.

aajet patch types are stored in ``boundary`` as ``physicalType <type>;`` and in ``inGroups``, so a
write/read round trip restores them exactly; OpenFOAM ignores both entries. Floats are written with
Python's shortest round-trip representation (≤ 17 significant digits), so points round-trip
bit for bit.
"""

from __future__ import annotations

import logging
import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from aajet.mesh.core import PATCH_TYPES, Mesh, MeshError, Patch
from aajet.mesh.io.atomic import atomic_open
from aajet.mesh.io.foam_file import FoamFile
from aajet.mesh.io.patch_types import patch_type_from_name

logger = logging.getLogger(__name__)

_BANNER = (
    "/*--------------------------------*- C++ -*----------------------------------*\\\n"
    "  Written by aajet (semi-resolved CFD-DEM of micro-abrasive air jets)\n"
    "\\*---------------------------------------------------------------------------*/\n"
)
_SEPARATOR = "// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //\n\n"

#: OpenFOAM patch type written for each aajet patch type.
FOAM_TYPE: dict[str, str] = {
    "inlet": "patch",
    "outlet": "patch",
    "opening": "patch",
    "wall": "wall",
    "symmetry": "symmetry",
}


# ----------------------------------------------------------------------------------- writing
def _header(cls: str, obj: str, note: str | None = None) -> str:
    lines = [
        "FoamFile",
        "{",
        "    version     2.0;",
        "    format      ascii;",
        f"    class       {cls};",
    ]
    if note is not None:
        lines.append(f'    note        "{note}";')
    lines += ['    location    "constant/polyMesh";', f"    object      {obj};", "}"]
    return _BANNER + "\n".join(lines) + "\n" + _SEPARATOR


def _write_labels(path: Path, obj: str, labels: np.ndarray, note: str) -> None:
    with atomic_open(path) as fh:
        fh.write(_header("labelList", obj, note))
        fh.write(f"{labels.size}\n(\n")
        if labels.size:
            fh.write("\n".join(map(str, labels.tolist())))
            fh.write("\n")
        fh.write(")\n")


def write_openfoam(mesh: Mesh, case_dir: str | os.PathLike) -> Path:
    """Write ``mesh`` as an OpenFOAM ASCII ``polyMesh``.

    Parameters
    ----------
    mesh : Mesh
        The mesh to write.
    case_dir : path-like
        OpenFOAM case folder; the files go to ``case_dir/constant/polyMesh``.

    Returns
    -------
    Path
        The ``polyMesh`` folder.

    Notes
    -----
    Each file is written atomically (temporary file, then ``os.replace``).
    """
    poly = Path(case_dir) / "constant" / "polyMesh"
    poly.mkdir(parents=True, exist_ok=True)
    note = (
        f"nPoints:{mesh.n_points}  nCells:{mesh.n_cells}  nFaces:{mesh.n_faces}  "
        f"nInternalFaces:{mesh.n_internal_faces}"
    )
    with atomic_open(poly / "points") as fh:
        fh.write(_header("vectorField", "points"))
        fh.write(f"{mesh.n_points}\n(\n")
        # repr of a Python float is the shortest string that round-trips exactly
        fh.write("".join(f"({x!r} {y!r} {z!r})\n" for x, y, z in mesh.points.tolist()))
        fh.write(")\n")
    with atomic_open(poly / "faces") as fh:
        fh.write(_header("faceList", "faces"))
        fh.write(f"{mesh.n_faces}\n(\n")
        off = mesh.face_offsets.tolist()
        fp = mesh.face_points.tolist()
        fh.write(
            "".join(
                f"{off[f + 1] - off[f]}({' '.join(map(str, fp[off[f] : off[f + 1]]))})\n"
                for f in range(mesh.n_faces)
            )
        )
        fh.write(")\n")
    _write_labels(poly / "owner", "owner", mesh.owner, note)
    _write_labels(poly / "neighbour", "neighbour", mesh.neighbour, note)
    with atomic_open(poly / "boundary") as fh:
        fh.write(_header("polyBoundaryMesh", "boundary"))
        fh.write(f"{len(mesh.patches)}\n(\n")
        for p in mesh.patches:
            fh.write(
                f"    {p.name}\n    {{\n"
                f"        type            {FOAM_TYPE[p.type]};\n"
                f"        physicalType    {p.type};\n"
                f"        inGroups        List<word> 1({p.type});\n"
                f"        nFaces          {p.size};\n"
                f"        startFace       {p.start};\n"
                "    }\n"
            )
        fh.write(")\n")
    for name in ("points", "faces", "owner", "neighbour", "boundary"):
        stale = poly / f"{name}.gz"  # a compressed copy would shadow or contradict the new file
        if stale.exists():
            stale.unlink()
    logger.info("wrote OpenFOAM polyMesh %s (%d cells)", poly, mesh.n_cells)
    return poly


# ----------------------------------------------------------------------------------- reading
_FOAM_TYPES_READ = ("patch", "wall", "symmetry", "symmetryPlane", "empty", "wedge")


def _aajet_type(
    name: str, entries: dict[str, list[str]], overrides: Mapping[str, str], where: str
) -> str:
    """Map an OpenFOAM patch dictionary to an aajet patch type."""
    if name in overrides:
        return overrides[name]
    foam_type = (entries.get("type") or ["patch"])[0]
    if foam_type not in _FOAM_TYPES_READ:
        raise MeshError(
            f"{where}: patch {name!r} has OpenFOAM type {foam_type!r}, which aajet does not "
            f"support (supported: {', '.join(_FOAM_TYPES_READ)})"
        )
    physical = (entries.get("physicalType") or [""])[0]
    if physical in PATCH_TYPES:
        return physical
    if foam_type == "wall":
        return "wall"
    if foam_type in ("symmetry", "symmetryPlane"):
        return "symmetry"
    if foam_type in ("empty", "wedge"):
        logger.warning("%s: patch %r of type %s is treated as symmetry", where, name, foam_type)
        return "symmetry"
    groups = [t for t in entries.get("inGroups", []) if t in PATCH_TYPES and t != "wall"]
    if groups:
        return groups[0]
    guessed = patch_type_from_name(name, default=None)
    if guessed is None:
        logger.warning(
            "%s: patch %r of type patch has no physicalType and no type word in its name; "
            "treated as opening",
            where,
            name,
        )
        return "opening"
    return guessed


def _poly_mesh_dir(path: Path) -> Path:
    for cand in (path / "constant" / "polyMesh", path / "polyMesh", path):
        if (cand / "faces").exists() or (cand / "faces.gz").exists():
            return cand
    raise MeshError(f"{path}: no OpenFOAM polyMesh found (looked for constant/polyMesh/faces)")


def read_openfoam(
    path: str | os.PathLike, patch_types: Mapping[str, str] | None = None, name: str | None = None
) -> Mesh:
    """Read an ASCII OpenFOAM ``polyMesh``.

    Parameters
    ----------
    path : path-like
        A case folder (holding ``constant/polyMesh``), a ``constant`` folder or a ``polyMesh``
        folder. Files may be gzip-compressed (``points.gz`` …).
    patch_types : mapping patch name → aajet type, optional
        Overrides the type mapping for the named patches.
    name : str, optional
        Label of the mesh (default: the case folder name).

    Returns
    -------
    Mesh

    Notes
    -----
    Patch types: ``physicalType`` or an aajet type in ``inGroups`` (written by
    :func:`write_openfoam`) wins; otherwise ``wall`` → wall, ``symmetry``/``symmetryPlane`` →
    symmetry, ``empty``/``wedge`` → symmetry (with a warning), ``patch`` → from the name
    (``inlet*``, ``outlet*``, …), else opening (with a warning).

    Raises
    ------
    MeshError
        On a missing or malformed file, naming the file and line.
    """
    poly = _poly_mesh_dir(Path(path))
    overrides = dict(patch_types or {})
    bad = {k: v for k, v in overrides.items() if v not in PATCH_TYPES}
    if bad:
        raise MeshError(f"patch_types {bad}: allowed types are {', '.join(PATCH_TYPES)}")
    points = FoamFile(poly / "points").vectors()
    faces_file = FoamFile(poly / "faces")
    face_offsets, face_points = faces_file.faces()
    owner_file = FoamFile(poly / "owner")
    owner, _ = owner_file.labels(owner_file.body_start)
    neigh_file = FoamFile(poly / "neighbour")
    neighbour, _ = neigh_file.labels(neigh_file.body_start)
    n_faces = face_offsets.size - 1
    if owner.size != n_faces:
        raise MeshError(f"{owner_file.path}: {owner.size} owners for {n_faces} faces")
    if neighbour.size == n_faces and n_faces and neighbour.min() < 0:
        neighbour = neighbour[neighbour >= 0]  # old format: −1 for boundary faces
    bfile = FoamFile(poly / "boundary")
    patches = []
    for pname, entries, line in bfile.boundary():
        where = f"{bfile.path}, line {line}"
        try:
            n = int(entries["nFaces"][0])
            start = int(entries["startFace"][0])
        except (KeyError, IndexError, ValueError):
            raise MeshError(
                f"{where}: patch {pname!r} needs integer nFaces and startFace"
            ) from None
        try:
            ptype = _aajet_type(pname, entries, overrides, where)
        except MeshError:
            if n:
                raise
            logger.info("%s: skipping empty patch %r of unsupported type", where, pname)
            continue
        if n == 0:  # OpenFOAM allows any startFace for an empty patch
            start = patches[-1].start + patches[-1].size if patches else neighbour.size
        patches.append(Patch(pname, ptype, start, n))
    try:
        mesh = Mesh(
            points,
            face_offsets,
            face_points,
            owner,
            neighbour,
            patches,
            name=name or poly.parent.parent.name or "openfoam",
        )
    except MeshError as exc:
        raise MeshError(f"{poly}: {exc}") from exc
    logger.info("read OpenFOAM polyMesh %s: %r", poly, mesh)
    return mesh
