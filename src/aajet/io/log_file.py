"""The run log ``log.txt``: a logging file handler on the ``aajet`` logger, attached and detached.

Lines look like ``2026-05-09 07:35:25,123 INFO    aajet.simulation: step 100, t = 1e-06 s``.
The file is opened in append mode, so a resumed run continues the log of the run it resumes.

Every record is written whole with one unbuffered ``write`` and its size checked; if the write
fails or falls short (a full disk), the file is cut back to the end of the previous record and
the handler stops writing, so log.txt never ends mid-line and no logging traceback reaches the
terminal. :attr:`RunLogHandler.failure` then holds the error (the caller reports it).
"""

from __future__ import annotations

import contextlib
import logging
import os
from pathlib import Path

from aajet.io.run_directory import LOG

#: The write of one record (``os.write``; replaced by the fault-injection tests).
_write = os.write

LOG_FORMAT = "%(asctime)s %(levelname)-8s %(name)s: %(message)s"


class RunLogHandler(logging.Handler):
    """Writes whole records to a file opened for appending; stops cleanly on a write error.

    Attributes
    ----------
    baseFilename : str
        The log file (as :class:`logging.FileHandler` names it).
    failure : OSError or None
        The error that stopped the logging to the file, if any.
    """

    logger_name: str = "aajet"
    previous_level: int = logging.NOTSET

    def __init__(self, path: str | os.PathLike, encoding: str = "utf-8") -> None:
        super().__init__()
        self.baseFilename = os.fspath(Path(path).absolute())
        self.encoding = encoding
        self.failure: OSError | None = None
        self._fd: int | None = os.open(
            self.baseFilename, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644
        )

    def emit(self, record: logging.LogRecord) -> None:
        if self._fd is None:
            return
        try:
            data = (self.format(record) + "\n").encode(self.encoding, "replace")
        except Exception:  # a formatting error of the record: as logging.Handler does
            self.handleError(record)
            return
        with self.lock:
            size = os.fstat(self._fd).st_size
            try:
                written = _write(self._fd, data)
                if written != len(data):
                    raise OSError(28, "No space left on device (short write)")
            except OSError as exc:
                self._stop(exc, size)

    def _stop(self, exc: OSError, size: int) -> None:
        """Cut the file back to ``size`` bytes (the last whole record) and stop writing."""
        self.failure = exc
        with contextlib.suppress(OSError):
            os.ftruncate(self._fd, size)
        self._close_fd()

    def _close_fd(self) -> None:
        if self._fd is not None:
            with contextlib.suppress(OSError):
                os.close(self._fd)
            self._fd = None

    def close(self) -> None:
        self._close_fd()
        super().close()


def attach_log_file(
    directory: str | os.PathLike,
    level: int = logging.INFO,
    logger_name: str = "aajet",
    file_name: str = LOG,
) -> RunLogHandler:
    """Start logging to ``directory/log.txt`` (append mode, timestamps, level names).

    Parameters
    ----------
    directory : path-like
        Run folder; created if needed.
    level : int
        Lowest level written (``logging.INFO`` by default).
    logger_name : str
        Logger whose records (and its children's) are written; ``"aajet"`` captures the library.
    file_name : str
        Name of the log file in ``directory``.

    Returns
    -------
    RunLogHandler
        The handler; pass it to :func:`detach_log_file`.

    Notes
    -----
    If the logger's effective level is above ``level``, its level is lowered to ``level`` so
    the records reach the file; :func:`detach_log_file` restores it.
    """
    path = Path(directory) / file_name
    path.parent.mkdir(parents=True, exist_ok=True)
    handler = RunLogHandler(path, encoding="utf-8")
    handler.setLevel(level)
    handler.setFormatter(logging.Formatter(LOG_FORMAT))
    target = logging.getLogger(logger_name)
    handler.logger_name = logger_name
    handler.previous_level = target.level
    if target.getEffectiveLevel() > level:
        target.setLevel(level)
    target.addHandler(handler)
    return handler


def detach_log_file(handler: logging.Handler) -> None:
    """Stop logging to the file of ``handler``: remove it, close the file, restore the level.

    Parameters
    ----------
    handler : RunLogHandler
        As returned by :func:`attach_log_file`.
    """
    name = getattr(handler, "logger_name", "aajet")
    target = logging.getLogger(name)
    target.removeHandler(handler)
    if isinstance(handler, RunLogHandler):
        target.setLevel(handler.previous_level)
    handler.close()
