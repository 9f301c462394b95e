"""Closest point on a triangle and segment–triangle crossing (aajet.dem.geometry)."""

import numpy as np
import pytest

from aajet.dem.geometry import (
    REGION_FACE,
    REGION_VERTEX_0,
    closest_point_on_triangle,
    segment_triangle_parameter,
    triangle_normals,
)

TRI = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.2, 0.8, 0.0]])


def _brute_force_closest(p, tri, n=400):
    """Closest of a dense barycentric sampling of the triangle (reference)."""
    u, v = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n))
    keep = u + v <= 1.0
    u, v = u[keep], v[keep]
    pts = tri[0] + np.outer(u, tri[1] - tri[0]) + np.outer(v, tri[2] - tri[0])
    return pts[np.argmin(np.linalg.norm(pts - p, axis=1))]


def test_closest_point_matches_dense_sampling_in_every_region():
    """Distance agrees with a 400² sampling to its resolution (2.5e-3 of the size)."""
    rng = np.random.default_rng(0)
    seen = set()
    for p in rng.uniform(-1.0, 2.0, (300, 3)):
        qx, qy, qz, region = closest_point_on_triangle(*p, TRI)
        seen.add(region)
        ref = _brute_force_closest(p, TRI)
        assert np.linalg.norm(p - (qx, qy, qz)) <= np.linalg.norm(p - ref) + 1e-12
        assert np.linalg.norm(np.array([qx, qy, qz]) - ref) < 5e-3
    assert seen == set(range(7))


def test_region_codes():
    assert closest_point_on_triangle(0.4, 0.3, 1.0, TRI)[3] == REGION_FACE
    assert closest_point_on_triangle(-1.0, -1.0, 0.0, TRI)[3] == REGION_VERTEX_0
    assert closest_point_on_triangle(0.5, -1.0, 0.3, TRI)[3] == 1  # edge 0-1


def test_segment_crossing_parameter():
    s = segment_triangle_parameter(0.3, 0.3, -1.0, 0.3, 0.3, 3.0, TRI, 1e-10)
    assert s == pytest.approx(0.25, rel=1e-14)
    assert segment_triangle_parameter(0.3, 0.3, 0.5, 0.3, 0.3, 3.0, TRI, 1e-10) == -1.0
    assert segment_triangle_parameter(2.0, 2.0, -1.0, 2.0, 2.0, 1.0, TRI, 1e-10) == -1.0
    # starting on the plane does not count, ending on it does
    assert segment_triangle_parameter(0.3, 0.3, 0.0, 0.3, 0.3, 1.0, TRI, 1e-10) == -1.0
    assert segment_triangle_parameter(0.3, 0.3, -1.0, 0.3, 0.3, 0.0, TRI, 1e-10) == 1.0


def test_normals_and_areas():
    normals, areas = triangle_normals(TRI[None])
    assert normals[0] == pytest.approx([0.0, 0.0, 1.0])
    assert areas[0] == pytest.approx(0.4)
