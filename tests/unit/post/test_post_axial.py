"""Time-averaged axial profiles of particle velocity and drag from synthetic snapshots."""

import numpy as np
import pytest

from aajet.post.axial import axial_edges, axial_profile

R, L, LJ = 0.14e-3, 7e-3, 0.5e-3


def snapshot(t, z, r=0.0, scale=1.0):
    """Particles at z with u_z = 20 + 1e4 z and F_d = scale·(1e-7, 0, 2e-6 − 2e-4 z)."""
    n = z.size
    pos = np.column_stack([np.full(n, r), np.zeros(n), z])
    vel = np.column_stack([np.zeros(n), np.zeros(n), 20.0 + 1e4 * z])
    drag = scale * np.column_stack([np.full(n, 1e-7), np.zeros(n), 2e-6 - 2e-4 * z])
    return {"time": t, "position": pos, "velocity": vel, "drag_force": drag, "diameter": np.ones(n)}


def test_edges_cover_nozzle_and_free_jet_in_01mm_bins():
    e = axial_edges(0.0, L + LJ)
    assert e.size == 76 and e[-1] == pytest.approx(7.5e-3)
    np.testing.assert_allclose(np.diff(e), 0.1e-3)


def test_bin_means_are_the_pooled_sample_means():
    rng = np.random.default_rng(0)
    snaps = []
    for k in range(5):
        z = rng.uniform(0.0, L + LJ, 300)
        snaps.append(snapshot(0.3e-3 + k * 1e-5, z))
    snaps.insert(0, snapshot(0.1e-3, np.full(50, 3.05e-3), scale=100.0))  # transient: skipped
    prof = axial_profile(snaps, z_max=L + LJ, nozzle_radius=R, nozzle_length=L)
    assert prof.snapshots == 5 and prof.samples == 1500
    z_all = np.concatenate([s["position"][:, 2] for s in snaps[1:]])
    idx = np.minimum((z_all / 0.1e-3).astype(int), 74)
    for i in (0, 30, 74):
        zi = z_all[idx == i]
        assert prof.count[i] == zi.size
        assert prof.axial_velocity_mean[i] == pytest.approx(np.mean(20.0 + 1e4 * zi), rel=1e-12)
        fz = 2e-6 - 2e-4 * zi
        assert prof.drag_axial_mean[i] == pytest.approx(np.mean(fz), rel=1e-12)
        assert prof.drag_magnitude_mean[i] == pytest.approx(np.mean(np.hypot(1e-7, fz)), rel=1e-12)
        f_abs = np.hypot(1e-7, fz)
        assert prof.drag_magnitude_std[i] == pytest.approx(np.std(f_abs, ddof=1), rel=1e-9)
        assert prof.drag_magnitude_sem[i] == pytest.approx(
            np.std(f_abs, ddof=1) / np.sqrt(f_abs.size), rel=1e-9
        )
    np.testing.assert_array_equal(prof.axis_count, prof.count)  # all on the axis


def test_empty_bins_and_off_axis_samples():
    snaps = [
        snapshot(0.5e-3, np.array([0.05e-3, 0.05e-3])),
        snapshot(0.6e-3, np.array([0.25e-3]), r=0.1e-3),
    ]
    prof = axial_profile(snaps, z_max=L + LJ, nozzle_radius=R, nozzle_length=L)
    np.testing.assert_array_equal(prof.count[:3], [2, 0, 1])
    assert np.isnan(prof.axial_velocity_mean[1]) and np.isnan(prof.drag_magnitude_mean[1])
    assert prof.axis_count[2] == 0 and np.isnan(prof.axis_velocity_mean[2])  # r > R/2
    assert prof.axial_velocity_std[0] == 0.0 and np.isnan(prof.axial_velocity_std[2])
    none = axial_profile([snapshot(0.1e-3, np.array([1e-3]))], z_max=L + LJ, nozzle_radius=R)
    assert none.snapshots == 0 and none.samples == 0 and np.isnan(none.axial_velocity_mean).all()
