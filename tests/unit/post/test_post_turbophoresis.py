"""u′ and the pseudo-gradient G* = −∂(u′/U_g,c)²/∂r′ (paper Eq. 21) against prescribed
radial-velocity fluctuations."""

import numpy as np
import pytest

from aajet.post.radial import radial_bins
from aajet.post.turbophoresis import derivative_on_centres, radial_velocity, turbophoresis

R = 0.14e-3
U_GC = 300.0


def sigma2(r):
    """Prescribed variance of u_r [m²/s²], quadratic in r: σ² = 4 + 30 r/R − 20 (r/R)²."""
    x = r / R
    return 4.0 + 30.0 * x - 20.0 * x**2


def dsigma2_dr(r):
    x = r / R
    return (30.0 - 40.0 * x) / R


def test_radial_velocity_projection():
    pos = np.array([[1e-5, 0, 0], [0, 2e-5, 0], [3e-5, 4e-5, 0], [0, 0, 0]])
    vel = np.array([[5.0, 7.0, 100.0], [1.0, -2.0, 1.0], [3.0, 4.0, 0.0], [9.0, 9.0, 9.0]])
    np.testing.assert_allclose(radial_velocity(pos, vel), [5.0, -2.0, 5.0, 0.0])


def test_derivative_exact_for_quadratics_interior_and_one_sided_at_ends():
    f = lambda x: 2.0 - 3.0 * x + 5.0 * x**2  # noqa: E731
    x = np.array([0.0, 0.1, 0.25, 0.3, 0.5, 0.55])  # non-uniform
    d = derivative_on_centres(x, f(x))
    np.testing.assert_allclose(d[1:-1], -3.0 + 10.0 * x[1:-1], rtol=1e-12, atol=1e-12)
    # one-sided: (f1 − f0)/h = f′(x0) + c h, c = 5
    assert d[0] == pytest.approx(-3.0 + 10.0 * x[0] + 5.0 * (x[1] - x[0]), rel=1e-12)
    assert d[-1] == pytest.approx(-3.0 + 10.0 * x[-1] - 5.0 * (x[-1] - x[-2]), rel=1e-12)


def test_derivative_skips_missing_values():
    x = np.arange(6.0)
    f = x**2
    f[2] = np.nan
    d = derivative_on_centres(x, f)
    assert np.isnan(d[2])
    assert d[1] == pytest.approx(1.0)  # backward (1 − 0)/1
    assert d[3] == pytest.approx(7.0)  # forward (16 − 9)/1
    assert d[4] == pytest.approx(8.0)  # central
    lone = np.array([np.nan, 1.0, np.nan])
    assert np.isnan(derivative_on_centres(np.arange(3.0), lone)).all()


def two_point_samples(bins, per_bin=4, drift=2.5):
    """Per bin, samples at the bin centre with u_r = drift ± σ(r_c): population RMS exactly σ."""
    rc = np.repeat(bins.centres, per_bin)
    sign = np.tile([1.0, -1.0], rc.size // 2)
    return rc, drift + sign * np.sqrt(sigma2(rc))


def test_u_prime_and_gstar_exact_on_a_quadratic_variance_profile():
    b = radial_bins(R)
    r, ur = two_point_samples(b)
    t = turbophoresis(r, ur, b, U_GC, R)
    np.testing.assert_allclose(t.radial_velocity_rms, np.sqrt(sigma2(b.centres)), rtol=1e-12)
    np.testing.assert_allclose(t.radial_velocity_mean, 2.5, rtol=1e-12)
    np.testing.assert_allclose(t.normalised_rms, np.sqrt(sigma2(b.centres)) / U_GC, rtol=1e-12)
    exact = -dsigma2_dr(b.centres) / U_GC**2  # G* = −d(σ/U)²/dr
    # atol: the exact G* crosses zero at one bin centre (2.8e-16 there, round-off of O(1) terms)
    np.testing.assert_allclose(t.gstar[1:-1], exact[1:-1], rtol=1e-9, atol=1e-12)
    h = b.edges[1] - b.edges[0]
    c2 = -20.0 / R**2 / U_GC**2  # curvature of (σ/U)²: one-sided error ∓ c h at the ends
    assert t.gstar[0] == pytest.approx(exact[0] - c2 * h, rel=1e-9)
    assert t.gstar[-1] == pytest.approx(exact[-1] + c2 * h, rel=1e-9)
    i = int(np.argmax(t.gstar))
    assert t.gstar_max == t.gstar[i] and t.r_at_gstar_max == b.centres[i]


def test_u_prime_and_gstar_from_gaussian_samples_within_statistical_bounds():
    """Gaussian u_r with σ per bin: u′ within 5 σ of its sampling error (σ/√(2n)), G* within
    5 σ of the propagated error √(2·2σ⁴/n)/(2h U²)."""
    rng = np.random.default_rng(11)
    b = radial_bins(R)
    n = 4000
    rc = np.repeat(b.centres, n)
    r = rc + (rng.random(rc.size) - 0.5) * 1e-6  # inside the bins
    s = np.sqrt(sigma2(rc))
    ur = -1.0 + s * rng.standard_normal(rc.size)
    t = turbophoresis(r, ur, b, U_GC, R)
    sig = np.sqrt(sigma2(b.centres))
    assert np.all(np.abs(t.radial_velocity_rms - sig) < 5 * sig / np.sqrt(2 * n))
    h = b.edges[1] - b.edges[0]
    sd_g = np.sqrt(2 * 2 * sig[1:-1] ** 4 / n) / (2 * h * U_GC**2)
    exact = -dsigma2_dr(b.centres[1:-1]) / U_GC**2
    assert np.all(np.abs(t.gstar[1:-1] - exact) < 5 * sd_g)


def paper_like_q(x):
    """(u′/U)² over x = r′/R: flat below 10/14, falling to 12/14 (G* > 0), rising to 1 (G* < 0)."""
    return np.where(
        x < 10 / 14,
        1e-4,
        np.where(
            x < 12 / 14, 1e-4 - 2e-4 * (x - 10 / 14), 1e-4 - 2e-4 * (2 / 14) + 3e-4 * (x - 12 / 14)
        ),
    )


def two_point_from_q(bins, q):
    """Two samples per bin at the centre with u_r = ±U √q: u′/U = √q exactly."""
    rc = np.repeat(bins.centres, 2)
    return rc, np.repeat(np.sqrt(q) * U_GC, 2) * np.tile([1.0, -1.0], bins.size)


@pytest.mark.parametrize("radius", [0.14e-3, 0.23e-3])
def test_zone_reading_matches_the_paper_and_scales_with_radius(radius):
    b = radial_bins(radius)
    q = paper_like_q(b.centres / radius)
    t = turbophoresis(*two_point_from_q(b, q), b, U_GC, radius)
    np.testing.assert_allclose(t.zones.edges, radius * np.array([10 / 14, 12 / 14]))
    assert t.zones.inner_small and t.zones.middle_positive and t.zones.outer_negative
    assert t.zones.matches_paper
    assert 10 / 14 * radius < t.r_at_gstar_max < 12 / 14 * radius
    # bin 10 straddles the kink at 10/14 R: (q₁₁ − q₉)/(2h) = −1.5e-4/R
    assert t.gstar_max == pytest.approx(1.5e-4 / radius, rel=1e-9)
    flipped = turbophoresis(*two_point_from_q(b, 2e-4 - q), b, U_GC, radius)
    assert not flipped.zones.middle_positive and not flipped.zones.outer_negative
    assert not flipped.zones.matches_paper


def test_sparse_and_empty_bins_give_nan_without_crashing():
    b = radial_bins(R)
    r = np.array([5e-6, 5e-6, 45e-6])  # bin 0: two samples, bin 4: one (below min_count)
    t = turbophoresis(r, np.array([1.0, -1.0, 3.0]), b, U_GC, R)
    assert t.radial_velocity_rms[0] == pytest.approx(1.0)
    assert np.isnan(t.radial_velocity_rms[1:]).all()
    assert np.isnan(t.gstar).all() and np.isnan(t.gstar_max)
    np.testing.assert_array_equal(t.count[[0, 4]], [2, 1])
    none = turbophoresis(np.array([]), np.array([]), b, U_GC, R)
    assert (none.count == 0).all() and not none.zones.matches_paper
    with pytest.raises(ValueError):
        turbophoresis(r, r, b, 0.0, R)


def test_gstar_standard_error_matches_the_scatter_of_repeated_samples():
    """Over 200 independent data sets of Gaussian u_r with the prescribed σ²(r), the scatter of
    G* in each bin equals its standard error (within the 10 % that 200 repeats resolve), and
    the mean G* is the exact −∂(σ²/U²)/∂r′ (unbiased)."""
    b = radial_bins(R)
    n_per_bin = 400
    rc = np.repeat(b.centres, n_per_bin)
    rng = np.random.default_rng(11)
    g, s = [], []
    for _ in range(200):
        ur = rng.normal(0.0, np.sqrt(sigma2(rc)))
        t = turbophoresis(rc, ur, b, U_GC, R)
        g.append(t.gstar)
        s.append(t.gstar_sem)
    g, s = np.array(g), np.array(s)
    scatter = g.std(axis=0, ddof=1)
    np.testing.assert_allclose(s.mean(axis=0), scatter, rtol=0.15)
    # Gaussian: Var(m₂) = 2σ⁴/n; the central difference of independent bins
    h = b.edges[1] - b.edges[0]
    inner = slice(1, b.size - 1)
    var_sem2 = 2 * sigma2(b.centres) ** 2 / n_per_bin
    expected = np.sqrt(var_sem2[2:] + var_sem2[:-2]) / (2 * h) / U_GC**2
    np.testing.assert_allclose(s.mean(axis=0)[inner], expected, rtol=0.05)
    exact = -dsigma2_dr(b.centres) / U_GC**2
    np.testing.assert_allclose(g.mean(axis=0)[inner], exact[inner],
                               atol=float(4 * expected.max() / np.sqrt(200)))  # fmt: skip


def test_zone_statements_without_data_are_not_evaluable_with_the_reason():
    """Crossings only below 0.10 mm: the middle and outer statements are None (not evaluable,
    the reason names the radii), never False, and the reading does not 'fail to match'."""
    b = radial_bins(R)
    q = paper_like_q(b.centres / R)
    r, ur = two_point_from_q(b, q)
    keep = r < 0.095e-3
    t = turbophoresis(r[keep], ur[keep], b, U_GC, R)
    z = t.zones
    assert z.middle_positive is None and z.outer_negative is None
    assert z.matches_paper is None
    assert "0.12–0.14 mm" in z.not_evaluable["outer_negative"]
    assert "no radial bin" in z.not_evaluable["middle_positive"]


def test_zone_sign_within_two_standard_errors_is_not_evaluable():
    """Pure noise (σ² constant): the sign statements are not read from noise."""
    b = radial_bins(R)
    rc = np.repeat(b.centres, 50)
    ur = np.random.default_rng(5).normal(0.0, 2.0, rc.size)
    t = turbophoresis(rc, ur, b, U_GC, R)
    for name in ("middle_positive", "outer_negative"):
        value = getattr(t.zones, name)
        i = 1 if name == "middle_positive" else 2
        significant = abs(t.zones.mean_gstar[i]) > 2 * t.zones.mean_gstar_sem[i]
        assert (value is None) == (not significant)
        if value is None:
            assert "within two standard errors" in t.zones.not_evaluable[name]


def test_zone_statements_name_the_radii_of_the_nozzle():
    """The report's G* statements give this nozzle's zone radii, not always the paper's."""
    from aajet.post.turbophoresis import ZONE_FRACTIONS, zone_statements

    paper = zone_statements(0.14e-3 * np.asarray(ZONE_FRACTIONS), 0.14e-3)
    assert paper["middle_positive"] == "G* > 0 for 0.1–0.12 mm"
    assert "scaled" not in paper["inner_small"]
    wide = zone_statements(0.23e-3 * np.asarray(ZONE_FRACTIONS), 0.23e-3)
    assert wide["outer_negative"] == "G* < 0 for 0.197–0.23 mm"
    assert wide["inner_small"] == "G* small for r′ < 0.164 mm (the paper's zones scaled with R)"
