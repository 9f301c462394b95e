"""aajet: semi-resolved CFD-DEM simulator of micro-abrasive air jets (AAJ).

Implements and extends Zhu et al., "Semi-resolved CFD-DEM modeling of gas-particle two-phase
flow in the micro-abrasive air jet machining", Powder Technol. 381 (2021) 585-600.

Python interface (:mod:`aajet.api`, docs/user_guide.md "Python API")
--------------------------------------------------------------------
load_case : a bundled case, a case file or the default, validated.
with_settings : a copy of a case with some settings changed.
run_case : run a case as ``aajet run`` does; returns a :class:`RunResult`.
read_results : read a run folder back.
RunResult : a run folder, its ``summary.json`` and its statistics tables.

They are loaded on first use, so that ``import aajet.config`` (or the CLI) loads nothing else.
"""

from importlib.metadata import PackageNotFoundError, version
from typing import Any

try:
    __version__ = version("aajet")
except PackageNotFoundError:  # running from a source tree without installation
    __version__ = "0.0.0+unknown"

#: The names of :mod:`aajet.api` exported here.
API = ("RunResult", "load_case", "read_results", "run_case", "with_settings")

__all__ = ["__version__", *API]


def __getattr__(name: str) -> Any:
    """``aajet.run_case`` and the other API names, imported from :mod:`aajet.api` on first use."""
    if name in API:
        from aajet import api

        return getattr(api, name)
    raise AttributeError(f"module 'aajet' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted([*globals(), *API])
