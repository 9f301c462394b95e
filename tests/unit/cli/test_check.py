"""``aajet check``: exit codes and output."""

from __future__ import annotations

from aajet.cli import EXIT_INVALID_INPUT, EXIT_OK, main


def test_default_case_is_valid(capsys):
    assert main(["check"]) == EXIT_OK
    out = capsys.readouterr().out
    assert out.startswith("quickstart (built-in): valid\n")
    assert "cylindrical_nozzle 0.28 mm x 7 mm" in out
    assert "0.6 MPa gauge" in out


def test_file_and_overrides(tmp_path, capsys):
    path = tmp_path / "case.toml"
    path.write_text('[case]\nname = "mine"\n[gas]\nflux = "hllc"\n', encoding="utf-8")
    assert main(["check", str(path), "--set", "particles.diameter=20 um"]) == EXIT_OK
    out = capsys.readouterr().out
    assert out.startswith(f"{path}: valid\n")
    assert "mine: " in out
    assert "hllc" in out
    assert "particles 20 um" in out


def test_bundled_case_by_name(capsys):
    assert main(["check", "quickstart"]) == EXIT_OK
    assert capsys.readouterr().out.startswith("quickstart: valid")


def test_every_problem_is_listed(tmp_path, capsys):
    path = tmp_path / "bad.toml"
    path.write_text(
        '[gas]\nflux = "roe"\ninlet_total_pressure = "0.6 MPaa"\n[particles]\nrestitution = 1.5\n',
        encoding="utf-8",
    )
    assert main(["check", str(path), "--set", "coupling.kernal=gaussian"]) == EXIT_INVALID_INPUT
    captured = capsys.readouterr()
    assert captured.out == ""
    err = captured.err.splitlines()
    assert err[0] == f"{path}: invalid (4 problems)"
    assert err[1].startswith("  gas.flux = 'roe': unknown name 'roe'")
    assert err[2].startswith("  gas.inlet_total_pressure = '0.6 MPaa': unknown unit 'MPaa'")
    assert err[3].startswith("  particles.restitution = 1.5: must be in (0, 1]")
    assert err[4].startswith("  coupling.kernal = 'gaussian': unknown key")


def test_missing_file_and_bad_set(capsys):
    assert main(["check", "no/such/case.toml"]) == EXIT_INVALID_INPUT
    assert "case file not found" in capsys.readouterr().err
    assert main(["check", "--set", "gas.cfl"]) == EXIT_INVALID_INPUT
    assert "--set = 'gas.cfl'" in capsys.readouterr().err


def test_check_prints_the_mesh_cell_count_and_a_run_time_estimate(tmp_path, capsys):
    """The cell count is that of the mesh the run builds; the estimate is the one of
    aajet.study.estimate for it (no gas cache in an empty folder)."""
    from aajet.config import load_case
    from aajet.mesh import build_mesh
    from aajet.study.estimate import estimate_run_time, estimate_text
    from aajet.study.kernels import kernels_compiled

    args = ["check", "--set", 'mesh.cell_size=["70 um","70 um","110 um"]',
            "--gas-cache", str(tmp_path / "empty")]  # fmt: skip
    assert main(args) == EXIT_OK
    out = capsys.readouterr().out
    case = load_case(None, ['mesh.cell_size=["70 um","70 um","110 um"]'])
    cells = build_mesh(case.mesh).n_cells
    assert f"  mesh: {cells:,} cells" in out
    expected = estimate_run_time(case, cells, gas_cached=False,
                                 kernels_cached=kernels_compiled() is not False)  # fmt: skip
    assert f"  run time: {estimate_text(expected)}" in out
    assert "steady gas" in out and "8,000 steps" in out
