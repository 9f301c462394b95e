"""benchmarks/vs_openfoam.py and its OpenFOAM case writer (benchmarks/openfoam/foam_case.py).

Without OpenFOAM the benchmark must skip with a JSON line saying so; the case writer and the
log parser are checked without OpenFOAM; the end-to-end smoke run (a tiny mesh, a few steps
of each solver) needs ``rhoPimpleFoam`` on PATH and is skipped otherwise.
"""

from __future__ import annotations

import importlib.util
import json
import re
import shutil
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]


def _load(name: str, path: Path):
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def bench():
    return _load("vs_openfoam", ROOT / "benchmarks" / "vs_openfoam.py")


@pytest.fixture(scope="module")
def foam_case(bench):
    return bench.foam_case


def test_skips_with_a_json_line_without_openfoam(bench, tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("PATH", str(tmp_path))  # no rhoPimpleFoam on it
    result = bench.main(["--json", "--workdir", str(tmp_path / "work")])
    lines = capsys.readouterr().out.strip().splitlines()
    assert "skipped" in lines[0] and "OpenFOAM" in lines[0]
    last = json.loads(lines[-1])
    assert last["skipped"] is True and "rhoPimpleFoam" in last["reason"]
    assert result["skipped"] is True
    assert not (tmp_path / "work").exists()  # nothing was built


def test_case_writer_fills_every_placeholder(foam_case, tmp_path):
    poly = tmp_path / "mesh" / "constant" / "polyMesh"
    poly.mkdir(parents=True)
    n = 7
    state = {
        "p": np.linspace(2e5, 1e5, n), "T": np.full(n, 290.0),
        "U": np.tile([0.0, 0.0, 100.0], (n, 1)), "k": np.full(n, 10.0),
        "epsilon": np.full(n, 1e6),
    }  # fmt: skip
    settings = foam_case.FoamSettings()
    case = foam_case.write_case(tmp_path / "case", poly, settings, 2e-8, 5, state, 0.0, 190.0)
    files = sorted(p for p in case.rglob("*") if p.is_file() and p.name != "case.foam")
    names = {str(p.relative_to(case)) for p in files}
    assert {"0/p", "0/U", "0/T", "0/k", "0/epsilon", "0/nut", "0/alphat"} <= names
    assert {"system/controlDict", "system/fvSchemes", "system/fvSolution"} <= names
    for path in files:
        left = set(re.findall(r"@([A-Z0-9_]+)@", path.read_text())) - {"NAME"}
        assert not left, f"{path.name}: unfilled {left}"
    assert (case / "constant" / "polyMesh").resolve() == poly.resolve()
    control = (case / "system" / "controlDict").read_text()
    assert re.search(r"deltaT\s+2e-08;", control) and re.search(r"endTime\s+1e-07;", control)
    p = (case / "0" / "p").read_text()
    assert f"nonuniform List<scalar>\n{n}\n(" in p
    assert "p0              constant 701325.0;" in p  # no ramp from a developed state
    assert f"nonuniform List<vector>\n{n}\n(" in (case / "0" / "U").read_text()
    k_inlet = 1.5 * (0.05 * 190.0) ** 2
    assert f"value           uniform {k_inlet!r};" in (case / "0" / "k").read_text()
    thermo = (case / "constant" / "thermophysicalProperties").read_text()
    molar_mass = float(re.search(r"molWeight\s+([0-9.e+-]+);", thermo).group(1))
    cp = float(re.search(r"Cp\s+([0-9.e+-]+);", thermo).group(1))
    assert foam_case.FOAM_RR / molar_mass == pytest.approx(287.05, rel=1e-7)
    assert cp == pytest.approx(3.5 * 287.05, rel=1e-7)
    turbulence = (case / "constant" / "turbulenceProperties").read_text()
    assert re.search(r"epsilonMin\s+1\.0;", turbulence)


def test_case_writer_ramps_the_inlet_from_rest(foam_case, tmp_path):
    poly = tmp_path / "polyMesh"
    poly.mkdir()
    settings = foam_case.FoamSettings()
    case = foam_case.write_case(tmp_path / "case", poly, settings, 1e-8, 3, None, 2e-6)
    p = (case / "0" / "p").read_text()
    assert "internalField   uniform 101325.0;" in p
    assert "(0 101325.0)" in p and "(2e-06 701325.0)" in p


def test_sutherland_constant_of_openfoam_gives_aajets_viscosity(foam_case):
    s = foam_case.FoamSettings()
    for t in (120.0, 293.15, 400.0):
        aajet = (s.sutherland_reference_viscosity * (t / s.sutherland_reference_temperature)
                 ** 1.5 * (s.sutherland_reference_temperature + s.sutherland_constant)
                 / (t + s.sutherland_constant))  # fmt: skip
        foam = s.sutherland_as * np.sqrt(t) / (1.0 + s.sutherland_constant / t)
        assert foam == pytest.approx(aajet, rel=1e-12)


LOG = """\
Courant Number mean: 0 max: 0

Starting time loop

Courant Number mean: 0.025 max: 0.23
Time = 2e-08

GAMG:  Solving for p, Initial residual = 0.1, Final residual = 1e-05, No Iterations 3
GAMG:  Solving for p, Initial residual = 0.01, Final residual = 1e-09, No Iterations 4
ExecutionTime = 1.5 s  ClockTime = 2 s

Courant Number mean: 0.026 max: 0.24
Time = 4e-08

GAMG:  Solving for p, Initial residual = 0.1, Final residual = 1e-05, No Iterations 1
ExecutionTime = 2.25 s  ClockTime = 3 s

End
"""


def test_log_parser_reads_steps_courant_numbers_and_pressure_iterations(foam_case):
    steps = foam_case.parse_log(LOG)
    assert steps["time"] == [2e-8, 4e-8]
    assert steps["courant_max"] == [0.23, 0.24] and steps["courant_mean"] == [0.025, 0.026]
    assert steps["execution_time"] == [1.5, 2.25]
    assert steps["p_iterations"] == [7.0, 1.0]


def test_timing_summary_leaves_out_the_first_steps(foam_case, tmp_path):
    log = tmp_path / "log"
    log.write_text(LOG + LOG.replace("2e-08", "6e-08").replace("4e-08", "8e-08"))
    run = foam_case.SolverRun(0, 5.0, [1.0, 1.5, 2.0, 2.5], log)
    summary = foam_case.timing_summary(run, 2e-8, skip=1)
    assert summary["timed_steps"] == 3
    assert summary["s_per_simulated_us"] == pytest.approx(1.5 / 0.06)
    assert summary["s_per_step"] == pytest.approx(0.5)


@pytest.mark.smoke
@pytest.mark.skipif(shutil.which("rhoPimpleFoam") is None, reason="OpenFOAM not installed")
def test_smoke_run_on_a_tiny_mesh(bench, tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("NUMBA_NUM_THREADS", "1")
    result = bench.main([
        "--set", 'mesh.cell_size=["70 um","70 um","200 um"]', "--set", "mesh.nozzle_length=2 mm",
        "--workdir", str(tmp_path), "--steady-iterations", "0", "--openfoam-dt", "2e-8",
        "--openfoam-steps", "5", "--aajet-steps", "2", "--skip-coupled", "--json",
    ])  # fmt: skip
    last = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert last == json.loads(json.dumps(result))
    for key in ("openfoam_s_per_simulated_us", "aajet_s_per_simulated_us",
                "speedup_time_accurate"):  # fmt: skip
        assert np.isfinite(last[key]) and last[key] > 0.0
    assert last["openfoam_delta_t_s"] == 2e-8 and last["cores"] == 1
    assert last["gas_state"]["source"] == "initial_guess"
    assert last["speedup_coupled"] is None  # --skip-coupled
