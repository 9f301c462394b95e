"""Plane-crossing selection (transient, direction, repeats) and the assembled plane statistics."""

import numpy as np
import pytest

from aajet.post.crossings import plane_statistics, select_crossings

R = 0.14e-3


def with_transient(crossings, n_early, seed=2):
    """Prepend n_early crossings before 0.3 ms with absurd velocities (u_z = 1000, on the rim)."""
    rng = np.random.default_rng(seed)
    pos = np.column_stack([np.full(n_early, 0.13e-3), np.zeros(n_early), np.full(n_early, 7e-3)])
    vel = np.tile([0.0, 50.0, 1000.0], (n_early, 1))
    out = {
        "id": np.concatenate([crossings["id"], 10**6 + np.arange(n_early)]),
        "time": np.concatenate([crossings["time"], 0.3e-3 * rng.random(n_early)]),
        "position": np.vstack([crossings["position"], pos]),
        "velocity": np.vstack([crossings["velocity"], vel]),
        "direction": np.concatenate([crossings["direction"], np.ones(n_early, np.int8)]),
    }
    return out


def test_transient_is_discarded_and_counted(disk_crossings):
    base = disk_crossings(5000, R, u0=100.0, noise=0.0)
    data = with_transient(base, 700)
    st = plane_statistics(data, R, end_time=1.5e-3)
    ref = plane_statistics(base, R, end_time=1.5e-3)
    assert st.selection.total == 5700 and st.selection.discarded_transient == 700
    assert st.crossings == 5000
    assert st.mean_axial_velocity == pytest.approx(ref.mean_axial_velocity, rel=1e-14)
    np.testing.assert_array_equal(st.regions.count, ref.regions.count)
    assert st.duration == pytest.approx(1.2e-3)
    everything = plane_statistics(data, R, statistics_start=0.0, end_time=1.5e-3)
    assert everything.crossings == 5700
    assert everything.mean_axial_velocity > ref.mean_axial_velocity + 50


def test_direction_and_first_crossing_selection():
    n = 6
    data = {
        "id": np.array([1, 1, 2, 3, 3, 4]),
        "time": np.array([0.4, 0.5, 0.6, 0.7, 0.8, 0.1]) * 1e-3,
        "position": np.zeros((n, 3)),
        "velocity": np.tile([0.0, 0.0, 50.0], (n, 1)),
        "direction": np.array([1, -1, 1, 1, 1, 1], np.int8),
    }
    sel = select_crossings(data)
    assert sel.count == 4 and sel.discarded_transient == 1 and sel.discarded_direction == 1
    first = select_crossings(data, first_only=True)
    assert first.count == 3 and first.discarded_repeat == 1
    np.testing.assert_allclose(np.sort(first.time), [0.4e-3, 0.6e-3, 0.7e-3])
    both = select_crossings(data, forward_only=False)
    assert both.count == 5
    no_dir = {k: v for k, v in data.items() if k != "direction"}
    no_dir["velocity"] = no_dir["velocity"].copy()
    no_dir["velocity"][2, 2] = -1.0  # the sign of u_z is used without a direction column
    assert select_crossings(no_dir).count == 4


def test_centreline_and_mean_velocity_of_a_parabolic_profile(disk_crossings):
    """Mean over the disc of U0 (1 − r²/R²) is U0/2; the centreline mean over r < R/4 (the
    definition of aajet.post.centreline) is U0 (1 − 1/32); the fit at r = 0 gives U0."""
    u0 = 100.0
    st = plane_statistics(disk_crossings(50_000, R, u0=u0, noise=0.5, seed=4), R, end_time=1.5e-3)
    assert st.mean_axial_velocity == pytest.approx(u0 / 2, abs=5 * u0 / np.sqrt(12 * 50_000))
    assert st.centerline_radius == pytest.approx(0.25 * R)
    n_c = st.centerline_count
    assert n_c == pytest.approx(50_000 / 16, abs=5 * np.sqrt(50_000 / 16))
    # noise and profile spread inside R/4: r²/R² is uniform on [0, 1/16] over the core
    sd = np.sqrt(0.5**2 + (u0 / 16) ** 2 / 12)
    assert st.centerline_axial_velocity == pytest.approx(u0 * (1 - 1 / 32), abs=5 * sd / n_c**0.5)
    assert st.centerline_axial_velocity_fit == pytest.approx(u0, rel=1e-3)
    # the standard error is s/√n; s within 10 % of the known spread (n ≈ 3,100: SE(s)/s ≈ 1 %)
    assert st.centerline_axial_velocity_sem == pytest.approx(sd / np.sqrt(n_c), rel=0.10)
    assert st.turbophoresis is None


def test_centreline_standard_error_matches_the_spread_of_repeated_samples(disk_crossings):
    """Over 40 independent data sets, the scatter of the centreline mean equals its SEM."""
    runs = [plane_statistics(disk_crossings(4000, R, u0=100.0, noise=2.0, seed=s), R,
                             end_time=1.5e-3) for s in range(40)]  # fmt: skip
    means = np.array([r.centerline_axial_velocity for r in runs])
    sems = np.array([r.centerline_axial_velocity_sem for r in runs])
    # the sample std of 40 means has a relative standard error of 1/√78 ≈ 11 %: 35 % is 3 sigma
    assert means.std(ddof=1) == pytest.approx(np.median(sems), rel=0.35)


def test_free_jet_plane_bins_beyond_the_nozzle_radius(disk_crossings):
    st = plane_statistics(
        disk_crossings(20_000, 2 * R, seed=8),
        R,
        name="free_jet",
        outer_radius=2 * R,
        end_time=1.5e-3,
    )
    assert st.bins.size == 28
    assert st.concentration.count.sum() == 20_000
    a1, a2 = (0.05 / 0.28) ** 2, (0.10 / 0.28) ** 2  # regions keep their radii, jet is wider
    exact = np.array([a1, a2 - a1, 1 - a2])
    assert np.all(np.abs(st.regions.fraction - exact) < 5 * np.sqrt(exact * (1 - exact) / 20_000))


def test_with_gas_velocity_gives_turbophoresis(disk_crossings):
    st = plane_statistics(
        disk_crossings(20_000, R, radial_sigma=3.0, seed=6),
        R,
        gas_centerline_exit_velocity=300.0,
        end_time=1.5e-3,
    )
    t = st.turbophoresis
    assert t is not None
    ok = t.count > 100
    assert np.all(np.abs(t.radial_velocity_rms[ok] - 3.0) < 5 * 3.0 / np.sqrt(2 * t.count[ok]))


def test_empty_and_all_transient_input_does_not_crash():
    empty = {"time": np.zeros(0), "position": np.zeros((0, 3)), "velocity": np.zeros((0, 3))}
    st = plane_statistics(empty, R, gas_centerline_exit_velocity=300.0)
    assert st.crossings == 0 and np.isnan(st.mean_axial_velocity)
    assert np.isnan(st.regions.fraction).all() and np.isnan(st.centerline_axial_velocity)
    assert np.isnan(st.centerline_axial_velocity_sem)
    assert (st.axial_velocity.count == 0).all() and np.isnan(st.concentration.flux).all()
    early = {
        "time": np.array([1e-4]),
        "position": np.zeros((1, 3)),
        "velocity": np.array([[0, 0, 10.0]]),
    }
    st2 = plane_statistics(early, R, end_time=1.5e-3)
    assert st2.crossings == 0 and st2.selection.discarded_transient == 1
    assert (st2.concentration.flux == 0).all()
