"""Particles as VTK XML PolyData (``.vtp``): one vertex per particle, with per-particle fields.

Format: VTK file formats, "XML File Formats", PolyData with a ``Verts`` cell array (one
single-point vertex per particle), inline data zlib-compressed base64 (``vtkZLibDataCompressor``,
64-bit headers) or ASCII, exactly as :func:`aajet.mesh.io.write_vtu` writes them: the DataArray
encoder of :mod:`aajet.mesh.io.vtu` is reused. An empty particle set (n = 0) is a valid file
that ParaView opens. Every file is written atomically.
"""

from __future__ import annotations

import logging
import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from aajet.mesh.io.atomic import atomic_open

# The DataArray encoder of the mesh writer, shared so that the
# two writers cannot drift apart (same headers, block size, dtype table).
from aajet.mesh.io.vtu import (
    as_vtk_array,
    check_encoding,
    write_data_array,
    write_fields_block,
    write_file_open,
)

logger = logging.getLogger(__name__)

_INDENT = "        "


def write_particles_vtp(
    path: str | os.PathLike,
    positions: np.ndarray,
    point_data: Mapping[str, np.ndarray] | None = None,
    encoding: str = "zlib",
) -> Path:
    """Write particles as VTK XML PolyData vertices (``.vtp``), atomically.

    Parameters
    ----------
    path : path-like
        Output file; its folder is created if needed.
    positions : (n, 3) array of float
        Particle centres [m]. ``n = 0`` gives a valid empty file.
    point_data : mapping name → (n,) or (n, k) array, optional
        Per-particle fields in SI units, named by the caller (e.g. ``velocity`` (n, 3) [m/s],
        ``diameter`` (n,) [m], ``id`` (n,) int64). Booleans are written as UInt8, unsupported
        dtypes as Float64.
    encoding : {"zlib", "ascii"}
        zlib-compressed base64 (small, fast) or ASCII (exact, human-readable).

    Returns
    -------
    Path
        The written file.

    Raises
    ------
    ValueError
        If ``positions`` is not (n, 3), a field does not have n rows, or ``encoding`` is unknown.
    """
    check_encoding(encoding)
    pos = np.asarray(positions, dtype=np.float64)
    if pos.ndim != 2 or pos.shape[1] != 3:
        raise ValueError(f"positions: expected shape (n, 3), got {pos.shape}")
    n = pos.shape[0]
    points = as_vtk_array("positions", pos, n, "positions")
    data = {k: as_vtk_array(k, v, n, "point_data") for k, v in (point_data or {}).items()}
    connectivity = np.arange(n, dtype=np.int64)  # vertex i is point i
    offsets = np.arange(1, n + 1, dtype=np.int64)  # one point per vertex
    path = Path(path)
    with atomic_open(path) as fh:
        write_file_open(fh, "PolyData", encoding)
        fh.write("  <PolyData>\n")
        fh.write(
            f'    <Piece NumberOfPoints="{n}" NumberOfVerts="{n}" NumberOfLines="0" '
            'NumberOfStrips="0" NumberOfPolys="0">\n'
        )
        write_fields_block(fh, "PointData", data, encoding)
        fh.write("      <Points>\n")
        write_data_array(fh, None, points, encoding, _INDENT)
        fh.write("      </Points>\n      <Verts>\n")
        write_data_array(fh, "connectivity", connectivity, encoding, _INDENT)
        write_data_array(fh, "offsets", offsets, encoding, _INDENT)
        fh.write("      </Verts>\n    </Piece>\n  </PolyData>\n</VTKFile>\n")
    logger.debug("wrote %s (%d particles, %d fields)", path, n, len(data))
    return path
