"""The run log ``log.txt``: a logging file handler on the ``aajet`` logger, attached and detached.

Lines look like ``2026-05-09 07:35:25,123 INFO    aajet.simulation: step 100, t = 1e-06 s``.
The file is opened in append mode, so a resumed run continues the log of the run it resumes.
"""

from __future__ import annotations

import logging
import os
from pathlib import Path

from aajet.io.run_directory import LOG

LOG_FORMAT = "%(asctime)s %(levelname)-8s %(name)s: %(message)s"


class _RunLogHandler(logging.FileHandler):
    """A FileHandler that remembers the logger it serves and the level to restore."""

    logger_name: str = "aajet"
    previous_level: int = logging.NOTSET


def attach_log_file(
    directory: str | os.PathLike,
    level: int = logging.INFO,
    logger_name: str = "aajet",
    file_name: str = LOG,
) -> logging.FileHandler:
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
    logging.FileHandler
        The handler; pass it to :func:`detach_log_file`.

    Notes
    -----
    If the logger's effective level is above ``level``, its level is lowered to ``level`` so
    the records reach the file; :func:`detach_log_file` restores it.
    """
    path = Path(directory) / file_name
    path.parent.mkdir(parents=True, exist_ok=True)
    handler = _RunLogHandler(path, mode="a", encoding="utf-8")
    handler.setLevel(level)
    handler.setFormatter(logging.Formatter(LOG_FORMAT))
    target = logging.getLogger(logger_name)
    handler.logger_name = logger_name
    handler.previous_level = target.level
    if target.getEffectiveLevel() > level:
        target.setLevel(level)
    target.addHandler(handler)
    return handler


def detach_log_file(handler: logging.FileHandler) -> None:
    """Stop logging to the file of ``handler``: remove it, close the file, restore the level.

    Parameters
    ----------
    handler : logging.FileHandler
        As returned by :func:`attach_log_file`.
    """
    name = getattr(handler, "logger_name", "aajet")
    target = logging.getLogger(name)
    target.removeHandler(handler)
    if isinstance(handler, _RunLogHandler):
        target.setLevel(handler.previous_level)
    handler.close()
