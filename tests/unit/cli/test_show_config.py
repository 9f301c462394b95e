"""``aajet show-config``: prints the resolved TOML, which loads back to the same case."""

from __future__ import annotations

import tomllib

import pytest

from aajet.cli import EXIT_INVALID_INPUT, EXIT_OK, main
from aajet.config import case_to_toml, load_case


def test_prints_the_resolved_default_case(capsys):
    assert main(["show-config"]) == EXIT_OK
    out = capsys.readouterr().out
    assert out == case_to_toml(load_case())


def test_overrides_are_resolved_and_round_trip(tmp_path, capsys):
    args = ["show-config", "--set", "gas.inlet_total_pressure=0.43MPa", "--set", "gas.cfl=0.5"]
    assert main(args) == EXIT_OK
    out = capsys.readouterr().out
    data = tomllib.loads(out)
    assert data["gas"]["inlet_total_pressure"] == "0.43 MPa"
    assert data["gas"]["cfl"] == 0.5
    path = tmp_path / "resolved.toml"
    path.write_text(out, encoding="utf-8")
    assert load_case(path) == load_case(None, ["gas.inlet_total_pressure=0.43MPa", "gas.cfl=0.5"])


def test_invalid_input_exits_with_status_2(capsys):
    with pytest.raises(SystemExit) as info:
        main(["show-config", "--set", "gas.flux=roe"])
    assert info.value.code == EXIT_INVALID_INPUT
    captured = capsys.readouterr()
    assert captured.out == ""
    assert "gas.flux = 'roe'" in captured.err
