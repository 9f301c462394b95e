"""The bytes of a checkpoint file: composed in memory, sealed with a trailer, verified on reading.

A checkpoint file is the image of an HDF5 file composed in memory (HDF5's ``core`` driver, so the
library never writes to the disk and a full disk cannot fail inside it) followed by a trailer::

    \\nAAJET-SHA256 <SHA-256 of the HDF5 bytes, 64 hex digits> <their count, 16 digits>\\n

HDF5 ignores bytes after the end of its data, so the file stays an ordinary HDF5 file for other
tools. On reading, the whole file is read and the trailer checked before the HDF5 library sees a
byte (:func:`open_verified`): any changed, missing or added byte is refused in the time it takes
to hash the file, and a damaged file can never make the library loop. A file without trailer
that is shorter than the size its HDF5 superblock records (a truncated one) is refused at once;
any other (written by an earlier aajet) is first opened and checked in a child process that is
stopped after :func:`legacy_parse_timeout` seconds.
"""

from __future__ import annotations

import contextlib
import hashlib
import io
import os
import subprocess
import sys
import uuid
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

import h5py

from aajet.io.hdf5_tree import write_tree


class CheckpointError(Exception):
    """A checkpoint that cannot be read, is incomplete or corrupt, or belongs to another run."""


#: Start of the trailer after the HDF5 bytes: ``\\nAAJET-SHA256 <64 hex> <16 digits>\\n``.
TRAILER_MAGIC = b"\nAAJET-SHA256 "
TRAILER_SIZE = len(TRAILER_MAGIC) + 64 + 1 + 16 + 1

#: The low-level write of checkpoint bytes (``os.write``; replaced by fault-injection tests).
_write = os.write


def trailer(body: bytes) -> bytes:
    digest = hashlib.sha256(body).hexdigest().encode("ascii")
    return TRAILER_MAGIC + digest + b" " + b"%016d" % len(body) + b"\n"


def verified_body(path: Path, data: bytes) -> bytes | None:
    """The HDF5 bytes of a checkpoint file whose trailer matches them; None without a trailer.

    Raises
    ------
    CheckpointError
        If the file has a trailer (or its remains) that does not match its content.
    """
    tail = data[-TRAILER_SIZE:]
    if not tail.startswith(TRAILER_MAGIC):
        if TRAILER_MAGIC in data[-4 * TRAILER_SIZE :]:
            raise CheckpointError(
                f"checkpoint {path} is unreadable or corrupt: its checksum trailer is damaged"
            )
        return None
    body = data[:-TRAILER_SIZE]
    try:
        size = int(tail[len(TRAILER_MAGIC) + 65 : -1])
    except ValueError:
        size = -1
    if size != len(body):
        raise CheckpointError(
            f"checkpoint {path} is unreadable or corrupt: {len(body)} bytes before its trailer, "
            f"{size} written (truncated or extended)"
        )
    if trailer(body) != tail:
        raise CheckpointError(
            f"checkpoint {path} is unreadable or corrupt: checksum mismatch of the whole file "
            "(SHA-256): bytes changed after it was written"
        )
    return body


#: HDF5 file signature, at offset 0 of the files aajet writes (no user block).
HDF5_SIGNATURE = b"\x89HDF\r\n\x1a\n"

#: Offset of the end-of-file address in the superblock, by superblock version (8-byte offsets).
_EOF_OFFSET = {0: 40, 1: 44, 2: 28, 3: 28}


def hdf5_end(data: bytes) -> int | None:
    """The file size an HDF5 file's superblock records (its end-of-file address), or None.

    Read from the fixed layout of the superblock at offset 0 (versions 0 to 3, 8-byte
    addresses, as h5py writes them), without the HDF5 library; None for anything else.
    """
    if len(data) < 64 or not data.startswith(HDF5_SIGNATURE):
        return None
    version = data[8]
    size_of_offsets = data[13] if version < 2 else data[9]
    if version not in _EOF_OFFSET or size_of_offsets != 8:
        return None
    start = _EOF_OFFSET[version]
    return int.from_bytes(data[start : start + 8], "little")


def legacy_parse_timeout(size: int) -> float:
    """Seconds allowed to a child process that opens and checks a checkpoint without trailer.

    10 s plus 1 s per 20 MB: far more than a sound file needs, a bound for a damaged one.
    """
    return 10.0 + size / 20e6


_LEGACY_CHECK = """
import sys
from aajet.io import checkpoint_file
from aajet.io.checkpoint import CheckpointError, CheckpointManager
checkpoint_file._PARSE_IN_PROCESS = True
path, verify, required = sys.argv[1], sys.argv[2] == "1", sys.argv[3:]
try:
    CheckpointManager._check_file(path, required, verify)
except CheckpointError as err:
    print(err)
    sys.exit(3)
"""

#: True in the child process that checks a file without trailer (it parses it itself).
_PARSE_IN_PROCESS = False

#: Files without trailer already checked in a child process: (path, size, mtime) → problem.
_LEGACY_CHECKED: dict[tuple[str, int, int], str | None] = {}


def _check_legacy(path: Path, required: Sequence[str], verify: bool) -> None:
    """Open and check a checkpoint without trailer in a child process with a time limit."""
    stat = path.stat()
    key = (str(path.resolve()), stat.st_size, stat.st_mtime_ns)
    if key not in _LEGACY_CHECKED:
        timeout = legacy_parse_timeout(stat.st_size)
        command = [sys.executable, "-c", _LEGACY_CHECK, str(path), "1" if verify else "0",
                   *required]  # fmt: skip
        try:
            done = subprocess.run(command, capture_output=True, text=True, timeout=timeout)
        except subprocess.TimeoutExpired:
            problem = (
                f"checkpoint {path} is unreadable or corrupt: not parsed within {timeout:.0f} s "
                "(damaged HDF5 metadata)"
            )
        else:
            if done.returncode == 0:
                problem = None
            elif done.returncode == 3:
                problem = done.stdout.strip() or f"checkpoint {path} is unreadable or corrupt"
            else:
                last = (done.stderr.strip().splitlines() or ["no message"])[-1]
                problem = f"checkpoint {path} is unreadable or corrupt: {last}"
        _LEGACY_CHECKED[key] = problem
    problem = _LEGACY_CHECKED[key]
    if problem is not None:
        raise CheckpointError(problem)


@contextlib.contextmanager
def open_verified(path: Path, required: Sequence[str], verify: bool) -> Iterator[h5py.File]:
    """The checkpoint file opened for reading after its bytes are verified (module docstring)."""
    try:
        data = path.read_bytes()
    except OSError as err:
        raise CheckpointError(f"checkpoint {path} cannot be read: {err.strerror}") from err
    body = verified_body(path, data)
    if body is None:
        end = hdf5_end(data)
        if end is not None and end > len(data):  # cut short: refused without parsing
            raise CheckpointError(
                f"checkpoint {path} is unreadable or corrupt: truncated ({len(data)} bytes; "
                f"its HDF5 superblock records {end})"
            )
        if not _PARSE_IN_PROCESS:
            _check_legacy(path, required, verify)
        source: Any = path
    else:
        source = io.BytesIO(body)
    try:
        f = h5py.File(source, "r")
    except Exception as err:  # h5py raises OSError, KeyError, ValueError, RuntimeError
        raise CheckpointError(f"checkpoint {path} is unreadable or corrupt: {err}") from err
    with f:
        yield f


def file_image(state: Mapping[str, Any], attrs: Mapping[str, Any]) -> bytes:
    """The bytes of an HDF5 checkpoint file of ``state``, composed in memory."""
    name = f"aajet-checkpoint-{uuid.uuid4().hex}.h5"
    with h5py.File(name, "w", driver="core", backing_store=False, track_order=True) as f:
        for key, value in attrs.items():
            f.attrs[key] = value
        write_tree(f.create_group("state", track_order=True), state)
        f.flush()
        f.attrs["complete"] = True  # last: a file without it was never finished
        f.flush()
        return bytes(f.id.get_file_image())


def write_all(fd: int, data: bytes) -> None:
    view = memoryview(data)
    while view:
        written = _write(fd, view)
        view = view[written:]
