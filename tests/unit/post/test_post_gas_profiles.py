"""Gas exit-plane radial profiles from layered cell data: interpolation between the layers
bracketing z = L, volume-weighted radial bins, centreline velocity, Mach number."""

import numpy as np
import pytest

from aajet.post.gas_profiles import bracketing_layer_spacing, gas_exit_profile
from aajet.post.radial import radial_bins

R, L = 0.14e-3, 7e-3
DX, DZ = 25e-6, 40e-6


def layered_cells(z_layers):
    """Square 25 µm columns inside r < R (nozzle) and a wider box, at the given centre heights."""
    g = (np.arange(-8, 8) + 0.5) * DX
    x, y = np.meshgrid(g, g, indexing="ij")
    x, y = x.ravel(), y.ravel()
    cols = []
    for z in z_layers:
        keep = np.hypot(x, y) < R if z < L else np.ones(x.size, bool)
        cols.append(np.column_stack([x[keep], y[keep], np.full(keep.sum(), z)]))
    return np.vstack(cols)


def fields(c, beta=2e5):
    """Linear in z about L, parabolic in r: u_z = 300 (1 − r²/(4R²)) + β (z − L)."""
    r2 = c[:, 0] ** 2 + c[:, 1] ** 2
    uz = 300.0 * (1 - r2 / (4 * R**2)) + beta * (c[:, 2] - L)
    u = np.column_stack([np.full(len(c), 5.0), np.zeros(len(c)), uz])
    rho = np.full(len(c), 2.0)
    p = np.full(len(c), 2.0e5)
    k = 100.0 + 1e9 * r2 + 1e4 * (c[:, 2] - L)
    eps = 1e7 * (1.0 + r2 / R**2)
    return rho, u, p, k, eps


@pytest.mark.parametrize("offset", [0.0, 10e-6])
def test_interpolates_linear_fields_to_the_plane(offset):
    """Layers at L − DZ/2 + offset and L + DZ/2 + offset (plus farther ones that must get no
    weight): a field linear in z is recovered at z = L exactly, per radial bin."""
    zl = L + offset + DZ * np.array([-2.5, -1.5, -0.5, 0.5, 1.5])
    c = layered_cells(zl)
    rho, u, p, k, eps = fields(c)
    assert bracketing_layer_spacing(c[:, 2], L) == pytest.approx(DZ, rel=1e-6)
    b = radial_bins(R, width=R / 7)
    prof = gas_exit_profile(
        c,
        rho,
        u,
        p,
        k,
        eps,
        plane_z=L,
        nozzle_radius=R,
        cell_volumes=np.full(len(c), DX * DX * DZ),
        bins=b,
    )
    # reference: the same columns evaluated exactly at z = L, averaged per bin; inside r < R the
    # nozzle layer below and the jet layer above share the same columns
    at_plane = c[c[:, 2] == zl[2]].copy()
    at_plane[:, 2] = L
    rho0, u0, p0, k0, eps0 = fields(at_plane)
    idx = b.index(np.hypot(at_plane[:, 0], at_plane[:, 1]))
    for i in range(b.size):
        m = idx == i
        if m.any():
            assert prof.axial_velocity[i] == pytest.approx(u0[m, 2].mean(), rel=1e-10)
            assert prof.turbulent_kinetic_energy[i] == pytest.approx(k0[m].mean(), rel=1e-10)
        else:
            assert np.isnan(prof.axial_velocity[i]) and prof.cells[i] == 0
    a = np.sqrt(1.4 * 2.0e5 / 2.0)  # a = √(γ p/ρ)
    np.testing.assert_allclose(prof.mach, prof.speed / a, rtol=1e-12)
    near = np.hypot(at_plane[:, 0], at_plane[:, 1]) <= 0.1 * R * 2.5  # innermost ring of cells
    assert prof.gas_centerline_exit_velocity == pytest.approx(u0[near, 2].mean(), rel=1e-10)


def test_temperature_sets_the_sound_speed():
    zl = L + DZ * np.array([-0.5, 0.5])
    c = layered_cells(zl)
    rho, u, p, k, eps = fields(c)
    t = np.full(len(c), 250.0)
    prof = gas_exit_profile(c, rho, u, p, k, eps, L, R, temperature=t)
    np.testing.assert_allclose(prof.mach, prof.speed / np.sqrt(1.4 * 287.05 * 250.0), rtol=1e-12)


def test_layer_on_the_plane_takes_all_the_weight():
    zl = L + DZ * np.array([-1.0, 0.0, 1.0])
    c = layered_cells(zl)
    rho, u, p, k, eps = fields(c, beta=1e7)
    assert bracketing_layer_spacing(c[:, 2], L) == pytest.approx(DZ, rel=1e-6)
    prof = gas_exit_profile(c, rho, u, p, k, eps, L, R, bins=radial_bins(R, width=R))
    on = c[:, 2] == zl[1]
    assert prof.axial_velocity[0] == pytest.approx(
        u[on & (np.hypot(c[:, 0], c[:, 1]) < R), 2].mean()
    )
    with pytest.raises(ValueError, match="both sides"):
        bracketing_layer_spacing(c[:, 2], L + 1e-3)
