"""Imported meshes for the validation tests: a good OpenFOAM and gmsh box, and broken variants.

The box is 0.4 × 0.4 × 1 mm (4 × 4 × 10 hexahedra) with an ``inlet`` at z = 0, an ``outlet``
at z = 1 mm and ``walls`` around. Each variant damages one file as a user's broken export
would; :data:`CORRUPT` maps its name to the maker and the words the refusal must contain.
"""

from __future__ import annotations

import shutil
from collections.abc import Callable
from pathlib import Path

import meshio
import numpy as np

from aajet.mesh import box_mesh
from aajet.mesh.io import write_openfoam

SIDES = {
    "z_min": ("inlet", "inlet"),
    "z_max": ("outlet", "outlet"),
    "x_min": ("walls", "wall"),
    "x_max": ("walls", "wall"),
    "y_min": ("walls", "wall"),
    "y_max": ("walls", "wall"),
}
GROUP_TAGS = {"inlet": 1, "outlet": 2, "walls": 3}


def good_box():
    return box_mesh([-0.2e-3, -0.2e-3, 0.0], [0.2e-3, 0.2e-3, 1e-3], (4, 4, 10), SIDES)


def openfoam_box(folder: Path) -> Path:
    """The good box as an OpenFOAM case folder; returns the folder (holding constant/polyMesh)."""
    write_openfoam(good_box(), folder)
    return folder


def gmsh_box(path: Path, nan_point: bool = False, surfaces_only: bool = False) -> Path:
    """The good box as a gmsh 2.2 file with physical groups (inlet, outlet, walls, fluid)."""
    mesh = good_box()
    points = mesh.points.copy()
    if nan_point:
        points[5, 1] = np.nan
    blocks, physical = [], []
    for patch in mesh.patches:
        faces = np.array([mesh.face_point_list(f) for f in patch.faces])
        blocks.append(("quad", faces))
        physical.append(np.full(len(faces), GROUP_TAGS[patch.name]))
    if not surfaces_only:
        nx, ny, nz = 4, 4, 10
        index = np.arange(points.shape[0]).reshape(nx + 1, ny + 1, nz + 1)
        from aajet.mesh.build import hexes_from_structured_block

        hexes = hexes_from_structured_block(index)
        blocks.append(("hexahedron", hexes))
        physical.append(np.full(len(hexes), 10))
    fields = {name: np.array([tag, 2]) for name, tag in GROUP_TAGS.items()}
    fields["fluid"] = np.array([10, 3])
    msh = meshio.Mesh(
        points, blocks, cell_data={"gmsh:physical": physical, "gmsh:geometrical": physical},
        field_data=fields,
    )  # fmt: skip
    meshio.write(path, msh, file_format="gmsh22", binary=False)
    return path


def _poly(folder: Path) -> Path:
    return folder / "constant" / "polyMesh"


def _edit(path: Path, fn: Callable[[str], str]) -> None:
    path.write_text(fn(path.read_text()))


def _list_body(text: str) -> tuple[str, list[str], str]:
    """(header up to and including '(', the entry lines, the closing rest) of a FoamFile list."""
    start = text.index("\n(\n") + 3
    end = text.rindex("\n)")
    return text[:start], text[start:end].split("\n"), text[end:]


def _of_empty_folder(root: Path) -> Path:
    folder = root / "empty"
    folder.mkdir()
    return folder


def _of_copy(root: Path, name: str) -> Path:
    folder = root / name
    openfoam_box(folder)
    return folder


def _of_missing_owner(root: Path) -> Path:
    folder = _of_copy(root, "missing_owner")
    (_poly(folder) / "owner").unlink()
    return folder


def _of_truncated_faces(root: Path) -> Path:
    folder = _of_copy(root, "truncated_faces")
    path = _poly(folder) / "faces"
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    return folder


def _of_truncated_points(root: Path) -> Path:
    folder = _of_copy(root, "truncated_points")
    path = _poly(folder) / "points"
    data = path.read_bytes()
    path.write_bytes(data[: int(len(data) * 0.7)])
    return folder


def _of_nan_points(root: Path) -> Path:
    folder = _of_copy(root, "nan_points")

    def nan(text: str) -> str:
        head, lines, tail = _list_body(text)
        lines[3] = "(nan 0 0.0005)"
        return head + "\n".join(lines) + tail

    _edit(_poly(folder) / "points", nan)
    return folder


def _of_owner_out_of_range(root: Path) -> Path:
    folder = _of_copy(root, "owner_out_of_range")

    def big(text: str) -> str:
        head, lines, tail = _list_body(text)
        lines[-1] = "999999"
        return head + "\n".join(lines) + tail

    _edit(_poly(folder) / "owner", big)
    return folder


def _of_unused_cell(root: Path) -> Path:
    """Owner entries shifted so that one cell index is never used (cells skipped)."""
    folder = _of_copy(root, "unused_cell")

    def shift(text: str) -> str:
        head, lines, tail = _list_body(text)
        top = max(int(x) for x in lines)
        lines = [str(int(x) + 1) if int(x) == top else x for x in lines]
        return head + "\n".join(lines) + tail

    _edit(_poly(folder) / "owner", shift)
    return folder


def _of_flipped_face(root: Path) -> Path:
    """One internal face with its points reversed: its cells are no longer closed."""
    folder = _of_copy(root, "flipped_face")

    def flip(text: str) -> str:
        head, lines, tail = _list_body(text)
        count, _, rest = lines[0].partition("(")
        lines[0] = f"{count}({' '.join(reversed(rest.rstrip(')').split()))})"
        return head + "\n".join(lines) + tail

    _edit(_poly(folder) / "faces", flip)
    return folder


def _of_tangled_cell(root: Path) -> Path:
    """The centre point moved 3.5 cells along z: its cells tangle, closed and of positive volume."""
    folder = _of_copy(root, "tangled_cell")
    points = good_box().points
    index = int(np.argmin(np.linalg.norm(points - [0.0, 0.0, 0.5e-3], axis=1)))
    x, y, z = (float(v) for v in points[index])

    def move(text: str) -> str:
        head, lines, tail = _list_body(text)
        lines[index] = f"({x!r} {y!r} {z + 0.35e-3!r})"
        return head + "\n".join(lines) + tail

    _edit(_poly(folder) / "points", move)
    return folder


def _of_bad_point_index(root: Path) -> Path:
    folder = _of_copy(root, "bad_point_index")

    def bad(text: str) -> str:
        head, lines, tail = _list_body(text)
        lines[2] = "4(0 1 2 123456)"
        return head + "\n".join(lines) + tail

    _edit(_poly(folder) / "faces", bad)
    return folder


def _of_boundary_mismatch(root: Path) -> Path:
    folder = _of_copy(root, "boundary_mismatch")
    _edit(_poly(folder) / "boundary", lambda t: t.replace("nFaces          16;", "nFaces 40;", 1))
    return folder


def _of_no_inlet(root: Path) -> Path:
    folder = _of_copy(root, "no_inlet")
    _edit(
        _poly(folder) / "boundary",
        lambda t: t.replace("physicalType    inlet", "physicalType    wall"),
    )
    return folder


def _gmsh_empty(root: Path) -> Path:
    path = root / "empty.msh"
    path.write_text("")
    return path


def _gmsh_truncated(root: Path) -> Path:
    path = gmsh_box(root / "truncated.msh")
    data = path.read_bytes()
    path.write_bytes(data[: int(len(data) * 0.6)])
    return path


def _gmsh_nan(root: Path) -> Path:
    return gmsh_box(root / "nan.msh", nan_point=True)


def _gmsh_surfaces_only(root: Path) -> Path:
    return gmsh_box(root / "surfaces.msh", surfaces_only=True)


def _gmsh_garbage(root: Path) -> Path:
    path = root / "garbage.msh"
    path.write_bytes(b"\x00\x01 this is not a mesh \xff\xfe" * 20)
    return path


#: name → (generator, maker(root) -> path, words the refusal names)
CORRUPT: dict[str, tuple[str, Callable[[Path], Path], str]] = {
    "openfoam empty folder": ("openfoam", _of_empty_folder, "no OpenFOAM polyMesh"),
    "openfoam missing owner": ("openfoam", _of_missing_owner, "owner"),
    "openfoam truncated faces": ("openfoam", _of_truncated_faces, "faces"),
    "openfoam truncated points": ("openfoam", _of_truncated_points, "points"),
    "openfoam NaN point": ("openfoam", _of_nan_points, "non-finite"),
    "openfoam owner out of range": ("openfoam", _of_owner_out_of_range, "cell"),
    "openfoam unused cell index": ("openfoam", _of_unused_cell, "cell"),
    "openfoam flipped face": ("openfoam", _of_flipped_face, "not closed"),
    "openfoam tangled cell": ("openfoam", _of_tangled_cell, "tangled or inverted"),
    "openfoam face point out of range": ("openfoam", _of_bad_point_index, "point"),
    "openfoam boundary nFaces wrong": ("openfoam", _of_boundary_mismatch, "faces"),
    "openfoam no inlet patch": ("openfoam", _of_no_inlet, "no inlet patch"),
    "gmsh empty file": ("gmsh", _gmsh_empty, "gmsh"),
    "gmsh truncated file": ("gmsh", _gmsh_truncated, "gmsh"),
    "gmsh NaN node": ("gmsh", _gmsh_nan, "non-finite"),
    "gmsh surfaces only": ("gmsh", _gmsh_surfaces_only, "no volume cells"),
    "gmsh garbage bytes": ("gmsh", _gmsh_garbage, "gmsh"),
}


def make(name: str, root: Path) -> tuple[str, Path]:
    """Write the variant ``name`` under ``root``; return (mesh.generator, mesh.path)."""
    generator, maker, _ = CORRUPT[name]
    root.mkdir(parents=True, exist_ok=True)
    return generator, maker(root)


__all__ = ["CORRUPT", "gmsh_box", "make", "openfoam_box", "shutil"]
