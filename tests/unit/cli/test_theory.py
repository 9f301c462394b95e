"""``aajet theory``: JSON document, spec §6 mass flow, physical trends, table, invalid input.

The reference numbers are those of ``spec/physics.md`` §6 (DERIVED Fanno table, gauge reading),
not outputs of this code.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from aajet.cli import EXIT_INVALID_INPUT, EXIT_OK, main

SCALARS = ("air_mass_flow_rate", "exit_gas_velocity", "exit_particle_velocity", "exit_mach",
           "exit_static_pressure", "free_jet_end_particle_velocity")  # fmt: skip
ARRAYS = ("z", "gas_velocity", "particle_velocity", "gas_density")
#: physics.md §6: Fanno air mass flow of the 0.28 mm × 7 mm nozzle at 0.60 MPa gauge [kg/s].
SPEC_MASS_FLOW_060 = 0.083e-3
#: physics.md §8 item 4: "Fanno module reproduces the table in §6 (ṁ within 1 %)" (the tighter of
#: that and the 3 % allowed by the task, so 1 % is used).
SPEC_MASS_FLOW_RTOL = 0.01


def _theory_json(capsys, *argv: str) -> dict:
    assert main(["theory", *argv, "--json"]) == EXIT_OK
    out = capsys.readouterr().out
    lines = [line for line in out.splitlines() if line.strip()]
    assert len(lines) == 1, out  # exactly one JSON object on stdout

    def reject(constant: str) -> None:
        raise AssertionError(f"non-standard JSON constant {constant}")

    return json.loads(lines[0], parse_constant=reject)


def test_json_keys_units_and_finite_values(capsys):
    doc = _theory_json(capsys, "zhu2021_baseline")
    units = doc["units"]
    assert set(units) == set(doc) - {"units"}  # every key has a unit
    assert units["air_mass_flow_rate"] == "kg/s"
    assert units["z"] == "m"
    assert units["gas_velocity"] == units["particle_velocity"] == "m/s"
    for key in SCALARS:
        assert isinstance(doc[key], float) and math.isfinite(doc[key]), key
    n = len(doc["z"])
    assert n > 200  # ≥ 200 nozzle segments (spec §4) plus the free jet
    for key in ARRAYS:
        values = np.asarray(doc[key], dtype=float)
        assert values.shape == (n,), key
        assert np.all(np.isfinite(values)), key
    assert doc["case"] == "zhu2021_baseline"


def test_baseline_matches_the_spec_fanno_table(capsys):
    """physics.md §6, p_g = 0.60 MPa: ṁ_air = 0.083 g/s, choked, sonic exit at ≈ 313 m/s."""
    doc = _theory_json(capsys, "zhu2021_baseline")
    assert doc["air_mass_flow_rate"] == pytest.approx(SPEC_MASS_FLOW_060, rel=SPEC_MASS_FLOW_RTOL)
    assert doc["choked"] is True
    assert doc["exit_mach"] == pytest.approx(1.0, abs=1e-9)
    # table values rounded to 3 digits (313 m/s, 0.302 MPa): 1 %
    assert doc["exit_gas_velocity"] == pytest.approx(313.0, rel=0.01)
    assert doc["exit_static_pressure"] == pytest.approx(0.302e6, rel=0.01)


def test_particles_lag_the_gas_and_accelerate_along_the_nozzle(capsys):
    doc = _theory_json(capsys, "zhu2021_baseline")
    assert 0.0 < doc["exit_particle_velocity"] < doc["exit_gas_velocity"]
    z = np.asarray(doc["z"])
    vp = np.asarray(doc["particle_velocity"])
    in_nozzle = z <= doc["nozzle_length"] * (1 + 1e-12)
    assert z[0] == 0.0 and z[-1] > doc["nozzle_length"]  # nozzle, then free jet
    assert np.all(np.diff(z) > 0)
    assert np.all(np.diff(vp[in_nozzle]) > 0)
    # spec §8 item 9: particles keep accelerating in the first 0.5 mm of the free jet
    assert doc["free_jet_end_particle_velocity"] > doc["exit_particle_velocity"]


@pytest.mark.parametrize("pressure, sign", [("0.43 MPa", -1), ("0.69 MPa", +1)])
def test_inlet_pressure_changes_the_mass_flow_in_the_right_direction(capsys, pressure, sign):
    """Choked flow: ṁ ∝ p₀ (spec §6: 0.062 < 0.083 < 0.094 g/s); v_p rises with p_g (spec §4)."""
    base = _theory_json(capsys, "zhu2021_baseline")
    changed = _theory_json(
        capsys, "zhu2021_baseline", "--set", f"gas.inlet_total_pressure={pressure}"
    )
    assert changed["inlet_total_pressure_absolute"] != base["inlet_total_pressure_absolute"]
    assert sign * (changed["air_mass_flow_rate"] - base["air_mass_flow_rate"]) > 0
    assert sign * (changed["exit_particle_velocity"] - base["exit_particle_velocity"]) > 0


def test_default_case_is_the_quickstart_and_prints_a_table(capsys):
    assert main(["theory"]) == EXIT_OK
    out = capsys.readouterr().out
    assert out.startswith("quickstart (built-in): 1-D theory")
    for label, unit in [
        ("air mass flow rate", "g/s"),
        ("exit gas velocity", "m/s"),
        ("exit Mach number", "-"),
        ("exit static pressure", "Pa"),
        ("exit particle velocity", "m/s"),
        ("particle velocity at free-jet end", "m/s"),
    ]:
        line = next((x for x in out.splitlines() if x.strip().startswith(label)), None)
        assert line is not None, label
        assert line.rstrip().endswith(unit), line
    assert "choked" in out and "yes" in out


def test_invalid_case_exits_with_status_2(capsys):
    assert main(["theory", "no_such_case", "--json"]) == EXIT_INVALID_INPUT
    captured = capsys.readouterr()
    assert captured.out == ""
    assert "no_such_case: invalid" in captured.err
    assert main(["theory", "--set", "gas.flux=roe"]) == EXIT_INVALID_INPUT
    assert "gas.flux = 'roe'" in capsys.readouterr().err
