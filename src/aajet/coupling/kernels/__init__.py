"""Smoothing kernels of the semi-resolved coupling, registered by name.

Config value = registry key = module name: ``double_cosine`` (default, docs/physics.md §2.2),
``gaussian`` (§2.3) and ``host_cell`` (unresolved CFD-DEM). Numba kernels cannot take Python
callables cheaply, so a name maps to an integer id that :func:`kernel_value` and its
derivatives dispatch on inside njit code. ``host_cell`` has no radial profile; its stencil
comes from :func:`~aajet.coupling.kernels.host_cell.host_cell_stencil`.
"""

from __future__ import annotations

import numba

from aajet.coupling.kernels import double_cosine, gaussian, host_cell
from aajet.coupling.kernels.gaussian import truncated_mass
from aajet.coupling.kernels.host_cell import host_cell_stencil

DOUBLE_COSINE = double_cosine.ID
GAUSSIAN = gaussian.ID
HOST_CELL = host_cell.ID

#: name → module; the module's ``ID`` is the dispatch id.
KERNEL_MODULES = {m.NAME: m for m in (double_cosine, gaussian, host_cell)}
#: name → dispatch id.
KERNELS: dict[str, int] = {name: m.ID for name, m in KERNEL_MODULES.items()}
#: kernels with a radial profile W(r; H) (usable by :func:`kernel_value`).
SMOOTHING_KERNELS: tuple[str, ...] = (double_cosine.NAME, gaussian.NAME)


def kernel_id(name: str) -> int:
    """Dispatch id of kernel ``name``; ValueError listing the known names if unknown."""
    try:
        return KERNELS[name]
    except KeyError:
        raise ValueError(f"unknown kernel {name!r}; known: {', '.join(KERNELS)}") from None


@numba.njit(cache=True)
def kernel_value(kid, r, support, dim, kappa):
    """W(r; H) [m^-dim] of kernel ``kid`` (double cosine or Gaussian; 0 for host_cell).

    Parameters
    ----------
    kid : int
        Kernel id (:data:`KERNELS`).
    r : float
        Distance [m].
    support : float
        Support radius H [m].
    dim : int
        Space dimension 1, 2 or 3.
    kappa : float
        Support factor κ (sets the Gaussian's h = H/κ; unused by the double cosine).
    """
    if kid == DOUBLE_COSINE:
        return double_cosine.value(r, support, dim)
    if kid == GAUSSIAN:
        return gaussian.value(r, support, dim, kappa)
    return 0.0


@numba.njit(cache=True)
def kernel_derivative(kid, r, support, dim, kappa):
    """dW/dr [m^-(dim+1)] of kernel ``kid`` (see :func:`kernel_value`)."""
    if kid == DOUBLE_COSINE:
        return double_cosine.derivative(r, support, dim)
    if kid == GAUSSIAN:
        return gaussian.derivative(r, support, dim, kappa)
    return 0.0


@numba.njit(cache=True)
def kernel_second_derivative(kid, r, support, dim, kappa):
    """d²W/dr² [m^-(dim+2)] of kernel ``kid`` (see :func:`kernel_value`)."""
    if kid == DOUBLE_COSINE:
        return double_cosine.second_derivative(r, support, dim)
    if kid == GAUSSIAN:
        return gaussian.second_derivative(r, support, dim, kappa)
    return 0.0


__all__ = [
    "DOUBLE_COSINE",
    "GAUSSIAN",
    "HOST_CELL",
    "KERNELS",
    "KERNEL_MODULES",
    "SMOOTHING_KERNELS",
    "host_cell_stencil",
    "kernel_derivative",
    "kernel_id",
    "kernel_second_derivative",
    "kernel_value",
    "truncated_mass",
]
