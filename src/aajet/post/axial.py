"""Time-averaged axial profiles of particle velocity and drag force (paper Fig. 9, Figs. 5–6).

The particles of the periodic snapshots taken after ``statistics_start`` are pooled and binned by
their axial position z (default 0.1 mm bins over nozzle + free jet, z = 0 at the nozzle inlet).
Per bin: the mean axial velocity ū_z, the mean drag-force magnitude |F_d| and axial component
F_d,z, and the same velocity over the particles near the axis (r′ < ``axis_radius``), which is
the simulated counterpart of the 1-D centreline theory (:mod:`aajet.theory.particle_velocity`).

Pooling weighs each particle sample equally, i.e. the time average of the bin sum divided by the
time average of the bin count (a particle-weighted time average).
"""

from __future__ import annotations

import logging
import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass

import numpy as np

from aajet.post.centreline import centreline_radius
from aajet.post.crossings import STATISTICS_START

logger = logging.getLogger(__name__)

#: Default axial bin width [m].
AXIAL_BIN_WIDTH = 0.1e-3


@dataclass(frozen=True)
class AxialProfile:
    """Binned axial profiles.

    Attributes
    ----------
    edges : (m + 1,) ndarray
        Axial bin edges [m].
    count : (m,) int ndarray
        Particle samples per bin (all snapshots).
    axial_velocity_mean, axial_velocity_std : (m,) ndarray
        Mean and standard deviation (ddof = 1) of u_z [m/s].
    drag_magnitude_mean : (m,) ndarray
        Mean |F_d| [N].
    drag_axial_mean : (m,) ndarray
        Mean F_d,z [N].
    axis_count : (m,) int ndarray
        Samples with r′ < axis_radius.
    axis_velocity_mean : (m,) ndarray
        Mean u_z of those samples [m/s].
    axis_radius : float
        [m].
    snapshots : int
        Snapshots used.
    nozzle_length : float
        L [m] (the exit, marked in figures; NaN if unknown).
    statistics_start : float
        [s].
    axis_velocity_std : (m,) ndarray
        Standard deviation (ddof = 1) of u_z of the near-axis samples [m/s] (NaN below two
        samples; all NaN when read from an ``axial.csv`` written before the column existed).
    drag_magnitude_std : (m,) ndarray
        Standard deviation (ddof = 1) of |F_d| [N] (NaN below two samples; all NaN when read
        from an ``axial.csv`` written before the column existed).
    """

    edges: np.ndarray
    count: np.ndarray
    axial_velocity_mean: np.ndarray
    axial_velocity_std: np.ndarray
    drag_magnitude_mean: np.ndarray
    drag_axial_mean: np.ndarray
    axis_count: np.ndarray
    axis_velocity_mean: np.ndarray
    axis_radius: float
    snapshots: int
    nozzle_length: float
    statistics_start: float
    axis_velocity_std: np.ndarray | None = None
    drag_magnitude_std: np.ndarray | None = None

    def __post_init__(self) -> None:
        for name in ("axis_velocity_std", "drag_magnitude_std"):
            if getattr(self, name) is None:
                object.__setattr__(self, name, np.full(self.count.shape, np.nan))

    @property
    def axial_velocity_sem(self) -> np.ndarray:
        """Standard error of the bin means of u_z, std/√n [m/s] (samples taken as independent)."""
        with np.errstate(invalid="ignore", divide="ignore"):
            return self.axial_velocity_std / np.sqrt(self.count)

    @property
    def axis_velocity_sem(self) -> np.ndarray:
        """Standard error of the near-axis bin means of u_z [m/s]."""
        with np.errstate(invalid="ignore", divide="ignore"):
            return self.axis_velocity_std / np.sqrt(self.axis_count)

    @property
    def drag_magnitude_sem(self) -> np.ndarray:
        """Standard error of the bin means of |F_d| [N] (samples taken as independent)."""
        with np.errstate(invalid="ignore", divide="ignore"):
            return self.drag_magnitude_std / np.sqrt(self.count)

    @property
    def centres(self) -> np.ndarray:
        """Bin mid-points [m]."""
        return 0.5 * (self.edges[1:] + self.edges[:-1])

    @property
    def samples(self) -> int:
        """All binned samples."""
        return int(self.count.sum())


def axial_edges(z_min: float, z_max: float, width: float = AXIAL_BIN_WIDTH) -> np.ndarray:
    """Edges z_min, z_min + w, … ≥ z_max [m] (last bin completed to a whole width)."""
    if not (z_max > z_min and width > 0.0):
        raise ValueError("axial_edges: need z_max > z_min and width > 0")
    n = max(1, int(math.ceil((z_max - z_min) / width * (1.0 - 1e-9))))
    return z_min + width * np.arange(n + 1)


def _pool(snapshots: Iterable[Mapping], statistics_start: float) -> tuple[int, dict]:
    """Concatenate the particle arrays of the snapshots with time ≥ statistics_start."""
    keys = ("position", "velocity", "drag_force")
    parts: dict[str, list[np.ndarray]] = {k: [] for k in keys}
    used = 0
    for snap in snapshots:  # loop over snapshots, not particles
        if float(snap["time"]) < statistics_start:
            continue
        used += 1
        for k in keys:
            parts[k].append(np.asarray(snap[k], dtype=np.float64).reshape(-1, 3))
    pooled = {k: np.concatenate(v) if v else np.zeros((0, 3)) for k, v in parts.items()}
    return used, pooled


def _bin_mean(idx: np.ndarray, values: np.ndarray, m: int) -> tuple[np.ndarray, np.ndarray]:
    """Per-bin count and mean (NaN where empty)."""
    count = np.bincount(idx, minlength=m)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.bincount(idx, weights=values, minlength=m) / count
    return count, np.where(count > 0, mean, np.nan)


def _bin_std(
    idx: np.ndarray, values: np.ndarray, mean: np.ndarray, count: np.ndarray, m: int
) -> np.ndarray:
    """Per-bin sample standard deviation (ddof = 1), NaN below two samples."""
    dev2 = np.bincount(idx, weights=(values - np.nan_to_num(mean)[idx]) ** 2, minlength=m)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(count > 1, np.sqrt(dev2 / np.maximum(count - 1, 1)), np.nan)


def axial_profile(
    snapshots: Iterable[Mapping],
    z_max: float,
    nozzle_radius: float,
    nozzle_length: float = math.nan,
    z_min: float = 0.0,
    width: float = AXIAL_BIN_WIDTH,
    edges: np.ndarray | None = None,
    statistics_start: float = STATISTICS_START,
    axis_radius: float | None = None,
    axis_xy: tuple[float, float] = (0.0, 0.0),
) -> AxialProfile:
    """Time-averaged particle velocity and drag force per axial bin (paper Fig. 9).

    Parameters
    ----------
    snapshots : iterable of mappings
        Each with ``time`` [s], ``position`` (n, 3) [m], ``velocity`` (n, 3) [m/s] and
        ``drag_force`` (n, 3) [N] (other keys, e.g. ``diameter``, are ignored).
    z_max : float
        End of the binned range, normally L + L_j [m].
    nozzle_radius : float
        R [m] (default axis radius R/4, :mod:`aajet.post.centreline`).
    nozzle_length : float
        L [m], stored for the figures.
    z_min, width, edges
        Binned range start [m], bin width [m] (default 0.1 mm) or explicit edges [m].
    statistics_start : float
        Snapshots before this time are skipped [s].
    axis_radius : float, optional
        Radius of the near-axis (centreline) average [m]; default R/4.
    """
    e = axial_edges(z_min, z_max, width) if edges is None else np.asarray(edges, dtype=float)
    used, pool = _pool(snapshots, statistics_start)
    pos, vel, drag = pool["position"], pool["velocity"], pool["drag_force"]
    m = e.size - 1
    idx = np.searchsorted(e, pos[:, 2], side="right") - 1
    keep = (idx >= 0) & (idx < m)
    idx, vel, drag, pos = idx[keep], vel[keep], drag[keep], pos[keep]
    count, u_mean = _bin_mean(idx, vel[:, 2], m)
    u_std = _bin_std(idx, vel[:, 2], u_mean, count, m)
    f_abs = np.linalg.norm(drag, axis=1)
    _, f_mag = _bin_mean(idx, f_abs, m)  # |F_d|
    f_std = _bin_std(idx, f_abs, f_mag, count, m)
    _, f_z = _bin_mean(idx, drag[:, 2], m)
    ra = centreline_radius(nozzle_radius) if axis_radius is None else float(axis_radius)
    near = np.hypot(pos[:, 0] - axis_xy[0], pos[:, 1] - axis_xy[1]) < ra
    a_count, a_mean = _bin_mean(idx[near], vel[near, 2], m)
    a_std = _bin_std(idx[near], vel[near, 2], a_mean, a_count, m)
    if used == 0:
        logger.warning("axial profile: no snapshot at or after %.3g s", statistics_start)
    logger.info("axial profile: %d snapshots, %d particle samples", used, int(count.sum()))
    return AxialProfile(
        edges=e,
        count=count,
        axial_velocity_mean=u_mean,
        axial_velocity_std=u_std,
        drag_magnitude_mean=f_mag,
        drag_axial_mean=f_z,
        axis_count=a_count,
        axis_velocity_mean=a_mean,
        axis_radius=ra,
        snapshots=used,
        nozzle_length=float(nozzle_length),
        statistics_start=float(statistics_start),
        axis_velocity_std=a_std,
        drag_magnitude_std=f_std,
    )
