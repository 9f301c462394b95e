"""Radial bins, per-bin statistics, even polynomial fit, concentration and region shares on
synthetic crossings with known answers."""

import math

import numpy as np
import pytest
from scipy.stats import chi2

from aajet.post.radial import (
    binned_statistic,
    concentration,
    fit_even_polynomial,
    radial_bins,
    radial_coordinate,
    region_edges,
    region_shares,
)

R = 0.14e-3
K_SIGMA = 5.0  # statistical bound: |observed − expected| < 5 σ (fixed seeds)


def test_default_bins_are_10um_for_the_paper_nozzle_and_put_region_edges_on_edges():
    b = radial_bins(R)
    assert b.size == 14
    np.testing.assert_allclose(np.diff(b.edges), 10e-6, rtol=1e-12)
    assert b.edges[-1] == pytest.approx(R, rel=1e-12)
    for r_edge in (*region_edges(R), 0.12e-3):  # regions and the G* zone boundary 0.12 mm
        assert np.min(np.abs(b.edges - r_edge)) < 1e-15
    np.testing.assert_allclose(b.areas, np.pi * (b.edges[1:] ** 2 - b.edges[:-1] ** 2))
    assert radial_bins(R, outer_radius=2 * R).size == 28
    assert radial_bins(R, width=20e-6).size == 7


def test_bins_and_regions_scale_with_a_046mm_nozzle():
    r46 = 0.23e-3
    b = radial_bins(r46)
    np.testing.assert_allclose(np.diff(b.edges), r46 / 14, rtol=1e-12)
    np.testing.assert_allclose(region_edges(r46), [0.05e-3 * 0.23 / 0.14, 0.10e-3 * 0.23 / 0.14])


def test_bin_index_half_open_and_outside():
    b = radial_bins(R)
    idx = b.index(np.array([0.0, 9.999e-6, 10e-6 * (1 + 1e-12), R, 2 * R, -1.0]))
    np.testing.assert_array_equal(idx, [0, 0, 1, -1, -1, -1])


def test_flat_concentration_for_radii_uniform_over_area(disk_crossings):
    """Chi-square over the 14 bins below its 1 − 10⁻⁶ quantile, and every bin within 5 σ."""
    n = 200_000
    c = disk_crossings(n, R)
    r = radial_coordinate(c["position"])
    b = radial_bins(R)
    duration = 1.2e-3
    conc = concentration(r, b, duration)
    expected = n * b.areas / (np.pi * R**2)
    stat = np.sum((conc.count - expected) ** 2 / expected)
    assert stat < chi2.ppf(1 - 1e-6, b.size - 1)
    assert np.all(np.abs(conc.count - expected) < K_SIGMA * np.sqrt(expected))
    flux0 = n / (duration * np.pi * R**2)
    assert np.all(np.abs(conc.flux - flux0) < K_SIGMA * conc.flux_sem)
    assert np.sum(conc.pdf * b.areas) == pytest.approx(1.0, rel=1e-12)
    np.testing.assert_allclose(conc.pdf, conc.count / (n * b.areas))


def test_concentration_exact_on_a_deterministic_set():
    b = radial_bins(R, width=0.07e-3)  # two bins
    r = np.array([0.01e-3, 0.02e-3, 0.08e-3])
    conc = concentration(r, b, duration=2.0)
    a1, a2 = np.pi * 0.07e-3**2, np.pi * (0.14e-3**2 - 0.07e-3**2)
    np.testing.assert_allclose(conc.flux, [2 / (2.0 * a1), 1 / (2.0 * a2)], rtol=1e-12)
    np.testing.assert_allclose(conc.pdf, [2 / (3 * a1), 1 / (3 * a2)], rtol=1e-12)


@pytest.mark.parametrize("degree", [2, 4])
def test_fit_recovers_parabolic_profile(disk_crossings, degree):
    """u_z = U0 (1 − (r/R)²) + N(0, 0.5 m/s): U0 to 1e-3 relative, curvature to 1e-2."""
    u0 = 100.0
    c = disk_crossings(20_000, R, u0=u0, noise=0.5, seed=3)
    r = radial_coordinate(c["position"])
    fit = fit_even_polynomial(r, c["velocity"][:, 2], degree=degree, length_scale=R)
    assert fit.value_at_axis == pytest.approx(u0, rel=1e-3)
    assert fit.coefficients[1] == pytest.approx(-u0 / R**2, rel=1e-2)
    assert fit.rms_residual == pytest.approx(0.5, rel=0.05)
    assert fit.powers == tuple(range(0, degree + 1, 2))
    assert fit(R) == pytest.approx(0.0, abs=0.1)


def test_fit_is_exact_without_noise():
    r = np.linspace(0.0, R, 50)
    u = 3.0 - 2.0 * (r / R) ** 2 + 0.5 * (r / R) ** 4
    fit = fit_even_polynomial(r, u, degree=4)
    np.testing.assert_allclose(
        fit.coefficients * R ** np.array([0, 2, 4]), [3, -2, 0.5], atol=1e-10
    )


def test_fit_with_too_few_samples_is_nan():
    fit = fit_even_polynomial(np.array([1e-5]), np.array([3.0]), degree=4)
    assert np.all(np.isnan(fit.coefficients)) and fit.samples == 1
    with pytest.raises(ValueError, match="degree"):
        fit_even_polynomial(np.zeros(3), np.zeros(3), degree=3)


def test_bin_means_match_the_area_average_of_the_profile(disk_crossings):
    """Mean of U0 (1 − r²/R²) over an area-uniform annulus = U0 (1 − (r₁² + r₂²)/(2R²))."""
    u0 = 100.0
    c = disk_crossings(100_000, R, u0=u0, noise=1.0, seed=5)
    r = radial_coordinate(c["position"])
    b = radial_bins(R)
    st = binned_statistic(r, c["velocity"][:, 2], b)
    exact = u0 * (1.0 - (b.edges[:-1] ** 2 + b.edges[1:] ** 2) / (2 * R**2))
    assert np.all(np.abs(st.mean - exact) < K_SIGMA * st.sem)
    assert st.count.sum() == 100_000


def test_region_shares_equal_area_fractions(disk_crossings):
    n = 100_000
    c = disk_crossings(n, R, seed=7)
    sh = region_shares(radial_coordinate(c["position"]), R)
    a1, a2 = (0.05 / 0.14) ** 2, (0.10 / 0.14) ** 2
    exact = np.array([a1, a2 - a1, 1 - a2])
    assert np.sum(sh.fraction) == pytest.approx(1.0, abs=1e-14)
    sigma = np.sqrt(exact * (1 - exact) / n)
    assert np.all(np.abs(sh.fraction - exact) < K_SIGMA * sigma)


def test_region_shares_scale_invariant_for_046mm_nozzle(disk_crossings):
    """Uniform over a 0.46 mm nozzle: the scaled regions keep the same area fractions."""
    n, r46 = 100_000, 0.23e-3
    sh = region_shares(radial_coordinate(disk_crossings(n, r46, seed=9)["position"]), r46)
    a1, a2 = (0.05 / 0.14) ** 2, (0.10 / 0.14) ** 2
    exact = np.array([a1, a2 - a1, 1 - a2])
    assert np.all(np.abs(sh.fraction - exact) < K_SIGMA * np.sqrt(exact * (1 - exact) / n))
    # unscaled 0.05/0.10 mm edges would give very different shares
    raw = region_shares(
        radial_coordinate(disk_crossings(n, r46, seed=9)["position"]), r46, edges=(0.05e-3, 0.10e-3)
    )
    assert raw.fraction[2] > exact[2] + 0.2


def test_region_shares_exact_on_a_deterministic_set():
    e1, e2 = region_edges(R)
    r = np.array([0.0, 0.01e-3, 0.04e-3, e1, 0.07e-3, 0.099e-3, e2, 0.13e-3])  # edges go up
    sh = region_shares(r, R)
    np.testing.assert_array_equal(sh.count, [3, 3, 2])
    np.testing.assert_allclose(sh.fraction, [3 / 8, 3 / 8, 2 / 8], rtol=0, atol=1e-15)


def test_empty_bins_are_nan_with_count_zero():
    b = radial_bins(R)
    r = np.array([5e-6, 6e-6, 25e-6])  # bins 0 (two samples) and 2 (one sample)
    st = binned_statistic(r, np.array([1.0, 3.0, 7.0]), b)
    np.testing.assert_array_equal(st.count[:4], [2, 0, 1, 0])
    assert st.mean[0] == 2.0 and st.std[0] == pytest.approx(math.sqrt(2.0))
    assert np.isnan(st.mean[1]) and st.mean[2] == 7.0 and np.isnan(st.std[2])
    assert np.isnan(st.mean[3:]).all() and (st.count[3:] == 0).all()
    empty = region_shares(np.array([]), R)
    assert empty.total == 0 and np.isnan(empty.fraction).all()
    conc = concentration(np.array([]), b, 1.0)
    assert (conc.count == 0).all() and (conc.flux == 0).all() and np.isnan(conc.pdf).all()


def test_fit_standard_error_at_the_axis_matches_the_scatter_of_repeated_fits():
    """a_0 of 300 independent data sets scatters as its least-squares standard error says."""
    from aajet.post.radial import fit_even_polynomial

    radius = 0.14e-3
    rng = np.random.default_rng(2)
    a0, se = [], []
    for _ in range(300):
        r = radius * np.sqrt(rng.random(400))  # uniform over the disc
        u = 100.0 * (1.0 - (r / radius) ** 2) + rng.normal(0.0, 3.0, r.size)
        fit = fit_even_polynomial(r, u, degree=4, length_scale=radius)
        a0.append(fit.value_at_axis)
        se.append(fit.value_at_axis_sem)
    a0, se = np.array(a0), np.array(se)
    assert np.mean(a0) == pytest.approx(100.0, abs=4 * np.std(a0) / np.sqrt(300))
    # 300 repeats resolve the scatter to ≈ 4 % (1/√(2·300))
    assert np.mean(se) == pytest.approx(np.std(a0, ddof=1), rel=0.12)
