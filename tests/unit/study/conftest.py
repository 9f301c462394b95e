"""A tiny ``aajet run`` shared by the tests of what a run reports while it goes (banner, monitor,
sessions, particle ids, ``--from``): run once per test session, into its own folder and gas
cache."""

from __future__ import annotations

import json

import pytest
from tiny_run import TINY, TinyRun, run_cli


@pytest.fixture(scope="session")
def tiny_run(tmp_path_factory) -> TinyRun:
    """``aajet run --no-progress`` of the tiny setting into a fresh folder and gas cache."""
    root = tmp_path_factory.mktemp("tiny_run")
    out, cache = root / "run", root / "gas_cache"
    code, stdout = run_cli(["run", "--out", str(out), "--gas-cache", str(cache),
                            "--no-progress", *TINY])  # fmt: skip
    summary = json.loads((out / "statistics" / "summary.json").read_text())
    return TinyRun(out, cache, stdout, summary, code)
