"""Exact distance from points to a triangulated surface (used for the wall distance y).

Closest point on a triangle after Ericson, *Real-Time Collision Detection* (2005) §5.1.5
(Voronoi regions of the vertices, edges and face). Candidate triangles are pruned with a
bounding-volume hierarchy (axis-aligned boxes, median split; Ericson §6): a subtree is skipped
when the distance from the point to its box is not below the best distance found so far, and
the nearer child is searched first, so the result is exact.
"""

from __future__ import annotations

import numba as nb
import numpy as np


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


@nb.njit(cache=True, inline="always")
def _distance2_to_triangle(p: np.ndarray, tri: np.ndarray) -> float:
    """|p − closest point on tri|² without temporaries (the same regions as
    :func:`closest_point_on_triangle`; tri is (3, 3))."""
    ax, ay, az = tri[0, 0], tri[0, 1], tri[0, 2]
    abx, aby, abz = tri[1, 0] - ax, tri[1, 1] - ay, tri[1, 2] - az
    acx, acy, acz = tri[2, 0] - ax, tri[2, 1] - ay, tri[2, 2] - az
    apx, apy, apz = p[0] - ax, p[1] - ay, p[2] - az
    d1 = abx * apx + aby * apy + abz * apz
    d2 = acx * apx + acy * apy + acz * apz
    # closest point q = a + v ab + w ac
    if d1 <= 0.0 and d2 <= 0.0:
        v, w = 0.0, 0.0
    else:
        bpx, bpy, bpz = apx - abx, apy - aby, apz - abz
        d3 = abx * bpx + aby * bpy + abz * bpz
        d4 = acx * bpx + acy * bpy + acz * bpz
        cpx, cpy, cpz = apx - acx, apy - acy, apz - acz
        d5 = abx * cpx + aby * cpy + abz * cpz
        d6 = acx * cpx + acy * cpy + acz * cpz
        vc = d1 * d4 - d3 * d2
        vb = d5 * d2 - d1 * d6
        va = d3 * d6 - d5 * d4
        if d3 >= 0.0 and d4 <= d3:
            v, w = 1.0, 0.0
        elif vc <= 0.0 and d1 >= 0.0 and d3 <= 0.0:
            v, w = d1 / (d1 - d3), 0.0
        elif d6 >= 0.0 and d5 <= d6:
            v, w = 0.0, 1.0
        elif vb <= 0.0 and d2 >= 0.0 and d6 <= 0.0:
            v, w = 0.0, d2 / (d2 - d6)
        elif va <= 0.0 and (d4 - d3) >= 0.0 and (d5 - d6) >= 0.0:
            w = (d4 - d3) / ((d4 - d3) + (d5 - d6))
            v = 1.0 - w
        else:
            denom = 1.0 / (va + vb + vc)
            v, w = vb * denom, vc * denom
    ex = apx - v * abx - w * acx
    ey = apy - v * aby - w * acy
    ez = apz - v * abz - w * acz
    return ex * ex + ey * ey + ez * ez


_LEAF_SIZE = 8


@nb.njit(cache=True)
def _build_bvh(triangles: np.ndarray) -> tuple:
    """Bounding-volume hierarchy of triangles: median split along the widest centroid axis.

    Returns (order, box_lo, box_hi, child, start, count, n_nodes): node k has the axis-aligned
    box [box_lo[k], box_hi[k]] of its triangles; an inner node's children are child[k] and
    child[k] + 1; a leaf (child[k] = −1) holds triangles order[start[k] : start[k] + count[k]].
    """
    n = triangles.shape[0]
    centroids = np.empty((n, 3))
    for t in range(n):
        for a in range(3):
            centroids[t, a] = (triangles[t, 0, a] + triangles[t, 1, a] + triangles[t, 2, a]) / 3.0
    order = np.arange(n)
    max_nodes = 2 * n + 1
    box_lo = np.empty((max_nodes, 3))
    box_hi = np.empty((max_nodes, 3))
    child = np.full(max_nodes, -1, dtype=np.int64)
    start = np.zeros(max_nodes, dtype=np.int64)
    count = np.zeros(max_nodes, dtype=np.int64)
    stack = np.empty(max_nodes, dtype=np.int64)
    start[0], count[0] = 0, n
    n_nodes, top = 1, 0
    stack[0] = 0
    while top >= 0:
        node = stack[top]
        top -= 1
        s, c = start[node], count[node]
        lo = np.full(3, np.inf)
        hi = np.full(3, -np.inf)
        clo = np.full(3, np.inf)
        chi = np.full(3, -np.inf)
        for i in range(s, s + c):
            t = order[i]
            for a in range(3):
                for v in range(3):
                    lo[a] = min(lo[a], triangles[t, v, a])
                    hi[a] = max(hi[a], triangles[t, v, a])
                clo[a] = min(clo[a], centroids[t, a])
                chi[a] = max(chi[a], centroids[t, a])
        box_lo[node] = lo
        box_hi[node] = hi
        if c <= _LEAF_SIZE:
            continue
        axis = int(np.argmax(chi - clo))
        seg = order[s : s + c].copy()
        seg = seg[np.argsort(centroids[seg, axis])]
        order[s : s + c] = seg
        half = c // 2
        left = n_nodes
        n_nodes += 2
        child[node] = left
        start[left], count[left] = s, half
        start[left + 1], count[left + 1] = s + half, c - half
        stack[top + 1] = left
        stack[top + 2] = left + 1
        top += 2
    return order, box_lo, box_hi, child, start, count, n_nodes


@nb.njit(cache=True, inline="always")
def _box_distance2(p: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> float:
    d2 = 0.0
    for a in range(3):
        e = max(lo[a] - p[a], 0.0, p[a] - hi[a])
        d2 += e * e
    return d2


@nb.njit(cache=True, parallel=True)
def _min_distance_bvh(points, triangles, order, box_lo, box_hi, child, start, count):
    n = points.shape[0]
    out = np.empty(n)
    for i in nb.prange(n):
        p = points[i]
        best2 = np.inf
        stack = np.empty(128, dtype=np.int64)  # depth ≤ log2(n/leaf) + 1 ≪ 128
        stack[0] = 0
        top = 0
        while top >= 0:
            node = stack[top]
            top -= 1
            if _box_distance2(p, box_lo[node], box_hi[node]) >= best2:
                continue
            left = child[node]
            if left < 0:
                for k in range(start[node], start[node] + count[node]):
                    d2 = _distance2_to_triangle(p, triangles[order[k]])
                    if d2 < best2:
                        best2 = d2
                continue
            # visit the nearer child first (pushed last)
            dl = _box_distance2(p, box_lo[left], box_hi[left])
            dr = _box_distance2(p, box_lo[left + 1], box_hi[left + 1])
            if dl < dr:
                stack[top + 1] = left + 1
                stack[top + 2] = left
            else:
                stack[top + 1] = left
                stack[top + 2] = left + 1
            top += 2
        out[i] = np.sqrt(best2)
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
    if triangles.shape[0] == 0:
        return np.full(points.shape[0], np.inf)
    order, box_lo, box_hi, child, start, count, _ = _build_bvh(triangles)
    return _min_distance_bvh(points, triangles, order, box_lo, box_hi, child, start, count)
