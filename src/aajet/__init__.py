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
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("aajet")
except PackageNotFoundError:  # running from a source tree without installation
    __version__ = "0.0.0+unknown"

from aajet.api import RunResult, load_case, read_results, run_case, with_settings  # noqa: E402

__all__ = ["RunResult", "__version__", "load_case", "read_results", "run_case", "with_settings"]
