"""Host cells of the particles, walking from each particle's previous host.

Particles move less than a cell per coupled step (|u_p| Δt ≈ 1 µm vs 25 µm cells in the AAJ),
so the face walk of :class:`aajet.mesh.locate.CellLocator` started in the previous host ends
after zero or one face crossing; new particles (host −1) start from the cell with the nearest
centre. A particle that no cell contains — it has left the gas mesh, or sits in a sliver
outside it — gets host −1 and is flagged: its neighbourhood is empty, it feels no fluid force
and deposits nothing (:class:`ParticleLocation`).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np

from aajet.mesh.core import Mesh
from aajet.mesh.locate import CellLocator, cell_locator

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class ParticleLocation:
    """Result of :func:`locate_particles`.

    Attributes
    ----------
    host : (n,) int64
        Host cell of each particle, −1 outside the mesh.
    outside : (n,) bool
        True where no cell contains the particle centre.
    """

    host: np.ndarray
    outside: np.ndarray

    @property
    def n_outside(self) -> int:
        """Number of particles outside the gas mesh."""
        return int(np.count_nonzero(self.outside))


def locate_particles(
    locator: CellLocator | Mesh,
    positions: np.ndarray,
    previous_host: np.ndarray | None = None,
) -> ParticleLocation:
    """Host cells of particle centres, walking from the previous host cells.

    Parameters
    ----------
    locator : CellLocator or Mesh
        The locator of the gas mesh (a mesh uses its cached locator).
    positions : (n, 3) float64
        Particle centres [m].
    previous_host : (n,) int, optional
        Host cells of the last call; entries < 0 (new particles) start at the nearest centre.

    Returns
    -------
    ParticleLocation
    """
    if isinstance(locator, Mesh):
        locator = cell_locator(locator)
    positions = np.ascontiguousarray(positions, dtype=np.float64).reshape(-1, 3)
    guess = None if previous_host is None else np.asarray(previous_host, dtype=np.int64)
    host = locator.locate(positions, guess)
    outside = host < 0
    if logger.isEnabledFor(logging.DEBUG) and np.any(outside):
        logger.debug("%d of %d particles outside the gas mesh", int(outside.sum()), host.size)
    return ParticleLocation(host, outside)
