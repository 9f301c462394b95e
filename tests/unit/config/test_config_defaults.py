"""Built-in defaults, resolved defaults, the absolute-pressure property, layer isolation."""

from __future__ import annotations

import dataclasses
import subprocess
import sys

import pytest

from aajet.config import Case, ConfigError, load_case
from aajet.config.sections import SECTION_TYPES


def test_defaults_are_the_quickstart_in_si():
    case = Case()
    assert case.name == "quickstart"
    assert case.mesh.generator == "cylindrical_nozzle"
    assert case.mesh.nozzle_diameter == 0.28e-3
    assert case.mesh.cell_size == (25e-6, 25e-6, 40e-6)
    assert case.gas.inlet_total_pressure == 0.6e6
    assert case.gas.ambient_pressure == 101325.0
    assert case.gas.inlet_turbulence_intensity == 0.05
    assert case.particles.diameter == 27e-6
    assert case.particles.mass_flow_rate == 0.04e-3
    assert case.particles.gravity == (0.0, 0.0, 9.81)
    assert case.coupling.support_factor == 3.0
    assert case.run.end_time == 1.5e-3
    assert case.run.gas_time_step is None  # "auto"
    assert case.output.every == 10e-6


def test_load_without_source_is_the_bundled_quickstart():
    assert load_case() == load_case("quickstart")
    assert load_case().case.name == "quickstart"


def test_unset_keys_resolve_from_others():
    case = Case()
    assert case.mesh.inlet_diameter == case.mesh.nozzle_diameter
    assert case.mesh.throat_diameter is None
    assert case.particles.diameter_min == 13.5e-6
    assert case.particles.diameter_max == 40.5e-6
    bigger = load_case(overrides=["particles.diameter=30um", "mesh.nozzle_diameter=0.5mm"])
    assert bigger.particles.diameter_max == 45e-6
    assert bigger.mesh.inlet_diameter == 0.5e-3


def test_absolute_inlet_total_pressure():
    gauge = Case().gas
    assert gauge.inlet_total_pressure_absolute == 0.6e6 + 101325.0
    assert gauge.inlet_total_pressure_gauge == pytest.approx(0.6e6)
    absolute = load_case(
        overrides=["gas.pressure_reference=absolute", 'gas.inlet_total_pressure="0.7 MPa"']
    ).gas
    assert absolute.inlet_total_pressure_absolute == 0.7e6
    assert absolute.inlet_total_pressure_gauge == pytest.approx(0.7e6 - 101325.0)


def test_case_is_frozen_and_hashable():
    case = Case()
    with pytest.raises(dataclasses.FrozenInstanceError):
        case.gas.cfl = 1.0  # type: ignore[misc]
    assert hash(case) == hash(Case())


def test_output_directory():
    assert str(Case().output_directory) == "results/quickstart"
    assert str(load_case(overrides=["output.directory=out/x"]).output_directory) == "out/x"


def test_every_field_has_help_and_defaults_validate():
    for section_type in SECTION_TYPES.values():
        assert section_type.TITLE
        for key, spec in section_type.specs().items():
            assert spec.help, key
    Case().validate()


def test_validate_catches_programmatic_changes():
    case = Case()
    bad = dataclasses.replace(case, particles=dataclasses.replace(case.particles, restitution=1.5))
    with pytest.raises(ConfigError) as info:
        bad.validate()
    assert info.value.key == "particles.restitution"
    worse = dataclasses.replace(
        case, coupling=dataclasses.replace(case.coupling, kernel="host_cell")
    )
    with pytest.raises(ConfigError, match="coupling.kernel"):
        worse.validate()


def test_config_imports_no_other_layer():
    code = (
        "import sys, aajet.config; "
        "print(sorted(m for m in sys.modules if m.startswith('aajet.') "
        "and not m.startswith('aajet.config')))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
