"""A nested state (dicts of arrays, scalars, strings) stored in an HDF5 group, bit for bit.

Every node carries an ``aajet_kind`` attribute naming the Python/NumPy type it came from, so that
:func:`read_tree` returns exactly what :func:`write_tree` was given: the same types, dtypes
(byte order included), shapes and bits (NaN payloads too). Every dataset carries the CRC-32
(:func:`zlib.crc32`) of its stored bytes in ``aajet_crc32``; :func:`read_tree` checks it.

Kinds
-----
dict, list, tuple           group; list/tuple members are named "0", "1", ...
ndarray                     dataset of the same dtype (bool, int, uint, float, complex, bytes "S")
ndarray_str                 unicode ("U") array as variable-length UTF-8, dtype in ``aajet_dtype``
npscalar                    NumPy scalar (np.float32(1), np.int8(3), ...) as a 0-d dataset
bool, int, float, complex   Python scalar as a 0-d dataset (bool, int64, float64, complex128)
bigint                      Python int beyond int64 (e.g. a PCG64 RNG state) as decimal text
str, npstr                  Python / NumPy string as variable-length UTF-8 (bytes if it has NUL)
bytes, npbytes              raw bytes as a uint8 dataset
none                        None as an empty (null-dataspace) dataset
"""

from __future__ import annotations

import zlib
from collections.abc import Mapping
from typing import Any

import h5py
import numpy as np

KIND = "aajet_kind"
CRC = "aajet_crc32"
DTYPE = "aajet_dtype"
_NUMERIC_KINDS = "biufc"
_INT64 = np.iinfo(np.int64)
_TEXT = h5py.string_dtype("utf-8")


def _payload(raw: Any) -> bytes:
    """Bytes of a stored value, the same whether taken before writing or after reading."""
    if isinstance(raw, h5py.Empty):
        return b""
    if isinstance(raw, str):
        return raw.encode("utf-8")
    if isinstance(raw, bytes):
        return raw
    a = np.asarray(raw)
    if a.dtype == object:  # variable-length strings: length-prefixed UTF-8 items
        parts = [x.encode("utf-8") if isinstance(x, str) else bytes(x) for x in a.ravel()]
        return b"".join(len(p).to_bytes(8, "little") + p for p in parts)
    return np.ascontiguousarray(a).tobytes()


def _crc32(raw: Any) -> int:
    return zlib.crc32(_payload(raw)) & 0xFFFFFFFF


def _check_name(key: Any, where: str) -> str:
    if not isinstance(key, str) or not key or "/" in key or key == ".":
        raise TypeError(f"{where}: key {key!r} must be a non-empty str without '/'")
    return key


def _encode_array(a: np.ndarray, where: str) -> tuple[Any, str, dict]:
    if a.dtype.kind in _NUMERIC_KINDS or a.dtype.kind == "S":
        if a.dtype.fields is not None:
            raise TypeError(f"{where}: structured dtype {a.dtype} is not supported")
        return a, "ndarray", {}
    if a.dtype.kind == "U":
        items = a.ravel().tolist()
        if any("\x00" in s for s in items):
            raise ValueError(f"{where}: unicode array items must not contain NUL")
        data = np.array(items, dtype=object).reshape(a.shape)
        return data, "ndarray_str", {DTYPE: a.dtype.str}
    raise TypeError(f"{where}: array dtype {a.dtype} is not supported in a checkpoint")


def _encode_text(text: str, kind: str) -> tuple[Any, str, dict]:
    if "\x00" in text:  # variable-length HDF5 strings end at NUL: store the bytes instead
        return np.frombuffer(text.encode("utf-8"), np.uint8), kind, {"aajet_nul": True}
    return text, kind, {}


def _encode(value: Any, where: str) -> tuple[Any, str, dict]:
    """Return (data to store, kind, extra attributes) of a leaf value."""
    if isinstance(value, np.ndarray):
        return _encode_array(value, where)
    if isinstance(value, np.str_):
        return _encode_text(str(value), "npstr")
    if isinstance(value, np.bytes_):
        return np.frombuffer(bytes(value), np.uint8), "npbytes", {}
    if isinstance(value, np.generic):
        if value.dtype.kind not in _NUMERIC_KINDS:
            raise TypeError(f"{where}: NumPy scalar of dtype {value.dtype} is not supported")
        return np.asarray(value), "npscalar", {}
    if value is None:
        return h5py.Empty("i1"), "none", {}
    if isinstance(value, bool):
        return np.bool_(value), "bool", {}
    if isinstance(value, int):
        if _INT64.min <= value <= _INT64.max:
            return np.int64(value), "int", {}
        return str(value), "bigint", {}
    if isinstance(value, float):
        return np.float64(value), "float", {}
    if isinstance(value, complex):
        return np.complex128(value), "complex", {}
    if isinstance(value, str):
        return _encode_text(value, "str")
    if isinstance(value, bytes):
        return np.frombuffer(value, np.uint8), "bytes", {}
    raise TypeError(f"{where}: {type(value).__name__} cannot be stored in a checkpoint")


def write_tree(group: h5py.Group, state: Mapping[str, Any], where: str = "state") -> None:
    """Store a nested mapping in ``group``.

    Parameters
    ----------
    group : h5py.Group
        Empty group to fill (created with ``track_order=True`` to keep key order).
    state : mapping str → value
        Values: mappings, lists, tuples, NumPy arrays and scalars, Python scalars, str, bytes,
        None (see the module docstring).
    where : str
        Name of ``state`` for error messages.

    Raises
    ------
    TypeError, ValueError
        For a value that cannot be stored exactly, naming its key path.
    """
    group.attrs[KIND] = "dict"
    _write_members(group, state.items(), where)


def _write_members(group: h5py.Group, items, where: str) -> None:
    for key, value in items:
        name = _check_name(key, where)
        path = f"{where}/{name}"
        if isinstance(value, Mapping):
            sub = group.create_group(name, track_order=True)
            sub.attrs[KIND] = "dict"
            _write_members(sub, value.items(), path)
        elif isinstance(value, (list, tuple)):
            sub = group.create_group(name, track_order=True)
            sub.attrs[KIND] = "list" if isinstance(value, list) else "tuple"
            _write_members(sub, ((str(i), v) for i, v in enumerate(value)), path)
        else:
            data, kind, extra = _encode(value, path)
            text = isinstance(data, str) or (isinstance(data, np.ndarray) and data.dtype == object)
            ds = group.create_dataset(name, data=data, dtype=_TEXT if text else None)
            ds.attrs[KIND] = kind
            ds.attrs[CRC] = np.uint32(_crc32(data))
            for attr, attr_value in extra.items():
                ds.attrs[attr] = attr_value


def _decode_text(raw: Any, ds: h5py.Dataset) -> str:
    if ds.attrs.get("aajet_nul", False):
        return np.asarray(raw, np.uint8).tobytes().decode("utf-8")
    return raw.decode("utf-8") if isinstance(raw, bytes) else str(raw)


def _decode(ds: h5py.Dataset, where: str, verify: bool) -> Any:
    kind = ds.attrs.get(KIND)
    if ds.shape is None:
        raw: Any = h5py.Empty(ds.dtype)
    else:
        raw = ds[...]
        if kind in ("str", "npstr", "bigint") and not ds.attrs.get("aajet_nul", False):
            raw = raw.item()  # 0-d object array → the bytes of the string
    if verify:
        if CRC not in ds.attrs:
            raise ValueError(f"{where}: no checksum")
        if _crc32(raw) != int(ds.attrs[CRC]):
            raise ValueError(f"{where}: checksum mismatch (stored data is corrupt)")
    if kind == "ndarray":
        return raw
    if kind == "ndarray_str":
        items = [x.decode("utf-8") for x in raw.ravel().tolist()]
        return np.array(items, dtype=np.dtype(ds.attrs[DTYPE])).reshape(raw.shape)
    if kind == "npscalar":
        return raw[()]
    if kind in ("bool", "int", "float", "complex"):
        return {"bool": bool, "int": int, "float": float, "complex": complex}[kind](raw[()])
    if kind == "bigint":
        return int(raw.decode("ascii") if isinstance(raw, bytes) else raw)
    if kind == "str":
        return _decode_text(raw, ds)
    if kind == "npstr":
        return np.str_(_decode_text(raw, ds))
    if kind == "bytes":
        return raw.tobytes()
    if kind == "npbytes":
        return np.bytes_(raw.tobytes())
    if kind == "none":
        return None
    raise ValueError(f"{where}: unknown stored kind {kind!r}")


def read_tree(group: h5py.Group, where: str = "state", verify: bool = True) -> Any:
    """Return the value stored by :func:`write_tree` in ``group``.

    Parameters
    ----------
    group : h5py.Group
        The group.
    where : str
        Its name, for error messages.
    verify : bool
        Check every dataset's CRC-32 against its stored bytes.

    Returns
    -------
    dict
        The nested state, identical to the one written.

    Raises
    ------
    ValueError
        For a missing or unknown kind, or (``verify``) a missing or wrong checksum.
    """
    kind = group.attrs.get(KIND)
    if kind not in ("dict", "list", "tuple"):
        raise ValueError(f"{where}: group kind {kind!r}, expected dict, list or tuple")
    members = {}
    for name, node in group.items():
        path = f"{where}/{name}"
        if isinstance(node, h5py.Group):
            members[name] = read_tree(node, path, verify)
        else:
            members[name] = _decode(node, path, verify)
    if kind == "dict":
        return members
    if sorted(members, key=int) != [str(i) for i in range(len(members))]:
        raise ValueError(f"{where}: {kind} members are not numbered 0..{len(members) - 1}")
    values = [members[str(i)] for i in range(len(members))]
    return values if kind == "list" else tuple(values)
