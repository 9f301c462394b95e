"""Fixtures of the sweep tests: a tiny 2 x 2 sweep file run by the stand-in runner."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:  # so that spawned Dask workers can import sweep_stand_in
    sys.path.insert(0, str(HERE))

TINY_SWEEP = """\
[sweep]
name = "tiny"
base = "quickstart"
mode = "grid"
runner = "sweep_stand_in:run_case"
output = "{output}"

[parameters]
"gas.inlet_total_pressure" = ["0.3 MPa", "0.5 MPa"]
"particles.mass_flow_rate" = ["0.02 g/s", "0.04 g/s"]

[set]
"run.end_time" = "0.5 ms"
"""


@pytest.fixture
def tiny_sweep_file(tmp_path: Path) -> Path:
    """A 4-case grid sweep (2 pressures x 2 mass flow rates) writing into ``tmp_path/out``."""
    path = tmp_path / "tiny.toml"
    path.write_text(TINY_SWEEP.format(output=(tmp_path / "out").as_posix()), encoding="utf-8")
    return path
