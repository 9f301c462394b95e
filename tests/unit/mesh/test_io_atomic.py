"""Atomic writes under a full disk: the file is named, the old version kept, no temporary left."""

from __future__ import annotations

import errno

import pytest

from aajet.mesh.io.atomic import OutputWriteError, atomic_open, atomic_write_text


def test_full_disk_names_the_file_and_keeps_the_previous_version(tmp_path):
    path = tmp_path / "figures" / "axial.png"
    atomic_write_text(path, "old")
    with pytest.raises(OutputWriteError) as info, atomic_open(path, "wb") as fh:
        fh.write(b"partial")
        raise OSError(errno.ENOSPC, "No space left on device")
    message = str(info.value)
    assert str(path) in message and "the disk is full" in message
    assert isinstance(info.value, OSError) and info.value.errno == errno.ENOSPC
    assert path.read_text() == "old"
    assert not list(path.parent.glob(".*.tmp"))


def test_a_folder_that_cannot_be_made_is_named(tmp_path):
    blocker = tmp_path / "statistics"
    blocker.write_text("a file where the folder should be")
    with pytest.raises(OutputWriteError, match="cannot write .*statistics/summary.json"):
        atomic_write_text(blocker / "summary.json", "{}")
