"""One-dimensional theory: Fanno nozzle flow and the Li-type particle-velocity model.

:func:`centreline_from_case` evaluates both for a validated case (used by the run pipeline and
``aajet theory``).
"""

from aajet.theory.fanno import FannoResult, fanno_nozzle
from aajet.theory.from_case import centreline_from_case, theory_inputs
from aajet.theory.particle_velocity import CentrelineVelocity, centreline_velocity

__all__ = [
    "CentrelineVelocity",
    "FannoResult",
    "centreline_from_case",
    "centreline_velocity",
    "fanno_nozzle",
    "theory_inputs",
]
