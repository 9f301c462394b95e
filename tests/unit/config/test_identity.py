"""The gas-state key: mesh and gas settings in, particles and names out, imported files tracked."""

from __future__ import annotations

import os

from aajet.config import load_case
from aajet.config.identity import gas_state_key
from aajet.study import gas_cache_key
from aajet.sweep import gas_key


def test_run_cache_and_sweep_groups_use_the_same_key():
    case = load_case("zhu2021_baseline")
    assert gas_cache_key(case) == gas_key(case) == gas_state_key(case)
    same_gas = load_case("zhu2021_baseline", ["coupling.method=unresolved",
                                              "coupling.kernel=host_cell"])  # fmt: skip
    assert gas_state_key(same_gas) == gas_state_key(case)  # the unresolved twin reuses the gas


def test_an_edited_imported_mesh_file_changes_the_key(tmp_path):
    mesh = tmp_path / "nozzle.msh"
    mesh.write_text("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n")
    overrides = ["mesh.generator=gmsh", f"mesh.path={mesh.as_posix()}"]
    before = gas_state_key(load_case("quickstart", overrides))
    assert gas_state_key(load_case("quickstart", overrides)) == before  # deterministic
    mesh.write_text("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n% edited\n")
    os.utime(mesh, ns=(1, 1))  # a different size and modification time
    assert gas_state_key(load_case("quickstart", overrides)) != before
