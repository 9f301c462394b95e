"""One-dimensional theory: Fanno nozzle flow (and, later, the Li-type particle-velocity model)."""

from aajet.theory.fanno import FannoResult, fanno_nozzle

__all__ = ["FannoResult", "fanno_nozzle"]
