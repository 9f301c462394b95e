"""Radial bins of a jet cross-section: per-bin statistics, polynomial fit, concentration, regions.

The paper (Zhu et al. 2021, §4.3, Figs. 10 and 13) divides the nozzle-exit and free-jet sections
into annuli by the radial distance r′ = √(x² + y²) from the jet axis, reports the mean axial
particle velocity per annulus with a polynomial fit, the particle number concentration per
annulus, and the share of particles in three regions: region 1 r′ < 0.05 mm, region 2
0.05 ≤ r′ < 0.10 mm, region 3 r′ ≥ 0.10 mm for the 0.28 mm nozzle (docs/physics.md §3.1). For
other nozzles every radius here scales with the nozzle radius R (0.05 mm → 0.05/0.14 R).

Default bins: width R/14 (10 µm for the 0.28 mm nozzle), so that the region boundaries
(5/14 R, 10/14 R) and the G* zone boundary (12/14 R) fall on bin edges.

All functions are vectorised (``np.bincount``); empty bins give NaN with count 0.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np

logger = logging.getLogger(__name__)

#: Radius of the paper's 0.28 mm nozzle [m]; the region and zone radii are given for it.
PAPER_NOZZLE_RADIUS = 0.14e-3
#: Region boundaries of the paper (§4.3) as fractions of the nozzle radius: 0.05 mm, 0.10 mm.
REGION_FRACTIONS = (0.05e-3 / PAPER_NOZZLE_RADIUS, 0.10e-3 / PAPER_NOZZLE_RADIUS)
#: Default number of bins across the nozzle radius (10 µm bins for R = 0.14 mm).
BINS_PER_RADIUS = 14


@dataclass(frozen=True)
class RadialBins:
    """Annular bins r_i ≤ r′ < r_{i+1}.

    Attributes
    ----------
    edges : (m + 1,) ndarray
        Bin edges [m], increasing, edges[0] ≥ 0.
    """

    edges: np.ndarray

    def __post_init__(self) -> None:
        edges = np.asarray(self.edges, dtype=np.float64)
        if edges.ndim != 1 or edges.size < 2:
            raise ValueError("RadialBins: need at least two edges")
        if edges[0] < 0.0 or np.any(np.diff(edges) <= 0.0):
            raise ValueError("RadialBins: edges must be ≥ 0 and strictly increasing")
        edges.flags.writeable = False
        object.__setattr__(self, "edges", edges)

    @property
    def size(self) -> int:
        """Number of bins."""
        return self.edges.size - 1

    @property
    def centres(self) -> np.ndarray:
        """Bin mid-radii (r_i + r_{i+1})/2 [m]."""
        return 0.5 * (self.edges[1:] + self.edges[:-1])

    @property
    def areas(self) -> np.ndarray:
        """Annulus areas π (r_{i+1}² − r_i²) [m²]."""
        return math.pi * (self.edges[1:] ** 2 - self.edges[:-1] ** 2)

    def index(self, r: np.ndarray) -> np.ndarray:
        """Bin index of each radius; −1 outside [edges[0], edges[-1])."""
        idx = np.searchsorted(self.edges, np.asarray(r, dtype=np.float64), side="right") - 1
        idx[(idx < 0) | (idx >= self.size)] = -1
        return idx


def radial_bins(
    nozzle_radius: float,
    outer_radius: float | None = None,
    width: float | None = None,
    edges: np.ndarray | None = None,
) -> RadialBins:
    """Radial bins scaled with the nozzle radius.

    Parameters
    ----------
    nozzle_radius : float
        Nozzle radius R [m].
    outer_radius : float, optional
        Last edge [m] (rounded up to a whole bin); default R (exit plane). Use e.g. 2 R for the
        free-jet plane, where the jet has spread.
    width : float, optional
        Bin width [m]; default R/14 (10 µm for R = 0.14 mm).
    edges : array, optional
        Explicit edges [m]; overrides the other arguments.

    Returns
    -------
    RadialBins
    """
    if edges is not None:
        return RadialBins(np.asarray(edges, dtype=np.float64))
    if nozzle_radius <= 0.0:
        raise ValueError(f"nozzle_radius = {nozzle_radius}: must be > 0")
    outer = nozzle_radius if outer_radius is None else float(outer_radius)
    w = nozzle_radius / BINS_PER_RADIUS if width is None else float(width)
    if w <= 0.0 or outer <= 0.0:
        raise ValueError("radial_bins: width and outer_radius must be > 0")
    n = max(1, int(math.ceil(outer / w * (1.0 - 1e-9))))
    # 15 significant digits: the edges read 1e-05, not 9.999999999999999e-06 (R/14 × k)
    return RadialBins(np.array([float(f"{e:.15g}") for e in w * np.arange(n + 1)]))


def radial_coordinate(
    position: np.ndarray, axis_xy: tuple[float, float] = (0.0, 0.0)
) -> np.ndarray:
    """r′ = √((x − x₀)² + (y − y₀)²) of points (n, 3) [m] from a jet axis along z."""
    p = np.asarray(position, dtype=np.float64)
    return np.hypot(p[:, 0] - axis_xy[0], p[:, 1] - axis_xy[1])


@dataclass(frozen=True)
class BinnedStatistic:
    """Per-bin sample statistics of one quantity.

    Attributes
    ----------
    bins : RadialBins
    count : (m,) int ndarray
        Samples per bin.
    mean, std, sem : (m,) ndarray
        Mean, standard deviation (ddof = 1) and standard error std/√n, in the quantity's units;
        NaN where the count is too small (mean: n = 0; std, sem: n < 2).
    """

    bins: RadialBins
    count: np.ndarray
    mean: np.ndarray
    std: np.ndarray
    sem: np.ndarray


def binned_statistic(r: np.ndarray, values: np.ndarray, bins: RadialBins) -> BinnedStatistic:
    """Count, mean, std and standard error of ``values`` per radial bin (samples outside dropped).

    Two-pass (mean, then Σ(v − mean)²) to avoid cancellation.
    """
    idx = bins.index(r)
    keep = idx >= 0
    idx, v = idx[keep], np.asarray(values, dtype=np.float64)[keep]
    m = bins.size
    count = np.bincount(idx, minlength=m)
    total = np.bincount(idx, weights=v, minlength=m)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.where(count > 0, total / np.maximum(count, 1), np.nan)
        dev2 = np.bincount(idx, weights=(v - mean[idx]) ** 2, minlength=m)
        std = np.where(count > 1, np.sqrt(dev2 / np.maximum(count - 1, 1)), np.nan)
        sem = std / np.sqrt(count)
    return BinnedStatistic(bins=bins, count=count, mean=mean, std=std, sem=sem)


@dataclass(frozen=True)
class EvenPolynomialFit:
    """Least-squares fit u(r′) = Σ_k a_k r′^(2k), k = 0 … degree/2.

    Attributes
    ----------
    degree : int
        Highest power of r′ (even).
    coefficients : (degree/2 + 1,) ndarray
        a_k in units [u]/m^(2k), lowest power first; NaN if the fit was impossible.
    powers : tuple of int
        The powers 0, 2, …, degree.
    rms_residual : float
        RMS of the sample residuals [u].
    samples : int
        Number of samples fitted.
    value_at_axis_sem : float
        Standard error of a_0 [u]: √(s² (DᵀD)⁻¹₀₀), s² = Σ residual² / (n − p), D the design
        matrix, p the number of coefficients (ordinary least squares with independent samples;
        NaN with n ≤ p).
    """

    degree: int
    coefficients: np.ndarray
    powers: tuple[int, ...]
    rms_residual: float
    samples: int
    value_at_axis_sem: float = math.nan

    def __call__(self, r: np.ndarray | float) -> np.ndarray:
        """The fitted curve at radii r [m]."""
        r2 = np.asarray(r, dtype=np.float64) ** 2
        return np.polynomial.polynomial.polyval(r2, self.coefficients)

    @property
    def value_at_axis(self) -> float:
        """u(0) = a_0."""
        return float(self.coefficients[0])


def fit_even_polynomial(
    r: np.ndarray, values: np.ndarray, degree: int = 4, length_scale: float | None = None
) -> EvenPolynomialFit:
    """Fit an even polynomial in r′ to individual samples.

    The least squares run over the samples themselves, so each radial bin weighs by its count and
    no bin-averaging bias enters (the mean of r′² over a bin is not the squared bin centre).

    Parameters
    ----------
    r, values : (n,) ndarray
        Radii [m] and values (e.g. axial velocity [m/s]).
    degree : {0, 2, 4, 6}
        Highest power of r′.
    length_scale : float, optional
        Scale for conditioning (fit in r′/ℓ, converted back); default max r′.
    """
    if degree not in (0, 2, 4, 6):
        raise ValueError(f"degree = {degree}: must be one of 0, 2, 4, 6")
    powers = tuple(range(0, degree + 1, 2))
    r = np.asarray(r, dtype=np.float64)
    v = np.asarray(values, dtype=np.float64)
    n = r.size
    if n < len(powers):
        logger.warning("polynomial fit: %d samples < %d coefficients; NaN fit", n, len(powers))
        nan = np.full(len(powers), np.nan)
        return EvenPolynomialFit(degree, nan, powers, math.nan, n)
    scale = float(length_scale or np.max(r) or 1.0)
    xi2 = (r / scale) ** 2
    design = np.vander(xi2, len(powers), increasing=True)  # columns 1, ξ², ξ⁴, …
    coef_xi, *_ = np.linalg.lstsq(design, v, rcond=None)
    coef = coef_xi / scale ** np.array(powers, dtype=np.float64)  # a_k = b_k / ℓ^(2k)
    residual = design @ coef_xi - v
    rms = float(np.sqrt(np.mean(residual**2)))
    a0_sem = math.nan
    p = len(powers)
    if n > p:
        s2 = float(residual @ residual) / (n - p)  # s² = RSS / (n − p)
        try:
            a0_sem = math.sqrt(s2 * float(np.linalg.inv(design.T @ design)[0, 0]))
        except np.linalg.LinAlgError:
            a0_sem = math.nan
    return EvenPolynomialFit(degree, coef, powers, rms, n, a0_sem)


@dataclass(frozen=True)
class Concentration:
    """Particle number concentration per radial bin.

    Attributes
    ----------
    bins : RadialBins
    count : (m,) int ndarray
        Crossings per bin.
    flux : (m,) ndarray
        Number flux density n_i / (Δt · A_i) [1/(m² s)], A_i = π (r_{i+1}² − r_i²).
    flux_sem : (m,) ndarray
        Poisson standard error √n_i / (Δt · A_i) [1/(m² s)].
    pdf : (m,) ndarray
        Area probability density n_i / (N · A_i) [1/m²], N = all crossings inside the bins, so
        Σ pdf_i A_i = 1 (NaN if N = 0).
    duration : float
        Sampling window Δt [s].
    pdf_sem : (m,) ndarray
        Binomial standard error of the pdf, √(f_i (1 − f_i) / N) / A_i with f_i = n_i / N
        [1/m²] (NaN if N = 0).
    """

    bins: RadialBins
    count: np.ndarray
    flux: np.ndarray
    flux_sem: np.ndarray
    pdf: np.ndarray
    duration: float
    pdf_sem: np.ndarray | None = None

    def __post_init__(self) -> None:
        if self.pdf_sem is None:
            object.__setattr__(self, "pdf_sem", np.full(self.bins.size, np.nan))


def concentration(r: np.ndarray, bins: RadialBins, duration: float) -> Concentration:
    """Crossings per unit time per unit annulus area, and the area PDF (paper Figs. 10c, 13).

    Parameters
    ----------
    r : (n,) ndarray
        Radii of the crossings [m].
    bins : RadialBins
    duration : float
        Length of the sampling window [s] (> 0).
    """
    if not duration > 0.0:
        raise ValueError(f"duration = {duration}: must be > 0")
    idx = bins.index(r)
    count = np.bincount(idx[idx >= 0], minlength=bins.size)
    area = bins.areas
    flux = count / (duration * area)  # n_i / (Δt π (r₂² − r₁²))
    flux_sem = np.sqrt(count) / (duration * area)
    total = int(count.sum())
    pdf = count / (total * area) if total > 0 else np.full(bins.size, np.nan)
    pdf_sem = np.full(bins.size, np.nan)
    if total > 0:
        f = count / total
        pdf_sem = np.sqrt(f * (1.0 - f) / total) / area  # √(f (1 − f)/N) / A_i
    return Concentration(bins, count, flux, flux_sem, pdf, float(duration), pdf_sem)


@dataclass(frozen=True)
class RegionShares:
    """Particle number shares of the paper's three regions (§4.3, Figs. 13b, 16).

    Attributes
    ----------
    edges : (2,) ndarray
        Region boundaries r₁, r₂ [m]: region 1 r′ < r₁, region 2 r₁ ≤ r′ < r₂, region 3 r′ ≥ r₂.
    count : (3,) int ndarray
        Crossings per region.
    fraction : (3,) ndarray
        count / Σ count (sums to 1; NaN if there are no crossings).
    fraction_sem : (3,) ndarray
        Binomial standard error √(f (1 − f) / N).
    """

    edges: np.ndarray
    count: np.ndarray
    fraction: np.ndarray
    fraction_sem: np.ndarray

    @property
    def total(self) -> int:
        """All crossings counted."""
        return int(self.count.sum())


def region_edges(nozzle_radius: float) -> np.ndarray:
    """Region boundaries (0.05, 0.10 mm) × R / 0.14 mm [m]."""
    return nozzle_radius * np.asarray(REGION_FRACTIONS)


def region_shares(
    r: np.ndarray, nozzle_radius: float, edges: tuple[float, float] | None = None
) -> RegionShares:
    """Shares of crossings in regions 1–3 (radii scaled with the nozzle radius).

    Parameters
    ----------
    r : (n,) ndarray
        Radii of the crossings [m].
    nozzle_radius : float
        R [m]; region edges are R·(0.05/0.14, 0.10/0.14) unless ``edges`` are given.
    edges : (r₁, r₂), optional
        Explicit region boundaries [m].
    """
    e = region_edges(nozzle_radius) if edges is None else np.asarray(edges, dtype=np.float64)
    region = np.searchsorted(e, np.asarray(r, dtype=np.float64), side="right")  # 0, 1, 2
    count = np.bincount(region, minlength=3)
    total = count.sum()
    if total == 0:
        nan = np.full(3, np.nan)
        return RegionShares(e, count, nan, nan.copy())
    frac = count / total
    sem = np.sqrt(frac * (1.0 - frac) / total)
    return RegionShares(e, count, frac, sem)
