"""Point–triangle and segment–triangle primitives for the wall contact and outflow kernels.

Closest point on a triangle: Ericson, *Real-Time Collision Detection* (2005) §5.1.5, with the
Voronoi region of the result reported (face, one of the three edges, one of the three vertices).
Segment–triangle intersection: Möller & Trumbore, J. Graphics Tools 2 (1997) 21–28.
"""

from __future__ import annotations

import numba
import numpy as np

#: Region codes returned by :func:`closest_point_on_triangle`.
REGION_FACE = 0
REGION_EDGE_01 = 1  # edge k = 0 joins vertices 0-1
REGION_EDGE_12 = 2  # edge k = 1 joins vertices 1-2
REGION_EDGE_20 = 3  # edge k = 2 joins vertices 2-0
REGION_VERTEX_0 = 4
REGION_VERTEX_1 = 5
REGION_VERTEX_2 = 6


@numba.njit(cache=True, inline="always")
def closest_point_on_triangle(px, py, pz, tri):
    """Closest point of triangle ``tri`` (3, 3) to point p, and its region code.

    Returns
    -------
    qx, qy, qz : float
        Closest point [m].
    region : int
        ``REGION_FACE`` (0), edge ``1 + k`` for edge k (vertices k, k+1 mod 3) or vertex
        ``4 + c`` for vertex c.
    """
    ax, ay, az = tri[0, 0], tri[0, 1], tri[0, 2]
    bx, by, bz = tri[1, 0], tri[1, 1], tri[1, 2]
    cx, cy, cz = tri[2, 0], tri[2, 1], tri[2, 2]
    abx, aby, abz = bx - ax, by - ay, bz - az
    acx, acy, acz = cx - ax, cy - ay, cz - az
    apx, apy, apz = px - ax, py - ay, pz - az
    d1 = abx * apx + aby * apy + abz * apz
    d2 = acx * apx + acy * apy + acz * apz
    if d1 <= 0.0 and d2 <= 0.0:
        return ax, ay, az, REGION_VERTEX_0
    bpx, bpy, bpz = px - bx, py - by, pz - bz
    d3 = abx * bpx + aby * bpy + abz * bpz
    d4 = acx * bpx + acy * bpy + acz * bpz
    if d3 >= 0.0 and d4 <= d3:
        return bx, by, bz, REGION_VERTEX_1
    vc = d1 * d4 - d3 * d2
    if vc <= 0.0 and d1 >= 0.0 and d3 <= 0.0:
        v = d1 / (d1 - d3)
        return ax + v * abx, ay + v * aby, az + v * abz, REGION_EDGE_01
    cpx, cpy, cpz = px - cx, py - cy, pz - cz
    d5 = abx * cpx + aby * cpy + abz * cpz
    d6 = acx * cpx + acy * cpy + acz * cpz
    if d6 >= 0.0 and d5 <= d6:
        return cx, cy, cz, REGION_VERTEX_2
    vb = d5 * d2 - d1 * d6
    if vb <= 0.0 and d2 >= 0.0 and d6 <= 0.0:
        w = d2 / (d2 - d6)
        return ax + w * acx, ay + w * acy, az + w * acz, REGION_EDGE_20
    va = d3 * d6 - d5 * d4
    if va <= 0.0 and (d4 - d3) >= 0.0 and (d5 - d6) >= 0.0:
        w = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        return bx + w * (cx - bx), by + w * (cy - by), bz + w * (cz - bz), REGION_EDGE_12
    denom = 1.0 / (va + vb + vc)
    v = vb * denom
    w = vc * denom
    return (
        ax + abx * v + acx * w,
        ay + aby * v + acy * w,
        az + abz * v + acz * w,
        REGION_FACE,
    )


@numba.njit(cache=True, inline="always")
def segment_triangle_parameter(p0x, p0y, p0z, p1x, p1y, p1z, tri, tol):
    """Parameter s ∈ (0, 1] where segment p0→p1 crosses triangle ``tri``, or -1.

    Barycentric coordinates are accepted down to ``-tol`` so that a segment through a shared
    edge is never missed (it may then hit both triangles; the caller keeps the first).
    """
    dx, dy, dz = p1x - p0x, p1y - p0y, p1z - p0z
    e1x, e1y, e1z = tri[1, 0] - tri[0, 0], tri[1, 1] - tri[0, 1], tri[1, 2] - tri[0, 2]
    e2x, e2y, e2z = tri[2, 0] - tri[0, 0], tri[2, 1] - tri[0, 1], tri[2, 2] - tri[0, 2]
    # h = d × e2, a = e1·h
    hx = dy * e2z - dz * e2y
    hy = dz * e2x - dx * e2z
    hz = dx * e2y - dy * e2x
    a = e1x * hx + e1y * hy + e1z * hz
    if a == 0.0:
        return -1.0  # parallel to the plane
    f = 1.0 / a
    sx, sy, sz = p0x - tri[0, 0], p0y - tri[0, 1], p0z - tri[0, 2]
    u = f * (sx * hx + sy * hy + sz * hz)
    if u < -tol or u > 1.0 + tol:
        return -1.0
    # q = s × e1
    qx = sy * e1z - sz * e1y
    qy = sz * e1x - sx * e1z
    qz = sx * e1y - sy * e1x
    v = f * (dx * qx + dy * qy + dz * qz)
    if v < -tol or u + v > 1.0 + tol:
        return -1.0
    s = f * (e2x * qx + e2y * qy + e2z * qz)
    if s <= 0.0 or s > 1.0:  # (0, 1]: a crossing that ends on the plane counts once
        return -1.0
    return s


def triangle_normals(triangles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit normals (right-hand rule on the vertex order) and areas of triangles.

    Parameters
    ----------
    triangles : (n, 3, 3) float
        Vertex coordinates [m].

    Returns
    -------
    normals : (n, 3) float64
        Unit normals (zero for degenerate triangles).
    areas : (n,) float64
        Areas [m²].
    """
    cross = np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])
    norm = np.linalg.norm(cross, axis=1)
    normals = np.zeros_like(cross)
    ok = norm > 0.0
    normals[ok] = cross[ok] / norm[ok, None]
    return normals, 0.5 * norm
