"""Simple triangulated geometries: a rectangle, a closed box, a faceted tube with end caps.

Used by the verification tests and benchmarks, and handy for particle-only studies without a
gas mesh. Every builder returns a :class:`~aajet.dem.walls.WallGeometry` whose triangle normals
point out of the particle domain.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from aajet.dem.walls import WallGeometry

#: Side names of :func:`box_walls`, in the order x−, x+, y−, y+, z−, z+.
BOX_SIDE_NAMES: tuple[str, ...] = ("x_min", "x_max", "y_min", "y_max", "z_min", "z_max")


def _oriented(triangles: np.ndarray, outward: np.ndarray) -> np.ndarray:
    """Flip triangles whose right-hand normal points against ``outward`` (n, 3)."""
    tri = np.array(triangles, dtype=np.float64)
    normal = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    flip = np.einsum("ij,ij->i", normal, outward) < 0.0
    tri[flip] = tri[flip][:, [0, 2, 1]]
    return tri


def _quad_triangles(p0, p1, p2, p3) -> np.ndarray:
    """Two triangles (p0, p1, p2) and (p0, p2, p3) of a planar quad."""
    return np.array([[p0, p1, p2], [p0, p2, p3]], dtype=np.float64)


def rectangle_walls(
    corner: Sequence[float],
    edge_u: Sequence[float],
    edge_v: Sequence[float],
    name: str = "wall",
    is_wall: bool = True,
) -> WallGeometry:
    """A rectangle of two triangles, corner + s·edge_u + t·edge_v, s, t ∈ [0, 1].

    The particle domain is on the side of ``edge_u × edge_v``; the triangle normals point
    the other way.
    """
    c, u, v = (np.asarray(a, dtype=np.float64) for a in (corner, edge_u, edge_v))
    tri = _quad_triangles(c, c + u, c + u + v, c + v)
    tri = _oriented(tri, np.tile(-np.cross(u, v), (2, 1)))
    return WallGeometry(tri, np.zeros(2, np.int32), [name], [is_wall])


def box_walls(
    lower: Sequence[float],
    upper: Sequence[float],
    open_sides: Sequence[str] = (),
) -> WallGeometry:
    """A closed box of 12 triangles, one patch per side (named :data:`BOX_SIDE_NAMES`).

    Parameters
    ----------
    lower, upper : (3,) float
        Opposite corners [m].
    open_sides : sequence of str
        Sides that are open (particles leave through them) instead of walls.
    """
    lo = np.asarray(lower, dtype=np.float64)
    hi = np.asarray(upper, dtype=np.float64)
    unknown = set(open_sides) - set(BOX_SIDE_NAMES)
    if unknown:
        raise ValueError(f"unknown box sides {sorted(unknown)}; known: {BOX_SIDE_NAMES}")
    tris, outward = [], []
    for axis in range(3):
        a, b = (axis + 1) % 3, (axis + 2) % 3
        for side, value in enumerate((lo[axis], hi[axis])):
            corners = []
            for sa, sb in ((0, 0), (1, 0), (1, 1), (0, 1)):
                p = np.empty(3)
                p[axis] = value
                p[a] = (lo[a], hi[a])[sa]
                p[b] = (lo[b], hi[b])[sb]
                corners.append(p)
            tris.append(_quad_triangles(*corners))
            out = np.zeros(3)
            out[axis] = 1.0 if side else -1.0
            outward.append(np.tile(out, (2, 1)))
    tri = _oriented(np.concatenate(tris), np.concatenate(outward))
    tri_patch = np.repeat(np.arange(6, dtype=np.int32), 2)
    is_wall = [name not in open_sides for name in BOX_SIDE_NAMES]
    return WallGeometry(tri, tri_patch, BOX_SIDE_NAMES, is_wall)


def tube_walls(
    radius: float,
    length: float,
    n_facets: int = 32,
    n_axial: int = 16,
    z0: float = 0.0,
    caps: tuple[str, str] = ("inlet", "outlet"),
) -> WallGeometry:
    """A faceted cylinder along +z with open end caps: patches ``wall``, inlet, outlet.

    The polygon's vertices lie on the circle of ``radius``, so the inscribed facets are
    slightly closer to the axis (by radius·(1 − cos(π/n_facets))).

    Parameters
    ----------
    radius, length : float
        Tube radius and length [m]; the tube spans z0 … z0 + length.
    n_facets, n_axial : int
        Facets around and segments along the tube.
    z0 : float
        Axial position of the inlet cap [m].
    caps : (str, str)
        Names of the open patches at z0 and z0 + length.
    """
    theta = 2.0 * np.pi * np.arange(n_facets) / n_facets
    z = z0 + np.linspace(0.0, length, n_axial + 1)
    ring = np.stack([radius * np.cos(theta), radius * np.sin(theta)], axis=1)
    tris, outward = [], []
    for i in range(n_axial):
        for j in range(n_facets):
            j1 = (j + 1) % n_facets
            p = [np.array([*ring[jj], zz]) for jj, zz in
                 ((j, z[i]), (j1, z[i]), (j1, z[i + 1]), (j, z[i + 1]))]  # fmt: skip
            tris.append(_quad_triangles(*p))
            mid = 0.5 * (ring[j] + ring[j1])
            outward.append(np.tile([mid[0], mid[1], 0.0], (2, 1)))
    wall = _oriented(np.concatenate(tris), np.concatenate(outward))
    cap_tris = []
    for zz, sign in ((z[0], -1.0), (z[-1], 1.0)):
        c = np.array([0.0, 0.0, zz])
        fan = np.array(
            [[c, [*ring[j], zz], [*ring[(j + 1) % n_facets], zz]] for j in range(n_facets)]
        )
        cap_tris.append(_oriented(fan, np.tile([0.0, 0.0, sign], (n_facets, 1))))
    tri = np.concatenate([wall, *cap_tris])
    tri_patch = np.concatenate(
        [np.zeros(len(wall), np.int32), np.ones(n_facets, np.int32), np.full(n_facets, 2, np.int32)]
    )
    return WallGeometry(tri, tri_patch, ["wall", caps[0], caps[1]], [True, False, False])
