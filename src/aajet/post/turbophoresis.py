"""Turbophoresis pseudo-gradient G* of the radial particle-velocity fluctuations (paper Eq. 21).

Zhu et al. (2021, §4.3, Eq. 21, Fig. 12) read the turbophoretic force from

    |F_tur| ~ −G* = −∂(u′/U_g,c)²/∂r′ ,

where u′ is the RMS of the wall-normal (radial) particle velocity fluctuation at a jet section and
U_g,c the gas centreline velocity at the nozzle exit. Here, per radial bin i,

    u_r = (x u_x + y u_y) / r′,   u′_i = √( mean_i[(u_r − mean_i u_r)²] )   (population RMS),

and G*_i is the derivative on the bin centres: the three-point formula exact for quadratics
(central differences on uniform bins), one-sided at the ends and next to empty bins.

Standard errors (crossings taken as independent samples): the population variance m₂ = u′² of
n samples has Var(m₂) ≈ (m₄ − m₂²)/n, m₄ the fourth central moment (the large-sample error
of a moment; e.g. Kendall & Stuart, *The Advanced Theory of Statistics* 1, ch. 10), so
SE[(u′/U_g,c)²] = √((m₄ − m₂²)/n) / U_g,c²;
G*_i is a linear combination Σ_k c_k (u′/U_g,c)²_k of independent bins, so
SE(G*_i) = √(Σ_k c_k² SE_k²).

The paper's reading (§4.3, docs/physics.md §8 trend 12), with radii scaled by R/0.14 mm: G*
small for r′ < 0.10 mm, positive for 0.10–0.12 mm, negative for 0.12–0.14 mm. Each statement is
evaluated only where it can be: a zone without a valid bin, or a zone mean within two standard
errors of zero, makes its statement *not evaluable* (with the reason), never a failed match.

The sign convention follows Eq. 21 as printed; the force magnitude is proportional to −G*.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np

from aajet.post.precision import with_error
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

    See :func:`derivative_with_error` for the formulas; this returns the derivative only.
    """
    return derivative_with_error(x, f, np.zeros_like(np.asarray(f, dtype=np.float64)))[0]


def derivative_with_error(
    x: np.ndarray, f: np.ndarray, f_sem: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """df/dx on points x from values f with standard errors f_sem, and its standard error.

    Interior points with both neighbours valid use the three-point formula
    f′_i = [h₋² f_{i+1} − h₊² f_{i−1} + (h₊² − h₋²) f_i] / (h₋ h₊ (h₋ + h₊)),
    h₋ = x_i − x_{i−1}, h₊ = x_{i+1} − x_i (exact for quadratics; central difference when
    h₋ = h₊). With only one valid neighbour a one-sided first difference is used; with none, NaN.
    The values are taken as independent, so the standard error of Σ c_k f_k is
    √(Σ c_k² f_sem_k²).
    """
    x = np.asarray(x, dtype=np.float64)
    f = np.asarray(f, dtype=np.float64)
    s2 = np.asarray(f_sem, dtype=np.float64) ** 2
    n = f.size
    out = np.full(n, np.nan)
    err = np.full(n, np.nan)
    if n < 2:
        return out, err
    ok = np.isfinite(f)
    left_ok = np.zeros(n, dtype=bool)
    right_ok = np.zeros(n, dtype=bool)
    left_ok[1:] = ok[:-1]
    right_ok[:-1] = ok[1:]
    fl = np.empty(n)
    fr = np.empty(n)
    sl = np.full(n, np.nan)
    sr = np.full(n, np.nan)
    sl[1:], sr[:-1] = s2[:-1], s2[1:]
    xl = np.empty(n)
    xr = np.empty(n)
    fl[1:], fl[0] = f[:-1], np.nan
    fr[:-1], fr[-1] = f[1:], np.nan
    xl[1:], xl[0] = x[:-1], np.nan
    xr[:-1], xr[-1] = x[1:], np.nan
    hm, hp = x - xl, xr - x
    with np.errstate(invalid="ignore"):
        d = hm * hp * (hm + hp)
        central = (hm**2 * fr - hp**2 * fl + (hp**2 - hm**2) * f) / d
        forward = (fr - f) / hp
        backward = (f - fl) / hm
        central_err = np.sqrt(hm**4 * sr + hp**4 * sl + (hp**2 - hm**2) ** 2 * s2) / d
        forward_err = np.sqrt(sr + s2) / hp
        backward_err = np.sqrt(s2 + sl) / hm
    both = ok & left_ok & right_ok
    only_right = ok & right_ok & ~left_ok
    only_left = ok & left_ok & ~right_ok
    out[both] = central[both]
    out[only_right] = forward[only_right]
    out[only_left] = backward[only_left]
    err[both] = central_err[both]
    err[only_right] = forward_err[only_right]
    err[only_left] = backward_err[only_left]
    return out, err


#: The paper's statements of the three zones (§4.3), by attribute of :class:`GStarZones`.
ZONE_STATEMENTS = {
    "inner_small": "G* small for r′ < 0.10 mm",
    "middle_positive": "G* > 0 for 0.10–0.12 mm",
    "outer_negative": "G* < 0 for 0.12–0.14 mm",
}


def zone_statements(edges: np.ndarray, nozzle_radius: float) -> dict[str, str]:
    """The three statements with the zone radii of this nozzle [mm] (:data:`ZONE_STATEMENTS`
    for the paper's R = 0.14 mm; scaled with R otherwise, and then said so)."""
    a, b, c = (f"{x * 1e3:.3g}" for x in (edges[0], edges[1], nozzle_radius))
    scaled = ("" if math.isclose(nozzle_radius, PAPER_NOZZLE_RADIUS, rel_tol=1e-6)
              else " (the paper's zones scaled with R)")  # fmt: skip
    return {"inner_small": f"G* small for r′ < {a} mm{scaled}",
            "middle_positive": f"G* > 0 for {a}–{b} mm",
            "outer_negative": f"G* < 0 for {b}–{c} mm"}  # fmt: skip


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
    mean_gstar_sem : (3,) ndarray
        Standard errors of the zone means [1/m].
    inner_small, middle_positive, outer_negative : bool or None
        The paper's statement of each zone: True or False where it can be evaluated, None where
        it cannot (the reason is in :attr:`not_evaluable`). The inner zone is small when
        |mean G*| + 2 SE ≤ ``small_fraction`` · max |G*| over r′ < R, and not small when
        |mean G*| − 2 SE exceeds it; the signs of the middle and outer zones are read only where
        the zone mean differs from 0 by more than two standard errors.
    not_evaluable : dict
        Statement name → why it cannot be evaluated.
    """

    edges: np.ndarray
    mean_gstar: np.ndarray
    inner_small: bool | None
    middle_positive: bool | None
    outer_negative: bool | None
    mean_gstar_sem: np.ndarray | None = None
    not_evaluable: dict[str, str] | None = None

    @property
    def matches_paper(self) -> bool | None:
        """True if all three statements hold, False if one is contradicted, else None."""
        values = (self.inner_small, self.middle_positive, self.outer_negative)
        if any(v is False for v in values):
            return False
        if any(v is None for v in values):
            return None
        return True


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
    normalised_rms_sem : (m,) ndarray
        Standard error of u′/U_g,c [–].
    gstar_sem : (m,) ndarray
        Standard error of G* [1/m].
    gstar_max_sem : float
        Standard error of G* at the maximum [1/m].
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
    normalised_rms_sem: np.ndarray | None = None
    gstar_sem: np.ndarray | None = None
    gstar_max_sem: float = math.nan


def gstar_zones(
    bins: RadialBins,
    gstar: np.ndarray,
    count: np.ndarray,
    nozzle_radius: float,
    small_fraction: float = 0.25,
    gstar_sem: np.ndarray | None = None,
) -> GStarZones:
    """Classify G* into the paper's three zones (radii scaled with the nozzle radius R).

    A statement is not evaluable (None, with the reason) where its zone has no bin with a valid
    G*, or, for the two sign statements, where the zone mean lies within two standard errors
    of zero.
    """
    edges = nozzle_radius * np.asarray(ZONE_FRACTIONS)
    c = bins.centres
    sem = np.zeros_like(gstar) if gstar_sem is None else np.asarray(gstar_sem, dtype=np.float64)
    valid = np.isfinite(gstar)
    zone = np.searchsorted(edges, c, side="right")  # 0 inner, 1 middle, 2 outer
    inside = valid & (c < nozzle_radius)
    w = np.where(inside, count, 0).astype(np.float64)
    g = np.where(inside, gstar, 0.0)
    s = np.where(inside & np.isfinite(sem), sem, 0.0)
    wsum = np.bincount(zone, weights=w, minlength=3)
    gsum = np.bincount(zone, weights=w * g, minlength=3)
    s2sum = np.bincount(zone, weights=(w * s) ** 2, minlength=3)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.where(wsum > 0, gsum / wsum, np.nan)
        mean_sem = np.where(wsum > 0, np.sqrt(s2sum) / wsum, np.nan)  # √(Σ w² σ²) / Σ w
    gmax = float(np.max(np.abs(gstar[inside]))) if np.any(inside) else math.nan
    mm = 1e3  # m → mm
    ranges = (f"0–{edges[0] * mm:.3g} mm", f"{edges[0] * mm:.3g}–{edges[1] * mm:.3g} mm",
              f"{edges[1] * mm:.3g}–{nozzle_radius * mm:.3g} mm")  # fmt: skip
    reasons: dict[str, str] = {}
    values: list[bool | None] = []
    for i, name in enumerate(ZONE_STATEMENTS):
        if not np.isfinite(mean[i]):
            reasons[name] = f"no radial bin with a valid G* (≥ 2 crossings) in r′ = {ranges[i]}"
            values.append(None)
        elif i == 0:
            # small: |mean| ≤ f·max|G*| even at two standard errors; large: beyond it even then
            bound = small_fraction * gmax
            if abs(mean[0]) + 2.0 * mean_sem[0] <= bound:
                values.append(True)
            elif abs(mean[0]) - 2.0 * mean_sem[0] > bound:
                values.append(False)
            else:
                reasons[name] = (f"the mean G* in r′ = {ranges[0]}, "
                                 f"{with_error(mean[0], mean_sem[0], '1/m')}, cannot be told "
                                 f"from {small_fraction:g} × max |G*| = {bound:.2g} 1/m within "
                                 "two standard errors")  # fmt: skip
                values.append(None)
        elif mean[i] == 0.0:
            reasons[name] = f"the mean G* in r′ = {ranges[i]} is 0"
            values.append(None)
        elif abs(mean[i]) <= 2.0 * mean_sem[i]:
            reasons[name] = (f"the mean G* in r′ = {ranges[i]}, "
                             f"{with_error(mean[i], mean_sem[i], '1/m')}, is within two "
                             "standard errors of 0")  # fmt: skip
            values.append(None)
        else:
            values.append(bool(mean[i] > 0.0) if i == 1 else bool(mean[i] < 0.0))
    return GStarZones(
        edges=edges,
        mean_gstar=mean,
        inner_small=values[0],
        middle_positive=values[1],
        outer_negative=values[2],
        mean_gstar_sem=mean_sem,
        not_evaluable=reasons,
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
        m4 = np.bincount(idx, weights=(ur - mean[idx]) ** 4, minlength=m) / count
        # SE(m₂) = √((m₄ − m₂²)/n)
        var_sem = np.sqrt(np.maximum(m4 - (dev2 / count) ** 2, 0.0) / count)
    ok = count >= max(min_count, 1)
    rms = np.where(ok, rms, np.nan)
    mean = np.where(count > 0, mean, np.nan)
    u2 = gas_centerline_exit_velocity**2
    norm = rms / gas_centerline_exit_velocity
    q_sem = np.where(ok, var_sem / u2, np.nan)  # SE of (u′/U_g,c)²
    with np.errstate(invalid="ignore", divide="ignore"):
        norm_sem = q_sem / (2.0 * norm)  # d√q = dq / (2√q)
    g, g_sem = derivative_with_error(bins.centres, norm**2, q_sem)
    gstar, gstar_sem = -g, g_sem  # G* = −∂(u′/U_g,c)²/∂r′
    valid = np.isfinite(gstar)
    if np.any(valid):
        i = int(np.nanargmax(gstar))
        gmax, r_max, gmax_sem = float(gstar[i]), float(bins.centres[i]), float(gstar_sem[i])
    else:
        logger.warning("turbophoresis: no bin with a valid G*")
        gmax = r_max = gmax_sem = math.nan
    zones = gstar_zones(bins, gstar, count, nozzle_radius, gstar_sem=gstar_sem)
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
        normalised_rms_sem=norm_sem,
        gstar_sem=gstar_sem,
        gstar_max_sem=gmax_sem,
    )
