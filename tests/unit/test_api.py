"""The Python API (``aajet.load_case``, ``with_settings``, ``run_case``, ``read_results``) and
the runnable example ``examples/run_from_python.py``, run on a tiny setting."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest

import aajet
from aajet.config import ConfigError

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "run_from_python.py"

TINY = [
    'mesh.cell_size=["70 um","70 um","110 um"]', 'run.end_time="4 us"',
    'run.statistics_start="1 us"', 'output.every="1 us"', 'output.fields_every="2 us"',
]  # fmt: skip


def test_the_api_is_exported_from_the_package():
    for name in ("load_case", "with_settings", "run_case", "read_results", "RunResult"):
        assert name in aajet.__all__ and getattr(aajet, name).__doc__


def test_with_settings_changes_one_value_and_validates():
    base = aajet.load_case("quickstart")
    case = aajet.with_settings(base, {"particles.mass_flow_rate": "0.02 g/s",
                                      "mesh.cell_size": ["50 um", "50 um", "90 um"]})  # fmt: skip
    assert case.particles.mass_flow_rate == pytest.approx(2e-5, rel=1e-12)
    assert case.mesh.cell_size == pytest.approx((50e-6, 50e-6, 90e-6))
    assert base.particles.mass_flow_rate == pytest.approx(4e-5)  # the original is unchanged
    # everything else is the same case
    assert aajet.with_settings(case, {"particles.mass_flow_rate": "0.04 g/s",
                                      "mesh.cell_size": ["60 um", "60 um", "100 um"]}) == base
    # a bare number is refused where a case file refuses it (the unit is not SI)
    with pytest.raises(ConfigError, match="particles.mass_flow_rate.*no unit"):
        aajet.with_settings(base, {"particles.mass_flow_rate": 4e-5})
    same = aajet.load_case("quickstart", ['particles.mass_flow_rate="0.02 g/s"'])
    assert same.particles == case.particles
    with pytest.raises(ConfigError, match="did you mean 'particles.mass_flow_rate'"):
        aajet.with_settings(base, {"particles.mass_flow": "0.02 g/s"})


def test_read_results_names_what_is_missing(tmp_path):
    with pytest.raises(FileNotFoundError, match="summary.json"):
        aajet.read_results(tmp_path)


def test_example_script_runs_and_reads_the_statistics(tmp_path, capsys):
    """The example of the user guide, on a tiny mesh for 4 µs: it runs, its setting (half the
    mass flow rate) reaches the run, and it reads summary, axial table and monitor back."""
    spec = importlib.util.spec_from_file_location("run_from_python", EXAMPLE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    out = tmp_path / "example"
    argv = ["--out", str(out), "--max-gas-iterations", "60"]
    for setting in TINY:
        argv += ["--set", setting]
    result = module.main(argv)
    printed = capsys.readouterr().out
    assert isinstance(result, aajet.RunResult) and result.status == "completed"
    assert result.case.particles.mass_flow_rate == pytest.approx(2e-5)
    # 0.02 g/s for 4 µs of 27 µm alumina: ṁ t / m_p particles, to ±1 (docs/physics.md §7)
    m_p = 3950.0 * np.pi / 6 * 27e-6**3
    assert abs(result.summary["particles_injected"] - 2e-5 * 4e-6 / m_p) <= 1.0
    assert result.summary == json.loads((out / "statistics" / "summary.json").read_text())
    axial = result.table("axial")
    assert axial["z_m"].size == 75 and "u_z_mean_m_per_s" in axial
    assert result.monitor()["time_s"].size == 5
    assert "monitor.csv: 5 rows" in printed and "completed" in printed
    with pytest.raises(FileNotFoundError, match="the run has: "):
        result.table("nothing")
    again = aajet.read_results(out)
    assert again.summary == result.summary and again.case == result.case
