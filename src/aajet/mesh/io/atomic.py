"""Atomic file writes: write a temporary file in the target folder, then ``os.replace`` it.

A reader (ParaView, OpenFOAM, a restarted run) therefore never sees a half-written file, and an
interrupted write leaves the previous version in place. A write that fails (disk full, no
permission) removes its temporary file and raises :class:`OutputWriteError`, which names the
file and the cause in words.
"""

from __future__ import annotations

import contextlib
import errno
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import IO


class OutputWriteError(OSError):
    """An output file could not be written; the message names the file and why.

    An :class:`OSError` (``errno``, ``strerror`` and ``filename`` as the original error), so
    callers that handle I/O errors keep working.
    """

    def __str__(self) -> str:
        cause = self.strerror or "write failed"
        if self.errno in (errno.ENOSPC, errno.EDQUOT):
            cause += " (the disk is full or nearly full: free space, then run again or resume)"
        return f"cannot write {self.filename}: {cause}"


def output_write_error(path: str | os.PathLike, exc: OSError) -> OutputWriteError:
    """The :class:`OutputWriteError` of a failed write of ``path``."""
    if isinstance(exc, OutputWriteError):
        return exc
    return OutputWriteError(exc.errno or errno.EIO, exc.strerror or str(exc), os.fspath(path))


@contextlib.contextmanager
def atomic_open(path: str | os.PathLike, mode: str = "w", encoding: str = "utf-8") -> Iterator[IO]:
    """Open a temporary file beside ``path``; on success it replaces ``path`` atomically.

    Parameters
    ----------
    path : path-like
        Final file name; its folder is created if needed.
    mode : {"w", "wb"}
        Text or binary mode.
    encoding : str
        Text encoding (text mode only).

    Yields
    ------
    file object
        Write to it; if the block raises, the temporary file is removed and ``path`` is untouched.
    """
    if mode not in ("w", "wb"):
        raise ValueError(f"atomic_open: mode must be 'w' or 'wb', got {mode!r}")
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    except OSError as exc:
        raise output_write_error(path, exc) from exc
    try:
        kwargs = {"encoding": encoding, "newline": "\n"} if mode == "w" else {}
        with os.fdopen(fd, mode, **kwargs) as fh:
            yield fh
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except OSError as exc:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise output_write_error(path, exc) from exc
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def atomic_write_text(path: str | os.PathLike, text: str) -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    with atomic_open(path, "w") as fh:
        fh.write(text)
