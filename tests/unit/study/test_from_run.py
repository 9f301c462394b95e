"""``aajet run CASE --from RUN_DIR``: a new run at t = 0 from another run's final state."""

from __future__ import annotations

import json

import numpy as np
import pytest
from tiny_run import TINY, run_cli

from aajet.io import read_pvd


def _vtp(path, vtk_parser):
    _, arrays = vtk_parser(path)
    points = next(v for k, v in arrays.items() if k.startswith("Points/"))
    return arrays["PointData/id"], points, arrays["PointData/velocity"]


def test_from_run_carries_gas_and_particles_and_changes_the_mass_flow(tiny_run, tmp_path,
                                                                       vtk_parser):  # fmt: skip
    out = tmp_path / "lower_flow"
    code, stdout = run_cli(["run", "--out", str(out), "--gas-cache", str(tiny_run.gas_cache),
                            "--no-progress", "--from", str(tiny_run.out), *TINY,
                            "--set", 'particles.mass_flow_rate="0.2 g/s"',
                            "--set", 'run.end_time="2 us"'])  # fmt: skip
    assert code == 0, stdout
    assert f"gas: from the final state of {tiny_run.out}" in stdout
    summary = json.loads((out / "statistics" / "summary.json").read_text())
    carried = tiny_run.summary["particles_in_domain"]
    assert carried > 0
    assert summary["run"]["particles_carried_over"] == carried
    assert summary["run"]["started_from"] == str(tiny_run.out)
    assert summary["simulated_time_s"] == pytest.approx(2e-6)  # the clock starts at 0
    assert summary["particles_injected"] == (
        summary["particles_in_domain"] + summary["particles_exited"]
    )
    # the new run's first particle file is the old run's last one: same ids, same positions
    last_old = read_pvd(tiny_run.out / "particles.pvd")[-1][1]
    first_new = read_pvd(out / "particles.pvd")[0][1]
    ids_old, pos_old, vel_old = _vtp(tiny_run.out / last_old, vtk_parser)
    ids_new, pos_new, vel_new = _vtp(out / first_new, vtk_parser)
    np.testing.assert_array_equal(ids_new, ids_old)
    np.testing.assert_array_equal(pos_new, pos_old)
    np.testing.assert_array_equal(vel_new, vel_old)
    # injection goes on at the new rate: 0.2 g/s for 2 µs ≈ 2 particles of 27 µm alumina
    m_p = 3950.0 * np.pi / 6 * 27e-6**3
    assert abs(summary["particles_injected"] - carried - 0.2e-3 * 2e-6 / m_p) <= 1.0
    # the monitor starts from the carried state
    first_row = (out / "statistics" / "monitor.csv").read_text().splitlines()[1].split(",")
    assert int(first_row[4]) == carried  # particles_in_domain at t = 0


def test_from_run_refuses_other_mesh_settings_naming_the_key(tiny_run, tmp_path, capsys):
    code, stdout = run_cli(["run", "--out", str(tmp_path / "x"), "--from", str(tiny_run.out),
                            "--no-progress", *TINY,
                            "--set", 'mesh.cell_size=["65 um","65 um","120 um"]'])  # fmt: skip
    assert code == 2
    err = capsys.readouterr().err
    assert "cannot start from that run" in err and "mesh.cell_size" in err
    code, _ = run_cli(["run", "--out", str(tmp_path / "y"), "--from", str(tmp_path / "none"),
                       "--no-progress", *TINY])  # fmt: skip
    assert code == 2 and "no such folder" in capsys.readouterr().err
    code, _ = run_cli(["run", "--out", str(tmp_path / "z"), "--from", str(tiny_run.out),
                       "--resume", *TINY])  # fmt: skip
    assert code == 2 and "not with --resume" in capsys.readouterr().err


def test_particle_files_carry_ids_that_follow_the_particles(tiny_run, vtk_parser):
    """Every particle file has an int64 ``id`` per particle, unique, and a particle in two
    consecutive files keeps its id and moves downstream (+z): pathlines in ParaView."""
    files = [f for _, f in read_pvd(tiny_run.out / "particles.pvd")]
    ids_a, pos_a, _ = _vtp(tiny_run.out / files[-2], vtk_parser)
    ids_b, pos_b, _ = _vtp(tiny_run.out / files[-1], vtk_parser)
    assert ids_a.dtype == np.int64 and ids_b.dtype == np.int64
    assert np.unique(ids_b).size == ids_b.size and ids_b.size == pos_b.shape[0]
    common, ia, ib = np.intersect1d(ids_a, ids_b, return_indices=True)
    assert common.size > 0
    assert np.all(pos_b[ib, 2] > pos_a[ia, 2])
