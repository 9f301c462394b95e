"""The AAJ study: one case end to end (mesh → steady gas → coupled run → statistics → report).

Sits at the top of the library (with ``sweep``), above simulation, io, post and theory.
"""

from aajet.study.gas_stage import gas_cache_key, gas_ready, solve_gas, steady_gas
from aajet.study.pipeline import run_case
from aajet.study.sweep_case import run_sweep_case

__all__ = [
    "gas_cache_key",
    "gas_ready",
    "run_case",
    "run_sweep_case",
    "solve_gas",
    "steady_gas",
]
