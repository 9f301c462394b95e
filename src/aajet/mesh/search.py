"""Search on a mesh: host cell of points (:mod:`aajet.mesh.locate`) and cell neighbourhoods
within a radius (:mod:`aajet.mesh.radius`).

Both build a plain-array structure once per mesh (:class:`CellLocator`,
:class:`CellCentreGrid`, cached by :func:`locate_points` and :func:`radius_search`), so calls
inside the time loop rebuild nothing.
"""

from aajet.mesh.locate import CellLocator, cell_locator, locate_points
from aajet.mesh.radius import CellCentreGrid, cell_centre_grid, radius_search

__all__ = [
    "CellCentreGrid",
    "CellLocator",
    "cell_centre_grid",
    "cell_locator",
    "locate_points",
    "radius_search",
]
