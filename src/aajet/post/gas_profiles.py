"""Radial profiles of the gas at the nozzle-exit plane from cell data (paper Figs. 11, 17).

The exit plane z = L normally lies on the faces between two cell layers. Each cell gets the
weight

    w_j = V_j · max(0, 1 − |z_j − L| / Δz),

with Δz the distance between the centres of the two layers bracketing z = L: within a radial bin
this is linear interpolation between the two layers, volume-weighted inside each layer (a cell
centred exactly on the plane takes the whole weight). The weighted means per radial bin of u_z,
|u|, the Mach number |u|/a (a = √(γ p/ρ), or √(γ R T) when T is given), k and ε follow, and the
gas centreline exit velocity U_g,c (Eq. 21) is the weighted mean u_z of the cells nearest the
axis (r′ < R/4, the centreline of :mod:`aajet.post.centreline`, widened to the innermost cell
ring if none lies inside).
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np

from aajet.post.centreline import centreline_radius
from aajet.post.radial import RadialBins, radial_bins, radial_coordinate

logger = logging.getLogger(__name__)

#: Default number of gas bins across the nozzle radius (20 µm for R = 0.14 mm, cells are 25 µm).
GAS_BINS_PER_RADIUS = 7


@dataclass(frozen=True)
class GasExitProfile:
    """Gas radial profiles at one plane.

    Attributes
    ----------
    bins : RadialBins
    cells : (m,) int ndarray
        Cells with non-zero weight per bin.
    axial_velocity, speed : (m,) ndarray
        u_z and |u| [m/s].
    mach : (m,) ndarray
        |u|/a [–].
    density, pressure : (m,) ndarray
        ρ [kg/m³], p [Pa].
    turbulent_kinetic_energy : (m,) ndarray
        k [m²/s²].
    dissipation_rate : (m,) ndarray
        ε [m²/s³].
    gas_centerline_exit_velocity : float
        U_g,c [m/s].
    plane_z : float
        [m].
    layer_spacing : float
        Δz used [m].
    """

    bins: RadialBins
    cells: np.ndarray
    axial_velocity: np.ndarray
    speed: np.ndarray
    mach: np.ndarray
    density: np.ndarray
    pressure: np.ndarray
    turbulent_kinetic_energy: np.ndarray
    dissipation_rate: np.ndarray
    gas_centerline_exit_velocity: float
    plane_z: float
    layer_spacing: float


def bracketing_layer_spacing(z_centres: np.ndarray, plane_z: float, rel_tol: float = 1e-6) -> float:
    """Distance between the cell-centre layers just below and just above ``plane_z`` [m].

    Layers are the distinct centre z values (to ``rel_tol`` of the domain length). Suited to
    layered (extruded) meshes; pass an explicit spacing otherwise.
    """
    z = np.asarray(z_centres, dtype=np.float64)
    span = float(np.ptp(z)) or 1.0
    levels = np.unique(np.round(z / (rel_tol * span)).astype(np.int64)) * (rel_tol * span)
    below = levels[levels <= plane_z + 0.5 * rel_tol * span]
    above = levels[levels > plane_z + 0.5 * rel_tol * span]
    if below.size == 0 or above.size == 0:
        raise ValueError(f"no cell layers on both sides of z = {plane_z} m")
    lo, hi = below.max(), above.min()
    if abs(lo - plane_z) <= rel_tol * span and below.size > 1:
        return float(min(hi - lo, lo - below[-2]))  # a layer on the plane takes all the weight
    return float(hi - lo)


def gas_exit_profile(
    cell_centres: np.ndarray,
    density: np.ndarray,
    velocity: np.ndarray,
    pressure: np.ndarray,
    turbulent_kinetic_energy: np.ndarray,
    dissipation_rate: np.ndarray,
    plane_z: float,
    nozzle_radius: float,
    cell_volumes: np.ndarray | None = None,
    temperature: np.ndarray | None = None,
    bins: RadialBins | None = None,
    layer_spacing: float | None = None,
    centerline_radius: float | None = None,
    gamma: float = 1.4,
    gas_constant: float = 287.05,
    axis_xy: tuple[float, float] = (0.0, 0.0),
) -> GasExitProfile:
    """Radial gas profiles at the plane z = ``plane_z`` (paper Fig. 11).

    Parameters
    ----------
    cell_centres : (n, 3) ndarray
        [m].
    density, pressure : (n,) ndarray
        ρ [kg/m³], p [Pa].
    velocity : (n, 3) ndarray
        u [m/s].
    turbulent_kinetic_energy, dissipation_rate : (n,) ndarray
        k [m²/s²], ε [m²/s³].
    plane_z : float
        Plane position, normally the nozzle length L [m].
    nozzle_radius : float
        R [m].
    cell_volumes : (n,) ndarray, optional
        [m³]; default equal volumes.
    temperature : (n,) ndarray, optional
        T [K]; the sound speed is then √(γ R T) instead of √(γ p/ρ).
    bins : RadialBins, optional
        Default R/7 wide bins out to R.
    layer_spacing : float, optional
        Δz [m]; default :func:`bracketing_layer_spacing`.
    centerline_radius : float, optional
        Radius of the U_g,c average [m]; default R/4 (:mod:`aajet.post.centreline`), at
        least the cells nearest to the axis.
    gamma, gas_constant : float
        γ [–], R [J/(kg K)].
    """
    xc = np.asarray(cell_centres, dtype=np.float64).reshape(-1, 3)
    if bins is None:
        bins = radial_bins(nozzle_radius, width=nozzle_radius / GAS_BINS_PER_RADIUS)
    dz = bracketing_layer_spacing(xc[:, 2], plane_z) if layer_spacing is None else layer_spacing
    vol = np.ones(xc.shape[0]) if cell_volumes is None else np.asarray(cell_volumes, float)
    w = vol * np.maximum(0.0, 1.0 - np.abs(xc[:, 2] - plane_z) / dz)  # V_j (1 − |z_j − L|/Δz)
    sel = np.flatnonzero(w > 0.0)
    w = w[sel]
    r = radial_coordinate(xc[sel], axis_xy)
    u = np.asarray(velocity, dtype=np.float64).reshape(-1, 3)[sel]
    rho = np.asarray(density, dtype=np.float64)[sel]
    p = np.asarray(pressure, dtype=np.float64)[sel]
    if temperature is None:
        a = np.sqrt(gamma * p / rho)  # a = √(γ p/ρ)
    else:
        a = np.sqrt(gamma * gas_constant * np.asarray(temperature, dtype=np.float64)[sel])
    speed = np.linalg.norm(u, axis=1)
    fields = {
        "axial_velocity": u[:, 2],
        "speed": speed,
        "mach": speed / a,
        "density": rho,
        "pressure": p,
        "turbulent_kinetic_energy": np.asarray(turbulent_kinetic_energy, float)[sel],
        "dissipation_rate": np.asarray(dissipation_rate, float)[sel],
    }
    idx = bins.index(r)
    inb = idx >= 0
    m = bins.size
    wsum = np.bincount(idx[inb], weights=w[inb], minlength=m)
    cells = np.bincount(idx[inb], minlength=m)
    means = {}
    with np.errstate(invalid="ignore", divide="ignore"):
        for name, f in fields.items():
            s = np.bincount(idx[inb], weights=w[inb] * f[inb], minlength=m)
            means[name] = np.where(wsum > 0.0, s / wsum, np.nan)  # Σ w f / Σ w
    rc = centreline_radius(nozzle_radius)
    if centerline_radius is not None:
        rc = float(centerline_radius)
    if r.size:
        near = (r < rc) | (r <= float(r.min()) * (1.0 + 1e-6))
        u_gc = float(np.sum(w[near] * u[near, 2]) / np.sum(w[near]))
    else:
        logger.warning("gas exit profile: no cell near z = %g m", plane_z)
        u_gc = math.nan
    logger.info(
        "gas exit profile at z = %.4g m: %d cells, U_g,c = %.1f m/s", plane_z, sel.size, u_gc
    )
    return GasExitProfile(
        bins=bins,
        cells=cells,
        gas_centerline_exit_velocity=u_gc,
        plane_z=float(plane_z),
        layer_spacing=float(dz),
        **means,
    )
