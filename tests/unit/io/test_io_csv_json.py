"""CSV and JSON files: exact round trips, NaN handling, NumPy values, strict JSON."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from aajet.io import read_csv, read_json, to_json_value, write_csv, write_json


def test_csv_round_trip_is_exact(tmp_path):
    rng = np.random.default_rng(7)
    r = np.concatenate([rng.normal(0, 1e-4, 20), [0.0, -0.0, 5e-324, 1.7976931348623157e308]])
    n = r.size
    columns = {
        "r_m": r,
        "u_p_m_per_s": np.where(np.arange(n) % 5 == 0, np.nan, rng.normal(300, 50, n)),
        "flux_kg_per_m2_s": np.full(n, np.inf),
        "count": rng.integers(-(2**62), 2**62, n),
        "f32": rng.random(n).astype(np.float32),
        "inside": np.arange(n) % 2 == 0,
        "region": np.array([f"core, {i}" if i % 3 else 'wall "x"' for i in range(n)]),
    }
    path = write_csv(tmp_path / "stats" / "axial.csv", columns, header_comment="axial\nprofile")
    lines = path.read_text().splitlines()
    assert lines[:3] == ["# axial", "# profile", ",".join(columns)]
    back = read_csv(path)
    assert list(back) == list(columns)
    assert back["r_m"].tobytes() == r.tobytes()  # bitwise, including -0.0 and subnormals
    np.testing.assert_array_equal(back["u_p_m_per_s"], columns["u_p_m_per_s"])  # NaN == NaN
    assert np.isposinf(back["flux_kg_per_m2_s"]).all()
    assert back["count"].dtype == np.int64 and (back["count"] == columns["count"]).all()
    assert (back["f32"] == columns["f32"].astype(np.float64)).all()
    assert back["inside"].tolist() == columns["inside"].astype(int).tolist()
    assert back["region"].tolist() == columns["region"].tolist()


def test_csv_empty_table_and_errors(tmp_path):
    path = write_csv(tmp_path / "empty.csv", {"x_m": np.zeros(0), "n": np.zeros(0, int)})
    back = read_csv(path)
    assert list(back) == ["x_m", "n"] and all(v.size == 0 for v in back.values())
    with pytest.raises(ValueError, match="differ in length"):
        write_csv(tmp_path / "bad.csv", {"a": np.zeros(2), "b": np.zeros(3)})
    with pytest.raises(ValueError, match="1-D"):
        write_csv(tmp_path / "bad.csv", {"a": np.zeros((2, 2))})
    with pytest.raises(TypeError, match="unsupported dtype"):
        write_csv(tmp_path / "bad.csv", {"a": np.zeros(2, complex)})
    assert not (tmp_path / "bad.csv").exists()


def test_json_numpy_values_and_nan_as_null(tmp_path):
    obj = {
        "eta": np.float64(0.123456789012345678),
        "n": np.int32(7),
        "flag": np.bool_(True),
        "profile": np.array([[1.0, np.nan], [np.inf, -2.5e-7]]),
        "nan": float("nan"),
        "ids": (np.uint64(2**63), 3),
        3: "integer key",
        "nested": {"empty": np.zeros(0), "none": None, "f32": np.float32(0.1)},
    }
    path = write_json(tmp_path / "summary.json", obj, sort_keys=True)
    text = path.read_text()
    assert "NaN" not in text and "Infinity" not in text
    strict = json.loads(text, parse_constant=lambda c: pytest.fail(f"constant {c}"))
    assert strict == read_json(path)
    assert list(strict) == sorted(strict)
    assert strict["eta"] == 0.123456789012345678  # full precision
    assert strict["n"] == 7 and strict["flag"] is True
    assert strict["profile"] == [[1.0, None], [None, -2.5e-7]]
    assert strict["nan"] is None
    assert strict["ids"] == [2**63, 3]
    assert strict["3"] == "integer key"
    assert strict["nested"] == {"empty": [], "none": None, "f32": float(np.float32(0.1))}


def test_json_rejects_values_without_a_json_form(tmp_path):
    with pytest.raises(TypeError, match=r"\$\.a\[1\]"):
        write_json(tmp_path / "x.json", {"a": [1, 2j]})
    with pytest.raises(TypeError, match="key"):
        to_json_value({(1, 2): 3})
    assert not (tmp_path / "x.json").exists()
    (tmp_path / "nan.json").write_text('{"a": NaN}')
    with pytest.raises(ValueError, match="NaN"):
        read_json(tmp_path / "nan.json")
    assert math.isnan(json.loads('{"a": NaN}')["a"])  # what the strict reader refuses
