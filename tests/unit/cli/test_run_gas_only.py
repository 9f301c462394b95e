"""``aajet run --gas-only``: outputs and their consistency on a coarse, short run."""

import json

import numpy as np
import pytest

from aajet.cli import main
from aajet.io.csv_table import read_csv

COARSE = ["--set", 'mesh.cell_size=["70 um","70 um","110 um"]']
SUMMARY_KEYS = {
    "air_mass_flow_rate", "outflow_mass_flow_rate", "nozzle_exit_mach_mean",
    "nozzle_exit_centerline_velocity", "nozzle_exit_pressure_mean", "max_mach", "converged",
    "iterations", "wall_time_s", "cells",
}  # fmt: skip


@pytest.mark.smoke
def test_gas_only_writes_fields_and_statistics(tmp_path, capsys):
    out = tmp_path / "run"
    code = main(["run", *COARSE, "--gas-only", "--out", str(out), "--max-iterations", "40",
                 "--no-progress"])  # fmt: skip
    assert code == 0
    assert "air mass flow" in capsys.readouterr().out
    assert (out / "fields" / "gas_steady.vtu").stat().st_size > 0
    assert "gas_steady.vtu" in (out / "fields" / "gas.pvd").read_text()
    vtu = (out / "fields" / "gas_steady.vtu").read_text()
    for name in ("p", "T", "rho", "U", "Mach", "k", "epsilon", "nu_t", "y_plus"):
        assert f'Name="{name}"' in vtu
    summary = json.loads((out / "statistics" / "gas_summary.json").read_text())
    assert SUMMARY_KEYS <= set(summary)
    assert summary["iterations"] == 40 and summary["converged"] is False
    assert summary["cells"] == 4208
    assert summary["air_mass_flow_rate"] > 0.0
    cl = read_csv(out / "statistics" / "gas_centerline.csv")
    assert list(cl) == ["z_m", "u_z_m_per_s", "p_Pa", "T_K", "Mach", "k_m2_per_s2",
                        "epsilon_m2_per_s3"]  # fmt: skip
    assert cl["z_m"][0] == pytest.approx(0.0, abs=1e-4) and np.all(np.diff(cl["z_m"]) > 0)
    prof = read_csv(out / "statistics" / "gas_exit_profile.csv")
    assert {"r_m", "u_z_m_per_s", "Mach", "k_m2_per_s2", "epsilon_m2_per_s3"} <= set(prof)
    assert prof["r_m"].max() <= 0.14e-3 * (1 + 1e-6)
    assert (out / "case.resolved.toml").exists()


def test_gas_only_fills_and_uses_the_gas_cache(tmp_path, capsys):
    """A converged --gas-only solve goes into the cache that ``aajet run`` reads; a second
    --gas-only of the same gas settings takes it from there, with the same mass flow. An
    unconverged solve is not cached (issue 12: an unconverged state was reused silently)."""
    cache = tmp_path / "cache"
    loose = [*COARSE, "--set", "gas.steady_tolerance=1e-3", "--gas-cache", str(cache),
             "--no-progress", "--max-iterations", "150"]  # fmt: skip
    assert main(["run", "--gas-only", "--out", str(tmp_path / "a"), *loose]) == 0
    first = json.loads((tmp_path / "a" / "statistics" / "gas_summary.json").read_text())
    assert first["converged"] is True and first["from_cache"] is False
    assert len(list(cache.iterdir())) == 1
    capsys.readouterr()
    assert main(["run", "--gas-only", "--out", str(tmp_path / "b"), *loose]) == 0
    assert "from the cache" in capsys.readouterr().out
    second = json.loads((tmp_path / "b" / "statistics" / "gas_summary.json").read_text())
    assert second["from_cache"] is True
    assert second["air_mass_flow_rate"] == pytest.approx(first["air_mass_flow_rate"], rel=1e-12)
    # unconverged (40 iterations at the default tolerance): no new cache entry
    other = [*COARSE, "--gas-cache", str(cache), "--no-progress", "--max-iterations", "40"]
    assert main(["run", "--gas-only", "--out", str(tmp_path / "c"), *other]) == 0
    third = json.loads((tmp_path / "c" / "statistics" / "gas_summary.json").read_text())
    assert third["converged"] is False and third["from_cache"] is False
    assert len(list(cache.iterdir())) == 1
