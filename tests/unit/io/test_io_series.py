"""Series writers: the .pvd lists exactly the complete files, survives crashes, resumes."""

from __future__ import annotations

import numpy as np
import pytest

import aajet.io.series as series_module
import aajet.mesh.io.atomic as atomic_module
from aajet.io import FieldSeriesWriter, ParticleSeriesWriter, read_pvd
from aajet.mesh import box_mesh

TIMES = [0.0, 1e-5, 2.0000000000000003e-5, 3e-5]


def write_particles(writer, times, n=5):
    rng = np.random.default_rng(0)
    for t in times:
        writer.write(t, rng.random((n, 3)), {"speed": rng.random(n)})


def listed(directory, basename):
    return read_pvd(directory / f"{basename}.pvd")


def test_particle_series_lists_exactly_the_files_written(tmp_path, vtk_parser):
    writer = ParticleSeriesWriter(tmp_path)
    write_particles(writer, TIMES)
    entries = listed(tmp_path, "particles")
    assert entries == [(t, f"particles/particles_{i:06d}.vtp") for i, t in enumerate(TIMES)]
    assert sorted(p.name for p in (tmp_path / "particles").iterdir()) == [
        f"particles_{i:06d}.vtp" for i in range(len(TIMES))
    ]
    for _, name in entries:
        root, _ = vtk_parser(tmp_path / name)
        assert root.find("PolyData/Piece").get("NumberOfPoints") == "5"


def test_field_series_writes_vtu(tmp_path, vtk_parser):
    mesh = box_mesh([0, 0, 0], [3e-4, 2e-4, 5e-4], [3, 2, 5])
    writer = FieldSeriesWriter(tmp_path)
    p = np.linspace(1e5, 6e5, mesh.n_cells)
    path = writer.write(1e-6, mesh, {"p": p})
    assert path == tmp_path / "fields" / "fields_000000.vtu"
    _, arrays = vtk_parser(path)
    assert arrays["CellData/p"].tobytes() == p.tobytes()
    assert listed(tmp_path, "fields") == [(1e-6, "fields/fields_000000.vtu")]


def test_crash_while_writing_a_data_file_leaves_the_index_intact(tmp_path, monkeypatch):
    writer = ParticleSeriesWriter(tmp_path)
    write_particles(writer, TIMES[:2])
    before = (tmp_path / "particles.pvd").read_bytes()

    def crash_mid_write(path, positions, point_data, encoding):
        with atomic_module.atomic_open(path) as fh:  # a temporary that is never renamed
            fh.write('<?xml version="1.0"?>\n<VTKFile type="PolyData"')
            raise KeyboardInterrupt("simulated kill")

    monkeypatch.setattr(series_module, "write_particles_vtp", crash_mid_write)
    with pytest.raises(KeyboardInterrupt):
        write_particles(writer, TIMES[2:3])
    assert (tmp_path / "particles.pvd").read_bytes() == before
    assert not (tmp_path / "particles" / "particles_000002.vtp").exists()
    assert [f for _, f in listed(tmp_path, "particles")] == [
        "particles/particles_000000.vtp",
        "particles/particles_000001.vtp",
    ]


def test_crash_while_rewriting_the_index_keeps_the_old_index(tmp_path, monkeypatch):
    writer = ParticleSeriesWriter(tmp_path)
    write_particles(writer, TIMES[:2])
    before = (tmp_path / "particles.pvd").read_bytes()
    real_replace = atomic_module.os.replace

    def replace_or_die(src, dst):
        if str(dst).endswith(".pvd"):
            raise KeyboardInterrupt("simulated kill before the rename")
        real_replace(src, dst)

    monkeypatch.setattr(atomic_module.os, "replace", replace_or_die)
    with pytest.raises(KeyboardInterrupt):
        write_particles(writer, TIMES[2:3])
    monkeypatch.setattr(atomic_module.os, "replace", real_replace)
    assert (tmp_path / "particles.pvd").read_bytes() == before  # old index, complete files only
    assert (tmp_path / "particles" / "particles_000002.vtp").exists()  # written, not listed
    assert [p.name for p in tmp_path.iterdir() if p.suffix == ".tmp"] == []


def test_resume_truncates_the_index_and_continues_numbering(tmp_path):
    write_particles(ParticleSeriesWriter(tmp_path), TIMES)
    (tmp_path / "particles" / ".particles_000004.vtp.x.tmp").write_text("partial")
    resumed = ParticleSeriesWriter(tmp_path, restart_time=1.5e-5)
    assert listed(tmp_path, "particles") == [
        (0.0, "particles/particles_000000.vtp"),
        (1e-5, "particles/particles_000001.vtp"),
    ]
    assert sorted(p.name for p in (tmp_path / "particles").iterdir()) == [
        "particles_000000.vtp",
        "particles_000001.vtp",
    ]
    path = resumed.write(1.6e-5, np.zeros((2, 3)))
    assert path.name == "particles_000002.vtp"
    assert [t for t, _ in listed(tmp_path, "particles")] == [0.0, 1e-5, 1.6e-5]


def test_resume_keeps_an_entry_at_exactly_the_restart_time(tmp_path):
    write_particles(ParticleSeriesWriter(tmp_path), TIMES)
    ParticleSeriesWriter(tmp_path, restart_time=TIMES[2])
    assert [t for t, _ in listed(tmp_path, "particles")] == TIMES[:3]


def test_times_must_not_decrease_and_an_equal_time_replaces(tmp_path):
    writer = ParticleSeriesWriter(tmp_path)
    write_particles(writer, TIMES[:2])
    with pytest.raises(ValueError, match="before the last one"):
        writer.write(0.5e-5, np.zeros((1, 3)))
    writer.write(1e-5, np.zeros((3, 3)))
    assert listed(tmp_path, "particles") == [
        (0.0, "particles/particles_000000.vtp"),
        (1e-5, "particles/particles_000001.vtp"),
    ]
    assert 'NumberOfPoints="3"' in (tmp_path / "particles/particles_000001.vtp").read_text()


def test_index_times_carry_no_accumulated_round_off(tmp_path):
    """8,000 steps of 50 ns and a resume at the accumulated time: the index reads 0.0004."""
    t = 0.0
    for _ in range(8000):
        t += 5e-8
    assert t != 4e-4
    write_particles(ParticleSeriesWriter(tmp_path), [0.0, t])
    assert 'timestep="0.0004"' in (tmp_path / "particles.pvd").read_text()
    resumed = ParticleSeriesWriter(tmp_path, restart_time=t)
    assert [time for time, _ in resumed.entries] == [0.0, 4e-4]
    assert [time for time, _ in listed(tmp_path, "particles")] == [0.0, 4e-4]
