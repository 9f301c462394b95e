"""Whether the Numba kernels still have to be compiled, and compiling the gas kernels up front.

aajet's hot loops are Numba functions compiled on first use and cached on disk next to their
source (``cache=True``, Numba documentation, "Cache"); the first run of a fresh install
compiles them, about :data:`COMPILE_TIME_ESTIMATE_S` seconds on a 2-core machine, and later runs
load them in a second or two. :func:`kernels_compiled` tells the two apart before any work
starts (for the run banner); :func:`compile_gas_kernels` compiles the gas kernels on a
throw-away model before the steady gas solve starts, so that the gas progress bar measures
iterations, not compilation.
"""

from __future__ import annotations

import importlib
import logging
import pkgutil
import time
from typing import Any

logger = logging.getLogger(__name__)

#: Compilation time of the kernels of a quickstart run in a fresh install [s]: measured
#: 2026-12-16 on the 2-core development machine of docs/performance.md (mesh ≈ 8 s, gas
#: ≈ 25 s, coupled run ≈ 35 s, while another simulation shared the machine).
COMPILE_TIME_ESTIMATE_S = 70

#: The packages whose Numba kernels a run compiles.
KERNEL_PACKAGES = ("aajet.mesh", "aajet.gas", "aajet.dem", "aajet.coupling")

#: Below this share of cached kernels the cache counts as cold (a complete quickstart run
#: caches about 70 % of the non-inlined kernels; the others belong to models it does not use).
CACHED_SHARE = 0.5


def _dispatchers() -> list[Any]:
    """Every Numba dispatcher with an on-disk cache defined in :data:`KERNEL_PACKAGES`."""
    from numba.core.dispatcher import Dispatcher

    found = []
    for package in KERNEL_PACKAGES:
        module = importlib.import_module(package)
        for info in pkgutil.walk_packages(module.__path__, package + "."):
            sub = importlib.import_module(info.name)
            for obj in vars(sub).values():
                if (isinstance(obj, Dispatcher) and obj.__module__ == info.name
                        and obj.targetoptions.get("inline", "never") == "never"
                        and hasattr(obj._cache, "_cache_file")):  # fmt: skip
                    found.append(obj)
    return found


def cached_kernel_share() -> float | None:
    """Share of aajet's (non-inlined) Numba kernels with a valid on-disk cache, None if unknown.

    Reads Numba's cache index of each kernel (valid only for the unchanged source file); None
    when that private interface is not available in this Numba version.
    """
    try:
        kernels = _dispatchers()
        if not kernels:
            return None
        valid = sum(1 for k in kernels if k._cache._cache_file._load_index())
    except (AttributeError, ImportError, OSError) as error:  # pragma: no cover - other Numba
        logger.debug("Numba cache state unknown: %s", error)
        return None
    return valid / len(kernels)


def kernels_compiled() -> bool | None:
    """True if the kernels are cached (a run loads them), False if they will be compiled."""
    share = cached_kernel_share()
    return None if share is None else share >= CACHED_SHARE


def compile_gas_kernels(case: Any, mesh: Any) -> float:
    """Compile the gas kernels of ``case`` by two steady iterations of a throw-away model.

    Numba compiles per argument types, not sizes, so the kernels compiled here are those the
    steady solve and the coupled run use. Returns the wall time taken [s].
    """
    from aajet.gas import GasModel, GasParams
    from aajet.gas.initial import nozzle_initial_guess

    t0 = time.perf_counter()
    model = GasModel(mesh, GasParams.from_config(case))
    nozzle_initial_guess(model, float(case.mesh.nozzle_length))
    model.solve_steady(max_iterations=2, callback=None)
    elapsed = time.perf_counter() - t0
    logger.info("gas kernels compiled in %.1f s", elapsed)
    return elapsed
