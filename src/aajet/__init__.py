"""aajet: semi-resolved CFD-DEM simulator of micro-abrasive air jets (AAJ).

Implements and extends Zhu et al., "Semi-resolved CFD-DEM modeling of gas-particle two-phase
flow in the micro-abrasive air jet machining", Powder Technol. 381 (2021) 585-600.
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("aajet")
except PackageNotFoundError:  # running from a source tree without installation
    __version__ = "0.0.0+unknown"

__all__ = ["__version__"]
