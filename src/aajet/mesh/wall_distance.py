"""Exact distance from points to a triangulated surface (used for the wall distance y).

Closest point on a triangle after Ericson, *Real-Time Collision Detection* (2005) §5.1.5
(Voronoi regions of the vertices, edges and face). Candidate triangles are pruned with a k-d
tree on triangle centroids: the true nearest triangle of a point lies within
d₀ + r_max of the point, where d₀ is the distance to the nearest centroid and r_max the largest
centroid-to-vertex distance of any triangle.
"""

from __future__ import annotations

import numba as nb
import numpy as np
from scipy.spatial import cKDTree


@nb.njit(cache=True)
def closest_point_on_triangle(
    p: np.ndarray, a: np.ndarray, b: np.ndarray, c: np.ndarray
) -> np.ndarray:
    """Closest point to ``p`` on the triangle (a, b, c) [m] (all (3,) float64)."""
    ab = b - a
    ac = c - a
    ap = p - a
    d1 = np.dot(ab, ap)
    d2 = np.dot(ac, ap)
    if d1 <= 0.0 and d2 <= 0.0:
        return a.copy()
    bp = p - b
    d3 = np.dot(ab, bp)
    d4 = np.dot(ac, bp)
    if d3 >= 0.0 and d4 <= d3:
        return b.copy()
    vc = d1 * d4 - d3 * d2
    if vc <= 0.0 and d1 >= 0.0 and d3 <= 0.0:
        v = d1 / (d1 - d3)
        return a + v * ab
    cp = p - c
    d5 = np.dot(ab, cp)
    d6 = np.dot(ac, cp)
    if d6 >= 0.0 and d5 <= d6:
        return c.copy()
    vb = d5 * d2 - d1 * d6
    if vb <= 0.0 and d2 >= 0.0 and d6 <= 0.0:
        w = d2 / (d2 - d6)
        return a + w * ac
    va = d3 * d6 - d5 * d4
    if va <= 0.0 and (d4 - d3) >= 0.0 and (d5 - d6) >= 0.0:
        w = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        return b + w * (c - b)
    denom = 1.0 / (va + vb + vc)
    v = vb * denom
    w = vc * denom
    return a + ab * v + ac * w


@nb.njit(cache=True, parallel=True)
def _min_distance_csr(
    points: np.ndarray, triangles: np.ndarray, offsets: np.ndarray, candidates: np.ndarray
) -> np.ndarray:
    n = points.shape[0]
    out = np.empty(n)
    for i in nb.prange(n):
        best = np.inf
        for k in range(offsets[i], offsets[i + 1]):
            t = candidates[k]
            q = closest_point_on_triangle(
                points[i], triangles[t, 0], triangles[t, 1], triangles[t, 2]
            )
            d = np.sqrt(np.sum((points[i] - q) ** 2))
            if d < best:
                best = d
        out[i] = best
    return out


def distance_to_triangles(points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Distance of each point to the nearest of a set of triangles [m].

    Parameters
    ----------
    points : (n, 3) float64
        Query points [m].
    triangles : (m, 3, 3) float64
        Triangle vertices [m], m ≥ 1.

    Returns
    -------
    (n,) float64
        min over triangles of |p − closest point on triangle|.
    """
    points = np.ascontiguousarray(points, dtype=np.float64)
    triangles = np.ascontiguousarray(triangles, dtype=np.float64)
    centroids = triangles.mean(axis=1)
    r_max = float(np.linalg.norm(triangles - centroids[:, None, :], axis=2).max())
    tree = cKDTree(centroids)
    d0, _ = tree.query(points)
    # every triangle that can hold the closest point has its centroid within d0 + r_max
    lists = tree.query_ball_point(points, d0 + r_max * (1.0 + 1e-9) + 1e-15)
    counts = np.fromiter((len(x) for x in lists), dtype=np.int64, count=len(lists))
    offsets = np.zeros(points.shape[0] + 1, dtype=np.int64)
    np.cumsum(counts, out=offsets[1:])
    candidates = (
        np.fromiter((t for x in lists for t in x), dtype=np.int64, count=int(offsets[-1]))
        if offsets[-1]
        else np.zeros(0, dtype=np.int64)
    )
    return _min_distance_csr(points, triangles, offsets, candidates)
