"""The steady gas solve checkpoints itself; a resume continues it to the same iterate."""

from __future__ import annotations

import numpy as np
import pytest

from aajet.config import load_case
from aajet.io.checkpoint import CheckpointError
from aajet.mesh import build_mesh
from aajet.study.steady_checkpoints import gas_checkpoint_manager, solve_gas_checkpointed

OVERRIDES = ['mesh.cell_size=["70 um","70 um","110 um"]', "output.gas_checkpoint_every=20"]


@pytest.fixture(scope="module")
def setting():
    case = load_case(None, OVERRIDES)
    return case, build_mesh(case.mesh)


def test_resumed_solve_reaches_the_uninterrupted_iterate(tmp_path, setting):
    """60 iterations at once, or 40 (checkpoints at 20 and 40) then a resume to 60: the same
    conserved state bit for bit (the iteration is a function of the stored state)."""
    case, mesh = setting
    straight, _ = solve_gas_checkpointed(case, mesh, tmp_path / "a", max_iterations=60)
    out = tmp_path / "b"
    solve_gas_checkpointed(case, mesh, out, max_iterations=40)
    manager = gas_checkpoint_manager(out)
    assert [p.name for p in manager.files()] == ["checkpoint_000000020.h5",
                                                  "checkpoint_000000040.h5"]  # fmt: skip
    resumed, summary = solve_gas_checkpointed(case, mesh, out, max_iterations=60, resume=True)
    assert summary["resumed_from_iteration"] == 40 and summary["iterations"] == 60
    assert resumed.iteration == straight.iteration == 60
    np.testing.assert_array_equal(resumed.q, straight.q)


def test_gas_checkpoint_of_other_gas_settings_is_refused(tmp_path, setting):
    case, mesh = setting
    solve_gas_checkpointed(case, mesh, tmp_path, max_iterations=20)
    other = load_case(None, [*OVERRIDES, 'gas.inlet_total_pressure="0.43 MPa"'])
    with pytest.raises(CheckpointError, match="other mesh or gas settings"):
        solve_gas_checkpointed(other, mesh, tmp_path, max_iterations=40, resume=True)
