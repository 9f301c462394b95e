"""HDF5 checkpoints of the full run state: versioned, checksummed, written atomically.

File ``checkpoint_<step:09d>.h5``::

    /                 attributes: format_version, time [s], step, aajet_version, case_name,
                      fingerprint, written_utc, and ``complete`` = True, set last
    /state            the state, stored exactly (:mod:`aajet.io.hdf5_tree`: every dataset with
                      its CRC-32)

Writing: the file is composed in memory (HDF5's ``core`` driver, nothing touches the disk),
followed by a 96-byte trailer holding the SHA-256 of its bytes and their count
(:mod:`aajet.io.checkpoint_file`). Those bytes go to a hidden temporary file in the checkpoint
folder with plain writes, which is ``fsync``-ed, renamed over the final name (``os.replace``,
atomic) and the folder ``fsync``-ed; so a crash or kill at any moment leaves either the
previous set of checkpoints or the new one, never a partial file under a checkpoint name, and a
full disk ends the write with :class:`CheckpointWriteError` (naming the file; the temporary
file removed, the earlier checkpoints kept) rather than inside the HDF5 library. Then the
oldest files beyond ``keep_last`` are deleted.

Reading back: a file is read whole and its trailer checked before the HDF5 library sees it, so
any changed, missing or added byte (a truncation, a flipped bit in the data or in the HDF5
metadata) is refused in the time it takes to hash the file, and a damaged file can never make
the HDF5 library loop. A file without the trailer (written by an earlier aajet) is first opened
and checked in a child process that is stopped after
:func:`~aajet.io.checkpoint_file.legacy_parse_timeout` seconds.
Then the ``complete`` marker, the header and every dataset's CRC-32 are checked.
:meth:`CheckpointManager.latest_valid` takes the newest file that passes and falls back to
older ones with a warning; :func:`validate_compatible` refuses a checkpoint of another case or
format version.
"""

from __future__ import annotations

import contextlib
import dataclasses
import datetime
import errno
import hashlib
import logging
import os
import re
import shutil
import tempfile
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import h5py

from aajet import __version__
from aajet.io.checkpoint_file import (
    CheckpointError,
    file_image,
    open_verified,
    trailer,
    write_all,
)
from aajet.io.hdf5_tree import read_tree
from aajet.mesh.io.atomic import OutputWriteError

logger = logging.getLogger(__name__)

#: Free space kept on the disk beyond a checkpoint's size before it is written [bytes].
FREE_SPACE_MARGIN = 16_000_000

FORMAT_VERSION = 1
"""Version of the checkpoint layout; raise it when the stored state changes meaning."""

_FILE = re.compile(r"checkpoint_(\d{9})\.h5")


class CheckpointWriteError(OutputWriteError):
    """A checkpoint could not be written (disk full, no permission); the earlier ones are kept."""

    def __str__(self) -> str:
        return f"checkpoint not written: {super().__str__()}; the earlier checkpoints are kept"


@dataclasses.dataclass(frozen=True)
class CheckpointHeader:
    """What a checkpoint file says about itself (its root attributes).

    Attributes
    ----------
    path : Path
        The file.
    format_version : int
        Checkpoint layout version of the writer.
    time : float
        Simulated time of the state [s].
    step : int
        Time-step number of the state.
    aajet_version : str
        Version of aajet that wrote it.
    case_name : str or None
        Case name given at writing.
    fingerprint : str or None
        Case fingerprint given at writing (see :func:`case_fingerprint`).
    """

    path: Path
    format_version: int
    time: float
    step: int
    aajet_version: str
    case_name: str | None
    fingerprint: str | None


def case_fingerprint(*parts: str) -> str:
    """Return a short hash (16 hex digits of SHA-256) identifying a case.

    Parameters
    ----------
    *parts : str
        Texts that define the case, e.g. the resolved TOML of the keys that may not change on
        a resume (the caller chooses: an end time may change, the mesh may not).
    """
    digest = hashlib.sha256()
    for part in parts:
        digest.update(part.encode("utf-8"))
        digest.update(b"\x00")
    return digest.hexdigest()[:16]


def _fsync_path(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _fsync_directory(path: Path) -> None:
    with contextlib.suppress(OSError):  # not possible on every platform (Windows)
        _fsync_path(path)


def _header(path: Path, attrs: Mapping[str, Any]) -> CheckpointHeader:
    def text(key: str) -> str | None:
        value = attrs.get(key)
        return None if value is None else str(value)

    return CheckpointHeader(
        path=path,
        format_version=int(attrs["format_version"]),
        time=float(attrs["time"]),
        step=int(attrs["step"]),
        aajet_version=str(attrs.get("aajet_version", "unknown")),
        case_name=text("case_name"),
        fingerprint=text("fingerprint"),
    )


class CheckpointManager:
    """Write, prune, find and read the checkpoints of one run folder.

    Parameters
    ----------
    directory : path-like
        Checkpoint folder (created). One manager writes to a folder at a time; stale temporary
        files of an interrupted write there are removed at construction.
    keep_last : int
        Number of newest checkpoints kept; older ones are deleted after each write (>= 1).
    required : sequence of str
        Top-level state keys that a valid checkpoint must contain (e.g. ``("gas", "particles",
        "clock")``).
    verify_checksums : bool
        Check every dataset's CRC-32 when validating and reading.
    """

    def __init__(
        self,
        directory: str | os.PathLike,
        keep_last: int = 3,
        required: Sequence[str] = (),
        verify_checksums: bool = True,
    ) -> None:
        if keep_last < 1:
            raise ValueError(f"keep_last must be >= 1, got {keep_last}")
        self.directory = Path(directory)
        self.keep_last = int(keep_last)
        self.required = tuple(required)
        self.verify_checksums = verify_checksums
        self.directory.mkdir(parents=True, exist_ok=True)
        for tmp in self.directory.glob(".checkpoint_*.tmp"):
            logger.info("removing %s, left by an interrupted checkpoint write", tmp)
            tmp.unlink(missing_ok=True)

    def path_for(self, step: int) -> Path:
        """Return the file name of the checkpoint of time step ``step``."""
        return self.directory / f"checkpoint_{int(step):09d}.h5"

    def files(self) -> list[Path]:
        """Return the checkpoint files present, oldest (lowest step) first, valid or not."""
        found = [p for p in self.directory.iterdir() if _FILE.fullmatch(p.name)]
        return sorted(found, key=lambda p: int(_FILE.fullmatch(p.name).group(1)))

    def write(
        self,
        state: Mapping[str, Any],
        time: float,
        step: int,
        *,
        case_name: str | None = None,
        fingerprint: str | None = None,
    ) -> Path:
        """Write a checkpoint atomically, then prune old ones.

        Parameters
        ----------
        state : mapping str → value
            The full state (nested mappings of arrays, scalars, strings; see
            :mod:`aajet.io.hdf5_tree`), stored exactly.
        time : float
            Simulated time [s].
        step : int
            Time-step number; names the file. Files of a later step (left by an abandoned run
            that this one resumed before) are deleted.
        case_name, fingerprint : str, optional
            Recorded in the header for :func:`validate_compatible`; by default taken from
            ``state["case_name"]`` and ``state["fingerprint"]`` when those are strings.

        Returns
        -------
        Path
            The checkpoint file.
        """
        if not isinstance(state, Mapping):
            raise TypeError(f"checkpoint state must be a mapping, got {type(state).__name__}")
        if int(step) < 0:
            raise ValueError(f"checkpoint step must be >= 0, got {step}")
        final = self.path_for(step)
        case_name = case_name if case_name is not None else _str_or_none(state.get("case_name"))
        fingerprint = (
            fingerprint if fingerprint is not None else _str_or_none(state.get("fingerprint"))
        )
        attrs: dict[str, Any] = {
            "format_version": FORMAT_VERSION,
            "time": float(time),
            "step": int(step),
            "aajet_version": __version__,
            "written_utc": datetime.datetime.now(datetime.UTC).isoformat(),
        }
        if case_name is not None:
            attrs["case_name"] = case_name
        if fingerprint is not None:
            attrs["fingerprint"] = fingerprint
        body = file_image(state, attrs)
        data = body + trailer(body)
        self._write_bytes(final, data)
        logger.info("wrote checkpoint %s (t = %r s, step %d)", final, float(time), int(step))
        self._prune(int(step))
        return final

    def _write_bytes(self, final: Path, data: bytes) -> None:
        """Write ``data`` to ``final`` atomically (temporary file, fsync, rename).

        Raises
        ------
        CheckpointWriteError
            If the disk lacks the space (checked first) or a write fails; the temporary file
            is removed and ``final`` untouched.
        """
        try:
            free = shutil.disk_usage(self.directory).free
        except OSError:
            free = None
        if free is not None and free < len(data) + FREE_SPACE_MARGIN:
            raise CheckpointWriteError(
                errno.ENOSPC,
                f"too little free space ({free / 1e6:.1f} MB free, less than the checkpoint's "
                f"{len(data) / 1e6:.1f} MB plus the {FREE_SPACE_MARGIN / 1e6:.0f} MB kept free "
                "for log.txt, the summary and the other outputs)",
                str(final),
            )
        tmp: Path | None = None
        try:
            fd, tmp_name = tempfile.mkstemp(
                prefix=f".{final.name}.", suffix=".tmp", dir=self.directory
            )
            tmp = Path(tmp_name)
            try:
                write_all(fd, data)
                os.fsync(fd)
            finally:
                os.close(fd)
            os.replace(tmp, final)
            tmp = None
            _fsync_directory(self.directory)
        except OSError as err:
            raise CheckpointWriteError(
                err.errno or errno.EIO, err.strerror or str(err), str(final)
            ) from err
        finally:
            if tmp is not None:
                tmp.unlink(missing_ok=True)

    def _prune(self, step: int) -> None:
        files = self.files()
        newer = [p for p in files if int(_FILE.fullmatch(p.name).group(1)) > step]
        for path in newer:
            logger.info("removing %s: later than the checkpoint just written", path)
            path.unlink(missing_ok=True)
        files = [p for p in files if p not in newer]
        for path in files[: -self.keep_last]:
            logger.debug("removing old checkpoint %s (keep_last = %d)", path, self.keep_last)
            path.unlink(missing_ok=True)
        if newer or len(files) > self.keep_last:
            _fsync_directory(self.directory)

    def validate(self, path: str | os.PathLike) -> CheckpointHeader:
        """Check that a file is a complete, uncorrupted checkpoint and return its header.

        The format version is read, not compared: see :func:`validate_compatible`.

        Raises
        ------
        CheckpointError
            If it cannot be opened, lacks the ``complete`` marker or the header, misses the
            state or a required key, or a checksum does not match.
        """
        return self._check_file(path, self.required, self.verify_checksums)

    @staticmethod
    def _check_file(
        path: str | os.PathLike, required: Sequence[str], verify: bool
    ) -> CheckpointHeader:
        path = Path(path)
        try:
            with open_verified(path, required, verify) as f:
                header = CheckpointManager._check_header(path, f, required)
                read_tree(f["state"], verify=verify)
        except CheckpointError:
            raise
        except Exception as err:  # h5py raises OSError, KeyError, ValueError, RuntimeError
            raise CheckpointError(f"checkpoint {path} is unreadable or corrupt: {err}") from err
        return header

    def _check_open(self, path: Path, f: h5py.File) -> CheckpointHeader:
        return self._check_header(path, f, self.required)

    @staticmethod
    def _check_header(path: Path, f: h5py.File, required: Sequence[str]) -> CheckpointHeader:
        if not bool(f.attrs.get("complete", False)):
            raise CheckpointError(f"checkpoint {path} is incomplete (no 'complete' marker)")
        if "format_version" not in f.attrs:
            raise CheckpointError(f"checkpoint {path} has no format version")
        header = _header(path, f.attrs)
        if "state" not in f or not isinstance(f["state"], h5py.Group):
            raise CheckpointError(f"checkpoint {path} has no /state group")
        missing = [key for key in required if key not in f["state"]]
        if missing:
            raise CheckpointError(f"checkpoint {path} lacks required state {missing}")
        return header

    def latest_valid(self) -> Path | None:
        """Return the newest valid checkpoint, or None if there is none.

        An invalid newer file (truncated, incomplete, corrupt) is skipped with a WARNING.
        """
        files = self.files()
        for path in reversed(files):
            try:
                self.validate(path)
            except CheckpointError as err:
                logger.warning("%s; falling back to the previous checkpoint", err)
                continue
            return path
        if files:
            logger.warning("no valid checkpoint among %d files in %s", len(files), self.directory)
        return None

    def read_header(self, path: str | os.PathLike) -> CheckpointHeader:
        """Return the header of a checkpoint without reading its state."""
        path = Path(path)
        try:
            with open_verified(path, self.required, self.verify_checksums) as f:
                return self._check_open(path, f)
        except CheckpointError:
            raise
        except Exception as err:
            raise CheckpointError(f"checkpoint {path} is unreadable or corrupt: {err}") from err

    def read(self, path: str | os.PathLike) -> dict[str, Any]:
        """Return the state stored in a checkpoint, exactly as it was written.

        Raises
        ------
        CheckpointError
            As :meth:`validate`.
        """
        path = Path(path)
        try:
            with open_verified(path, self.required, self.verify_checksums) as f:
                self._check_open(path, f)
                state = read_tree(f["state"], verify=self.verify_checksums)
        except CheckpointError:
            raise
        except Exception as err:
            raise CheckpointError(f"checkpoint {path} is unreadable or corrupt: {err}") from err
        logger.info("read checkpoint %s", path)
        return state


def _str_or_none(value: Any) -> str | None:
    return value if isinstance(value, str) else None


def validate_compatible(
    state: CheckpointHeader | Mapping[str, Any],
    expected_fingerprint: str,
    format_version: int = FORMAT_VERSION,
    *,
    case_name: str | None = None,
) -> None:
    """Refuse to resume from a checkpoint of another case or checkpoint format.

    Parameters
    ----------
    state : CheckpointHeader or mapping
        The header of the checkpoint (:meth:`CheckpointManager.read_header`), or a state
        mapping with keys ``format_version``, ``fingerprint`` and optionally ``case_name``
        and ``path``.
    expected_fingerprint : str
        Fingerprint of this run's case.
    format_version : int
        Checkpoint format version this code reads.
    case_name : str, optional
        This run's case name, for the message.

    Raises
    ------
    CheckpointError
        Naming both values, if the format version or the fingerprint differ.
    """
    if isinstance(state, CheckpointHeader):
        found = dataclasses.asdict(state)
    else:
        found = dict(state)
    where = found.get("path") or "(in memory)"
    version = found.get("format_version")
    if version is None or int(version) != int(format_version):
        raise CheckpointError(
            f"checkpoint {where}: format version {format_version} expected, file has {version}; "
            f"it was written by aajet {found.get('aajet_version', 'unknown')}. Resume it with "
            "that version, or start a new run with a different --out"
        )
    fingerprint = found.get("fingerprint")
    if fingerprint != expected_fingerprint:
        raise CheckpointError(
            f"checkpoint {where} was written for case {found.get('case_name')!r} "
            f"(fingerprint {fingerprint}), this run is case {case_name!r} "
            f"(fingerprint {expected_fingerprint}); use a different --out or remove the "
            "checkpoints"
        )
