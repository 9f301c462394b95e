"""OpenFOAM polyMesh writer and reader: exact round trips, hand-written variants, errors."""

from __future__ import annotations

import gzip
import logging
import re

import numpy as np
import pytest

from aajet.mesh import Mesh, MeshError, Patch, box_mesh
from aajet.mesh.io import read_openfoam, write_openfoam

SIDES = {
    "x_min": ("inlet", "inlet"),
    "x_max": ("outlet", "outlet"),
    "y_min": ("side", "opening"),
    "y_max": ("sym", "symmetry"),
    "z_min": ("wall_lo", "wall"),
    "z_max": ("wall_hi", "wall"),
}


@pytest.fixture
def mesh():
    # irrational-looking coordinates exercise the exact float round trip
    return box_mesh([0.1, -0.2, 1 / 3], [0.1 + np.pi * 1e-4, 0.0, 0.5], [3, 4, 5], sides=SIDES)


def assert_same(a: Mesh, b: Mesh) -> None:
    for key in ("points", "face_offsets", "face_points", "owner", "neighbour"):
        assert np.array_equal(getattr(a, key), getattr(b, key)), key
    assert a.patches == b.patches


def test_round_trip_is_exact(tmp_path, mesh):
    stale = tmp_path / "case" / "constant" / "polyMesh" / "faces.gz"
    stale.parent.mkdir(parents=True)
    stale.write_bytes(gzip.compress(b"old mesh"))
    poly = write_openfoam(mesh, tmp_path / "case")
    assert not stale.exists()
    assert poly == tmp_path / "case" / "constant" / "polyMesh"
    assert sorted(p.name for p in poly.iterdir()) == [
        "boundary",
        "faces",
        "neighbour",
        "owner",
        "points",
    ]
    back = read_openfoam(tmp_path / "case")
    assert_same(mesh, back)
    assert back.name == "case"
    assert_same(mesh, read_openfoam(poly))  # the polyMesh folder itself
    assert back.volume == mesh.volume


def test_file_contents(tmp_path, mesh):
    poly = write_openfoam(mesh, tmp_path)
    owner = (poly / "owner").read_text()
    note = (
        f"nPoints:{mesh.n_points}  nCells:{mesh.n_cells}  nFaces:{mesh.n_faces}  "
        f"nInternalFaces:{mesh.n_internal_faces}"
    )
    assert f'note        "{note}";' in owner
    assert "class       labelList;" in owner
    faces = (poly / "faces").read_text()
    assert "class       faceList;" in faces and re.search(r"^4\(\d+ \d+ \d+ \d+\)$", faces, re.M)
    boundary = (poly / "boundary").read_text()
    for name, (_, expected) in {
        "sym": (0, "symmetry"),
        "side": (0, "patch"),
        "wall_lo": (0, "wall"),
    }.items():
        block = boundary[boundary.index(f"    {name}\n") :]
        assert re.search(rf"type\s+{expected};", block.split("}")[0])
    assert "physicalType    opening;" in boundary
    assert not list(tmp_path.rglob("*.tmp"))  # atomic writes leave no temporary files


def _rewrite(poly, name, fn):
    path = poly / name
    path.write_text(fn(path.read_text()))


def test_reads_openfoam_style_variants(tmp_path, mesh, caplog):
    """Comments, one-line lists, faceCompactList, gzip, plain OpenFOAM patch types."""
    poly = write_openfoam(mesh, tmp_path)
    # comments everywhere and a one-line owner list, like OpenFOAM writes short lists
    _rewrite(
        poly,
        "owner",
        lambda t: re.sub(
            r"\n(\d+)\n\(\n(.*?)\n\)",
            lambda m: (
                "\n// owners\n" + m.group(1) + "(" + m.group(2).replace("\n", " ") + ") /* end */"
            ),
            t,
            flags=re.S,
        ),
    )
    # faceCompactList
    off, fp = mesh.face_offsets, mesh.face_points
    compact = (
        (poly / "faces").read_text().split("FoamFile")[0]
        + "FoamFile\n{\n    version 2.0;\n    format ascii;\n"
        + "    class faceCompactList;\n    object faces;\n}\n"
        + f"{off.size}\n(\n"
        + "\n".join(map(str, off))
        + "\n)\n\n"
        + f"{fp.size}\n(\n"
        + "\n".join(map(str, fp))
        + "\n)\n"
    )
    (poly / "faces").write_text(compact)
    # gzip the points
    (poly / "points.gz").write_bytes(gzip.compress((poly / "points").read_bytes()))
    (poly / "points").unlink()
    # boundary as OpenFOAM writes it: no physicalType, inGroups 1(wall), symmetryPlane, empty
    edits = [
        ("physicalType    inlet;\n", ""),
        ("inGroups        List<word> 1(inlet);\n", ""),
        ("physicalType    outlet;\n", ""),
        ("List<word> 1(outlet)", "1(patch)"),
        ("physicalType    opening;\n", ""),
        ("List<word> 1(opening)", "List<word> 0()"),
        ("physicalType    symmetry;\n", ""),
        ("type            symmetry;", "type symmetryPlane;"),
        ("physicalType    wall;\n", ""),
        ("List<word> 1(wall)", "1(wall)"),
    ]
    text = (poly / "boundary").read_text()
    for old, new in edits:
        assert old in text
        text = text.replace(old, new)
    (poly / "boundary").write_text(text)
    with caplog.at_level(logging.WARNING):
        back = read_openfoam(tmp_path)
    assert {p.name: p.type for p in back.patches} == {
        "inlet": "inlet",
        "outlet": "outlet",
        "side": "opening",  # no type word in the name → opening, with a warning
        "sym": "symmetry",
        "wall_lo": "wall",
        "wall_hi": "wall",
    }
    assert "'side'" in caplog.text
    assert np.array_equal(back.points, mesh.points)
    assert np.array_equal(back.face_points, mesh.face_points)
    assert np.array_equal(back.owner, mesh.owner)
    # empty → symmetry (warning); overrides win
    _rewrite(poly, "boundary", lambda t: t.replace("type symmetryPlane;", "type empty;"))
    caplog.clear()
    with caplog.at_level(logging.WARNING):
        back = read_openfoam(tmp_path, patch_types={"side": "outlet"})
    assert back.patch("sym").type == "symmetry" and "empty" in caplog.text
    assert back.patch("side").type == "outlet"


def test_zero_size_patch_round_trip(tmp_path):
    m = box_mesh([0, 0, 0], [1, 1, 1], [1, 1, 1])
    p = list(m.patches)
    p.insert(2, Patch("unused", "opening", p[2].start, 0))
    m2 = Mesh(m.points, m.face_offsets, m.face_points, m.owner, m.neighbour, p)
    write_openfoam(m2, tmp_path)
    assert read_openfoam(tmp_path).patches == m2.patches


@pytest.mark.parametrize(
    "file, find, replace, message",
    [
        ("faces", "4(", "5(", r"faces, line \d+: face 0 announces 5 points but lists 4"),
        ("faces", "4(", "4x(", r"faces, line \d+: face 0: expected"),
        ("owner", "\n0\n", "\nzero\n", r"owner, line \d+: 'zero' is not an integer label"),
        ("points", "(0.1 ", "(0.1 0.3 ", r"points, line \d+: point 0: bad vector"),
        ("points", "(0.1 ", "(0.1x ", r"points, line \d+: point 0: bad vector"),
        (
            "points",
            "format      ascii",
            "format      binary",
            r"points: format 'binary' is not supported",
        ),
        ("boundary", "startFace", "startFaces", r"boundary, line \d+: patch 'inlet' needs integer"),
        ("boundary", "type            patch;", "type cyclic;", r"OpenFOAM type 'cyclic'"),
        (
            "boundary",
            "nFaces          20;\n        startFace       ",
            "nFaces 20;\n        startFace 1",
            r"starts at face",
        ),
    ],
)
def test_malformed_input_names_file_and_line(tmp_path, mesh, file, find, replace, message):
    poly = write_openfoam(mesh, tmp_path)
    text = (poly / file).read_text()
    assert find in text
    (poly / file).write_text(text.replace(find, replace, 1))
    with pytest.raises(MeshError, match=message):
        read_openfoam(tmp_path)


def test_error_line_number(tmp_path, mesh):
    poly = write_openfoam(mesh, tmp_path)
    lines = (poly / "faces").read_text().splitlines()
    k = next(i for i, line in enumerate(lines) if line.startswith("4(")) + 7  # the 8th face
    lines[k] = lines[k].replace(")", " 9)")
    (poly / "faces").write_text("\n".join(lines) + "\n")
    with pytest.raises(
        MeshError, match=rf"faces, line {k + 1}: face 7 announces 4 points but lists 5"
    ):
        read_openfoam(tmp_path)


def test_missing_files(tmp_path, mesh):
    with pytest.raises(MeshError, match="no OpenFOAM polyMesh"):
        read_openfoam(tmp_path)
    poly = write_openfoam(mesh, tmp_path)
    (poly / "neighbour").unlink()
    with pytest.raises(MeshError, match="neighbour: file not found"):
        read_openfoam(tmp_path)


BANNER = r"""/*--------------------------------*- C++ -*----------------------------------*\
  =========                 |
  \\      /  F ield         | OpenFOAM: The Open Source CFD Toolbox
   \\    /   O peration     | Website:  https://openfoam.org
    \\  /    A nd           | Version:  11
     \\/     M anipulation  |
\*---------------------------------------------------------------------------*/
"""
END = "\n\n// ************************************************************************* //\n"


def _foam(cls, obj, body, note=None):
    note = f'    note        "{note}";\n' if note else ""
    return (
        BANNER + "FoamFile\n{\n    format      ascii;\n"
        f"    class       {cls};\n{note}"
        f'    location    "constant/polyMesh";\n    object      {obj};\n}}\n'
        "// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //\n\n"
        + body
        + END
    )


def test_reads_openfoam11_style_files(tmp_path, caplog):
    """Files in the style OpenFOAM 11's blockMesh writes (two hex cells stacked in z)."""
    ref = box_mesh([0, 0, 0], [1e-3, 2e-3, 3e-3], [1, 1, 2])
    poly = tmp_path / "constant" / "polyMesh"
    poly.mkdir(parents=True)
    pts = "\n".join(f"({x:g} {y:g} {z:g})" for x, y, z in ref.points.tolist())
    (poly / "points").write_text(_foam("vectorField", "points", f"\n12\n(\n{pts}\n)\n"))
    faces = "\n".join(
        f"{len(f)}({' '.join(map(str, f))})"
        for f in (ref.face_point_list(i).tolist() for i in range(ref.n_faces))
    )
    (poly / "faces").write_text(_foam("faceList", "faces", f"\n11\n(\n{faces}\n)\n"))
    note = "nPoints: 12 nCells: 2 nFaces: 11 nInternalFaces: 1"
    owner = "\n".join(map(str, ref.owner.tolist()))
    (poly / "owner").write_text(_foam("labelList", "owner", f"\n11\n(\n{owner}\n)\n", note))
    (poly / "neighbour").write_text(_foam("labelList", "neighbour", "\n1\n(\n1\n)\n", note))
    entry = (
        "    {}\n    {{\n        type            {};\n{}"
        "        nFaces          {};\n        startFace       {};\n    }}\n"
    )
    group = "        inGroups        List<word> 1({});\n"
    boundary = (
        "\n4\n(\n"
        + "".join(
            [
                entry.format("fixedWalls", "wall", group.format("wall"), 4, 1),
                entry.format("frontAndBack", "empty", group.format("empty"), 4, 5),
                entry.format("inlet", "patch", "", 1, 9),
                entry.format("nozzleExit", "patch", "", 1, 10),
            ]
        )
        + ")\n"
    )
    (poly / "boundary").write_text(_foam("polyBoundaryMesh", "boundary", boundary))
    with caplog.at_level(logging.WARNING):
        m = read_openfoam(tmp_path, patch_types={"nozzleExit": "outlet"})
    assert np.array_equal(m.points, ref.points)
    assert np.array_equal(m.face_points, ref.face_points) and np.array_equal(m.owner, ref.owner)
    assert [(p.name, p.type, p.start, p.size) for p in m.patches] == [
        ("fixedWalls", "wall", 1, 4),
        ("frontAndBack", "symmetry", 5, 4),
        ("inlet", "inlet", 9, 1),
        ("nozzleExit", "outlet", 10, 1),
    ]
    assert "frontAndBack" in caplog.text  # empty → symmetry is reported
    assert m.volume == pytest.approx(6e-9)
