"""Common look and atomic PNG output of the post-processing figures.

Figures are built on :class:`matplotlib.figure.Figure` directly (no pyplot state, Agg canvas),
with readable fonts, and saved at 150 dpi through a temporary file and ``os.replace``. The
helpers here give every figure the same reference lines (nozzle exit, nozzle wall), labelled in
the legend, the same wording of planes, and the same note on what the error bars are.
"""

from __future__ import annotations

import contextlib
import logging
import math
import os
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import matplotlib as mpl
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from aajet.mesh.io.atomic import atomic_open
from aajet.post.names import words

logger = logging.getLogger(__name__)

DPI = 150
#: Style applied while a figure is built.
RC = {
    "font.size": 11,
    "axes.titlesize": 12,
    "axes.labelsize": 11,
    "legend.fontsize": 9,
    "xtick.labelsize": 10,
    "ytick.labelsize": 10,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "lines.linewidth": 1.6,
    "lines.markersize": 5,
}
#: Metres → millimetres for radial and axial axes.
MM = 1e3
#: What the error bars of every figure are.
ERROR_BARS = "error bars: ± 1 standard error"
#: ... and of the figures of shares (binomial errors).
BINOMIAL_ERROR_BARS = "error bars: ± 1 binomial standard error"
#: Style of the reference lines.
EXIT_LINE = {"color": "0.3", "ls": "--", "lw": 1.0}
WALL_LINE = {"color": "0.45", "ls": "-.", "lw": 1.0}


@contextlib.contextmanager
def figure_style() -> Iterator[None]:
    """Context in which figures get the package style."""
    with mpl.rc_context(RC):
        yield


def new_figure(
    nrows: int = 1, ncols: int = 1, width: float = 6.4, height: float = 4.2, **subplot_kw
) -> tuple[Figure, list]:
    """A constrained-layout figure and its axes as a flat list (inside :func:`figure_style`)."""
    fig = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(nrows, ncols, squeeze=False, **subplot_kw)
    return fig, list(axes.ravel())


def save_figure(fig: Figure, path: str | os.PathLike) -> Path:
    """Write ``fig`` as PNG (150 dpi) atomically; returns the path."""
    path = Path(path)
    with atomic_open(path, "wb") as fh:
        fig.savefig(fh, format="png", dpi=DPI)
    logger.info("wrote figure %s", path)
    return path


def plane_label(name: str, z: float, crossings: int | None = None) -> str:
    """``'nozzle exit, z = 7 mm (192 crossings)'``: a plane in a reader's words."""
    text = words(name)
    if math.isfinite(z):
        text += f", z = {z * MM:.3g} mm"
    if crossings is not None:
        text += f" ({crossings:,} crossings)"
    return text


def mark_exit(ax: Any, nozzle_length: float, label: bool = True) -> None:
    """Vertical line at the nozzle exit z = L, labelled in the legend."""
    if math.isfinite(nozzle_length):
        ax.axvline(nozzle_length * MM, label=f"nozzle exit, z = L = {nozzle_length * MM:.3g} mm"
                   if label else None, **EXIT_LINE)  # fmt: skip


def mark_wall_band(
    ax: Any, nozzle_radius: float, particle_diameter: float | None, label: bool = True
) -> None:
    """Shade R − d/2 < r′ < R, where no particle centre fits inside the nozzle, labelled.

    A crossing of the nozzle exit cannot lie there, so empty bins there are no result.
    """
    if particle_diameter is None or not math.isfinite(particle_diameter):
        return
    inner = nozzle_radius - 0.5 * particle_diameter
    if math.isfinite(nozzle_radius) and 0.0 < inner < nozzle_radius:
        ax.axvspan(inner * MM, nozzle_radius * MM, color="0.85", alpha=0.6, lw=0, zorder=0,
                   label=(f"r′ > R − d/2 = {inner * MM:.4g} mm: no particle centre fits in the "
                          "nozzle" if label else None))  # fmt: skip


def mark_wall(ax: Any, nozzle_radius: float, label: bool = True) -> None:
    """Vertical line at the nozzle wall r′ = R, labelled in the legend."""
    if math.isfinite(nozzle_radius):
        ax.axvline(nozzle_radius * MM, label=f"nozzle wall, r′ = R = {nozzle_radius * MM:.3g} mm"
                   if label else None, **WALL_LINE)  # fmt: skip
