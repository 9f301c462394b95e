"""Loading case files, bundled cases and ``--set`` overrides of every value type."""

from __future__ import annotations

from pathlib import Path

import pytest

from aajet.config import Case, ConfigError, load_case, parse_override


def write(tmp_path: Path, text: str, name: str = "case.toml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_file_is_merged_over_the_defaults(tmp_path):
    path = write(
        tmp_path,
        '[case]\nname = "small"\n[gas]\ninlet_total_pressure = "87 psi"\nflux = "hllc"\n'
        '[particles]\ndiameter = "2.0e-5 m"\n',
    )
    case = load_case(path)
    assert case.name == "small"
    assert case.gas.inlet_total_pressure == pytest.approx(599843.8845056, rel=1e-12)
    assert case.gas.flux == "hllc"
    assert case.particles.diameter == 2.0e-5
    assert case.mesh == Case().mesh
    assert load_case(str(path)) == case


def test_empty_file_is_refused_not_taken_as_a_third_case(tmp_path):
    for text in ("", "# only a comment\n"):
        with pytest.raises(ConfigError) as info:
            load_case(write(tmp_path, text))
        assert info.value.key == "CASE"
        assert "the case file is empty" in str(info.value)
        assert "aajet show-config quickstart" in str(info.value)


def test_a_file_without_a_name_is_named_after_the_file(tmp_path):
    case = load_case(write(tmp_path, "[gas]\ncfl = 0.5\n", name="my case-1.toml"))
    assert case.name == "my_case-1"
    assert case.output_directory.name == "my_case-1"
    assert load_case(write(tmp_path, '[case]\nname = "x"\n', name="y.toml")).name == "x"


@pytest.mark.parametrize(
    ("override", "section", "key", "expected"),
    [
        ('gas.inlet_total_pressure="0.43 MPa"', "gas", "inlet_total_pressure", 0.43e6),
        ("gas.inlet_total_pressure=0.43 MPa", "gas", "inlet_total_pressure", 0.43e6),
        ("gas.inlet_total_pressure=0.43MPa", "gas", "inlet_total_pressure", 0.43e6),
        ("gas.ambient_pressure=101000", "gas", "ambient_pressure", 1.01e5),
        ("gas.total_temperature=300", "gas", "total_temperature", 300.0),
        ("output.checkpoint_every=0", "output", "checkpoint_every", 0.0),
        ("gas.inlet_turbulence_intensity=3 %", "gas", "inlet_turbulence_intensity", 0.03),
        ("coupling.support_factor=2.5", "coupling", "support_factor", 2.5),
        ("coupling.support_factor=2", "coupling", "support_factor", 2.0),
        ("coupling.coupling_interval=5", "coupling", "coupling_interval", 5),
        ("gas.steady_max_iterations=2e4", "gas", "steady_max_iterations", 20000),
        ("coupling.magnus=true", "coupling", "magnus", True),
        ("output.write_fields=false", "output", "write_fields", False),
        ("gas.flux=hllc", "gas", "flux", "hllc"),
        ('gas.flux="rusanov"', "gas", "flux", "rusanov"),
        ("case.name=run_2", "case", "name", "run_2"),
        ("case.description=a = b", "case", "description", "a = b"),
        ('mesh.cell_size=["20 um", "20 um", "30 um"]', "mesh", "cell_size", (20e-6, 20e-6, 30e-6)),
        ("particles.gravity=[0, 0, -9.81]", "particles", "gravity", (0.0, 0.0, -9.81)),
        ("run.gas_time_step=2e-8", "run", "gas_time_step", 2e-8),
        ("run.gas_time_step=20 ns", "run", "gas_time_step", 2e-8),
        ("run.gas_time_step=auto", "run", "gas_time_step", None),
        ("particles.seed=0", "particles", "seed", 0),
        ("particles.mass_flow_rate=2.4 g/min", "particles", "mass_flow_rate", 4e-5),
        ("gas.total_temperature=20 degC", "gas", "total_temperature", 293.15),
    ],
)
def test_overrides_of_every_type(override, section, key, expected):
    case = load_case(None, [override])
    value = getattr(getattr(case, section), key)
    assert value == (pytest.approx(expected) if isinstance(expected, float) else expected)
    assert type(value) is type(expected)


def test_overrides_apply_over_a_file_and_in_order(tmp_path):
    path = write(tmp_path, '[gas]\nflux = "hllc"\n')
    case = load_case(path, ["gas.flux=rusanov", "gas.cfl=0.5", "gas.cfl=0.4"])
    assert case.gas.flux == "rusanov"
    assert case.gas.cfl == 0.4


def test_parse_override():
    assert parse_override("gas.cfl=0.5") == ("gas", "cfl", 0.5)
    assert parse_override("gas.flux = hllc") == ("gas", "flux", "hllc")
    assert parse_override('case.name="x"') == ("case", "name", "x")
    for bad in ("gas.cfl", "cfl=0.5", "gas.cfl.x=1", ".cfl=1", "gas.=1"):
        with pytest.raises(ConfigError) as info:
            parse_override(bad)
        assert info.value.key == "--set"
        assert bad in str(info.value)


def test_error_message_format():
    with pytest.raises(ConfigError) as info:
        load_case(overrides=['gas.inlet_total_pressure="0.6 MPaa"'])
    error = info.value
    assert str(error) == (
        "gas.inlet_total_pressure = '0.6 MPaa': unknown unit 'MPaa'; allowed: a pressure with its "
        'unit, such as "0.6 MPa", "87 psi", "6 bar"'
    )
    assert error.key == "gas.inlet_total_pressure"
    assert error.value == "0.6 MPaa"
    assert error.allowed.startswith("a pressure with its unit")
    assert error.errors == [error]


def test_all_problems_of_a_file_are_reported_together(tmp_path):
    path = write(
        tmp_path,
        '[gas]\nflux = "roe"\ncfl = 3.0\n[particles]\nrestitution = 1.5\n[coupling]\nkernal = 1\n',
    )
    with pytest.raises(ConfigError) as info:
        load_case(path, ["bogus"])
    keys = [e.key for e in info.value.errors]
    assert keys == ["--set", "gas.flux", "gas.cfl", "particles.restitution", "coupling.kernal"]
    message = str(info.value)
    assert message.startswith("5 problems:")
    assert "(did you mean 'coupling.kernel'?)" in message
    assert info.value.key == "--set"  # attributes of the first problem


def test_bundled_case_lookup_and_unknown_name():
    assert load_case("quickstart").case.name == "quickstart"
    with pytest.raises(ConfigError) as info:
        load_case("quickstrat")
    assert "(did you mean 'quickstart'?)" in str(info.value)
    assert "quickstrat" in str(info.value)


def test_missing_file_and_invalid_toml(tmp_path):
    with pytest.raises(ConfigError, match="case file not found"):
        load_case(tmp_path / "nope.toml")
    with pytest.raises(ConfigError, match="case file not found"):
        load_case("nope.toml")
    with pytest.raises(ConfigError, match="invalid TOML"):
        load_case(write(tmp_path, "[gas\ncfl = 1"))
    with pytest.raises(ConfigError, match="not a file"):
        load_case(tmp_path)


def test_imported_mesh_path_is_relative_to_the_case_file(tmp_path):
    mesh_dir = tmp_path / "meshes" / "polyMesh"
    mesh_dir.mkdir(parents=True)
    path = write(tmp_path, '[mesh]\ngenerator = "openfoam"\npath = "meshes/polyMesh"\n')
    case = load_case(path)
    assert Path(case.mesh.path) == mesh_dir
    assert case.mesh.imported


def test_set_path_is_relative_to_the_working_directory(tmp_path, monkeypatch):
    (tmp_path / "m.msh").write_text("", encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    case = load_case(None, ["mesh.generator=gmsh", "mesh.path=m.msh"])
    assert case.mesh.path == "m.msh"


def test_converging_diverging_nozzle():
    case = load_case(
        overrides=[
            "mesh.generator=converging_diverging_nozzle",
            "mesh.inlet_diameter=0.6mm",
            "mesh.throat_diameter=0.25mm",
            "mesh.nozzle_diameter=0.3mm",
        ]
    )
    assert case.mesh.min_nozzle_diameter == 0.25e-3
    assert case.mesh.max_nozzle_diameter == 0.6e-3
