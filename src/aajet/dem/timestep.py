"""DEM time-step limits: Rayleigh time and contact duration at the largest impact speed.

Rayleigh time (Li, Xu & Thornton, Powder Technol. 160 (2005) 219; LIGGGHTS
``fix_check_timestep_gran.cpp``)::

    T_R = π R sqrt(ρ/G) / (0.1631 ν + 0.8766),   G = Y / (2 (1 + ν))

Contact duration: Hertz, elastic, t_c = 2.868 (m*²/(R* Y*² v))^(1/5) at the largest expected
impact speed v (it shrinks as v^(-1/5)); linear spring–dashpot, paper Eq. 18.

A time step above :data:`SAFE_TIME_STEP_FRACTION` = 0.2 of the smaller of the two is refused.
0.2 is LIGGGHTS' customary warning level for the Rayleigh time (``check/timestep/gran``) and
leaves at least 5 steps per contact at the fastest impact; stability is lost near 0.3–0.5 of
the contact time. Accurate restitution needs far smaller steps (about 1/50 of t_c for 1 %,
1/500 for 0.1 %: see the verification tests), which the limit does not enforce.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from aajet.dem.contact import HERTZ_MINDLIN, contact_model_id
from aajet.dem.contact.hertz_mindlin import hertz_contact_time
from aajet.dem.contact.linear_spring_dashpot import (
    linear_contact_time,
    linear_normal_stiffness,
)
from aajet.dem.materials import RESTITUTION, WALL_MATERIAL, Y_STAR, ContactTable
from aajet.dem.params import MaterialParams, ParticleParams

#: Largest accepted Δt as a fraction of min(Rayleigh time, contact time).
SAFE_TIME_STEP_FRACTION = 0.2


def rayleigh_time(radius: float, material: MaterialParams) -> float:
    """Rayleigh wave time of a sphere [s].

    Parameters
    ----------
    radius : float
        Particle radius [m].
    material : MaterialParams
        Its material (Y [Pa], ν, ρ [kg/m³]).
    """
    shear = material.youngs_modulus / (2.0 * (1.0 + material.poisson_ratio))  # G = Y/(2(1+ν))
    # T_R = π R sqrt(ρ/G) / (0.1631 ν + 0.8766)
    return (math.pi * radius * math.sqrt(material.density / shear)
            / (0.1631 * material.poisson_ratio + 0.8766))  # fmt: skip


@dataclass(frozen=True)
class TimeStepLimits:
    """The time scales a DEM step must resolve [s].

    Attributes
    ----------
    rayleigh : float
        Rayleigh time of the smallest particle.
    contact_particle : float
        Contact duration of two smallest particles at the largest impact speed.
    contact_wall : float
        Contact duration of the smallest particle with a wall at the largest impact speed.
    impact_velocity : float
        Impact speed used [m/s].
    """

    rayleigh: float
    contact_particle: float
    contact_wall: float
    impact_velocity: float

    @property
    def limit(self) -> float:
        """Largest accepted time step [s]."""
        return SAFE_TIME_STEP_FRACTION * min(self.rayleigh, self.contact_particle,
                                             self.contact_wall)  # fmt: skip


def time_step_limits(
    params: ParticleParams, table: ContactTable | None = None, particle_material: int = 0
) -> TimeStepLimits:
    """Rayleigh and contact times for the smallest particle of ``params``.

    Parameters
    ----------
    params : ParticleParams
        Particle settings (diameters, contact model, max_impact_velocity).
    table : ContactTable, optional
        Contact properties; default ``ContactTable.from_params(params)``.
    particle_material : int
        Material index of the particles in ``table``.
    """
    table = table or ContactTable.from_params(params)
    radius = 0.5 * params.smallest_diameter()
    material = table.materials[particle_material]
    mass = material.density * 4.0 / 3.0 * math.pi * radius**3
    v = params.max_impact_velocity
    model = contact_model_id(params.contact_model)

    def contact_time(partner: int, m_star: float, r_star: float) -> float:
        prop = table.props[particle_material, partner]
        if model == HERTZ_MINDLIN:
            return hertz_contact_time(m_star, r_star, prop[Y_STAR], v)
        k_n = params.linear_normal_stiffness or linear_normal_stiffness(
            r_star, m_star, prop[Y_STAR], params.characteristic_velocity
        )
        return linear_contact_time(m_star, k_n, prop[RESTITUTION])

    wall = min(WALL_MATERIAL, table.n_materials - 1)
    return TimeStepLimits(
        rayleigh=rayleigh_time(radius, material),
        contact_particle=contact_time(particle_material, 0.5 * mass, 0.5 * radius),
        contact_wall=contact_time(wall, mass, radius),
        impact_velocity=v,
    )


def check_time_step(time_step: float, limits: TimeStepLimits) -> None:
    """Refuse a time step above the safe fraction of the limits.

    Raises
    ------
    ValueError
        Naming the time step, the limits and what to change.
    """
    if time_step <= limits.limit:
        return
    raise ValueError(
        f"particles.time_step = {time_step:.4g} s is too large: the limit is "
        f"{limits.limit:.4g} s = {SAFE_TIME_STEP_FRACTION} × min(Rayleigh time "
        f"{limits.rayleigh:.4g} s, particle–particle contact time {limits.contact_particle:.4g} s, "
        f"particle–wall contact time {limits.contact_wall:.4g} s at an impact speed of "
        f"{limits.impact_velocity:.4g} m/s). Use time_step ≤ {limits.limit:.3g} s, or soften the "
        f"materials (lower youngs_modulus), or lower max_impact_velocity if impacts are slower."
    )
