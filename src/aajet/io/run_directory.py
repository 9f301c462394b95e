"""The output folder of one run (docs/user_guide.md, "The outputs of a run"): layout and names.

::

    <root>/
      case.resolved.toml    log.txt    report.md
      fields.pvd            fields/*.vtu
      particles.pvd         particles/*.vtp
      statistics/           figures/           checkpoints/

Sub-folders are created when first asked for, so a run that writes no figures has no
``figures/``.
"""

from __future__ import annotations

import logging
import os
from pathlib import Path

from aajet.mesh.io.atomic import atomic_write_text

logger = logging.getLogger(__name__)

RESOLVED_CASE = "case.resolved.toml"
LOG = "log.txt"
REPORT = "report.md"


class RunDirectory:
    """Paths of a run's outputs under ``root``; folders are created lazily.

    Parameters
    ----------
    root : path-like
        The run folder, e.g. ``results/<case>``. Created at the first write or folder request.
    """

    def __init__(self, root: str | os.PathLike) -> None:
        self.root = Path(root)

    def __repr__(self) -> str:
        return f"RunDirectory({str(self.root)!r})"

    def _folder(self, name: str) -> Path:
        path = self.root / name
        if not path.is_dir():
            path.mkdir(parents=True, exist_ok=True)
            logger.debug("created %s", path)
        return path

    @property
    def fields(self) -> Path:
        """``fields/`` (gas fields, ``.vtu``), created on first use."""
        return self._folder("fields")

    @property
    def particles(self) -> Path:
        """``particles/`` (particles, ``.vtp``), created on first use."""
        return self._folder("particles")

    @property
    def statistics(self) -> Path:
        """``statistics/`` (CSV tables, ``summary.json``), created on first use."""
        return self._folder("statistics")

    @property
    def figures(self) -> Path:
        """``figures/`` (PNG plots), created on first use."""
        return self._folder("figures")

    @property
    def checkpoints(self) -> Path:
        """``checkpoints/`` (HDF5 checkpoints), created on first use."""
        return self._folder("checkpoints")

    @property
    def resolved_case_path(self) -> Path:
        """``case.resolved.toml``: the case with every default filled in."""
        return self.root / RESOLVED_CASE

    @property
    def log_path(self) -> Path:
        """``log.txt``: the run log."""
        return self.root / LOG

    @property
    def report_path(self) -> Path:
        """``report.md``: the run report."""
        return self.root / REPORT

    def statistics_file(self, name: str) -> Path:
        """Return ``statistics/<name>`` (e.g. ``"axial.csv"``), creating the folder."""
        return self.statistics / name

    def figure_file(self, name: str) -> Path:
        """Return ``figures/<name>`` (e.g. ``"axial_velocity.png"``), creating the folder."""
        return self.figures / name

    def write_resolved_case(self, toml_text: str) -> Path:
        """Write ``case.resolved.toml`` atomically.

        Parameters
        ----------
        toml_text : str
            The resolved case, e.g. :func:`aajet.config.case_to_toml` (which names the aajet
            version in its header).

        Returns
        -------
        Path
            The written file.
        """
        path = self.resolved_case_path
        atomic_write_text(path, toml_text if toml_text.endswith("\n") else toml_text + "\n")
        logger.debug("wrote %s", path)
        return path
