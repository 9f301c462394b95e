"""Turbophoresis pseudo-gradient G* of the radial particle-velocity fluctuations (paper Eq. 21).

Zhu et al. (2021, §4.3, Eq. 21, Fig. 12) read the turbophoretic force from

    |F_tur| ~ −G* = −∂(u′/U_g,c)²/∂r′ ,

where u′ is the RMS of the wall-normal (radial) particle velocity fluctuation at a jet section and
U_g,c the gas centreline velocity at the nozzle exit. Here, per radial bin i,

    u_r = (x u_x + y u_y) / r′,   u′_i = √( mean_i[(u_r − mean_i u_r)²] )   (population RMS),

and G*_i is the derivative on the bin centres: the three-point formula exact for quadratics
(central differences on uniform bins), one-sided at the ends and next to empty bins.

The paper's reading (§4.3, spec §8 trend 12), with radii scaled by R/0.14 mm: G* small for
r′ < 0.10 mm, positive for 0.10–0.12 mm, negative for 0.12–0.14 mm.

The sign convention follows Eq. 21 as printed; the force magnitude is proportional to −G*.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np

from aajet.post.radial import PAPER_NOZZLE_RADIUS, RadialBins

logger = logging.getLogger(__name__)

#: Zone boundaries of the paper's reading (0.10, 0.12 mm) as fractions of the nozzle radius.
ZONE_FRACTIONS = (0.10e-3 / PAPER_NOZZLE_RADIUS, 0.12e-3 / PAPER_NOZZLE_RADIUS)


def radial_velocity(
    position: np.ndarray, velocity: np.ndarray, axis_xy: tuple[float, float] = (0.0, 0.0)
) -> np.ndarray:
    """u_r = ((x − x₀) u_x + (y − y₀) u_y) / r′ [m/s]; 0 on the axis (r′ = 0)."""
    p = np.asarray(position, dtype=np.float64)
    v = np.asarray(velocity, dtype=np.float64)
    dx, dy = p[:, 0] - axis_xy[0], p[:, 1] - axis_xy[1]
    r = np.hypot(dx, dy)
    with np.errstate(invalid="ignore", divide="ignore"):
        ur = (dx * v[:, 0] + dy * v[:, 1]) / r
    return np.where(r > 0.0, ur, 0.0)


def derivative_on_centres(x: np.ndarray, f: np.ndarray) -> np.ndarray:
    """df/dx on points x from values f; NaN entries are treated as missing.

    Interior points with both neighbours valid use the three-point formula
    f′_i = [h₋² f_{i+1} − h₊² f_{i−1} + (h₊² − h₋²) f_i] / (h₋ h₊ (h₋ + h₊)),
    h₋ = x_i − x_{i−1}, h₊ = x_{i+1} − x_i (exact for quadratics; central difference when
    h₋ = h₊). With only one valid neighbour a one-sided first difference is used; with none, NaN.
    """
    x = np.asarray(x, dtype=np.float64)
    f = np.asarray(f, dtype=np.float64)
    n = f.size
    out = np.full(n, np.nan)
    if n < 2:
        return out
    ok = np.isfinite(f)
    left_ok = np.zeros(n, dtype=bool)
    right_ok = np.zeros(n, dtype=bool)
    left_ok[1:] = ok[:-1]
    right_ok[:-1] = ok[1:]
    fl = np.empty(n)
    fr = np.empty(n)
    xl = np.empty(n)
    xr = np.empty(n)
    fl[1:], fl[0] = f[:-1], np.nan
    fr[:-1], fr[-1] = f[1:], np.nan
    xl[1:], xl[0] = x[:-1], np.nan
    xr[:-1], xr[-1] = x[1:], np.nan
    hm, hp = x - xl, xr - x
    with np.errstate(invalid="ignore"):
        central = (hm**2 * fr - hp**2 * fl + (hp**2 - hm**2) * f) / (hm * hp * (hm + hp))
        forward = (fr - f) / hp
        backward = (f - fl) / hm
    both = ok & left_ok & right_ok
    only_right = ok & right_ok & ~left_ok
    only_left = ok & left_ok & ~right_ok
    out[both] = central[both]
    out[only_right] = forward[only_right]
    out[only_left] = backward[only_left]
    return out


@dataclass(frozen=True)
class GStarZones:
    """The paper's three-zone reading of G* (§4.3).

    Attributes
    ----------
    edges : (2,) ndarray
        Zone boundaries [m] (0.10, 0.12 mm × R/0.14 mm).
    mean_gstar : (3,) ndarray
        Count-weighted mean G* over the bins whose centres lie in each zone [1/m]; the outer zone
        ends at R. NaN if a zone has no valid bin.
    inner_small : bool
        |mean G*| of the inner zone ≤ ``small_fraction`` · max |G*| over r′ < R.
    middle_positive, outer_negative : bool
        Sign of the zone means.
    """

    edges: np.ndarray
    mean_gstar: np.ndarray
    inner_small: bool
    middle_positive: bool
    outer_negative: bool

    @property
    def matches_paper(self) -> bool:
        """All three statements of the paper hold."""
        return self.inner_small and self.middle_positive and self.outer_negative


@dataclass(frozen=True)
class Turbophoresis:
    """u′ and G* per radial bin at one jet section.

    Attributes
    ----------
    bins : RadialBins
    count : (m,) int ndarray
        Samples per bin.
    radial_velocity_mean : (m,) ndarray
        mean u_r per bin [m/s].
    radial_velocity_rms : (m,) ndarray
        u′ [m/s]; NaN where count < ``min_count``.
    normalised_rms : (m,) ndarray
        u′ / U_g,c [–].
    gstar : (m,) ndarray
        G* = −∂(u′/U_g,c)²/∂r′ [1/m].
    gstar_max : float
        max G* [1/m] (NaN if none valid).
    r_at_gstar_max : float
        Bin centre of the maximum [m].
    gas_centerline_exit_velocity : float
        U_g,c used [m/s].
    zones : GStarZones
    """

    bins: RadialBins
    count: np.ndarray
    radial_velocity_mean: np.ndarray
    radial_velocity_rms: np.ndarray
    normalised_rms: np.ndarray
    gstar: np.ndarray
    gstar_max: float
    r_at_gstar_max: float
    gas_centerline_exit_velocity: float
    zones: GStarZones


def gstar_zones(
    bins: RadialBins,
    gstar: np.ndarray,
    count: np.ndarray,
    nozzle_radius: float,
    small_fraction: float = 0.25,
) -> GStarZones:
    """Classify G* into the paper's three zones (radii scaled with the nozzle radius R)."""
    edges = nozzle_radius * np.asarray(ZONE_FRACTIONS)
    c = bins.centres
    valid = np.isfinite(gstar)
    zone = np.searchsorted(edges, c, side="right")  # 0 inner, 1 middle, 2 outer
    inside = valid & (c < nozzle_radius)
    w = np.where(inside, count, 0).astype(np.float64)
    g = np.where(inside, gstar, 0.0)
    wsum = np.bincount(zone, weights=w, minlength=3)
    gsum = np.bincount(zone, weights=w * g, minlength=3)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.where(wsum > 0, gsum / wsum, np.nan)
    gmax = float(np.max(np.abs(gstar[inside]))) if np.any(inside) else math.nan
    inner_small = bool(np.isfinite(mean[0]) and abs(mean[0]) <= small_fraction * gmax)
    return GStarZones(
        edges=edges,
        mean_gstar=mean,
        inner_small=inner_small,
        middle_positive=bool(mean[1] > 0.0),
        outer_negative=bool(mean[2] < 0.0),
    )


def turbophoresis(
    r: np.ndarray,
    radial_velocity_samples: np.ndarray,
    bins: RadialBins,
    gas_centerline_exit_velocity: float,
    nozzle_radius: float,
    min_count: int = 2,
) -> Turbophoresis:
    """u′/U_g,c and the pseudo-gradient G* per radial bin (paper Eq. 21, Fig. 12).

    Parameters
    ----------
    r : (n,) ndarray
        Radii of the samples [m].
    radial_velocity_samples : (n,) ndarray
        Radial particle velocity u_r of each sample [m/s] (see :func:`radial_velocity`).
    bins : RadialBins
    gas_centerline_exit_velocity : float
        U_g,c [m/s] (> 0).
    nozzle_radius : float
        R [m], for the zone reading.
    min_count : int
        Bins with fewer samples get u′ = NaN.
    """
    if not gas_centerline_exit_velocity > 0.0:
        raise ValueError(f"gas_centerline_exit_velocity = {gas_centerline_exit_velocity}: > 0")
    idx = bins.index(r)
    keep = idx >= 0
    idx = idx[keep]
    ur = np.asarray(radial_velocity_samples, dtype=np.float64)[keep]
    m = bins.size
    count = np.bincount(idx, minlength=m)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.bincount(idx, weights=ur, minlength=m) / count
        dev2 = np.bincount(idx, weights=(ur - mean[idx]) ** 2, minlength=m)
        rms = np.sqrt(dev2 / count)  # u′ = √(mean((u_r − ū_r)²))
    rms = np.where(count >= max(min_count, 1), rms, np.nan)
    mean = np.where(count > 0, mean, np.nan)
    norm = rms / gas_centerline_exit_velocity
    gstar = -derivative_on_centres(bins.centres, norm**2)  # G* = −∂(u′/U_g,c)²/∂r′
    valid = np.isfinite(gstar)
    if np.any(valid):
        i = int(np.nanargmax(gstar))
        gmax, r_max = float(gstar[i]), float(bins.centres[i])
    else:
        logger.warning("turbophoresis: no bin with a valid G*")
        gmax = r_max = math.nan
    zones = gstar_zones(bins, gstar, count, nozzle_radius)
    return Turbophoresis(
        bins=bins,
        count=count,
        radial_velocity_mean=mean,
        radial_velocity_rms=rms,
        normalised_rms=norm,
        gstar=gstar,
        gstar_max=gmax,
        r_at_gstar_max=r_max,
        gas_centerline_exit_velocity=float(gas_centerline_exit_velocity),
        zones=zones,
    )
