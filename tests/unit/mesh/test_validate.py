"""Validation of imported meshes: good boxes pass, each kind of damage is named."""

from __future__ import annotations

import pytest
from corrupt_meshes import CORRUPT, SIDES, gmsh_box, make, openfoam_box

from aajet.mesh import MeshError, box_mesh
from aajet.mesh.io import read_gmsh, read_openfoam
from aajet.mesh.validate import mesh_problems


def test_good_meshes_have_no_problems(tmp_path):
    assert mesh_problems(read_openfoam(openfoam_box(tmp_path / "of"))) == []
    assert mesh_problems(read_gmsh(gmsh_box(tmp_path / "box.msh"))) == []


def test_a_box_without_an_outlet_is_named():
    sides = dict(SIDES, z_max=("top", "wall"))
    mesh = box_mesh([0, 0, 0], [1e-3, 1e-3, 1e-3], (2, 2, 2), sides)
    assert mesh_problems(mesh) == ["no outlet or opening patch: the gas has no way out"]


@pytest.mark.parametrize("name", sorted(CORRUPT))
def test_each_corrupt_mesh_is_refused_by_the_reader_or_the_validation(tmp_path, name):
    generator, path = make(name, tmp_path)
    reader = read_openfoam if generator == "openfoam" else read_gmsh
    words = CORRUPT[name][2]
    try:
        mesh = reader(path)
    except MeshError as exc:
        assert words in str(exc), str(exc)
        return
    problems = mesh_problems(mesh)
    assert problems, f"{name}: read and validated without a problem"
    assert any(words in p for p in problems), problems


def test_a_tangled_cell_is_caught_only_by_the_face_pyramids(tmp_path):
    """Closed and of positive volume, yet inside out: the pyramid check is what refuses it."""
    _, path = make("openfoam tangled cell", tmp_path)
    mesh = read_openfoam(path)
    assert mesh.cell_volumes.min() > 0.0
    (problem,) = mesh_problems(mesh)
    assert problem.startswith("4 cell(s) tangled or inverted"), problem


@pytest.mark.parametrize(
    "overrides",
    [[], ["mesh.generator=converging_nozzle", 'mesh.inlet_diameter="0.5 mm"']],
    ids=["cylindrical", "converging"],
)
def test_built_in_meshes_pass_every_check(overrides):
    from aajet.config import load_case
    from aajet.mesh import build_mesh

    assert mesh_problems(build_mesh(load_case(None, overrides).mesh)) == []
