"""``aajet sweep``: dry run, invalid input (exit 2), a sweep with a failed case (exit 1), resume."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

from aajet.cli import EXIT_FAILURE, EXIT_INVALID_INPUT, EXIT_OK, main

STAND_IN_DIR = Path(__file__).resolve().parents[1] / "sweep"  # sweep_stand_in.py
if str(STAND_IN_DIR) not in sys.path:  # inherited by the spawned Dask workers
    sys.path.insert(0, str(STAND_IN_DIR))

SWEEP = """\
[sweep]
name = "cli"
base = "quickstart"
runner = "{runner}"
output = "{output}"

[parameters]
"gas.inlet_total_pressure" = ["0.3 MPa", "0.5 MPa"]
"particles.mass_flow_rate" = ["0.02 g/s", "0.04 g/s"]
"""


def _sweep_file(tmp_path: Path, runner: str = "sweep_stand_in:run_case") -> Path:
    path = tmp_path / "cli.toml"
    text = SWEEP.format(runner=runner, output=(tmp_path / "out").as_posix())
    path.write_text(text, encoding="utf-8")
    return path


def test_dry_run_lists_the_cases(tmp_path, capsys):
    assert main(["sweep", str(_sweep_file(tmp_path)), "--dry-run"]) == EXIT_OK
    out = capsys.readouterr().out
    assert out.startswith("cli: valid, 4 cases (grid over gas.inlet_total_pressure, ")
    assert "runner: sweep_stand_in:run_case\n" in out
    assert "cli_3_p0-0p5MPa_mdot-0p04gps: gas.inlet_total_pressure = '0.5 MPa'" in out
    assert out.count("; to run") == 4
    assert not (tmp_path / "out").exists()


def test_bundled_grid_dry_run(capsys):
    assert main(["sweep", "zhu2021_operating_grid", "--dry-run"]) == EXIT_OK
    out = capsys.readouterr().out
    assert "zhu2021_operating_grid: valid, 9 cases" in out
    assert out.count("zhu2021_operating_grid_") == 9


def test_invalid_sweep_lists_every_problem(tmp_path, capsys):
    path = tmp_path / "bad.toml"
    path.write_text(
        '[sweep]\nbase = "quickstart"\nmode = "list"\n[parameters]\n'
        '"gas.inlet_total_pressure" = ["0.3 MPa", "0.3 MPa"]\n'
        '"particles.mass_flow_rate" = ["0.02 g/s", "0.02 g/s"]\n'
        '"gas.fluxx" = ["hllc", "hllc"]\n',
        encoding="utf-8",
    )
    assert main(["sweep", str(path), "--dry-run"]) == EXIT_INVALID_INPUT
    captured = capsys.readouterr()
    assert captured.out == ""
    assert f"{path}: invalid (2 problems)" in captured.err
    assert "parameters.gas.fluxx: unknown key of [gas] (did you mean 'gas.flux'?)" in captured.err
    assert "case 1 repeats case 0" in captured.err


def test_unimportable_runner_is_invalid_input(tmp_path, capsys):
    path = _sweep_file(tmp_path, runner="no_such_module_xyz:run_case")
    assert main(["sweep", str(path)]) == EXIT_INVALID_INPUT
    err = capsys.readouterr().err
    assert "sweep.runner = 'no_such_module_xyz:run_case': cannot import the case runner" in err
    assert not (tmp_path / "out" / "cases").exists()  # no work started


def test_workers_must_be_positive(tmp_path):
    with pytest.raises(SystemExit) as exc_info:
        main(["sweep", str(_sweep_file(tmp_path)), "--workers", "0"])
    assert exc_info.value.code == EXIT_INVALID_INPUT


def test_failed_case_exits_1_then_resume(tmp_path, capsys, monkeypatch):
    path = _sweep_file(tmp_path)
    monkeypatch.setenv("AAJET_SWEEP_STAND_IN_REJECT", "cli_2_")
    assert main(["sweep", str(path), "--workers", "2"]) == EXIT_FAILURE
    out = capsys.readouterr().out
    assert "cli: 3 of 4 cases finished (0 skipped: finished earlier), 1 failed" in out
    assert "failed: cli_2_p0-0p5MPa_mdot-0p02gps: ValueError: the stand-in runner rejects" in out
    report = (tmp_path / "out" / "report.md").read_text(encoding="utf-8")
    assert "- `cli_2_p0-0p5MPa_mdot-0p02gps`: ValueError" in report

    assert main(["sweep", str(path), "--dry-run"]) == EXIT_OK
    listing = capsys.readouterr().out
    assert listing.count("; finished") == 3 and listing.count("; failed") == 1

    monkeypatch.delenv("AAJET_SWEEP_STAND_IN_REJECT")
    assert main(["sweep", str(path), "--workers", "2"]) == EXIT_OK
    out = capsys.readouterr().out
    assert "cli: 4 of 4 cases finished (3 skipped: finished earlier), 0 failed" in out


def test_unreachable_scheduler_is_invalid_input(tmp_path, capsys):
    import dask

    with dask.config.set({"distributed.comm.timeouts.connect": "1s"}):
        code = main(["sweep", str(_sweep_file(tmp_path)), "--scheduler", "tcp://127.0.0.1:9"])
    assert code == EXIT_INVALID_INPUT
    err = capsys.readouterr().err
    assert "--scheduler = 'tcp://127.0.0.1:9': cannot connect to the Dask scheduler" in err


def test_output_into_a_closed_pipe_is_not_an_error(monkeypatch):
    """``aajet sweep ... --dry-run | head -1``: the reader leaves, the command exits 0 quietly."""
    read_end, write_end = os.pipe()
    os.close(read_end)  # the reader (head) has gone: every write raises BrokenPipeError
    stream = open(write_end, "w", buffering=1)  # line-buffered: each print() writes
    monkeypatch.setattr(sys, "stdout", stream)
    try:
        assert main(["sweep", "zhu2021_operating_grid", "--dry-run"]) == EXIT_OK
        stream.write("x\n")  # stdout now points at /dev/null: later writes succeed
        stream.flush()
    finally:
        monkeypatch.undo()
        stream.close()
