"""Shared test helpers: decode VTK XML DataArrays (ascii, or zlib base64, UInt64 headers)."""

from __future__ import annotations

import base64
import xml.etree.ElementTree as ET
import zlib

import numpy as np
import pytest

DTYPES = {
    "Float64": "<f8",
    "Float32": "<f4",
    "Int64": "<i8",
    "Int32": "<i4",
    "Int8": "i1",
    "UInt8": "u1",
    "UInt64": "<u8",
}


def decode_data_array(da: ET.Element, compressed: bool) -> np.ndarray:
    """Decode one DataArray independently of the writer (VTK XML file-format rules)."""
    dtype = np.dtype(DTYPES[da.get("type")])
    text = (da.text or "").strip()
    if da.get("format") == "ascii":
        values = np.array(text.split(), dtype=np.float64 if dtype.kind == "f" else np.int64)
        values = values.astype(dtype)
    else:
        assert compressed
        n_blocks = int(np.frombuffer(base64.b64decode(text[:12])[:8], "<u8")[0])
        n_header = 8 * (3 + n_blocks)
        n_chars = 4 * ((n_header + 2) // 3)
        header = np.frombuffer(base64.b64decode(text[:n_chars]), "<u8")
        data = base64.b64decode(text[n_chars:])
        raw, pos = b"", 0
        for size in header[3:]:
            raw += zlib.decompress(data[pos : pos + int(size)])
            pos += int(size)
        assert len(raw) == (n_blocks - 1) * header[1] + header[2]
        values = np.frombuffer(raw, dtype)
    ncomp = int(da.get("NumberOfComponents", "1"))
    return values.reshape(-1, ncomp) if ncomp > 1 else values


def parse_vtk(path) -> tuple[ET.Element, dict[str, np.ndarray]]:
    """Return the root element and every DataArray as ``"<parent tag>/<Name>"`` → array."""
    root = ET.parse(path).getroot()
    compressed = root.get("compressor") == "vtkZLibDataCompressor"
    arrays = {}
    for parent in root.iter():
        for da in parent.findall("DataArray"):
            arrays[f"{parent.tag}/{da.get('Name')}"] = decode_data_array(da, compressed)
    return root, arrays


@pytest.fixture
def vtk_parser():
    """The :func:`parse_vtk` helper."""
    return parse_vtk


@pytest.fixture(autouse=True)
def _signal_handlers_restored():
    """Every test leaves the SIGINT and SIGTERM handlers as it found them: a handler left
    installed (a deferred-interrupt handler of an in-process run) made later signal tests
    depend on the order of the suite (CI, 2026-12-22)."""
    import signal

    before = (signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM))
    yield
    if before[0] is not None and signal.getsignal(signal.SIGINT) is not before[0]:
        signal.signal(signal.SIGINT, before[0])
    if before[1] is not None and signal.getsignal(signal.SIGTERM) is not before[1]:
        signal.signal(signal.SIGTERM, before[1])
