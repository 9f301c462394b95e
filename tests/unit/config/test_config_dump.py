"""TOML writer: every key with units and help, version header, exact round trip."""

from __future__ import annotations

import tomllib

import pytest

from aajet import __version__
from aajet.config import Case, case_to_toml, load_case
from aajet.config.sections import SECTION_TYPES


def round_trip(case: Case, tmp_path) -> Case:
    path = tmp_path / "resolved.toml"
    path.write_text(case_to_toml(case), encoding="utf-8")
    return load_case(path)


def test_default_case_round_trips(tmp_path):
    assert round_trip(Case(), tmp_path) == Case()


# Groups of overrides, each group a valid change on its own; all groups together are valid too.
NON_DEFAULT = [
    ["case.name=cd-nozzle_1"],
    ['case.description=quotes " and \\ and tab\t and µ, 0.6 MPa'],
    [
        "mesh.generator=converging_diverging_nozzle",
        "mesh.nozzle_diameter=0.3mm",
        "mesh.inlet_diameter=0.61 mm",
        "mesh.throat_diameter=0.2537 mm",
        "mesh.throat_position=0.3",
        'mesh.cell_size=["17.3 um", "17.3 um", "31.7 um"]',
        "mesh.free_jet_shape=cylinder",
    ],
    ["gas.inlet_total_pressure=87 psi", "gas.pressure_reference=absolute"],
    ["gas.total_temperature=21.3 degC", "gas.cfl=0.3", "gas.steady_tolerance=1.234567e-7"],
    ["gas.inlet_turbulence_intensity=3.3 %"],
    [
        "particles.diameter=0.0000123456789 m",
        "particles.diameter_distribution=lognormal",
        "particles.diameter_std=4.1 um",
    ],
    ["particles.mass_flow_rate=2.4 g/min", "particles.gravity=[0.1, -0.2, 9.80665]"],
    ["coupling.method=unresolved", "coupling.kernel=host_cell", "coupling.stokes_branch=true"],
    ["run.gas_time_step=2.5e-8", "run.threads=2"],
    ["output.directory=out/here", "output.checkpoint_every=0"],
]


@pytest.mark.parametrize("overrides", NON_DEFAULT, ids=lambda group: group[0].split("=")[0])
def test_each_non_default_group_round_trips(tmp_path, overrides):
    case = load_case(None, overrides)
    assert case != Case()
    assert round_trip(case, tmp_path) == case


def test_all_non_default_groups_together_round_trip(tmp_path):
    case = load_case(None, [o for group in NON_DEFAULT for o in group])
    assert round_trip(case, tmp_path) == case


def test_floats_without_short_text_round_trip(tmp_path):
    case = load_case(None, ["gas.ambient_pressure=101325.00000000001", "gas.cfl=0.1234567890123"])
    assert round_trip(case, tmp_path) == case


def test_every_key_is_written_with_its_help_line_above():
    text = case_to_toml(Case())
    lines = text.splitlines()
    data = tomllib.loads(text)
    for name, section_type in SECTION_TYPES.items():
        for key, spec in section_type.specs().items():
            if spec.optional and getattr(getattr(Case(), name), key) is None:
                assert f"# {key}: not set" in lines
                continue
            assert key in data[name], f"{name}.{key}"
            header = lines.index(f"[{name}]")
            index = next(
                i for i, line in enumerate(lines) if i > header and line.startswith(f"{key} = ")
            )
            assert lines[index - 1] == f"# {spec.help}"


def test_readable_units_and_header():
    text = case_to_toml(Case())
    assert text.startswith(f"# aajet {__version__} ")
    data = tomllib.loads(text)
    assert data["mesh"]["nozzle_diameter"] == "0.28 mm"
    assert data["mesh"]["cell_size"] == ["25 um", "25 um", "40 um"]
    assert data["gas"]["inlet_total_pressure"] == "0.6 MPa"
    assert data["gas"]["ambient_pressure"] == "101325 Pa"
    assert data["gas"]["inlet_turbulence_intensity"] == "5 %"
    assert data["particles"]["diameter_max"] == "40.5 um"
    assert data["particles"]["mass_flow_rate"] == "0.04 g/s"
    assert data["run"]["gas_time_step"] == "auto"
    assert data["gas"]["steady_max_iterations"] == 20000
    assert data["coupling"]["stokes_branch"] is False
