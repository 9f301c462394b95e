"""The tiny ``aajet run`` of the study tests: its settings, a runner, and the result type."""

from __future__ import annotations

import contextlib
import io
from dataclasses import dataclass
from pathlib import Path

from aajet.cli import main

#: The settings of the tiny run: coarse mesh, 4 µs of flow, 60 gas iterations.
TINY = [
    "--set", 'mesh.cell_size=["70 um","70 um","110 um"]',
    "--set", 'run.end_time="4 us"',
    "--set", 'run.statistics_start="1 us"',
    "--set", 'output.every="1 us"',
    "--set", 'output.fields_every="2 us"',
    "--set", 'particles.mass_flow_rate="0.5 g/s"',
    "--max-iterations", "60",
]  # fmt: skip


@dataclass(frozen=True)
class TinyRun:
    """A finished tiny run: its folder, what it printed, its summary and its exit code."""

    out: Path
    gas_cache: Path
    stdout: str
    summary: dict
    code: int


def run_cli(args: list[str]) -> tuple[int, str]:
    """``aajet ARGS`` in this process; (exit code, stdout)."""
    buffer = io.StringIO()
    with contextlib.redirect_stdout(buffer):
        code = main(args)
    return code, buffer.getvalue()
