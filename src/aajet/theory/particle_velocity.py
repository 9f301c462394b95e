"""Li-type one-dimensional particle-velocity model of a micro-abrasive air jet.

Reconstruction of Li, Wang & Fan (2009) as specified in ``docs/physics.md`` §4 (the paper's
reference "theory" curve, Figs. 5–6): the gas follows the Fanno line through the straight nozzle
(:mod:`aajet.theory.fanno`); a single particle (ε = 1, no loading) is accelerated segment by
segment with constant acceleration per segment,

    a_k = (3/4) C_d ρ_g,k |u_g,k − v_k| (u_g,k − v_k) / (ρ_p d),   v_{k+1}² = v_k² + 2 a_k Δx,

then continues in the free jet, where the gas centreline velocity is the fully expanded jet
velocity V_j over a potential core of ``core_length_ratio``·d_n and decays as 1/z beyond it.
The radial profile is the corrected Eq. 20 of the paper,

    U_p(x, z) = U_p(0, z) exp[−ln 2 (x / b(z))²],   b(z) = d_n/2 + z tan(θ_A/2).

ASSUMED parts (docs/physics.md §4): the Fanno gas model, the free-jet core length (6 d_n) and
decay law, the squared Gaussian argument and b(z).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from aajet.theory.fanno import FannoResult, fanno_nozzle, fanno_parameter, sutherland_viscosity


def dallavalle_drag_coefficient(reynolds: float) -> float:
    """C_d = (0.63 + 4.8/√Re)² (Dallavalle; Di Felice 1994)."""
    return (0.63 + 4.8 / math.sqrt(max(reynolds, 1e-12))) ** 2


def schiller_naumann_drag_coefficient(reynolds: float) -> float:
    """C_d = 24/Re (1 + 0.15 Re^0.687) for Re < 1000, 0.44 above (Schiller & Naumann 1933)."""
    re = max(reynolds, 1e-12)
    return 24.0 / re * (1.0 + 0.15 * re**0.687) if re < 1000.0 else 0.44


DRAG_LAWS = {
    "dallavalle": dallavalle_drag_coefficient,
    "schiller_naumann": schiller_naumann_drag_coefficient,
}


@dataclass(frozen=True)
class CentrelineVelocity:
    """1-D centreline solution through the nozzle and the free jet.

    Attributes
    ----------
    z : (n,) ndarray
        Axial position [m]; 0 at the nozzle inlet, ``nozzle_length`` at the exit.
    gas_velocity, particle_velocity : (n,) ndarray
        Gas and particle centreline velocity [m/s].
    gas_density : (n,) ndarray
        Gas density [kg/m³].
    exit_gas_velocity, exit_particle_velocity : float
        Values at the nozzle exit [m/s].
    nozzle_transit_time : float
        Particle residence time in the nozzle [s].
    nozzle : FannoResult
        The gas solution in the nozzle.
    """

    z: np.ndarray
    gas_velocity: np.ndarray
    particle_velocity: np.ndarray
    gas_density: np.ndarray
    exit_gas_velocity: float
    exit_particle_velocity: float
    nozzle_transit_time: float
    nozzle: FannoResult


def _fanno_state_along(
    result: FannoResult,
    t0: float,
    friction: float,
    diameter: float,
    z: np.ndarray,
    gamma: float,
    gas_constant: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Gas velocity, density and temperature at positions z along the Fanno line."""
    f_l1 = fanno_parameter(result.inlet_mach, gamma)
    u = np.empty_like(z)
    rho = np.empty_like(z)
    temp = np.empty_like(z)
    for i, zi in enumerate(z):  # setup only (≈ 10² points), not a time loop
        target = f_l1 - friction * zi / diameter
        if target <= 1e-14:
            m = result.exit_mach
        else:
            m = brentq(
                lambda mm, t=target: fanno_parameter(mm, gamma) - t,
                result.inlet_mach * (1 - 1e-12),
                1.0,
                xtol=1e-14,
            )
        t = t0 / (1.0 + 0.5 * (gamma - 1.0) * m * m)
        u[i] = m * math.sqrt(gamma * gas_constant * t)
        rho[i] = result.mass_flux / u[i]
        temp[i] = t
    return u, rho, temp


def centreline_velocity(
    total_pressure: float,
    total_temperature: float,
    ambient_pressure: float,
    nozzle_diameter: float,
    nozzle_length: float,
    particle_diameter: float,
    particle_density: float,
    injection_velocity: float = 1.0,
    free_jet_length: float = 2.0e-3,
    segments: int = 400,
    core_length_ratio: float = 6.0,
    drag_law: str = "dallavalle",
    gamma: float = 1.4,
    gas_constant: float = 287.05,
) -> CentrelineVelocity:
    """Centreline particle velocity of the 1-D model (docs/physics.md §4), nozzle and free jet.

    Parameters
    ----------
    total_pressure : float
        Absolute stagnation pressure p₀ [Pa].
    total_temperature : float
        Stagnation temperature [K].
    ambient_pressure : float
        Absolute ambient pressure [Pa].
    nozzle_diameter, nozzle_length : float
        Straight nozzle [m].
    particle_diameter, particle_density : float
        Particle [m, kg/m³].
    injection_velocity : float
        Particle velocity at the nozzle inlet [m/s].
    free_jet_length : float
        Distance downstream of the exit to integrate [m].
    segments : int
        Number of nozzle segments (≥ 200, docs/physics.md §4); the free jet uses segments of
        the same length.
    core_length_ratio : float
        Potential-core length of the free jet in nozzle diameters.
    drag_law : {"dallavalle", "schiller_naumann"}
        Single-sphere drag coefficient.
    """
    if segments < 200:
        raise ValueError(f"segments = {segments}: at least 200 are needed (docs/physics.md §4)")
    if drag_law not in DRAG_LAWS:
        raise ValueError(f"drag_law = {drag_law!r}; allowed: {sorted(DRAG_LAWS)}")
    cd_of = DRAG_LAWS[drag_law]
    nozzle = fanno_nozzle(
        total_pressure,
        total_temperature,
        ambient_pressure,
        nozzle_diameter,
        nozzle_length,
        gamma,
        gas_constant,
    )
    dz = nozzle_length / segments
    n_jet = max(1, int(math.ceil(free_jet_length / dz)))
    z_noz = np.linspace(0.0, nozzle_length, segments + 1)
    u_noz, rho_noz, t_noz = _fanno_state_along(
        nozzle,
        total_temperature,
        nozzle.friction_factor,
        nozzle_diameter,
        z_noz,
        gamma,
        gas_constant,
    )
    z_jet = nozzle_length + dz * np.arange(1, n_jet + 1)
    s = z_jet - nozzle_length
    core = core_length_ratio * nozzle_diameter
    t_jet = total_temperature / (1.0 + 0.5 * (gamma - 1.0) * nozzle.jet_mach**2)
    # U_c = V_j for s ≤ core, V_j core/s beyond (self-similar round jet, ASSUMED)
    u_jet = nozzle.jet_velocity * np.minimum(1.0, core / np.maximum(s, 1e-300))
    rho_jet = np.full_like(s, ambient_pressure / (gas_constant * t_jet))
    temp_jet = np.full_like(s, t_jet)
    z = np.concatenate([z_noz, z_jet])
    u = np.concatenate([u_noz, u_jet])
    rho = np.concatenate([rho_noz, rho_jet])
    temp = np.concatenate([t_noz, temp_jet])
    v = np.empty_like(z)
    v[0] = injection_velocity
    transit = 0.0
    for k in range(z.size - 1):  # ≤ 10³ segments, setup-time theory curve
        rel = u[k] - v[k]
        mu = sutherland_viscosity(temp[k])
        re = rho[k] * particle_diameter * abs(rel) / mu
        # a_k = (3/4) C_d ρ_g |u − v| (u − v) / (ρ_p d)
        a = 0.75 * cd_of(re) * rho[k] * abs(rel) * rel / (particle_density * particle_diameter)
        step = z[k + 1] - z[k]
        v[k + 1] = math.sqrt(max(v[k] ** 2 + 2.0 * a * step, 0.0))
        if z[k + 1] <= nozzle_length + 1e-15:
            transit += 2.0 * step / max(v[k] + v[k + 1], 1e-300)
    return CentrelineVelocity(
        z=z,
        gas_velocity=u,
        particle_velocity=v,
        gas_density=rho,
        exit_gas_velocity=float(u[segments]),
        exit_particle_velocity=float(v[segments]),
        nozzle_transit_time=transit,
        nozzle=nozzle,
    )


def radial_profile(
    centreline: float | np.ndarray,
    r: np.ndarray,
    z_from_exit: float,
    nozzle_diameter: float,
    expansion_angle_deg: float = 13.5,
) -> np.ndarray:
    """Radial particle-velocity profile, corrected paper Eq. 20 [m/s].

    U_p(r, z) = U_p(0, z) exp[−ln2 (r/b)²],  b = d_n/2 + z tan(θ_A/2), z measured from the exit.
    """
    b = 0.5 * nozzle_diameter + z_from_exit * math.tan(math.radians(0.5 * expansion_angle_deg))
    return np.asarray(centreline) * np.exp(-math.log(2.0) * (np.asarray(r) / b) ** 2)
