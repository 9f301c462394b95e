"""``aajet mesh``: JSON output, written files, OpenFOAM round trip, invalid input."""

import json

import pytest

from aajet.cli import main

KEYS = (
    "cells", "faces", "points", "internal_faces", "patches", "volume", "min_cell_volume",
    "max_cell_volume", "max_closedness_error", "max_non_orthogonality_deg",
    "mean_non_orthogonality_deg", "max_skewness", "negative_volumes", "bounding_box",
    "build_time_s",
)  # fmt: skip
COARSE = ["--set", 'mesh.cell_size=["50 um", "50 um", "200 um"]']


def _json_run(capsys, argv):
    code = main(argv)
    out = capsys.readouterr().out
    lines = [line for line in out.splitlines() if line.strip()]
    assert len(lines) == 1, out  # exactly one JSON object on stdout
    return code, json.loads(lines[0])


def test_mesh_json_paper_case(tmp_path, capsys):
    """The paper's mesh (zhu2021_baseline): about 57,744 cells (the quickstart is coarser)."""
    code, stats = _json_run(capsys, ["mesh", "zhu2021_baseline", "--json", "--out", str(tmp_path)])
    assert code == 0
    for key in KEYS:
        assert key in stats, key
    assert abs(stats["cells"] / 57_744 - 1) < 0.10
    assert stats["ok"] and stats["negative_volumes"] == 0
    assert list(stats["patches"]) == [
        "inlet", "nozzle_wall", "exit_wall", "free_jet_side", "free_jet_outlet",
    ]  # fmt: skip
    assert (tmp_path / "mesh.vtu").stat().st_size > 0
    assert (tmp_path / "boundary.vtp").stat().st_size > 0


def test_mesh_openfoam_round_trip(tmp_path, capsys):
    out = tmp_path / "foam"
    code, built = _json_run(
        capsys, ["mesh", *COARSE, "--format", "openfoam", "--out", str(out), "--json"]
    )
    assert code == 0 and (out / "constant" / "polyMesh" / "faces").exists()
    code, read = _json_run(
        capsys,
        [
            "mesh", "--json", "--out", str(tmp_path / "again"),
            "--set", "mesh.generator=openfoam", "--set", f'mesh.path="{out}"',
        ],
    )  # fmt: skip
    assert code == 0
    assert (read["cells"], read["faces"], read["points"]) == (
        built["cells"], built["faces"], built["points"],
    )  # fmt: skip
    assert read["volume"] == pytest.approx(built["volume"], rel=1e-12)
    assert {k: v["type"] for k, v in read["patches"].items()} == {
        k: v["type"] for k, v in built["patches"].items()
    }


def test_mesh_human_summary(tmp_path, capsys):
    assert main(["mesh", *COARSE, "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "cells" in out and "nozzle_wall" in out and "non-orthogonality" in out


def test_mesh_invalid_input_exits_2(tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["mesh", "--set", 'mesh.free_jet_width="0.2 mm"', "--out", str(tmp_path)])
    assert exc.value.code == 2
