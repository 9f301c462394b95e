"""aajet.coupling: semi-resolved (and unresolved) gas–particle coupling (docs/physics.md §2).

Entry point: :class:`CoupledModel` with its :class:`CouplingParams`. The steps it chains are
public too: particle location (:func:`locate_particles`), kernel neighbourhoods with the wall
extension (:class:`NeighbourhoodSearch`), Shepard-normalised weights
(:func:`neighbourhood_weights`), void fraction (per cell and Eq. 17), interpolation, drag laws
and extra forces, turbulent dispersion and the conservative deposit.
"""

from aajet.coupling.deposit import deposit, drag_work_source, momentum_source, scatter
from aajet.coupling.dispersion import (
    RandomWalkState,
    lagrangian_time_scale,
    random_walk_step,
    taylor_diffusivity,
)
from aajet.coupling.drag import (
    DRAG_LAWS,
    DRAG_MODULES,
    drag_coefficient,
    drag_forces,
    drag_law_id,
)
from aajet.coupling.forces import magnus_lift, pressure_gradient_force, saffman_mei_lift
from aajet.coupling.interpolate import interpolate
from aajet.coupling.kernels import (
    DOUBLE_COSINE,
    GAUSSIAN,
    HOST_CELL,
    KERNELS,
    SMOOTHING_KERNELS,
    host_cell_stencil,
    kernel_id,
    kernel_value,
)
from aajet.coupling.locate import ParticleLocation, locate_particles
from aajet.coupling.model import CoupledModel, exponential_factor
from aajet.coupling.neighbourhood import (
    Neighbourhood,
    NeighbourhoodSearch,
    find_neighbourhoods,
    neighbourhood_search,
    support_radius,
)
from aajet.coupling.params import METHODS, CouplingParams
from aajet.coupling.void_fraction import (
    MIN_VOID_FRACTION,
    cell_void_fraction,
    host_solid_volume,
    kernel_solid_volume,
    particle_void_fraction,
    particle_volume,
)
from aajet.coupling.weights import kernel_weights, neighbourhood_weights

__all__ = [
    "DOUBLE_COSINE",
    "DRAG_LAWS",
    "DRAG_MODULES",
    "GAUSSIAN",
    "HOST_CELL",
    "KERNELS",
    "METHODS",
    "MIN_VOID_FRACTION",
    "SMOOTHING_KERNELS",
    "CoupledModel",
    "CouplingParams",
    "Neighbourhood",
    "NeighbourhoodSearch",
    "ParticleLocation",
    "RandomWalkState",
    "cell_void_fraction",
    "deposit",
    "drag_coefficient",
    "drag_forces",
    "drag_law_id",
    "drag_work_source",
    "exponential_factor",
    "find_neighbourhoods",
    "host_cell_stencil",
    "host_solid_volume",
    "interpolate",
    "kernel_id",
    "kernel_solid_volume",
    "kernel_value",
    "kernel_weights",
    "lagrangian_time_scale",
    "locate_particles",
    "magnus_lift",
    "momentum_source",
    "neighbourhood_search",
    "neighbourhood_weights",
    "particle_void_fraction",
    "particle_volume",
    "pressure_gradient_force",
    "random_walk_step",
    "saffman_mei_lift",
    "scatter",
    "support_radius",
    "taylor_diffusivity",
]
