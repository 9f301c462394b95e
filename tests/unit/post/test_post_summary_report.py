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
                 "drag_magnitude_mean", "drag_axial_mean", "axis_count", "axis_velocity_mean",
                 "axis_velocity_std", "drag_magnitude_std"):  # fmt: skip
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
    assert "5,000" in text and math.isfinite(s["exit_plane"]["mean_axial_velocity"])


def test_report_values_carry_units_errors_and_not_evaluable_reasons(planes, disk_crossings,
                                                                    tmp_path):  # fmt: skip
    """Every key number has a unit column and, where it has one, its standard error at the
    precision the error supports; an empty plane reads 'not evaluable' with the reason; the
    opening names the case, operating point, mesh, coupling, command and total wall time."""
    from aajet.config import load_case
    from aajet.post.precision import with_error

    ex, _ = planes
    empty = plane_statistics(disk_crossings(50, R, seed=8), R, name="free_jet", z=7.5e-3,
                             statistics_start=1.0, end_time=1.5)  # every crossing before 1 s
    run = {"case": "quickstart", "status": "completed", "simulated_time_s": 4e-4,
           "statistics_start_s": 2e-4, "steps": 8000, "wall_time_s": 100.0,
           "coupled_wall_time_s": 80.0, "total_wall_time_s": 250.0, "sessions": 2,
           "started": "2026-12-16T10:00:00+00:00", "command": "aajet run --resume",
           "mesh_cells": 4820, "particles_injected": 393, "particles_in_domain": 146,
           "particles_exited": 247, "air_mass_flow_rate": 8.144e-5}  # fmt: skip
    s = build_summary(ex, empty, axial(), run=run)
    text = write_report(tmp_path / "report.md", s, [], case=load_case("quickstart")).read_text()
    for piece in ("`quickstart`: paper baseline", "0.7013 MPa absolute (0.600 MPa gauge)",
                  "0.0400 g/s of 27.0 µm particles", "4,820 cells", "semi-resolved CFD-DEM, "
                  "double cosine kernel", "Di Felice drag", "`aajet run --resume`",
                  "4.2 min (250 s) in total over 2 sessions", "0.0814"):  # fmt: skip
        assert piece in text, piece
    mean = with_error(ex.mean_axial_velocity, ex.mean_axial_velocity_sem)
    assert f"| Mean axial particle velocity | m/s | {mean} | not evaluable [1] |" in text
    assert "±" in mean and len(mean.split(" ± ")[1].replace(".", "").lstrip("0")) == 2
    assert "[1] free-jet section, Mean axial particle velocity: no crossing of " \
        "this plane after the statistics start t = 1,000 ms (50 recorded, 50 before it)." in text
    # the G* zones without data are not evaluable, never a failed match
    assert "matches the paper: no" not in text
    assert "| Axial bin width | mm | 0.100 |" in text
    assert "centreline* means r′ < R/4" in text
