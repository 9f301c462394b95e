"""Time series of VTK files with a ParaView ``.pvd`` index that is valid at every moment.

Layout under the run folder ``directory``::

    <basename>.pvd                      the index (ParaView opens this)
    <basename>/<basename>_000012.vtu    output number 12 (``.vtp`` for particles)

Each :meth:`write` first writes the data file atomically, then rewrites the ``.pvd`` atomically
(:mod:`aajet.mesh.io.atomic`). A crash at any moment therefore leaves a ``.pvd`` that lists only
complete files: at worst the newest data file exists but is not listed yet. After a restart at
time t, a writer opened with ``restart_time=t`` keeps the index entries with time ≤ t, removes the
data files of the dropped entries, and continues the numbering after the last kept one.
"""

from __future__ import annotations

import logging
import os
import re
import xml.etree.ElementTree as ET
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from aajet.io.particles_vtk import write_particles_vtp
from aajet.mesh.core import Mesh
from aajet.mesh.io import write_pvd, write_vtu

logger = logging.getLogger(__name__)

_DIGITS = 6
#: Decimal places [s] of the times in the index: 1 ps, far below any output interval, so that
#: 8,000 steps of 50 ns read 0.0004, not 0.0003999999999999248.
TIME_DECIMALS = 12


def _clean(time: float) -> float:
    """``time`` [s] rounded to :data:`TIME_DECIMALS` places (no accumulated round-off)."""
    return round(float(time), TIME_DECIMALS)


def read_pvd(path: str | os.PathLike) -> list[tuple[float, str]]:
    """Read the (time [s], file) entries of a ParaView collection (``.pvd``).

    Parameters
    ----------
    path : path-like
        The ``.pvd`` file.

    Returns
    -------
    list of (float, str)
        Times and file names (relative to the ``.pvd`` folder, POSIX separators), in file order.
    """
    root = ET.parse(path).getroot()
    return [(float(ds.get("timestep")), ds.get("file")) for ds in root.iter("DataSet")]


class _SeriesWriter:
    """Numbered data files plus a ``.pvd`` index; subclasses write one data file."""

    extension = ""

    def __init__(
        self,
        directory: str | os.PathLike,
        basename: str,
        restart_time: float | None = None,
        encoding: str = "zlib",
    ) -> None:
        if not re.fullmatch(r"[A-Za-z0-9_.-]+", basename):
            raise ValueError(f"series basename {basename!r}: use letters, digits, '_', '-', '.'")
        self.directory = Path(directory)
        self.basename = basename
        self.encoding = encoding
        self.pvd_path = self.directory / f"{basename}.pvd"
        self.data_dir = self.directory / basename
        self._entries: list[tuple[float, str]] = []
        self._next_index = 0
        if restart_time is not None:
            self._reopen(_clean(restart_time))
        elif self.pvd_path.exists():
            logger.warning("%s exists; a new series replaces it at the first write", self.pvd_path)

    @property
    def entries(self) -> list[tuple[float, str]]:
        """The (time [s], file relative to the ``.pvd`` folder) entries listed in the index."""
        return list(self._entries)

    def file_name(self, index: int) -> str:
        """Return the data file of output number ``index``, relative to the ``.pvd`` folder."""
        return f"{self.basename}/{self.basename}_{index:0{_DIGITS}d}{self.extension}"

    def _index_of(self, name: str) -> int | None:
        pattern = rf"{re.escape(self.basename)}/{re.escape(self.basename)}_(\d+)"
        match = re.fullmatch(pattern + re.escape(self.extension), name)
        return int(match.group(1)) if match else None

    def _reopen(self, restart_time: float) -> None:
        if not self.pvd_path.exists():
            logger.info("%s: no index to resume from; starting a new series", self.pvd_path)
            return
        entries = read_pvd(self.pvd_path)
        self._entries = [(_clean(t), f) for t, f in entries if _clean(t) <= restart_time]
        indices = [i for i in (self._index_of(f) for _, f in self._entries) if i is not None]
        self._next_index = max(indices) + 1 if indices else 0
        write_pvd(self.pvd_path, self._entries)
        self._remove_unlisted_files()
        logger.info(
            "%s: resumed at t = %r s with %d of %d entries",
            self.pvd_path,
            restart_time,
            len(self._entries),
            len(entries),
        )

    def _remove_unlisted_files(self) -> None:
        """Remove our numbered files from index ``_next_index`` on, and stale temporaries.

        These are the files of the dropped entries, a data file whose index entry a crash
        prevented, and temporaries of interrupted atomic writes (``.<name>.*.tmp``).
        """
        if not self.data_dir.is_dir():
            return
        for path in self.data_dir.iterdir():
            index = self._index_of(f"{self.basename}/{path.name}")
            stale_tmp = path.name.startswith(f".{self.basename}_") and path.name.endswith(".tmp")
            if stale_tmp or (index is not None and index >= self._next_index):
                logger.debug("removing %s (not in the resumed index)", path)
                path.unlink(missing_ok=True)

    def _claim(self, time: float) -> tuple[int, str]:
        """Return (index, name) for an output at ``time``; an equal time reuses the last one."""
        time = _clean(time)
        if self._entries:
            last_time, last_name = self._entries[-1]
            if time < last_time:
                raise ValueError(
                    f"{self.pvd_path}: output time {time!r} s is before the last one "
                    f"({last_time!r} s); series times must not decrease"
                )
            index = self._index_of(last_name)
            if time == last_time and index is not None:
                return index, last_name
        return self._next_index, self.file_name(self._next_index)

    def _commit(self, time: float, index: int, name: str) -> Path:
        time = _clean(time)
        if self._entries and self._entries[-1][0] == time:
            self._entries.pop()  # the same output time written again replaces the entry
        self._entries.append((time, name))
        self._next_index = max(self._next_index, index + 1)
        write_pvd(self.pvd_path, self._entries)  # after the data file: lists complete files only
        logger.debug("%s: %d entries, newest t = %r s", self.pvd_path, len(self._entries), time)
        return self.directory / name


class FieldSeriesWriter(_SeriesWriter):
    """Gas fields on the mesh as a ``.vtu`` series with a ``.pvd`` index.

    Parameters
    ----------
    directory : path-like
        Run folder: the index is ``directory/<basename>.pvd``, the files
        ``directory/<basename>/<basename>_NNNNNN.vtu``.
    basename : str
        Series name, default ``"fields"``.
    restart_time : float, optional
        Resume an existing series after a restart at this time [s]: index entries with a later
        time are dropped and their files removed. ``None`` starts a new series (an existing
        index is overwritten at the first :meth:`write`).
    encoding : {"zlib", "ascii"}
        As in :func:`aajet.mesh.io.write_vtu`.
    """

    extension = ".vtu"

    def __init__(
        self,
        directory: str | os.PathLike,
        basename: str = "fields",
        restart_time: float | None = None,
        encoding: str = "zlib",
    ) -> None:
        super().__init__(directory, basename, restart_time, encoding)

    def write(
        self,
        time: float,
        mesh: Mesh,
        cell_data: Mapping[str, np.ndarray] | None = None,
        point_data: Mapping[str, np.ndarray] | None = None,
    ) -> Path:
        """Write the fields at ``time`` [s] and add them to the index.

        Parameters
        ----------
        time : float
            Simulated time [s]; not before the last written time (equal replaces it).
        mesh : Mesh
            The mesh.
        cell_data, point_data : mapping name → array, optional
            As in :func:`aajet.mesh.io.write_vtu`.

        Returns
        -------
        Path
            The data file written.
        """
        time = float(time)
        index, name = self._claim(time)
        write_vtu(mesh, self.directory / name, cell_data, point_data, encoding=self.encoding)
        return self._commit(time, index, name)


class ParticleSeriesWriter(_SeriesWriter):
    """Particles as a ``.vtp`` series with a ``.pvd`` index.

    Parameters
    ----------
    directory : path-like
        Run folder: the index is ``directory/<basename>.pvd``, the files
        ``directory/<basename>/<basename>_NNNNNN.vtp``.
    basename : str
        Series name, default ``"particles"``.
    restart_time : float, optional
        As in :class:`FieldSeriesWriter`.
    encoding : {"zlib", "ascii"}
        As in :func:`aajet.io.write_particles_vtp`.
    """

    extension = ".vtp"

    def __init__(
        self,
        directory: str | os.PathLike,
        basename: str = "particles",
        restart_time: float | None = None,
        encoding: str = "zlib",
    ) -> None:
        super().__init__(directory, basename, restart_time, encoding)

    def write(
        self,
        time: float,
        positions: np.ndarray,
        point_data: Mapping[str, np.ndarray] | None = None,
    ) -> Path:
        """Write the particles at ``time`` [s] and add them to the index.

        Parameters
        ----------
        time : float
            Simulated time [s]; not before the last written time (equal replaces it).
        positions : (n, 3) array
            Particle centres [m].
        point_data : mapping name → (n,) or (n, k) array, optional
            Per-particle fields, as in :func:`aajet.io.write_particles_vtp`.

        Returns
        -------
        Path
            The data file written.
        """
        time = float(time)
        index, name = self._claim(time)
        write_particles_vtp(self.directory / name, positions, point_data, encoding=self.encoding)
        return self._commit(time, index, name)
