"""The 1-D theory (Fanno nozzle + Li-type particle model) evaluated for a validated case.

One mapping from a :class:`aajet.config.Case` to the inputs of
:func:`aajet.theory.particle_velocity.centreline_velocity`, shared by the run pipeline (the
theory-comparison figure) and ``aajet theory``. The model is that of ``docs/physics.md`` §4 and §6:
a straight nozzle of the case's ``mesh.nozzle_diameter`` and ``mesh.nozzle_length``, fed from the
absolute inlet total pressure, and a single particle of ``particles.diameter`` (no loading).
"""

from __future__ import annotations

import logging

from aajet.config import Case
from aajet.theory.particle_velocity import CentrelineVelocity, centreline_velocity

logger = logging.getLogger(__name__)

#: Smallest particle velocity at the nozzle inlet passed to the model [m/s]: the segment
#: integration divides by the particle velocity, so an injection speed of 0 is raised to this.
MIN_INJECTION_VELOCITY = 1e-3


def theory_inputs(case: Case) -> dict[str, float]:
    """Keyword arguments of :func:`centreline_velocity` for ``case`` (all SI).

    Parameters
    ----------
    case : Case
        A validated case.

    Returns
    -------
    dict of str to float
        ``total_pressure`` (absolute) [Pa], ``total_temperature`` [K], ``ambient_pressure`` [Pa],
        ``nozzle_diameter``, ``nozzle_length``, ``particle_diameter``, ``free_jet_length`` [m],
        ``particle_density`` [kg/m³], ``injection_velocity`` [m/s] (at least
        :data:`MIN_INJECTION_VELOCITY`), ``gamma`` [-] and ``gas_constant`` [J/(kg K)].
    """
    return {
        "total_pressure": float(case.gas.inlet_total_pressure_absolute),
        "total_temperature": float(case.gas.total_temperature),
        "ambient_pressure": float(case.gas.ambient_pressure),
        "nozzle_diameter": float(case.mesh.nozzle_diameter),
        "nozzle_length": float(case.mesh.nozzle_length),
        "particle_diameter": float(case.particles.diameter),
        "particle_density": float(case.particles.density),
        "injection_velocity": max(float(case.particles.injection_velocity), MIN_INJECTION_VELOCITY),
        "free_jet_length": float(case.mesh.free_jet_length),
        "gamma": float(case.gas.gamma),
        "gas_constant": float(case.gas.gas_constant),
    }


def centreline_from_case(case: Case) -> CentrelineVelocity:
    """The 1-D centreline solution (docs/physics.md §4) for the case's operating point.

    Parameters
    ----------
    case : Case
        A validated case. The model treats the nozzle as straight, with the exit diameter
        ``mesh.nozzle_diameter`` over ``mesh.nozzle_length``; for other nozzle shapes a warning is
        logged and that approximation is used.

    Returns
    -------
    CentrelineVelocity
        Gas and particle velocity along the axis [m/s] at z [m] (0 at the nozzle inlet), through
        the nozzle and ``mesh.free_jet_length`` of free jet, with the Fanno solution.
    """
    generator = case.mesh.generator
    if generator != "cylindrical_nozzle":
        logger.warning(
            "1-D theory: mesh.generator = %r; the model treats the nozzle as straight "
            "(diameter %.4g mm, length %.4g mm)",
            generator,
            case.mesh.nozzle_diameter * 1e3,
            case.mesh.nozzle_length * 1e3,
        )
    return centreline_velocity(**theory_inputs(case))
