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
