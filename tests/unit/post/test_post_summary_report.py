"""summary.json schema, CSV tables with units in the header, and report.md assembly."""

import json
import math

import numpy as np
import pytest

from aajet.post.axial import axial_profile
from aajet.post.crossings import plane_statistics
from aajet.post.report import write_report
from aajet.post.summary import (
    PLANE_KEYS,
    build_summary,
    json_ready,
    validate_summary,
    write_summary_json,
)
from aajet.post.tables import read_axial_csv, write_axial_csv, write_plane_csv, write_regions_csv

R = 0.14e-3


@pytest.fixture
def planes(disk_crossings):
    ex = plane_statistics(
        disk_crossings(5000, R, noise=1.0, radial_sigma=2.0),
        R,
        name="exit",
        z=7e-3,
        end_time=1.5e-3,
        gas_centerline_exit_velocity=300.0,
    )
    jet = plane_statistics(
        disk_crossings(5000, 2 * R, seed=3),
        R,
        name="free_jet",
        z=7.5e-3,
        outer_radius=2 * R,
        end_time=1.5e-3,
    )
    return ex, jet


def axial():
    z = np.linspace(0.0, 7.45e-3, 200)
    snap = {
        "time": 1e-3,
        "position": np.column_stack([0 * z, 0 * z, z]),
        "velocity": np.column_stack([0 * z, 0 * z, 10 + 1e4 * z]),
        "drag_force": np.column_stack([0 * z, 0 * z, 1e-6 * np.exp(-z / 1e-3)]),
    }
    return axial_profile([snap], z_max=7.5e-3, nozzle_radius=R, nozzle_length=7e-3)


def test_summary_has_the_required_keys_and_strict_json(planes, tmp_path):
    ex, jet = planes
    s = build_summary(ex, jet, axial(), run={"case": "synthetic", "wall_time_s": 1.5})
    for plane in ("exit_plane", "free_jet_plane"):
        assert all(k in s[plane] for k in PLANE_KEYS)
        assert sum(s[plane]["region_shares"]) == pytest.approx(1.0, abs=1e-12)
    assert s["exit_plane"]["crossings"] == 5000
    assert s["exit_plane"]["gstar_max"] == pytest.approx(ex.turbophoresis.gstar_max)
    assert s["free_jet_plane"]["gstar_max"] is None  # no U_g,c given
    assert s["axial"]["z_at_drag_max_m"] == pytest.approx(0.05e-3)
    assert len(s["exit_plane"]["bins"]["edges_m"]) == 15
    path = write_summary_json(tmp_path / "statistics" / "summary.json", s)
    back = json.loads(path.read_text())  # strict: NaN became null
    assert back["exit_plane"]["crossings"] == 5000
    assert back["run"]["case"] == "synthetic"
    assert not list(path.parent.glob(".*.tmp"))  # atomic write left no temporary file


def test_json_ready_and_validation():
    assert json_ready({"a": np.array([1.0, np.nan]), "b": np.int64(3), "c": np.bool_(True)}) == {
        "a": [1.0, None],
        "b": 3,
        "c": True,
    }
    with pytest.raises(ValueError, match="gstar_max"):
        validate_summary({"schema_version": 1, "exit_plane": {"crossings": 1}})
    bad = {"schema_version": 1, "exit_plane": dict.fromkeys(PLANE_KEYS, 0)}
    bad["exit_plane"]["region_shares"] = [0.5, 0.4, 0.3]
    with pytest.raises(ValueError, match="sum"):
        validate_summary(bad)


def test_csv_tables_have_units_and_read_back(planes, tmp_path):
    ex, jet = planes
    p = write_plane_csv(tmp_path / "exit_plane.csv", ex)
    header = p.read_text().splitlines()[0].split(",")
    assert header[:5] == ["r_inner_m", "r_outer_m", "r_m", "count", "u_z_mean_m_per_s"]
    assert "gstar_per_m" in header and "number_flux_per_m2_per_s" in header
    data = np.genfromtxt(p, delimiter=",", names=True)
    np.testing.assert_allclose(data["u_z_mean_m_per_s"], ex.axial_velocity.mean, rtol=1e-9)
    assert data["count"].sum() == 5000
    jet_csv = np.genfromtxt(
        write_plane_csv(tmp_path / "free_jet_plane.csv", jet), delimiter=",", names=True
    )
    assert np.isnan(jet_csv["gstar_per_m"]).all() and jet_csv.size == 28
    reg = write_regions_csv(tmp_path / "regions.csv", [ex, jet]).read_text().splitlines()
    assert reg[0] == "plane,region,r_inner_m,r_outer_m,count,share,share_sem"
    assert len(reg) == 7 and reg[1].startswith("exit,1,0.0,")
    ax = np.genfromtxt(write_axial_csv(tmp_path / "axial.csv", axial()), delimiter=",", names=True)
    assert "drag_magnitude_mean_N" in ax.dtype.names and ax.size == 75


def test_axial_csv_reads_back_exactly(tmp_path):
    """write_axial_csv → read_axial_csv is the identity on every array (exact float text)."""
    prof = axial()
    back = read_axial_csv(write_axial_csv(tmp_path / "axial.csv", prof), axis_radius=7e-5,
                          snapshots=prof.snapshots, nozzle_length=prof.nozzle_length)  # fmt: skip
    for name in ("edges", "count", "axial_velocity_mean", "axial_velocity_std",
                 "drag_magnitude_mean", "drag_axial_mean", "axis_count", "axis_velocity_mean"):  # fmt: skip
        np.testing.assert_array_equal(getattr(back, name), getattr(prof, name), err_msg=name)
    assert back.axis_radius == 7e-5 and back.snapshots == prof.snapshots
    (tmp_path / "bad.csv").write_text("z_m,count\n0.1,3\n")
    with pytest.raises(ValueError, match="missing columns"):
        read_axial_csv(tmp_path / "bad.csv")


def test_report_lists_run_key_numbers_tables_and_figures(planes, tmp_path):
    ex, jet = planes
    s = build_summary(ex, jet, run={"case": "zhu2021_baseline", "simulated_time_s": 1.5e-3})
    path = write_report(
        tmp_path / "report.md",
        s,
        [("Radial velocity", "figures/radial.png")],
        tables={"Cases": [{"case": "a", "u": 1.23456}]},
    )
    text = path.read_text()
    assert text.startswith("# aajet report: zhu2021_baseline")
    assert "![Radial velocity](figures/radial.png)" in text
    assert "| Mean axial particle velocity | m/s |" in text
    assert f"{100 * ex.regions.fraction[0]:.1f}" in text
    assert "| a | 1.235 |" in text
    assert "5000" in text and math.isfinite(s["exit_plane"]["mean_axial_velocity"])
