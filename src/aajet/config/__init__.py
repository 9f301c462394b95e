"""Configuration layer: case files (TOML) to frozen, validated dataclasses (SI units).

The top layer of ``aajet``: it imports nothing from the others. Units are
parsed here only.

Public API
----------
load_case : read the defaults, a case file or a bundled case, plus ``--set`` overrides.
Case : the validated case (sections ``case``, ``mesh``, ``gas``, ``particles``, ``coupling``,
    ``run``, ``output``).
ConfigError : every invalid-input problem, with ``key``, ``value``, ``allowed`` and ``errors``.
parse_quantity : ``"0.6 MPa"`` -> 600000.0.
case_to_toml : the fully resolved case as TOML text (round-trips through :func:`load_case`).
"""

from aajet.config.case import Case
from aajet.config.dump import case_to_toml
from aajet.config.errors import ConfigError
from aajet.config.loader import bundled_case_names, load_case, parse_override
from aajet.config.sections import (
    CaseSection,
    CouplingSection,
    GasSection,
    MeshSection,
    OutputSection,
    ParticlesSection,
    RunSection,
)
from aajet.config.units import UnitError, format_quantity, parse_quantity

__all__ = [
    "Case",
    "CaseSection",
    "ConfigError",
    "CouplingSection",
    "GasSection",
    "MeshSection",
    "OutputSection",
    "ParticlesSection",
    "RunSection",
    "UnitError",
    "bundled_case_names",
    "case_to_toml",
    "format_quantity",
    "load_case",
    "parse_override",
    "parse_quantity",
]
