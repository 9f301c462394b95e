"""VTK XML files for ParaView: cells (``.vtu``), boundary patches (``.vtp``), series (``.pvd``).

Format: VTK file formats, "XML File Formats" (UnstructuredGrid, PolyData, Collection), inline
data either zlib-compressed base64 (``vtkZLibDataCompressor``, 64-bit headers) or ASCII.
Hexahedra and tetrahedra are written as native VTK cells, all other cells as VTK_POLYHEDRON
(see :mod:`aajet.mesh.io.vtk_cells`). Every file is written atomically.
"""

from __future__ import annotations

import base64
import logging
import os
import zlib
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import IO
from xml.sax.saxutils import quoteattr

import numpy as np

from aajet.mesh.core import Mesh
from aajet.mesh.io.atomic import atomic_open
from aajet.mesh.io.vtk_cells import vtk_cells

logger = logging.getLogger(__name__)

_VTK_TYPE = {
    np.dtype(np.float64): "Float64",
    np.dtype(np.float32): "Float32",
    np.dtype(np.int64): "Int64",
    np.dtype(np.int32): "Int32",
    np.dtype(np.int16): "Int16",
    np.dtype(np.int8): "Int8",
    np.dtype(np.uint64): "UInt64",
    np.dtype(np.uint32): "UInt32",
    np.dtype(np.uint16): "UInt16",
    np.dtype(np.uint8): "UInt8",
}
_BLOCK = 32768
ENCODINGS = ("zlib", "ascii")


def as_vtk_array(name: str, values, n: int, what: str) -> np.ndarray:
    a = np.asarray(values)
    if a.dtype == np.bool_:
        a = a.astype(np.uint8)
    if a.dtype not in _VTK_TYPE:
        a = a.astype(np.float64)
    if a.ndim not in (1, 2) or a.shape[0] != n:
        raise ValueError(f"{what} {name!r}: expected shape ({n},) or ({n}, k), got {a.shape}")
    return np.ascontiguousarray(a.astype(a.dtype.newbyteorder("<")))


def write_data_array(fh: IO, name: str | None, a: np.ndarray, encoding: str, indent: str) -> None:
    attrs = f'type="{_VTK_TYPE[a.dtype.newbyteorder("=")]}"'
    if name is not None:
        attrs += f" Name={quoteattr(name)}"
    if a.ndim == 2:
        attrs += f' NumberOfComponents="{a.shape[1]}"'
    if encoding == "ascii":
        fh.write(f'{indent}<DataArray {attrs} format="ascii">\n')
        flat = a.ravel().tolist()
        for i in range(0, len(flat), 3 * 1024):
            fh.write(" ".join(map(repr, flat[i : i + 3 * 1024])))
            fh.write("\n")
        fh.write(f"{indent}</DataArray>\n")
        return
    raw = a.tobytes()
    blocks = [zlib.compress(raw[i : i + _BLOCK]) for i in range(0, len(raw), _BLOCK)] or [
        zlib.compress(b"")
    ]
    last = len(raw) - (len(blocks) - 1) * _BLOCK
    # header: number of blocks, block size, size of the last block, compressed block sizes
    header = np.array([len(blocks), _BLOCK, last, *map(len, blocks)], dtype="<u8")
    fh.write(f'{indent}<DataArray {attrs} format="binary">')
    fh.write(base64.b64encode(header.tobytes()).decode("ascii"))
    fh.write(base64.b64encode(b"".join(blocks)).decode("ascii"))
    fh.write("</DataArray>\n")


def write_file_open(fh: IO, kind: str, encoding: str) -> None:
    compressor = ' compressor="vtkZLibDataCompressor"' if encoding == "zlib" else ""
    fh.write('<?xml version="1.0"?>\n')
    fh.write(
        f'<VTKFile type="{kind}" version="1.0" byte_order="LittleEndian" '
        f'header_type="UInt64"{compressor}>\n'
    )


def write_fields_block(fh: IO, tag: str, data: Mapping[str, np.ndarray], encoding: str) -> None:
    if not data:
        return
    fh.write(f"      <{tag}>\n")
    for key, arr in data.items():
        write_data_array(fh, key, arr, encoding, "        ")
    fh.write(f"      </{tag}>\n")


def check_encoding(encoding: str) -> None:
    if encoding not in ENCODINGS:
        raise ValueError(f"encoding {encoding!r}; allowed: {', '.join(ENCODINGS)}")


def write_vtu(
    mesh: Mesh,
    path: str | os.PathLike,
    cell_data: Mapping[str, np.ndarray] | None = None,
    point_data: Mapping[str, np.ndarray] | None = None,
    encoding: str = "zlib",
) -> Path:
    """Write the mesh and its fields as a VTK XML UnstructuredGrid (``.vtu``).

    Parameters
    ----------
    mesh : Mesh
        The mesh.
    path : path-like
        Output file.
    cell_data : mapping name → (n_cells,) or (n_cells, k) array, optional
        Cell fields (k = 3 for vectors), in SI units.
    point_data : mapping name → (n_points,) or (n_points, k) array, optional
        Point fields.
    encoding : {"zlib", "ascii"}
        zlib-compressed base64 (small, fast) or ASCII (exact, human-readable).

    Returns
    -------
    Path
        The written file.
    """
    check_encoding(encoding)
    cd = {k: as_vtk_array(k, v, mesh.n_cells, "cell_data") for k, v in (cell_data or {}).items()}
    pd = {k: as_vtk_array(k, v, mesh.n_points, "point_data") for k, v in (point_data or {}).items()}
    cells = vtk_cells(mesh)
    path = Path(path)
    with atomic_open(path) as fh:
        write_file_open(fh, "UnstructuredGrid", encoding)
        fh.write("  <UnstructuredGrid>\n")
        fh.write(f'    <Piece NumberOfPoints="{mesh.n_points}" NumberOfCells="{mesh.n_cells}">\n')
        write_fields_block(fh, "PointData", pd, encoding)
        write_fields_block(fh, "CellData", cd, encoding)
        fh.write("      <Points>\n")
        write_data_array(fh, None, mesh.points, encoding, "        ")
        fh.write("      </Points>\n      <Cells>\n")
        for key in ("connectivity", "offsets", "types", "faces", "faceoffsets"):
            if key in cells:
                write_data_array(fh, key, cells[key], encoding, "        ")
        fh.write("      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n")
    logger.debug("wrote %s (%d cells, %d fields)", path, mesh.n_cells, len(cd) + len(pd))
    return path


def write_boundary_vtp(
    mesh: Mesh,
    path: str | os.PathLike,
    face_data: Mapping[str, np.ndarray] | None = None,
    encoding: str = "zlib",
) -> Path:
    """Write the boundary faces as VTK XML PolyData (``.vtp``), to see the patches in ParaView.

    Parameters
    ----------
    mesh : Mesh
        The mesh.
    path : path-like
        Output file.
    face_data : mapping name → (n_boundary_faces,) or (n_boundary_faces, k) array, optional
        Extra fields on the boundary faces, in face order (``mesh.n_internal_faces`` onward).
    encoding : {"zlib", "ascii"}
        As in :func:`write_vtu`.

    Returns
    -------
    Path
        The written file.

    Notes
    -----
    Cell fields always written: ``patch_id`` (index into ``mesh.patches``, Int32),
    ``patch_type_id`` (index into :data:`aajet.mesh.core.PATCH_TYPES`, Int32) and
    ``face_id`` (mesh face index, Int64). The patch names are listed in an XML comment.
    """
    from aajet.mesh.core import PATCH_TYPES

    check_encoding(encoding)
    ni, nf = mesh.n_internal_faces, mesh.n_faces
    nb = nf - ni
    fpts = mesh.face_points[mesh.face_offsets[ni] : mesh.face_offsets[nf]]
    used, conn = np.unique(fpts, return_inverse=True)
    offsets = (mesh.face_offsets[ni + 1 : nf + 1] - mesh.face_offsets[ni]).astype(np.int64)
    patch_id = mesh.face_patch[ni:].astype(np.int32)
    type_of_patch = np.array([PATCH_TYPES.index(p.type) for p in mesh.patches], dtype=np.int32)
    data = {
        "patch_id": patch_id,
        "patch_type_id": type_of_patch[patch_id] if nb else np.zeros(0, np.int32),
        "face_id": np.arange(ni, nf, dtype=np.int64),
    }
    for k, v in (face_data or {}).items():
        data[k] = as_vtk_array(k, v, nb, "face_data")
    path = Path(path)
    with atomic_open(path) as fh:
        write_file_open(fh, "PolyData", encoding)
        names = ", ".join(f"{i}: {p.name} ({p.type})" for i, p in enumerate(mesh.patches))
        fh.write(f"  <!-- patch_id: {names.replace('--', '- -')} -->\n")
        fh.write("  <PolyData>\n")
        fh.write(f'    <Piece NumberOfPoints="{used.size}" NumberOfPolys="{nb}">\n')
        write_fields_block(fh, "CellData", data, encoding)
        fh.write("      <Points>\n")
        write_data_array(fh, None, np.ascontiguousarray(mesh.points[used]), encoding, "        ")
        fh.write("      </Points>\n      <Polys>\n")
        write_data_array(fh, "connectivity", conn.astype(np.int64), encoding, "        ")
        write_data_array(fh, "offsets", offsets, encoding, "        ")
        fh.write("      </Polys>\n    </Piece>\n  </PolyData>\n</VTKFile>\n")
    logger.debug("wrote %s (%d boundary faces)", path, nb)
    return path


def write_pvd(path: str | os.PathLike, entries: Iterable[tuple[float, str | os.PathLike]]) -> Path:
    """Write a ParaView collection (``.pvd``) of a time series, atomically.

    Parameters
    ----------
    path : path-like
        The ``.pvd`` file.
    entries : iterable of (time [s], file)
        Data files of each time; relative names are relative to the ``.pvd`` folder, absolute
        ones are made relative to it.

    Returns
    -------
    Path
        The written file.
    """
    path = Path(path)
    lines = [
        '<?xml version="1.0"?>',
        '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">',
        "  <Collection>",
    ]
    for time, fname in entries:
        name = Path(fname)
        if name.is_absolute():
            name = Path(os.path.relpath(name, path.parent.resolve()))
        lines.append(
            f'    <DataSet timestep="{float(time)!r}" group="" part="0" '
            f"file={quoteattr(name.as_posix())}/>"
        )
    lines += ["  </Collection>", "</VTKFile>", ""]
    with atomic_open(path) as fh:
        fh.write("\n".join(lines))
    return path
