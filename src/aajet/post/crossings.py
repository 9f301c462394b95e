"""Statistics of the particles crossing a recorder plane (nozzle exit, end of the free jet).

Paper §4.3 (Zhu et al. 2021, Figs. 10, 12, 13): the particles passing a jet cross-section are
accumulated over the run; per radial annulus the mean axial velocity (with a polynomial fit), the
number concentration, the shares of regions 1–3 and the turbophoresis pseudo-gradient G* are
reported. Crossings before ``statistics_start`` (default 0.3 ms, docs/physics.md §7: about two
nozzle transit times) are discarded as start-up transient.

Input: the columns of :class:`aajet.dem.records.PlaneRecorder` — ``id`` (int64), ``time`` [s],
``position`` (n, 3) [m], ``velocity`` (n, 3) [m/s] and optionally ``direction`` (±1); the jet
axis is x = y = 0 along +z.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from aajet.post import centreline
from aajet.post.radial import (
    BinnedStatistic,
    Concentration,
    EvenPolynomialFit,
    RadialBins,
    RegionShares,
    binned_statistic,
    concentration,
    fit_even_polynomial,
    radial_bins,
    radial_coordinate,
    region_shares,
)
from aajet.post.turbophoresis import Turbophoresis, radial_velocity, turbophoresis

logger = logging.getLogger(__name__)

#: Default start of the statistics window [s] (docs/physics.md §7).
STATISTICS_START = 0.3e-3
#: Radius, as a fraction of R, inside which the centreline velocity is averaged
#: (:mod:`aajet.post.centreline`).
CENTRELINE_FRACTION = centreline.CENTRELINE_FRACTION


@dataclass(frozen=True)
class CrossingSelection:
    """The crossings kept for statistics.

    Attributes
    ----------
    time : (n,) ndarray [s]
    position, velocity : (n, 3) ndarray [m], [m/s]
    r : (n,) ndarray
        Radial coordinate r′ [m].
    total : int
        Crossings recorded.
    discarded_transient : int
        Dropped because time < statistics_start.
    discarded_direction : int
        Dropped because they crossed against the plane normal (direction = −1).
    discarded_repeat : int
        Dropped repeat crossings of the same particle (only with ``first_only``).
    """

    time: np.ndarray
    position: np.ndarray
    velocity: np.ndarray
    r: np.ndarray
    total: int
    discarded_transient: int
    discarded_direction: int
    discarded_repeat: int

    @property
    def count(self) -> int:
        """Crossings kept."""
        return int(self.time.size)


def select_crossings(
    crossings: Mapping[str, np.ndarray],
    statistics_start: float = STATISTICS_START,
    forward_only: bool = True,
    first_only: bool = False,
    axis_xy: tuple[float, float] = (0.0, 0.0),
) -> CrossingSelection:
    """Keep the crossings after the transient (and, by default, only those along +z).

    Parameters
    ----------
    crossings : mapping
        ``time`` (n,) [s], ``position`` (n, 3) [m], ``velocity`` (n, 3) [m/s]; optional ``id``
        (n,) and ``direction`` (n,) (±1; without it the sign of u_z is used).
    statistics_start : float
        Crossings with time < statistics_start are discarded [s].
    forward_only : bool
        Keep only crossings along +z.
    first_only : bool
        Keep only the first kept crossing of each particle id (needs ``id``).
    axis_xy : (x₀, y₀)
        Jet axis [m].
    """
    time = np.asarray(crossings["time"], dtype=np.float64).reshape(-1)
    pos = np.asarray(crossings["position"], dtype=np.float64).reshape(-1, 3)
    vel = np.asarray(crossings["velocity"], dtype=np.float64).reshape(-1, 3)
    n = time.size
    if pos.shape[0] != n or vel.shape[0] != n:
        raise ValueError("select_crossings: time, position and velocity differ in length")
    late = time >= statistics_start
    if "direction" in crossings:
        forward = np.asarray(crossings["direction"]).reshape(-1) > 0
    else:
        forward = vel[:, 2] > 0.0
    keep = late & forward if forward_only else late.copy()
    n_dir = int(np.count_nonzero(late & ~forward)) if forward_only else 0
    n_rep = 0
    if first_only:
        if "id" not in crossings:
            raise ValueError("select_crossings: first_only needs the 'id' column")
        ids = np.asarray(crossings["id"]).reshape(-1)
        cand = np.flatnonzero(keep)
        order = cand[np.lexsort((time[cand], ids[cand]))]  # by id, then time
        first = np.ones(order.size, dtype=bool)
        first[1:] = ids[order[1:]] != ids[order[:-1]]
        keep[:] = False
        keep[order[first]] = True
        n_rep = int(order.size - np.count_nonzero(first))
    sel = np.flatnonzero(keep)
    return CrossingSelection(
        time=time[sel],
        position=pos[sel],
        velocity=vel[sel],
        r=radial_coordinate(pos[sel], axis_xy),
        total=n,
        discarded_transient=int(np.count_nonzero(~late)),
        discarded_direction=n_dir,
        discarded_repeat=n_rep,
    )


@dataclass(frozen=True)
class PlaneStatistics:
    """All statistics of one recorder plane.

    Attributes
    ----------
    name : str
        Plane label, e.g. ``"exit"``, ``"free_jet"``.
    z : float
        Axial position of the plane [m] (NaN if unknown).
    nozzle_radius : float
        R [m].
    statistics_start, duration : float
        Start and length of the sampling window [s].
    selection : CrossingSelection
        The crossings used and the discarded counts.
    axial_velocity : BinnedStatistic
        u_z per radial bin [m/s].
    fit : EvenPolynomialFit
        Even polynomial u_z(r′) fitted to the crossings [m/s].
    concentration : Concentration
    regions : RegionShares
    mean_axial_velocity : float
        Mean u_z over all crossings kept [m/s].
    mean_axial_velocity_sem : float
        Its standard error std (ddof = 1) / √n [m/s] (NaN below two crossings).
    centerline_axial_velocity : float
        Mean u_z of the crossings with r′ < ``centerline_radius`` [m/s] (NaN if none).
    centerline_axial_velocity_sem : float
        Its standard error, std (ddof = 1) / √n [m/s] (NaN below two crossings). Crossings are
        treated as independent samples.
    centerline_axial_velocity_fit : float
        Fit at r′ = 0 [m/s].
    centerline_radius : float
        [m].
    centerline_count : int
        Crossings inside the centreline radius.
    turbophoresis : Turbophoresis or None
        u′ and G*; None when no gas centreline velocity was given.
    """

    name: str
    z: float
    nozzle_radius: float
    statistics_start: float
    duration: float
    selection: CrossingSelection
    axial_velocity: BinnedStatistic
    fit: EvenPolynomialFit
    concentration: Concentration
    regions: RegionShares
    mean_axial_velocity: float
    centerline_axial_velocity: float
    centerline_axial_velocity_sem: float
    centerline_axial_velocity_fit: float
    centerline_radius: float
    centerline_count: int
    turbophoresis: Turbophoresis | None
    mean_axial_velocity_sem: float = math.nan

    @property
    def bins(self) -> RadialBins:
        """The radial bins."""
        return self.axial_velocity.bins

    @property
    def crossings(self) -> int:
        """Crossings used."""
        return self.selection.count


def plane_statistics(
    crossings: Mapping[str, np.ndarray],
    nozzle_radius: float,
    name: str = "exit",
    z: float = math.nan,
    statistics_start: float = STATISTICS_START,
    end_time: float | None = None,
    bins: RadialBins | None = None,
    outer_radius: float | None = None,
    fit_degree: int = 4,
    gas_centerline_exit_velocity: float | None = None,
    centerline_radius: float | None = None,
    forward_only: bool = True,
    first_only: bool = False,
    axis_xy: tuple[float, float] = (0.0, 0.0),
) -> PlaneStatistics:
    """Statistics of the crossings of one plane (paper §4.3).

    Parameters
    ----------
    crossings : mapping
        Columns of a plane recorder (see :func:`select_crossings`).
    nozzle_radius : float
        R [m]; the bins, regions, centreline radius and G* zones scale with it.
    name : str
        Plane label.
    z : float
        Plane position [m] (for the report).
    statistics_start : float
        Start of the sampling window [s].
    end_time : float, optional
        End of the sampling window [s] (the run's end time); default the last crossing time.
        Only the concentration flux depends on it.
    bins : RadialBins, optional
        Default :func:`radial_bins` (R, outer_radius): width R/14.
    outer_radius : float, optional
        Outer edge of the default bins [m]; default R (use ~2 R for the free-jet plane).
    fit_degree : {0, 2, 4, 6}
        Highest power of r′ of the velocity fit.
    gas_centerline_exit_velocity : float, optional
        U_g,c [m/s]; without it no G* is computed.
    centerline_radius : float, optional
        Default R/4 (:mod:`aajet.post.centreline`).
    forward_only, first_only, axis_xy
        See :func:`select_crossings`.

    Returns
    -------
    PlaneStatistics
    """
    sel = select_crossings(crossings, statistics_start, forward_only, first_only, axis_xy)
    if bins is None:
        bins = radial_bins(nozzle_radius, outer_radius)
    if end_time is None:
        end_time = float(sel.time.max()) if sel.count else statistics_start
    duration = end_time - statistics_start
    if sel.count and sel.r.max() >= bins.edges[-1]:
        n_out = int(np.count_nonzero(sel.r >= bins.edges[-1]))
        logger.info(
            "plane %s: %d crossings beyond the last bin edge %.3g m", name, n_out, bins.edges[-1]
        )
    uz = sel.velocity[:, 2]
    prof = binned_statistic(sel.r, uz, bins)
    fit = fit_even_polynomial(sel.r, uz, fit_degree, length_scale=nozzle_radius)
    if duration > 0.0:
        conc = concentration(sel.r, bins, duration)
    else:
        logger.warning("plane %s: empty sampling window; concentration is NaN", name)
        nan = np.full(bins.size, np.nan)
        conc = Concentration(bins, np.zeros(bins.size, dtype=np.int64), nan, nan, nan, 0.0)
    regions = region_shares(sel.r, nozzle_radius)
    rc = CENTRELINE_FRACTION * nozzle_radius if centerline_radius is None else centerline_radius
    inner = sel.r < rc
    n_inner = int(np.count_nonzero(inner))
    u_c = float(uz[inner].mean()) if n_inner else math.nan
    # SEM(u_c) = s / √n, s the sample standard deviation (ddof = 1)
    u_c_sem = float(uz[inner].std(ddof=1) / math.sqrt(n_inner)) if n_inner > 1 else math.nan
    tur = None
    if gas_centerline_exit_velocity is not None:
        ur = radial_velocity(sel.position, sel.velocity, axis_xy)
        tur = turbophoresis(sel.r, ur, bins, gas_centerline_exit_velocity, nozzle_radius)
    logger.info(
        "plane %s: %d of %d crossings used (%d before %.3g s)",
        name,
        sel.count,
        sel.total,
        sel.discarded_transient,
        statistics_start,
    )
    return PlaneStatistics(
        name=name,
        z=float(z),
        nozzle_radius=float(nozzle_radius),
        statistics_start=float(statistics_start),
        duration=float(duration),
        selection=sel,
        axial_velocity=prof,
        fit=fit,
        concentration=conc,
        regions=regions,
        mean_axial_velocity=float(uz.mean()) if sel.count else math.nan,
        centerline_axial_velocity=u_c,
        centerline_axial_velocity_sem=u_c_sem,
        centerline_axial_velocity_fit=fit.value_at_axis,
        centerline_radius=float(rc),
        centerline_count=n_inner,
        turbophoresis=tur,
        mean_axial_velocity_sem=(
            float(uz.std(ddof=1) / math.sqrt(sel.count)) if sel.count > 1 else math.nan
        ),
    )
