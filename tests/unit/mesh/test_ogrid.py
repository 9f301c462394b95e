"""O-grid cross-sections: orientation, exact polygon areas, conformity of shared nodes."""

import math

import numpy as np
import pytest

from aajet.mesh.ogrid import free_jet_section, nozzle_section, transfinite


def _polygon_area(n_sides: int, radius: float) -> float:
    """Area of the regular n-gon inscribed in a circle: (n/2) ρ² sin(2π/n)."""
    return 0.5 * n_sides * radius**2 * math.sin(2 * math.pi / n_sides)


def test_transfinite_reproduces_a_bilinear_quad():
    c = np.array([[0.0, 0.0], [2.0, 0.3], [0.2, 1.0], [2.5, 1.5]])  # p00 p10 p01 p11
    u = np.linspace(0, 1, 5)[:, None]
    v = np.linspace(0, 1, 4)[:, None]
    grid = transfinite(
        bottom=(1 - u) * c[0] + u * c[1],
        top=(1 - u) * c[2] + u * c[3],
        left=(1 - v) * c[0] + v * c[2],
        right=(1 - v) * c[1] + v * c[3],
    )
    U, V = u[:, None, :], v[None, :, :]
    exact = (1 - U) * (1 - V) * c[0] + U * (1 - V) * c[1] + (1 - U) * V * c[2] + U * V * c[3]
    np.testing.assert_allclose(grid, exact, atol=1e-15)


@pytest.mark.parametrize(("n", "m"), [(9, 1), (6, 3)])
def test_nozzle_section_is_an_inscribed_polygon(n, m):
    sec = nozzle_section(n, m, core_fraction=0.6, roundness=0.35)
    assert sec.n_quads == n * n + 4 * n * m
    assert sec.n_points == (n + 1) ** 2 + 4 * n * m  # merged: every shared node once
    areas = sec.quad_areas()
    assert areas.min() > 0  # counter-clockwise, none folded
    np.testing.assert_allclose(areas.sum(), _polygon_area(4 * n, 1.0), rtol=1e-13)
    r = np.hypot(*sec.points.T)
    assert np.count_nonzero(np.abs(r - 1) < 1e-12) == 4 * n
    assert r.max() < 1 + 1e-14


def test_core_outside_the_circle_is_rejected():
    with pytest.raises(ValueError, match="inside the circle"):
        nozzle_section(9, 1, core_fraction=0.75, roundness=0.0)  # corner at 1.06 r


def test_free_jet_box_section():
    inner = nozzle_section(9, 1, 0.7, 0.35)
    jet = free_jet_section(inner, 140e-6, 2, 168e-6, 700e-6, 21, 21)
    assert jet.points[: inner.n_points].tolist() == (140e-6 * inner.points).tolist()
    np.testing.assert_array_equal(jet.quads[: inner.n_quads], inner.quads)
    areas = jet.quad_areas()
    assert areas.min() > 0
    np.testing.assert_allclose(areas.sum(), 1.4e-3**2, rtol=1e-13)
    # 9·9 + 4·9·1 + 4·9·2 + 4·9·21 + 4·21²
    assert jet.n_quads == 81 + 36 + 72 + 756 + 1764
    # every quad edge is used by one quad (boundary) or two (interior): conforming
    e = np.sort(np.concatenate([jet.quads[:, [k, (k + 1) % 4]] for k in range(4)]), axis=1)
    _, counts = np.unique(e, axis=0, return_counts=True)
    assert set(counts.tolist()) == {1, 2}
    n_boundary = np.count_nonzero(counts == 1)
    assert n_boundary == 4 * (9 + 2 * 21)


def test_free_jet_cylinder_section():
    inner = nozzle_section(9, 1, 0.7, 0.35)
    jet = free_jet_section(inner, 140e-6, 2, 168e-6, 420e-6, 10, 10, outer_radius=700e-6, m3=9)
    assert jet.quad_areas().min() > 0
    r = np.hypot(*jet.points.T)
    rim = jet.points[np.abs(r - 700e-6) < 1e-15]
    assert rim.shape[0] == 4 * (9 + 2 * 10)
    rim = rim[np.argsort(np.arctan2(rim[:, 1], rim[:, 0]))]
    x, y = rim.T
    polygon = 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)  # shoelace
    np.testing.assert_allclose(jet.quad_areas().sum(), polygon, rtol=1e-13)
    assert polygon > 0.99 * math.pi * 700e-6**2
