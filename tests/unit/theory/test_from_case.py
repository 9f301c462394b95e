"""Case → 1-D theory inputs: gauge/absolute pressure, SI values, non-straight nozzle warning."""

from __future__ import annotations

import logging

import numpy as np
import pytest

from aajet.config import load_case
from aajet.theory import centreline_from_case, centreline_velocity, theory_inputs


def test_inputs_follow_the_case_file():
    """zhu2021_baseline.toml: 0.60 MPa gauge + 101325 Pa ambient, 0.28 mm × 7 mm, 27 µm, 3950."""
    inputs = theory_inputs(load_case("zhu2021_baseline"))
    assert inputs["total_pressure"] == pytest.approx(0.60e6 + 101325.0, rel=1e-12)
    assert inputs["ambient_pressure"] == pytest.approx(101325.0, rel=1e-12)
    assert inputs["nozzle_diameter"] == pytest.approx(0.28e-3, rel=1e-12)
    assert inputs["nozzle_length"] == pytest.approx(7e-3, rel=1e-12)
    assert inputs["free_jet_length"] == pytest.approx(0.5e-3, rel=1e-12)
    assert inputs["particle_diameter"] == pytest.approx(27e-6, rel=1e-12)
    assert inputs["particle_density"] == pytest.approx(3950.0, rel=1e-12)
    assert inputs["injection_velocity"] == pytest.approx(5.0, rel=1e-12)
    absolute = theory_inputs(
        load_case(
            "zhu2021_baseline",
            ["gas.pressure_reference=absolute", "gas.inlet_total_pressure=0.60 MPa"],
        )
    )
    assert absolute["total_pressure"] == pytest.approx(0.60e6, rel=1e-12)
    still = theory_inputs(load_case("zhu2021_baseline", ["particles.injection_velocity=0 m/s"]))
    assert still["injection_velocity"] > 0.0  # the segment scheme needs v > 0


def test_solution_is_the_model_at_those_inputs():
    case = load_case("zhu2021_baseline")
    got = centreline_from_case(case)
    want = centreline_velocity(**theory_inputs(case))
    np.testing.assert_array_equal(got.particle_velocity, want.particle_velocity)
    assert got.nozzle == want.nozzle


def test_non_straight_nozzle_is_approximated_with_a_warning(caplog):
    case = load_case(None, ["mesh.generator=converging_nozzle", "mesh.inlet_diameter=0.5 mm"])
    with caplog.at_level(logging.WARNING, logger="aajet.theory.from_case"):
        centreline_from_case(case)
    assert "converging_nozzle" in caplog.text
