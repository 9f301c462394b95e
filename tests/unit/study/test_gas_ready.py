"""The sweep's gas probe of the study runner: a valid cached steady state under the case's key."""

from __future__ import annotations

import numpy as np

from aajet.config import load_case
from aajet.io.checkpoint import CheckpointManager
from aajet.study import gas_cache_key, gas_ready


def test_gas_ready_only_for_a_valid_checkpoint_under_the_case_key(tmp_path):
    case = load_case("quickstart")
    other = load_case("quickstart", ["gas.inlet_total_pressure=0.43 MPa"])
    assert not gas_ready(case, tmp_path)  # nothing cached
    assert not any(tmp_path.iterdir())  # and the probe created nothing
    folder = tmp_path / gas_cache_key(case)
    folder.mkdir()
    (folder / "checkpoint_000000010.h5").write_bytes(b"truncated")  # a broken file
    assert not gas_ready(case, tmp_path)
    CheckpointManager(folder, keep_last=1).write({"q": np.zeros(3)}, time=0.0, step=20)
    assert gas_ready(case, tmp_path)
    assert not gas_ready(other, tmp_path)  # another gas key
