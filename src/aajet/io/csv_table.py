"""Column tables as CSV: named columns (names carry the units, e.g. ``r_m``), exact numbers.

Format: optional ``#`` comment lines, one header line of column names, one line per row
(RFC 4180 quoting via :mod:`csv`). Floats are written with ``repr`` (the shortest text that
parses back to the identical float64; ``nan``, ``inf``), integers as integers, booleans as 0/1.
Files are written atomically.
"""

from __future__ import annotations

import csv
import io
import logging
import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from aajet.mesh.io.atomic import atomic_write_text

logger = logging.getLogger(__name__)


def _column_text(name: str, values) -> list[str]:
    a = np.asarray(values)
    if a.ndim != 1:
        raise ValueError(f"csv column {name!r}: expected a 1-D array, got shape {a.shape}")
    if a.dtype.kind == "b":
        return ["1" if v else "0" for v in a.tolist()]
    if a.dtype.kind in "iu":
        return [str(v) for v in a.tolist()]
    if a.dtype.kind == "f":
        return [repr(v) for v in a.astype(np.float64).tolist()]
    if a.dtype.kind in "US":
        return [v.decode() if isinstance(v, bytes) else v for v in a.tolist()]
    raise TypeError(f"csv column {name!r}: unsupported dtype {a.dtype}")


def write_csv(
    path: str | os.PathLike,
    columns: Mapping[str, np.ndarray],
    header_comment: str | None = None,
) -> Path:
    """Write named columns as a CSV table, atomically.

    Parameters
    ----------
    path : path-like
        Output file; its folder is created if needed.
    columns : mapping name → 1-D array
        Columns in order; all of the same length. Names should carry the unit
        (``r_m``, ``u_p_m_per_s``, ``count``). Float, integer, boolean or string values.
    header_comment : str, optional
        Text written before the header, each line prefixed with ``# ``.

    Returns
    -------
    Path
        The written file.

    Raises
    ------
    ValueError
        If there are no columns, the lengths differ, or a column is not 1-D.
    TypeError
        If a column has an unsupported dtype (complex, object, datetime).
    """
    if not columns:
        raise ValueError("write_csv: no columns")
    texts = {name: _column_text(name, values) for name, values in columns.items()}
    lengths = {name: len(t) for name, t in texts.items()}
    if len(set(lengths.values())) > 1:
        raise ValueError(f"write_csv: columns differ in length: {lengths}")
    buffer = io.StringIO()
    if header_comment:
        for line in header_comment.splitlines():
            buffer.write(f"# {line}\n".replace("# \n", "#\n"))
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(list(texts))
    writer.writerows(zip(*texts.values(), strict=True))
    path = Path(path)
    atomic_write_text(path, buffer.getvalue())
    logger.debug("wrote %s (%d columns, %d rows)", path, len(texts), next(iter(lengths.values())))
    return path


def _parse_column(cells: list[str]) -> np.ndarray:
    """Integers → int64, else numbers → float64 (empty cells → NaN), else strings."""
    try:
        return np.array([int(c) for c in cells], dtype=np.int64)
    except (ValueError, OverflowError):
        pass
    try:
        return np.array([float(c) if c.strip() else np.nan for c in cells], dtype=np.float64)
    except ValueError:
        return np.array(cells, dtype=str)


def read_csv(path: str | os.PathLike) -> dict[str, np.ndarray]:
    """Read a CSV table written by :func:`write_csv` (or any header-first CSV).

    Parameters
    ----------
    path : path-like
        The file. Leading lines starting with ``#`` are skipped.

    Returns
    -------
    dict name → 1-D array
        Columns in file order: int64 if every cell is an integer, float64 if every cell is a
        number or empty (``nan``/``inf`` included; an empty cell is NaN), otherwise str. An
        empty table gives float64 columns of length 0. Booleans come back as int64 0/1.
    """
    with open(path, encoding="utf-8", newline="") as fh:
        lines = [line for line in fh if not line.startswith("#")]
    rows = list(csv.reader(lines))
    if not rows:
        raise ValueError(f"{path}: no header line")
    header, body = rows[0], [r for r in rows[1:] if r]
    for number, row in enumerate(body, start=2):
        if len(row) != len(header):
            raise ValueError(f"{path}: row {number} has {len(row)} cells, header {len(header)}")
    cells = list(zip(*body, strict=True)) if body else [() for _ in header]
    return {
        name: _parse_column(list(col)) if body else np.zeros(0)
        for name, col in zip(header, cells, strict=True)
    }
