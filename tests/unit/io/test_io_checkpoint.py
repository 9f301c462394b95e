"""HDF5 checkpoints: exact round trip, pruning, fallback past corrupt files, compatibility."""

from __future__ import annotations

import logging
import struct

import h5py
import numpy as np
import pytest

from aajet.io import (
    FORMAT_VERSION,
    CheckpointError,
    CheckpointManager,
    case_fingerprint,
    validate_compatible,
)


def full_state() -> dict:
    """A state with every kind of value the run driver may store."""
    rng = np.random.default_rng(2021)
    bit_gen = np.random.PCG64(12345)
    bit_gen.advance(999)
    nan_payload = struct.unpack("<d", struct.pack("<Q", 0x7FF8_0000_DEAD_BEEF))[0]
    return {
        "case_name": "zhu2021_baseline",
        "fingerprint": case_fingerprint("[case]\nname = 'zhu2021_baseline'\n"),
        "config_toml": '[case]\nname = "zhu2021_baseline"  # µm ✓\n',
        "aajet_version": "0.1.0.dev0",
        "format_version": FORMAT_VERSION,
        "clock": {"time": 1.2345678901234567e-4, "step": 123456, "dt": np.float64(1e-9)},
        "gas": {
            "U": rng.normal(size=(57744, 5)),
            "k_eps": np.asfortranarray(rng.random((10, 2))).astype(np.float32),
            "epsilon_g": np.ones(7),
        },
        "particles": {
            "x": rng.random((3, 3)),
            "id": np.arange(3, dtype=np.int64),
            "active": np.array([True, False, True]),
            "material": np.array([0, 1, 255], dtype=np.uint8),
            "contact_history": {
                "pairs": np.zeros((0, 2), dtype=np.int32),
                "tangential_overlap": np.zeros((0, 3)),
            },
            "empty_scalar_array": np.array(2.5),
            "names": np.array(["alumina", "SiC"]),
            "tags": np.array([b"a", b"bc"]),
        },
        "injector": {"accumulated_mass": 3.5e-12, "count": 17, "pending": None},
        "rng": bit_gen.state,  # contains 128-bit Python ints
        "recorders": [{"plane_z_m": 7e-3, "hits": np.arange(4)}, {"plane_z_m": 7.5e-3}],
        "window": (1, 2.0, "three"),
        "scalars": {
            "python_bool": True,
            "numpy_bool": np.bool_(False),
            "int8": np.int8(-3),
            "uint64": np.uint64(2**64 - 1),
            "float32": np.float32(0.1),
            "complex": 1 - 2j,
            "nan_payload": nan_payload,
            "neg_zero": -0.0,
            "bigint_neg": -(2**100),
            "npstr": np.str_("plane"),
            "npbytes": np.bytes_(b"\x00\x01"),
            "raw": b"\x00\xff",
            "nul_text": "a\x00b",
            "empty_text": "",
        },
    }


def assert_identical(a, b, where="state"):
    """Same types, dtypes, shapes and bits, recursively."""
    assert type(a) is type(b), f"{where}: {type(a)} != {type(b)}"
    if isinstance(a, dict):
        assert list(a) == list(b), where
        for key in a:
            assert_identical(a[key], b[key], f"{where}/{key}")
    elif isinstance(a, (list, tuple)):
        assert len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            assert_identical(x, y, f"{where}/{i}")
    elif isinstance(a, np.ndarray):
        assert a.dtype == b.dtype and a.shape == b.shape, where
        assert np.ascontiguousarray(a).tobytes() == np.ascontiguousarray(b).tobytes(), where
    elif isinstance(a, (np.generic, float, complex)):
        assert np.asarray(a).dtype == np.asarray(b).dtype, where
        assert np.asarray(a).tobytes() == np.asarray(b).tobytes(), where
    else:
        assert a == b, where


def test_round_trip_is_exact(tmp_path):
    state = full_state()
    manager = CheckpointManager(tmp_path / "checkpoints")
    path = manager.write(state, time=1.2345678901234567e-4, step=123456)
    assert path.name == "checkpoint_000123456.h5"
    back = manager.read(path)
    assert_identical(state, back)
    # the restored RNG continues the same stream
    restored = np.random.PCG64()
    restored.state = back["rng"]
    reference = np.random.PCG64(12345)
    reference.advance(999)
    assert (
        np.random.Generator(restored).random(5) == np.random.Generator(reference).random(5)
    ).all()
    header = manager.read_header(path)
    assert (header.time, header.step) == (1.2345678901234567e-4, 123456)
    assert header.case_name == "zhu2021_baseline"
    assert header.fingerprint == state["fingerprint"]
    assert header.format_version == FORMAT_VERSION


def test_unsupported_values_are_rejected_with_their_path(tmp_path):
    manager = CheckpointManager(tmp_path)
    with pytest.raises(TypeError, match="state/gas/bad"):
        manager.write({"gas": {"bad": np.array([object()])}}, 0.0, 0)
    with pytest.raises(TypeError, match="state/when"):
        manager.write({"when": np.datetime64("2026-01-01")}, 0.0, 0)
    with pytest.raises(TypeError, match="key 3"):
        manager.write({3: 1.0}, 0.0, 0)
    assert manager.files() == [] and list(tmp_path.iterdir()) == []  # no temporary left


def test_keep_last_prunes_oldest_and_later_steps_are_dropped(tmp_path):
    manager = CheckpointManager(tmp_path, keep_last=3)
    for step in range(1, 7):
        manager.write({"step": step}, time=step * 1e-6, step=step * 10)
    assert [p.name for p in manager.files()] == [
        "checkpoint_000000040.h5",
        "checkpoint_000000050.h5",
        "checkpoint_000000060.h5",
    ]
    # resumed from step 40 and checkpointing at 45: 50 and 60 belong to the abandoned run
    manager.write({"step": 45}, time=4.5e-6, step=45)
    assert [p.name for p in manager.files()] == [
        "checkpoint_000000040.h5",
        "checkpoint_000000045.h5",
    ]
    assert manager.latest_valid() == tmp_path / "checkpoint_000000045.h5"


def test_truncated_newest_falls_back_with_a_warning(tmp_path, caplog):
    manager = CheckpointManager(tmp_path, keep_last=3)
    state = {"gas": {"U": np.arange(20000.0)}}
    older = manager.write(state, 1e-6, 1)
    newest = manager.write(state, 2e-6, 2)
    size = newest.stat().st_size
    with open(newest, "r+b") as fh:
        fh.truncate(size // 2)
    with caplog.at_level(logging.WARNING, logger="aajet.io.checkpoint"):
        assert manager.latest_valid() == older
    warnings = [r for r in caplog.records if r.levelno == logging.WARNING]
    assert len(warnings) == 1 and newest.name in warnings[0].getMessage()
    assert "falling back" in warnings[0].getMessage()
    with pytest.raises(CheckpointError, match="unreadable or corrupt"):
        manager.read(newest)


def test_flipped_bit_fails_the_checksum(tmp_path, caplog):
    manager = CheckpointManager(tmp_path)
    values = np.arange(1000, dtype=np.float64)
    older = manager.write({"gas": {"U": values}}, 0.0, 0)
    newest = manager.write({"gas": {"U": values}}, 1.0, 1)
    raw = bytearray(newest.read_bytes())
    where = raw.find(values[500:502].tobytes())
    assert where > 0
    raw[where] ^= 0x01
    newest.write_bytes(bytes(raw))
    with pytest.raises(CheckpointError, match="checksum mismatch"):
        manager.validate(newest)
    with caplog.at_level(logging.WARNING):
        assert manager.latest_valid() == older


def test_file_without_complete_marker_or_required_keys_is_rejected(tmp_path):
    manager = CheckpointManager(tmp_path, required=("gas",))
    older = manager.write({"gas": {"U": np.zeros(3)}}, 0.0, 0)
    newest = manager.write({"gas": {"U": np.zeros(3)}}, 1.0, 1)
    with h5py.File(newest, "a") as f:
        del f.attrs["complete"]
    with pytest.raises(CheckpointError, match="incomplete"):
        manager.validate(newest)
    assert manager.latest_valid() == older
    lacking = manager.write({"dem": {}}, 2.0, 2)
    with pytest.raises(CheckpointError, match=r"lacks required state \['gas'\]"):
        manager.validate(lacking)
    assert manager.latest_valid() == older


def test_no_files_or_only_invalid_ones_give_none(tmp_path, caplog):
    manager = CheckpointManager(tmp_path)
    assert manager.latest_valid() is None
    (tmp_path / "checkpoint_000000001.h5").write_bytes(b"not hdf5")
    with caplog.at_level(logging.WARNING):
        assert manager.latest_valid() is None
    assert "no valid checkpoint" in caplog.text


def test_stale_temporaries_are_ignored_and_removed(tmp_path):
    manager = CheckpointManager(tmp_path)
    good = manager.write({"a": 1}, 0.0, 5)
    stale = tmp_path / ".checkpoint_000000006.h5.abc.tmp"
    stale.write_bytes(b"half")
    assert manager.latest_valid() == good
    CheckpointManager(tmp_path)
    assert not stale.exists() and good.exists()


def test_wrong_fingerprint_names_both_cases(tmp_path):
    manager = CheckpointManager(tmp_path)
    path = manager.write({"x": 1.0}, 0.0, 3, case_name="A", fingerprint="aaaa1111")
    header = manager.read_header(path)
    validate_compatible(header, "aaaa1111", FORMAT_VERSION, case_name="A")  # no error
    with pytest.raises(CheckpointError) as err:
        validate_compatible(header, "bbbb2222", FORMAT_VERSION, case_name="B")
    message = str(err.value)
    for part in (str(path), "case 'A'", "aaaa1111", "case 'B'", "bbbb2222", "different --out"):
        assert part in message


def test_wrong_format_version_names_both_versions(tmp_path):
    manager = CheckpointManager(tmp_path)
    path = manager.write({"x": 1.0}, 0.0, 3, case_name="A", fingerprint="f")
    with h5py.File(path, "a") as f:
        f.attrs["format_version"] = FORMAT_VERSION + 1
    header = manager.validate(path)  # structurally valid, just newer
    with pytest.raises(
        CheckpointError,
        match=rf"format version {FORMAT_VERSION} expected, "
        rf"file has {FORMAT_VERSION + 1}",
    ):
        validate_compatible(header, "f", FORMAT_VERSION)
    state = {"format_version": 2, "fingerprint": "f"}
    with pytest.raises(CheckpointError, match="format version 1 expected, file has 2"):
        validate_compatible(state, "f", 1)


def test_fingerprint_is_stable_and_sensitive():
    assert case_fingerprint("a", "b") == case_fingerprint("a", "b")
    assert case_fingerprint("a", "b") != case_fingerprint("ab")
    assert len(case_fingerprint("x")) == 16
