"""Smoothing kernels: normalisation by quadrature, boundary values, discrete consistency.

References: spec/physics.md §2.2 (double cosine, corrected constants: ∫W dV = 1 in 1-D, 2-D,
3-D; W, W′, W″ vanish at H) and §2.3 (Gaussian: mass inside κh = 0.99956 for κ = 3 in 3-D).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from aajet.coupling.interpolate import interpolate
from aajet.coupling.kernels import (
    DOUBLE_COSINE,
    GAUSSIAN,
    KERNELS,
    kernel_derivative,
    kernel_id,
    kernel_second_derivative,
    kernel_value,
    truncated_mass,
)
from aajet.coupling.neighbourhood import find_neighbourhoods
from aajet.coupling.weights import neighbourhood_weights
from aajet.mesh import box_mesh
from aajet.mesh.search import locate_points

SHELL = {1: lambda r: 2.0, 2: lambda r: 2.0 * math.pi * r, 3: lambda r: 4.0 * math.pi * r * r}


def mass(kid, support, dim, kappa, upper):
    """∫ W dV over r ≤ upper (1-D: both sides) by adaptive quadrature."""
    value, _ = quad(
        lambda r: kernel_value(kid, r, support, dim, kappa) * SHELL[dim](r),
        0.0,
        upper,
        epsabs=0.0,
        epsrel=1e-13,
        limit=200,
    )
    return value


@pytest.mark.parametrize("dim", [1, 2, 3])
@pytest.mark.parametrize("support", [1.0, 81e-6])
def test_double_cosine_is_normalised(dim, support):
    assert mass(DOUBLE_COSINE, support, dim, 3.0, support) == pytest.approx(1.0, abs=1e-8)


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_double_cosine_vanishes_smoothly_at_the_support(dim):
    for support in (1.0, 81e-6):
        w0 = kernel_value(DOUBLE_COSINE, 0.0, support, dim, 3.0)
        # W(0) = 8 α, W′(0) = 0
        alpha = {1: 1 / 6, 2: math.pi / (3 * math.pi**2 - 16), 3: math.pi / (4 * math.pi**2 - 30)}
        assert w0 == pytest.approx(8.0 * alpha[dim] / support**dim, rel=1e-14)
        assert kernel_derivative(DOUBLE_COSINE, 0.0, support, dim, 3.0) == 0.0
        scale = [w0, w0 / support, w0 / support**2]  # |W|, |W′|, |W″| scales
        at_h = [
            f(DOUBLE_COSINE, support, support, dim, 3.0)
            for f in (kernel_value, kernel_derivative, kernel_second_derivative)
        ]
        for v, s in zip(at_h, scale, strict=True):
            assert abs(v) / s < 1e-12
        assert kernel_value(DOUBLE_COSINE, 1.0001 * support, support, dim, 3.0) == 0.0


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_gaussian_normalisation_and_truncated_mass(dim):
    kappa, h = 3.0, 27e-6
    # untruncated: a support of 40 h keeps all the mass representable in double precision
    assert mass(GAUSSIAN, 40.0 * h, dim, 40.0, 40.0 * h) == pytest.approx(1.0, abs=1e-8)
    # truncated at H = κh: erf(κ), 1 − e^{−κ²}, erf(κ) − 2κ/√π e^{−κ²}
    analytic = {
        1: math.erf(kappa),
        2: 1.0 - math.exp(-(kappa**2)),
        3: math.erf(kappa) - 2.0 * kappa / math.sqrt(math.pi) * math.exp(-(kappa**2)),
    }[dim]
    assert truncated_mass(kappa, dim) == pytest.approx(analytic, rel=1e-15)
    assert mass(GAUSSIAN, kappa * h, dim, kappa, kappa * h) == pytest.approx(analytic, abs=1e-10)
    if dim == 3:
        assert analytic == pytest.approx(0.99956, abs=5e-6)
    # non-zero boundary value e^{−κ²} of the centre value, zero outside
    w0 = kernel_value(GAUSSIAN, 0.0, kappa * h, dim, kappa)
    assert kernel_value(GAUSSIAN, kappa * h, kappa * h, dim, kappa) / w0 == pytest.approx(
        math.exp(-9.0), rel=1e-12
    )
    assert kernel_value(GAUSSIAN, 1.0001 * kappa * h, kappa * h, dim, kappa) == 0.0


@pytest.mark.parametrize("kid", [DOUBLE_COSINE, GAUSSIAN])
@pytest.mark.parametrize("dim", [1, 2, 3])
def test_derivatives_match_finite_differences(kid, dim):
    support = 81e-6
    e = 1e-4 * support
    for s in (0.1, 0.37, 0.6, 0.85):
        r = s * support
        w = [kernel_value(kid, r + k * e, support, dim, 3.0) for k in (-1, 0, 1)]
        d1 = kernel_derivative(kid, r, support, dim, 3.0)
        d2 = kernel_second_derivative(kid, r, support, dim, 3.0)
        assert (w[2] - w[0]) / (2 * e) == pytest.approx(d1, rel=1e-6)
        assert (w[2] - 2 * w[1] + w[0]) / e**2 == pytest.approx(d2, rel=1e-4)


def test_registry():
    assert set(KERNELS) == {"double_cosine", "gaussian", "host_cell"}
    assert kernel_id("gaussian") == GAUSSIAN
    with pytest.raises(ValueError, match="double_cosine, gaussian, host_cell"):
        kernel_id("cubic_spline")


def interpolation_errors(kernel: str, n: int, points: np.ndarray):
    """Constant and linear-field errors of the normalised sum on an n³ box of side 4H."""
    d = 27e-6
    support = 3.0 * d
    mesh = box_mesh([0.0, 0.0, 0.0], [4 * support] * 3, [n] * 3)
    host = locate_points(mesh, points)
    nbh = find_neighbourhoods(mesh, points, host, d, cap_factor=1.0)  # fixed H = κd
    w = neighbourhood_weights(nbh, mesh.cell_volumes, kernel_id(kernel))
    const = interpolate(nbh.offsets, nbh.cells, w, np.ones(mesh.n_cells)) - 1.0
    grad = np.array([0.3, -1.2, 0.7])
    lin = interpolate(nbh.offsets, nbh.cells, w, mesh.cell_centres @ grad) - points @ grad
    return np.abs(const).max(), np.abs(lin).max() / (np.linalg.norm(grad) * support)


@pytest.mark.parametrize("kernel", ["double_cosine", "gaussian"])
def test_discrete_consistency_converges(kernel):
    """Σ w_ij φ_j: constants to round-off; linear fields converge (h = H/2, H/4, H/8)."""
    support = 81e-6
    rng = np.random.default_rng(11)
    points = rng.uniform(1.5 * support, 2.5 * support, (100, 3))  # supports inside the box
    errors = []
    for n in (8, 16, 32):
        const, lin = interpolation_errors(kernel, n, points)
        assert const < 1e-14
        errors.append(lin)
    order = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    # measured: double cosine 5.4e-3, 3.5e-5, 3.1e-7 (order ≈ 7: smooth compact kernel);
    # Gaussian 2.6e-2, 5.9e-5, 1.6e-5 (the jump e^{−9} W(0) at H caps it near order 2)
    if kernel == "double_cosine":
        assert np.all(order >= 2.0), (errors, order)
        assert errors[-1] < 1e-6
    else:
        assert np.all(order >= 1.0), (errors, order)
        assert errors[-1] < 1e-4
