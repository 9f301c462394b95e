"""``[output]``: results folder, snapshot and checkpoint schedules."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from aajet.config.dimensions import TIME
from aajet.config.schema import Section, flag, integer, quantity, text


@dataclass(frozen=True)
class OutputSection(Section):
    """What is written where (times in s)."""

    NAME: ClassVar[str] = "output"
    TITLE: ClassVar[str] = "Output: results folder, ParaView snapshots, checkpoints."

    directory: str = text(
        "", "results folder (relative to the working directory); empty: results/<case.name>"
    )
    every: float = quantity(
        10e-6,
        TIME,
        "us",
        "interval between particle snapshots and axial-statistics samples (ASSUMED)",
        gt=0.0,
        le=10.0,
    )
    fields_every: float = quantity(
        0.1e-3, TIME, "ms", "interval between gas-field snapshots (~5 MB each)", gt=0.0, le=10.0
    )
    write_fields: bool = flag(True, "write gas fields (fields/*.vtu)")
    write_particles: bool = flag(True, "write particles (particles/*.vtp)")
    checkpoint_every: float = quantity(
        0.1e-3, TIME, "ms", "interval between checkpoints; 0: none", ge=0.0, le=10.0
    )
    checkpoint_wall_every: float = quantity(
        0.0, TIME, "min", "wall-clock interval between checkpoints; 0: none", ge=0.0, le=1e6
    )
    keep_checkpoints: int = integer(3, "number of most recent checkpoints kept", ge=1, le=1000)
    gas_checkpoint_every: int = integer(
        500,
        "iterations of the steady gas solve between its checkpoints (resumed by --resume); 0: none",
        ge=0,
        le=10_000_000,
    )
