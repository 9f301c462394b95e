"""A rough estimate of the wall time of a run, from its mesh size and settings (``aajet check``).

The costs are the measurements of docs/performance.md (2-core development machine, 2 Numba
threads, other jobs sharing it):

* steady gas, explicit solver: about :data:`GAS_ITERATION_S_PER_CELL` per cell and
  local-time-stepping iteration; the bundled cases converge after 70–90 % of
  ``gas.steady_max_iterations`` (quickstart 5,701 of 8,000, zhu2021_baseline 6,981 of 8,000),
  taken here as :data:`EXPECTED_ITERATION_SHARE`; implicit solver: about
  :data:`IMPLICIT_ITERATIONS` iterations of :data:`IMPLICIT_ITERATION_S_PER_CELL` per cell;
* coupled run with the quasi-steady gas: one coupling step (``coupling_interval`` DEM steps)
  costs :data:`STEP_OVERHEAD_S` plus :data:`STEP_S_PER_CELL` per cell, and every
  ``gas_update_interval`` the gas relaxation about :data:`UPDATE_ITERATIONS` implicit
  iterations of :data:`UPDATE_ITERATION_S_PER_CELL` per cell (one matrix assembly each update);
* coupled run with a time-accurate gas: coupling steps of a whole number of DEM steps no longer
  than the gas CFL step, ≈ 12.6 ns for the paper's 25 µm cells at CFL 0.8 (scaled with the
  smallest cell size and the CFL number), so one gas step per 10 ns DEM step on the paper mesh,
  at :data:`GAS_STEP_S_PER_CELL` per cell (≈ 1 M cell-steps/s), plus the DEM and coupling work;
* compilation of the kernels in a fresh install (:mod:`aajet.study.kernels`), and a few seconds
  of statistics and figures.

It is an order of magnitude for planning (± 50 % on a similar machine), not a measurement.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from aajet.config import Case
from aajet.study.kernels import COMPILE_TIME_ESTIMATE_S

#: Steady gas: wall time per cell and iteration [s] (≈ 1.0 µs idle, 2.0–2.5 µs shared).
GAS_ITERATION_S_PER_CELL = 1.5e-6
#: Share of ``gas.steady_max_iterations`` a bundled case needs to converge.
EXPECTED_ITERATION_SHARE = 0.8
#: Implicit steady solver: iterations to converge and wall time per cell and iteration [s]
#: (2026-12-22, shared machine: quickstart 250 iterations in 25 s, zhu2021_baseline 262 in
#: 349 s).
IMPLICIT_ITERATIONS = 260
IMPLICIT_ITERATION_S_PER_CELL = 2.2e-5
#: Quasi-steady coupling step without the gas: fixed cost [s] and cost per cell [s]
#: (zhu2021_baseline 2026-12-22: 15,000 steps and 750 gas updates in 1,316 s, about half of
#: it the gas updates).
STEP_OVERHEAD_S = 8e-3
STEP_S_PER_CELL = 6.3e-7
#: Implicit iterations per gas update of the quasi-steady gas (the limit, 3, in nearly all
#: updates of the paper case) and their cost per cell, a matrix assembly included [s].
UPDATE_ITERATIONS = 3.0
UPDATE_ITERATION_S_PER_CELL = 5.2e-6
#: Time-accurate gas: cost of one explicit gas step per cell [s].
GAS_STEP_S_PER_CELL = 1.0e-6
#: CFL step of the paper mesh (25 µm cells, CFL 0.8) [s] and its reference cell size [m].
PAPER_CFL_STEP_S = 12.6e-9
PAPER_CELL_SIZE_M = 25e-6
#: Statistics, figures and report [s].
RESULTS_S = 10.0


@dataclass(frozen=True)
class RunTimeEstimate:
    """Estimated wall time of a run, by stage [s].

    Attributes
    ----------
    cells : int
        Mesh cells.
    gas_s : float
        Steady gas solve (0 when the steady state is cached).
    coupling_steps : int
        Coupling steps of the coupled run.
    coupled_s : float
        Coupled run.
    compile_s : float
        Numba compilation (0 when the kernels are cached).
    results_s : float
        Statistics, figures and report.
    """

    cells: int
    gas_s: float
    coupling_steps: int
    coupled_s: float
    compile_s: float
    results_s: float = RESULTS_S

    @property
    def total_s(self) -> float:
        """The whole run [s]."""
        return self.gas_s + self.coupled_s + self.compile_s + self.results_s


def estimate_run_time(
    case: Case, cells: int, gas_cached: bool = False, kernels_cached: bool = True
) -> RunTimeEstimate:
    """The estimated wall time of ``aajet run`` for ``case`` on a mesh of ``cells`` cells.

    Parameters
    ----------
    case : Case
    cells : int
        Number of mesh cells.
    gas_cached : bool
        The steady gas state is in the cache (no gas solve).
    kernels_cached : bool
        The Numba kernels are compiled already.
    """
    gas_s = 0.0
    if not gas_cached and case.gas.steady_solver == "implicit":
        iterations = min(IMPLICIT_ITERATIONS, case.gas.implicit_max_iterations)
        gas_s = iterations * cells * IMPLICIT_ITERATION_S_PER_CELL
    elif not gas_cached:
        iterations = EXPECTED_ITERATION_SHARE * case.gas.steady_max_iterations
        gas_s = iterations * cells * GAS_ITERATION_S_PER_CELL
    c = case.coupling
    dt_dem = float(case.particles.time_step)
    end = float(case.run.end_time)
    if c.gas_stepping == "quasi_steady":
        steps = int(round(end / (c.coupling_interval * dt_dem)))
        updates = end / float(c.gas_update_interval)
        coupled_s = steps * (STEP_OVERHEAD_S + STEP_S_PER_CELL * cells) + (
            updates * UPDATE_ITERATIONS * UPDATE_ITERATION_S_PER_CELL * cells
        )
    else:
        h = min(float(x) for x in case.mesh.cell_size)
        dt_cfl = PAPER_CFL_STEP_S * (h / PAPER_CELL_SIZE_M) * (0.8 / float(case.gas.cfl))
        # a coupling step is a whole number of DEM steps, at most the CFL step (at least one
        # DEM step, with several gas steps in it when the CFL step is shorter)
        n_sub = max(1, math.floor(dt_cfl / dt_dem * (1.0 + 1e-9)))
        steps = int(round(end / (n_sub * dt_dem)))
        gas_steps = steps * max(1, math.ceil(n_sub * dt_dem / dt_cfl * (1.0 - 1e-9)))
        coupled_s = gas_steps * GAS_STEP_S_PER_CELL * cells + steps * STEP_OVERHEAD_S
    compile_s = 0.0 if kernels_cached else float(COMPILE_TIME_ESTIMATE_S)
    return RunTimeEstimate(int(cells), gas_s, steps, coupled_s, compile_s)


def estimate_text(estimate: RunTimeEstimate) -> str:
    """``'about 3 min 50 s (steady gas 46 s, coupled run 2 min 08 s for 8,000 steps, ...)'``."""
    from aajet.study.progress import format_duration

    parts = [f"steady gas {format_duration(estimate.gas_s)}" if estimate.gas_s else
             "steady gas cached",
             f"coupled run {format_duration(estimate.coupled_s)} for "
             f"{estimate.coupling_steps:,} steps"]  # fmt: skip
    if estimate.compile_s:
        parts.append(f"compiling kernels {format_duration(estimate.compile_s)}, first run only")
    return (f"about {format_duration(estimate.total_s)} on 2 cores ("
            + ", ".join(parts) + "; ± 50 %, from the costs in docs/performance.md)")
