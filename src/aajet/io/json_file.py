"""Strict JSON files (RFC 8259) from Python and NumPy values, written atomically.

NumPy scalars become Python numbers, arrays nested lists, tuples lists, paths strings; NaN and
±infinity, which strict JSON cannot represent, become ``null``. Floats keep full precision
(``repr``).
"""

from __future__ import annotations

import json
import logging
import math
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from aajet.mesh.io.atomic import atomic_write_text

logger = logging.getLogger(__name__)


def to_json_value(obj: Any, where: str = "$") -> Any:
    """Return ``obj`` as plain JSON-able Python values (dict, list, str, int, float, bool, None).

    Parameters
    ----------
    obj : any
        Mappings (string, integer or boolean keys), sequences, NumPy scalars and arrays, numbers,
        strings, ``None``, :class:`os.PathLike`.
    where : str
        Location of ``obj`` in the document, for error messages.

    Returns
    -------
    any
        The converted value; non-finite floats are ``None``.

    Raises
    ------
    TypeError
        For values with no JSON form (complex numbers, bytes, arbitrary objects).
    """
    if obj is None or isinstance(obj, (bool, str)):
        return obj
    if isinstance(obj, int):
        return int(obj)
    if isinstance(obj, float):
        return float(obj) if math.isfinite(obj) else None
    if isinstance(obj, np.ndarray):
        return to_json_value(obj.tolist(), where)
    if isinstance(obj, np.generic):
        return to_json_value(obj.item(), where)
    if isinstance(obj, os.PathLike):
        return os.fspath(obj)
    if isinstance(obj, Mapping):
        out = {}
        for key, value in obj.items():
            if isinstance(key, np.generic):
                key = key.item()
            if not isinstance(key, (str, int)):
                raise TypeError(f"JSON key at {where}: {key!r} is not a string or integer")
            name = key if isinstance(key, str) else json.dumps(key)
            out[name] = to_json_value(value, f"{where}.{name}")
        return out
    if isinstance(obj, (list, tuple)):
        return [to_json_value(v, f"{where}[{i}]") for i, v in enumerate(obj)]
    raise TypeError(f"JSON value at {where}: {type(obj).__name__} {obj!r} has no JSON form")


def write_json(
    path: str | os.PathLike, obj: Any, sort_keys: bool = False, indent: int | None = 2
) -> Path:
    """Write ``obj`` as strict JSON (NaN → ``null``), atomically.

    Parameters
    ----------
    path : path-like
        Output file; its folder is created if needed.
    obj : any
        See :func:`to_json_value`.
    sort_keys : bool
        Sort object keys (stable diffs between runs).
    indent : int or None
        Indentation; ``None`` writes one line.

    Returns
    -------
    Path
        The written file.
    """
    text = json.dumps(to_json_value(obj), allow_nan=False, sort_keys=sort_keys, indent=indent)
    path = Path(path)
    atomic_write_text(path, text + "\n")
    logger.debug("wrote %s", path)
    return path


def read_json(path: str | os.PathLike) -> Any:
    """Read a JSON file (strict: ``NaN``/``Infinity`` literals are rejected).

    Parameters
    ----------
    path : path-like
        The file.

    Returns
    -------
    any
        The parsed document.
    """

    def reject(constant: str) -> Any:
        raise ValueError(f"{path}: non-standard JSON constant {constant}")

    with open(path, encoding="utf-8") as fh:
        return json.load(fh, parse_constant=reject)
