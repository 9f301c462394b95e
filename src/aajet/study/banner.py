"""What a run says before it starts working: case, output folder, mesh, gas cache, compilation.

:func:`run_banner` is computed before anything is built, so the run driver can report it at
once (the CLI prints it, the run log records it); the mesh size follows as soon as the mesh is
built (:func:`mesh_line`), and the gas stage's outcome when it ends (:func:`gas_line`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from aajet import __version__
from aajet.config import Case
from aajet.io.run_folder import GAS_CHECKPOINT_FOLDER
from aajet.study.kernels import COMPILE_TIME_ESTIMATE_S, kernels_compiled
from aajet.study.progress import convergence_text


@dataclass(frozen=True)
class RunBanner:
    """The facts of a run known before it starts.

    Attributes
    ----------
    case, description : str
        ``case.name`` and ``case.description``.
    out : Path
        The run folder.
    gas_cache : Path or None
        The folder of the cached steady gas state of this case (None: no cache).
    gas_cache_hit : bool or None
        Whether that state is cached; None when the gas comes from a checkpoint.
    gas_source : str
        Where the gas comes from, in words.
    kernels_compiled : bool or None
        Whether Numba finds its compiled kernels (None: unknown).
    """

    case: str
    description: str
    out: Path
    gas_cache: Path | None
    gas_cache_hit: bool | None
    gas_source: str
    kernels_compiled: bool | None

    @property
    def compiles(self) -> bool:
        """The kernels will be compiled during this run."""
        return self.kernels_compiled is False

    def lines(self) -> list[str]:
        """The banner as lines of text."""
        out = [f"aajet {__version__}: case {self.case}"
               + (f" ({self.description})" if self.description else ""),
               f"  output folder: {self.out}",
               f"  gas: {self.gas_source}"]  # fmt: skip
        if self.compiles:
            out.append(f"  compiling kernels (first run only, about {COMPILE_TIME_ESTIMATE_S} s)")
        return out


def run_banner(
    case: Case,
    out: Path,
    gas_cache: Path | None,
    resumed_from: float | None = None,
    from_run: Any = None,
    gas_resumed: bool = False,
    max_iterations: int | None = None,
) -> RunBanner:
    """The banner of a run of ``case`` into ``out``.

    Parameters
    ----------
    case : Case
    out : Path
        The run folder.
    gas_cache : Path or None
        The gas cache folder of the run.
    resumed_from : float, optional
        Simulated time of the checkpoint a resumed run continues from [s].
    from_run : InitialState, optional
        The state of another run this one starts from (:mod:`aajet.study.from_run`).
    gas_resumed : bool
        A resume of a run stopped in its steady gas solve: the solve continues from its own
        checkpoints (:mod:`aajet.study.steady_checkpoints`) unless the cache now holds it.
    max_iterations : int, optional
        The iteration limit of the steady gas solve given by the caller (``--max-iterations``);
        by default the case's.
    """
    from aajet.study.gas_stage import gas_cache_key, gas_ready

    folder = Path(gas_cache) / gas_cache_key(case) if gas_cache is not None else None
    hit: bool | None = None
    if resumed_from is not None:
        source = f"from the checkpoint at t = {resumed_from * 1e3:.4g} ms (resumed run)"
    elif from_run is not None:
        source = (f"from the final state of {from_run.run_dir} ({from_run.source_case} at "
                  f"t = {from_run.time * 1e3:.4g} ms), with its particles")  # fmt: skip
    else:
        hit = bool(gas_cache is not None and gas_ready(case, Path(gas_cache)))
        top = case.gas.steady_iteration_limit if max_iterations is None else int(max_iterations)
        given = "" if max_iterations is None else " (--max-iterations)"
        limit = f"at most {top:,} {case.gas.steady_solver} iterations{given}"
        if hit:
            source = f"steady state from the cache ({folder}; cache hit)"
        elif gas_resumed:
            source = (f"steady state solve resumed from its checkpoints in "
                      f"{Path(out) / GAS_CHECKPOINT_FOLDER}, {limit} in all"
                      + (f", then cached in {folder}" if folder is not None else ""))  # fmt: skip
        elif folder is not None:
            source = (f"steady state not cached (cache miss): solved first, {limit}, then "
                      f"cached in {folder}")  # fmt: skip
        else:
            source = f"steady state solved first, {limit} (no cache)"
    return RunBanner(case.case.name, case.case.description, Path(out), folder, hit, source,
                     kernels_compiled())  # fmt: skip


def mesh_line(mesh: Any) -> str:
    """``'  mesh: 4,820 cells, 15,756 faces (cylindrical_nozzle)'``."""
    return f"  mesh: {mesh.n_cells:,} cells, {mesh.n_faces:,} faces ({mesh.name})"


def gas_line(info: Mapping[str, Any]) -> str:
    """How the steady gas stage ended: criterion met and iterations, or not converged."""
    if info.get("from_cache"):
        return (f"  gas steady state reused from the cache ({int(info['iterations']):,} "
                f"iterations when it was solved); air mass flow "
                f"{info['air_mass_flow_rate'] * 1e3:.4f} g/s")  # fmt: skip
    wall = info.get("wall_time_s")
    text = convergence_text(info, wall if isinstance(wall, int | float) else None)
    return f"  gas steady state {text}; air mass flow {info['air_mass_flow_rate'] * 1e3:.4f} g/s"
