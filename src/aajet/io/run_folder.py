"""The run folder before a run starts: nothing of an earlier run is lost or mistaken for this one.

A folder that holds checkpoints holds work: an interrupted or failed run that ``--resume``
continues, or a finished one whose state a later resume with a longer ``run.end_time`` extends.
A new run from t = 0 into it would replace those checkpoints, so :func:`prepare_run_folder`
refuses it (a :class:`~aajet.config.ConfigError`, exit status 2) unless the caller says what to
do: ``resume`` continues the run, ``overwrite`` deletes its checkpoints and its summary and
starts again. Either way, temporary files that a killed run left behind (``.<name>.*.tmp`` of an
interrupted atomic write) are removed, and an output path that names a file is refused.
"""

from __future__ import annotations

import logging
import re
import shutil
from pathlib import Path

from aajet.config import ConfigError

logger = logging.getLogger(__name__)

#: Folder of the coupled run's checkpoints, inside the run folder.
CHECKPOINT_FOLDER = "checkpoints"

#: Folder of the steady gas solve's checkpoints, inside the run folder.
GAS_CHECKPOINT_FOLDER = "checkpoints/gas_steady"

#: Run-folder sub-folders searched for stale temporary files.
OUTPUT_FOLDERS = ("", "statistics", "figures", "fields", "particles", "mesh")

_CHECKPOINT = re.compile(r"checkpoint_(\d{9})\.h5")


def checkpoint_files(out: Path | str) -> list[Path]:
    """Checkpoint files of the coupled run and of the steady gas in ``out`` (oldest first)."""
    found: list[Path] = []
    for folder in (Path(out) / CHECKPOINT_FOLDER, Path(out) / GAS_CHECKPOINT_FOLDER):
        if folder.is_dir():
            files = [p for p in folder.iterdir() if _CHECKPOINT.fullmatch(p.name)]
            found += sorted(files, key=lambda p: p.name)
    return found


def _describe(files: list[Path], out: Path) -> str:
    coupled = [p for p in files if p.parent.name == CHECKPOINT_FOLDER]
    gas = [p for p in files if p.parent.name != CHECKPOINT_FOLDER]
    parts = []
    if coupled:
        step = int(_CHECKPOINT.fullmatch(coupled[-1].name).group(1))
        parts.append(f"{len(coupled)} checkpoint(s) of a coupled run, the newest at step {step}")
    if gas:
        parts.append(f"{len(gas)} checkpoint(s) of a steady gas solve")
    return f"{out} holds " + " and ".join(parts)


def _check_is_folder(out: Path, option: str) -> None:
    if out.exists() and not out.is_dir():
        raise ConfigError(
            "exists and is not a folder",
            key=option,
            value=str(out),
            allowed="a folder (created if missing), not an existing file",
        )


def remove_stale_temporaries(
    out: Path | str, folders: tuple[str, ...] = OUTPUT_FOLDERS
) -> list[Path]:
    """Delete the ``.<name>.*.tmp`` files of interrupted atomic writes in an output folder.

    Parameters
    ----------
    out : path
        The folder: a run folder, the results folder of a sweep or of ``aajet report``.
    folders : tuple of str
        Its sub-folders written atomically (``""``: the folder itself); by default a run
        folder's.

    Returns
    -------
    list of Path
        The files removed.
    """
    removed = []
    for name in folders:
        folder = Path(out) / name
        if not folder.is_dir():
            continue
        for path in folder.glob(".*.tmp"):
            if path.is_file():
                logger.info("removing %s, left by an interrupted write", path)
                path.unlink(missing_ok=True)
                removed.append(path)
    return removed


def prepare_run_folder(
    out: Path | str, *, resume: bool = False, overwrite: bool = False, option: str = "--out"
) -> None:
    """Make ``out`` ready for a run; refuse to start over a run that holds checkpoints.

    Parameters
    ----------
    out : path
        The run folder.
    resume : bool
        The run continues from the folder's checkpoints (they are kept).
    overwrite : bool
        Delete the folder's checkpoints and ``statistics/summary.json`` and start from t = 0.
    option : str
        How the folder was given, for messages.

    Raises
    ------
    ConfigError
        ``out`` is a file; both ``resume`` and ``overwrite``; or the folder holds checkpoints
        and neither is given (the message says which to use).
    """
    out = Path(out)
    _check_is_folder(out, option)
    if resume and overwrite:
        raise ConfigError(
            "--resume continues the run in the folder, --overwrite deletes it: give one",
            key="--overwrite",
            allowed="--resume or --overwrite, not both",
        )
    files = checkpoint_files(out)
    if files and not (resume or overwrite):
        raise ConfigError(
            _describe(files, out) + "; a run from t = 0 would replace them",
            key=option,
            value=str(out),
            allowed="--resume to continue that run, --overwrite to delete its checkpoints and "
            "start again from t = 0, or another --out",
        )
    if overwrite and files:
        for folder in (out / GAS_CHECKPOINT_FOLDER, out / CHECKPOINT_FOLDER):
            if folder.is_dir():
                shutil.rmtree(folder)
        (out / "statistics" / "summary.json").unlink(missing_ok=True)
        logger.warning("--overwrite: deleted %d checkpoint(s) in %s; starting from t = 0",
                       len(files), out)  # fmt: skip
    remove_stale_temporaries(out)


__all__ = [
    "CHECKPOINT_FOLDER",
    "GAS_CHECKPOINT_FOLDER",
    "checkpoint_files",
    "prepare_run_folder",
    "remove_stale_temporaries",
]
