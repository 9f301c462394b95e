"""Sweep files: grid and list expansion, case names, and every problem named before any work."""

from __future__ import annotations

from pathlib import Path

import pytest

from aajet.config import ConfigError, load_case
from aajet.sweep import bundled_sweep_names, case_slug, load_sweep, sweep_from_dict


def _data(parameters, mode="grid", **sweep):
    return {
        "sweep": {"name": "s", "base": "quickstart", "mode": mode, **sweep},
        "parameters": parameters,
    }


def _lines(exc_info) -> list[str]:
    return exc_info.value.lines


def test_grid_is_the_cartesian_product(tiny_sweep_file):
    spec = load_sweep(tiny_sweep_file)
    assert spec.name == "tiny" and spec.mode == "grid" and spec.runner == "sweep_stand_in:run_case"
    pairs = [
        (sc.case.gas.inlet_total_pressure, sc.case.particles.mass_flow_rate) for sc in spec.cases
    ]
    assert pairs == [(3e5, 2e-5), (3e5, 4e-5), (5e5, 2e-5), (5e5, 4e-5)]
    assert [sc.index for sc in spec.cases] == [0, 1, 2, 3]
    first = spec.cases[0]
    assert first.name == "tiny_0_p0-0p3MPa_mdot-0p02gps"
    assert first.case.name == first.name
    assert first.out_dir == tiny_sweep_file.parent / "out" / "cases" / first.name
    assert first.case.output_directory == first.out_dir
    assert all(sc.case.run.end_time == pytest.approx(5e-4) for sc in spec.cases)  # [set]
    assert dict(first.parameters) == {
        "gas.inlet_total_pressure": "0.3 MPa",
        "particles.mass_flow_rate": "0.02 g/s",
    }


def test_list_mode_zips_equal_lengths(tmp_path):
    data = _data(
        {
            "gas.inlet_total_pressure": ["0.3 MPa", "0.5 MPa", "0.6 MPa"],
            "particles.diameter": ["20 um", "27 um", "30 um"],
        },
        mode="list",
    )
    spec = sweep_from_dict(data, tmp_path, output=tmp_path / "o")
    got = [(sc.case.gas.inlet_total_pressure, sc.case.particles.diameter) for sc in spec.cases]
    assert got == [(3e5, pytest.approx(20e-6)), (5e5, 27e-6), (6e5, 30e-6)]


def test_nested_tables_and_dotted_keys_are_the_same(tmp_path):
    nested = _data({"gas": {"inlet_total_pressure": ["0.3 MPa", "0.5 MPa"]}})
    dotted = _data({"gas.inlet_total_pressure": ["0.3 MPa", "0.5 MPa"]})
    a = sweep_from_dict(nested, tmp_path, output=tmp_path)
    b = sweep_from_dict(dotted, tmp_path, output=tmp_path)
    assert [c.case for c in a.cases] == [c.case for c in b.cases]


def test_unequal_list_lengths_are_rejected(tmp_path):
    data = _data(
        {"gas.inlet_total_pressure": ["0.3 MPa", "0.5 MPa"], "particles.diameter": ["20 um"]},
        mode="list",
    )
    with pytest.raises(ConfigError) as exc_info:
        sweep_from_dict(data, tmp_path)
    (line,) = _lines(exc_info)
    assert "equal lengths" in line
    assert "gas.inlet_total_pressure: 2" in line and "particles.diameter: 1" in line


def test_every_bad_key_is_named_at_once(tmp_path):
    data = {
        "sweep": {"name": "s", "base": "quickstart", "mdoe": "grid"},
        "parameters": {"gas.inlet_total_presure": ["1 MPa"], "nozzle.length": ["1 mm"]},
        "set": {"case.name": "x"},
        "extra": {},
    }
    with pytest.raises(ConfigError) as exc_info:
        sweep_from_dict(data, tmp_path)
    text = "\n".join(_lines(exc_info))
    assert "sweep.mdoe: unknown key of [sweep] (did you mean 'mode'?)" in text
    assert "parameters.gas.inlet_total_presure: unknown key of [gas]" in text
    assert "did you mean 'gas.inlet_total_pressure'?" in text
    assert "parameters.nozzle.length" in text
    assert "set.case.name: set by the sweep itself" in text
    assert "unknown table [extra]" in text
    assert len(exc_info.value.errors) == 5


def test_invalid_generated_value_names_key_and_cases(tmp_path):
    data = _data(
        {
            "gas.inlet_total_pressure": ["0.3 MPa", "-2 MPa"],
            "particles.mass_flow_rate": ["0.02 g/s", "0.04 g/s"],
        }
    )
    with pytest.raises(ConfigError) as exc_info:
        sweep_from_dict(data, tmp_path)
    (error,) = exc_info.value.errors
    assert error.key == "gas.inlet_total_pressure"
    assert error.value == "-2 MPa"
    assert "cases s_2_p0-m2MPa_mdot-0p02gps, s_3_p0-m2MPa_mdot-0p04gps" in error.reason


def test_cross_section_rule_violation_names_the_case(tmp_path):
    data = _data({"particles.diameter": ["27 um", "0.3 mm"]}, mode="list")
    with pytest.raises(ConfigError) as exc_info:
        sweep_from_dict(data, tmp_path)
    (error,) = exc_info.value.errors
    assert error.key == "particles.diameter_max"
    assert "case s_1_dp-0p3mm" in error.reason


def test_bad_set_value_is_reported_once(tmp_path):
    data = _data({"gas.inlet_total_pressure": ["0.3 MPa", "0.5 MPa"]})
    data["set"] = {"gas.flux": "roe"}
    with pytest.raises(ConfigError) as exc_info:
        sweep_from_dict(data, tmp_path)
    (error,) = exc_info.value.errors
    assert error.key == "gas.flux" and error.reason.startswith("[set] or base case")


def test_settings_checks(tmp_path):
    data = {"sweep": {"name": "bad name", "mode": "zip"}, "parameters": {}}
    with pytest.raises(ConfigError) as exc_info:
        sweep_from_dict(data, tmp_path)
    keys = [e.key for e in exc_info.value.errors]
    assert keys == ["sweep.base", "sweep.name", "sweep.mode", "parameters"]


def test_duplicate_and_non_list_values(tmp_path):
    data = _data({"gas.inlet_total_pressure": ["0.3 MPa", "0.3 MPa"], "gas.flux": "hllc"})
    with pytest.raises(ConfigError) as exc_info:
        sweep_from_dict(data, tmp_path)
    text = "\n".join(_lines(exc_info))
    assert "parameters.gas.inlet_total_pressure" in text and "appears twice" in text
    assert "parameters.gas.flux = 'hllc': expected a non-empty list" in text


def test_list_mode_allows_a_repeated_value_but_not_a_repeated_case(tmp_path):
    data = _data(
        {
            "coupling.method": ["semi_resolved", "semi_resolved", "unresolved"],
            "coupling.kernel": ["double_cosine", "gaussian", "host_cell"],
        },
        mode="list",
    )
    sweep = sweep_from_dict(data, tmp_path)
    assert [c.case.coupling.kernel for c in sweep.cases] == [
        "double_cosine", "gaussian", "host_cell"
    ]  # fmt: skip
    data["parameters"]["coupling.kernel"] = ["gaussian", "gaussian", "host_cell"]
    with pytest.raises(ConfigError) as exc_info:
        sweep_from_dict(data, tmp_path)
    assert "case 1 repeats case 0" in "\n".join(_lines(exc_info))


def test_base_relative_to_the_sweep_file(tmp_path):
    (tmp_path / "cases").mkdir()
    (tmp_path / "cases" / "mine.toml").write_text('[gas]\nflux = "hllc"\n', encoding="utf-8")
    sweep = tmp_path / "sweeps" / "s.toml"
    sweep.parent.mkdir()
    sweep.write_text(
        '[sweep]\nbase = "../cases/mine.toml"\n[parameters]\n"particles.seed" = [1, 2]\n',
        encoding="utf-8",
    )
    spec = load_sweep(sweep, output=tmp_path / "o")
    assert spec.name == "s"  # from the file name
    assert Path(spec.base) == (tmp_path / "cases" / "mine.toml").resolve()
    assert all(sc.case.gas.flux == "hllc" for sc in spec.cases)
    assert [sc.case.particles.seed for sc in spec.cases] == [1, 2]
    assert spec.output == tmp_path / "o"


def test_missing_base_and_missing_sweep_file(tmp_path):
    with pytest.raises(ConfigError, match="sweep.base = 'nosuchcase'"):
        sweep_from_dict(_data({"particles.seed": [1]}, base="nosuchcase"), tmp_path)
    with pytest.raises(ConfigError, match="no sweep file and no bundled sweep"):
        load_sweep("no_such_sweep")


def test_slug_characters_are_valid_in_case_names():
    slug = case_slug([("mesh.cell_size", ["25 um", "25 um", "40 um"]), ("coupling.magnus", True)])
    assert slug == "cell_size-25umx25umx40um_magnus-on"


def test_bundled_operating_grid():
    assert "zhu2021_operating_grid" in bundled_sweep_names()
    spec = load_sweep("zhu2021_operating_grid")
    assert spec.base == "zhu2021_baseline" and spec.mode == "grid" and len(spec.cases) == 9
    assert spec.output == Path("results/sweeps/zhu2021_operating_grid")
    pressures = sorted({sc.case.gas.inlet_total_pressure for sc in spec.cases})
    flows = sorted({sc.case.particles.mass_flow_rate for sc in spec.cases})
    assert pressures == [4.3e5, 6.0e5, 6.9e5]
    assert flows == pytest.approx([2e-5, 4e-5, 9e-5])
    assert len({sc.gas_key for sc in spec.cases}) == 3
    baseline = load_case("zhu2021_baseline")
    centre = spec.cases[4].case  # 0.60 MPa, 0.04 g/s: the baseline itself
    assert centre.gas == baseline.gas and centre.particles == baseline.particles


def test_bundled_quickstart_operating_grid_is_the_same_grid_on_the_quickstart_case():
    grid = load_sweep("zhu2021_operating_grid")
    quick = load_sweep("quickstart_operating_grid")
    assert quick.base == "quickstart" and quick.mode == "grid" and len(quick.cases) == 9
    assert quick.parameters == grid.parameters
    for q, g in zip(quick.cases, grid.cases, strict=True):
        assert q.case.gas.inlet_total_pressure == g.case.gas.inlet_total_pressure
        assert q.case.particles.mass_flow_rate == g.case.particles.mass_flow_rate
        assert q.case.mesh == load_case("quickstart").mesh
        assert q.case.run.end_time == pytest.approx(1.0e-3)
