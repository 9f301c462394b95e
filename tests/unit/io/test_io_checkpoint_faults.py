"""Checkpoints under faults: a corrupt file of each kind is refused within seconds and the
previous one used; a full disk ends the write with a message naming the file and loses nothing.
"""

from __future__ import annotations

import errno
import logging
import time

import h5py
import numpy as np
import pytest

from aajet.io import CheckpointManager, checkpoint, checkpoint_file
from aajet.io.checkpoint import CheckpointError, CheckpointWriteError

STATE = {
    "gas": {"q": np.arange(40_000, dtype=np.float64).reshape(-1, 5), "time": 1e-6},
    "particles": {"ids": np.arange(300), "position": np.ones((300, 3))},
    "clock": {"step": 7},
}


def _two_checkpoints(tmp_path):
    manager = CheckpointManager(tmp_path, keep_last=3, required=("gas", "clock"))
    older = manager.write(STATE, 1e-6, 1)
    newest = manager.write(STATE, 2e-6, 2)
    return manager, older, newest


def _flip(path, offset: int, bit: int = 0) -> None:
    raw = bytearray(path.read_bytes())
    raw[offset] ^= 1 << bit
    path.write_bytes(bytes(raw))


def _falls_back(manager, older, newest, caplog) -> str:
    start = time.perf_counter()
    with caplog.at_level(logging.WARNING, logger="aajet.io.checkpoint"):
        assert manager.latest_valid() == older
    assert time.perf_counter() - start < 5.0
    with pytest.raises(CheckpointError) as info:
        manager.read(newest)
    assert newest.name in str(info.value)
    assert "falling back to the previous checkpoint" in caplog.text
    assert manager.read(older)["clock"]["step"] == 7  # the previous one is intact
    return str(info.value)


def test_truncated_checkpoint_is_refused_and_the_previous_used(tmp_path, caplog):
    manager, older, newest = _two_checkpoints(tmp_path)
    with open(newest, "r+b") as fh:
        fh.truncate(newest.stat().st_size - 1000)
    assert "unreadable or corrupt" in _falls_back(manager, older, newest, caplog)


def test_bit_flip_in_the_data_is_refused(tmp_path, caplog):
    manager, older, newest = _two_checkpoints(tmp_path)
    where = newest.read_bytes().find(STATE["gas"]["q"][3000:3002].tobytes())
    assert where > 0
    _flip(newest, where + 3, bit=5)
    message = _falls_back(manager, older, newest, caplog)
    assert "checksum mismatch" in message


@pytest.mark.parametrize("offset", [9, 40, 60, 100, 300, 700, 1500, 2500])
def test_bit_flip_in_the_hdf5_metadata_is_refused_within_seconds(tmp_path, caplog, offset):
    """Superblock (first bytes), object headers, B-tree and heap (the first kB): refused by
    the whole-file checksum before the HDF5 library parses anything."""
    manager, older, newest = _two_checkpoints(tmp_path)
    data = STATE["gas"]["q"].tobytes()
    start_of_data = newest.read_bytes().find(data[:64])
    assert offset < start_of_data  # metadata, not the array
    _flip(newest, offset, bit=3)
    message = _falls_back(manager, older, newest, caplog)
    assert "checksum mismatch" in message


def test_damaged_trailer_is_refused(tmp_path, caplog):
    manager, older, newest = _two_checkpoints(tmp_path)
    size = newest.stat().st_size
    digest = size - checkpoint_file.TRAILER_SIZE + len(checkpoint_file.TRAILER_MAGIC)
    _flip(newest, digest + 5)
    assert "checksum mismatch" in _falls_back(manager, older, newest, caplog)


def test_trailer_shifted_by_appended_bytes_is_refused(tmp_path, caplog):
    manager, older, newest = _two_checkpoints(tmp_path)
    with open(newest, "ab") as fh:
        fh.write(b"junk")
    assert "trailer is damaged" in _falls_back(manager, older, newest, caplog)


def test_flipped_magic_word_leaves_an_intact_file_read_as_one_without_trailer(tmp_path):
    """Without its magic word the trailer is not recognised; the HDF5 bytes are intact and
    pass the bounded check in a child process."""
    manager, older, newest = _two_checkpoints(tmp_path)
    _flip(newest, newest.stat().st_size - checkpoint_file.TRAILER_SIZE + 3)
    checkpoint_file._LEGACY_CHECKED.clear()
    assert manager.latest_valid() == newest


def _legacy(path) -> None:
    """Strip the trailer: a checkpoint as written before it existed."""
    data = path.read_bytes()
    assert data[-checkpoint_file.TRAILER_SIZE :].startswith(checkpoint_file.TRAILER_MAGIC)
    path.write_bytes(data[: -checkpoint_file.TRAILER_SIZE])


def test_checkpoint_without_trailer_is_still_read(tmp_path):
    manager, older, newest = _two_checkpoints(tmp_path)
    _legacy(newest)
    assert manager.latest_valid() == newest
    np.testing.assert_array_equal(manager.read(newest)["gas"]["q"], STATE["gas"]["q"])


def test_checkpoint_without_trailer_that_hangs_the_parser_is_refused(tmp_path, caplog,
                                                                     monkeypatch):  # fmt: skip
    """The child process that parses a file without trailer is stopped at its time limit
    (here shortened so that any parse overruns it) and the previous checkpoint is used."""
    manager, older, newest = _two_checkpoints(tmp_path)
    _legacy(older)
    _legacy(newest)
    checkpoint_file._LEGACY_CHECKED.clear()
    monkeypatch.setattr(checkpoint_file, "legacy_parse_timeout", lambda size: 0.001)
    with caplog.at_level(logging.WARNING, logger="aajet.io.checkpoint"):
        assert manager.latest_valid() is None
    assert "not parsed within" in caplog.text
    checkpoint_file._LEGACY_CHECKED.clear()
    monkeypatch.undo()
    assert manager.latest_valid() == newest


@pytest.mark.parametrize("offset", [20, 200, 900])
def test_checkpoint_without_trailer_and_a_metadata_flip_never_hangs(tmp_path, offset):
    manager, older, newest = _two_checkpoints(tmp_path)
    _legacy(newest)
    _flip(newest, offset, bit=2)
    checkpoint_file._LEGACY_CHECKED.clear()
    start = time.perf_counter()
    try:
        manager.validate(newest)
    except CheckpointError as err:
        assert newest.name in str(err)
    bound = checkpoint_file.legacy_parse_timeout(newest.stat().st_size) + 5.0
    assert time.perf_counter() - start < bound


@pytest.mark.parametrize("libver", ["earliest", "v108", "latest"])
def test_the_hdf5_end_is_read_from_the_superblock(tmp_path, libver):
    """Superblock versions 0, 2 and 3: the recorded end-of-file address is the file size."""
    path = tmp_path / "f.h5"
    with h5py.File(path, "w", libver=libver) as f:
        f["x"] = np.arange(1000.0)
    data = path.read_bytes()
    assert checkpoint_file.hdf5_end(data) == len(data)
    assert checkpoint_file.hdf5_end(b"not an HDF5 file" * 8) is None


@pytest.mark.parametrize("trailer", [True, False], ids=["with trailer", "without trailer"])
def test_a_truncated_checkpoint_is_refused_without_parsing(tmp_path, caplog, monkeypatch,
                                                           trailer):  # fmt: skip
    """Cut short (its trailer gone, or a file without one): refused from the superblock's
    recorded size, without the child process that parses files without trailer."""
    manager, older, newest = _two_checkpoints(tmp_path)
    if not trailer:
        _legacy(newest)
    with open(newest, "r+b") as fh:
        fh.truncate(newest.stat().st_size // 2)
    checkpoint_file._LEGACY_CHECKED.clear()

    def no_child(*args, **kwargs):
        raise AssertionError("a child process parsed a truncated file")

    monkeypatch.setattr(checkpoint_file.subprocess, "run", no_child)
    start = time.perf_counter()
    with pytest.raises(CheckpointError, match="truncated"):
        manager.validate(newest)
    assert time.perf_counter() - start < 1.0
    monkeypatch.undo()
    assert "truncated" in _falls_back(manager, older, newest, caplog)


def test_disk_full_during_the_write_names_the_file_and_keeps_the_earlier(tmp_path, monkeypatch):
    manager, older, newest = _two_checkpoints(tmp_path)
    real = checkpoint_file._write
    calls = {"n": 0}

    def full(fd, data):
        calls["n"] += 1
        if calls["n"] > 1:
            raise OSError(errno.ENOSPC, "No space left on device")
        return real(fd, data[: len(data) // 3])  # a first part reaches the disk

    monkeypatch.setattr(checkpoint_file, "_write", full)
    with pytest.raises(CheckpointWriteError) as info:
        manager.write(STATE, 3e-6, 3)
    message = str(info.value)
    assert "checkpoint_000000003.h5" in message and "the disk is full" in message
    assert "the earlier checkpoints are kept" in message
    assert isinstance(info.value, OSError) and info.value.errno == errno.ENOSPC
    assert [p.name for p in manager.files()] == [older.name, newest.name]
    assert not list(tmp_path.glob(".*.tmp"))  # no temporary file left behind
    assert manager.latest_valid() == newest


def test_too_little_free_space_is_refused_before_writing(tmp_path, monkeypatch):
    manager, older, newest = _two_checkpoints(tmp_path)
    usage = type("Usage", (), {"free": 1000})

    monkeypatch.setattr(checkpoint.shutil, "disk_usage", lambda path: usage)
    with pytest.raises(CheckpointWriteError) as info:
        manager.write(STATE, 3e-6, 3)
    message = str(info.value)
    assert "too little free space (0.0 MB free, less than the checkpoint's" in message
    assert "plus the 16 MB kept free for log.txt, the summary and the other outputs" in message
    assert "the disk is full or nearly full" in message
    assert "the earlier checkpoints are kept" in message
    assert not list(tmp_path.glob(".*.tmp"))
    assert manager.latest_valid() == newest


def test_a_checkpoint_is_an_hdf5_file_with_a_trailer(tmp_path):
    """Other tools read it as HDF5 (the trailer follows the end of the HDF5 data)."""
    manager, older, newest = _two_checkpoints(tmp_path)
    with h5py.File(newest, "r") as f:
        assert bool(f.attrs["complete"]) and int(f.attrs["step"]) == 2
        np.testing.assert_array_equal(f["state/gas/q"][()], STATE["gas"]["q"])
