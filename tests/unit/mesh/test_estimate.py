"""The mesh-size estimate equals the cell count of the mesh the mesher builds."""

from __future__ import annotations

import time

import pytest

from aajet.config import load_case
from aajet.mesh import build_mesh
from aajet.mesh.estimate import (
    BASE_BYTES,
    BYTES_PER_CELL,
    estimate_mesh_from_config,
    format_bytes,
    machine_memory,
    memory_for_cells,
)

GEOMETRIES = {
    "quickstart box": [],
    "cylindrical free jet": ["mesh.free_jet_shape=cylinder"],
    "converging nozzle": ["mesh.generator=converging_nozzle", 'mesh.inlet_diameter="0.6 mm"'],
    "anisotropic cells, wide jet": [
        'mesh.cell_size=["40 um", "50 um", "90 um"]',
        'mesh.free_jet_width="2 mm"',
    ],
    "converging-diverging, cylinder": [
        "mesh.generator=converging_diverging_nozzle",
        'mesh.inlet_diameter="0.6 mm"',
        'mesh.throat_diameter="0.2 mm"',
        "mesh.free_jet_shape=cylinder",
        'mesh.cell_size=["40 um", "40 um", "100 um"]',
    ],
}


@pytest.mark.parametrize("overrides", GEOMETRIES.values(), ids=GEOMETRIES.keys())
def test_estimate_is_the_cell_count_of_the_built_mesh(overrides):
    case = load_case(None, overrides)
    estimate = estimate_mesh_from_config(case.mesh)
    mesh = build_mesh(case.mesh)
    assert estimate.cells == mesh.n_cells
    assert estimate.nozzle_cells + estimate.free_jet_cells == estimate.cells
    assert estimate.memory_bytes == BASE_BYTES + BYTES_PER_CELL * mesh.n_cells


def test_estimate_of_a_huge_mesh_takes_no_time():
    case = load_case(None, ['mesh.cell_size=["25 nm", "25 nm", "40 nm"]'])
    start = time.perf_counter()
    estimate = estimate_mesh_from_config(case.mesh)
    assert time.perf_counter() - start < 0.5
    # 2.4³ × 1000³ times the 4,820 cells of 60 × 60 × 100 um (rounding of the block counts)
    assert 5e13 < estimate.cells < 6e13


def test_memory_helpers():
    assert memory_for_cells(0) == BASE_BYTES
    assert format_bytes(2.5e9) == "2.5 GB" and format_bytes(3e12) == "3 TB"
    memory = machine_memory()
    assert memory is None or memory > 1e8
