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
