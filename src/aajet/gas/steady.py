"""Steady state by local time stepping, with a residual-based convergence test.

Every iteration is one step of the configured SSP-RK scheme with each cell's own stable time
step Δt_c (CFL = ``steady_cfl``), which leaves the steady solution unchanged and removes the
smallest cells' stiffness (e.g. Blazek 2015, §9.2). Convergence needs

* with inflow, the mass imbalance |ṁ_in − ṁ_out| / ṁ_in < ``mass_flow_tolerance``
  (ṁ_in through the patches with net inflow, ṁ_out the others), and one of
* ``residual``: the RMS density residual r = ‖R_ρ‖₂/√n of the current iterate has dropped
  below ``tolerance`` × its maximum over the run, or
* ``mass_flow``: the inflow ṁ_in has varied by less than ``mass_flow_change`` × ṁ_in over the
  last ``mass_flow_window`` iterations, (max − min)/ṁ_in < ``mass_flow_change``.

The second is the engineering test for the quantity the study is driven by: on the paper's
nozzle (default mesh, 0.60 MPa) the density residual levels off between 6·10⁻⁵ and 3·10⁻⁴ of its
maximum, never reaching 10⁻⁶, while ṁ_in settles to within ±1.5·10⁻⁴ of its final value after
about 7,000 iterations, where the default test (10⁻⁴ over 1,000 iterations) stops the solve.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from aajet.gas.reductions import patch_sums, rms_columns

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class SteadyProgress:
    """What :func:`solve_steady` reports to its callback.

    Attributes
    ----------
    iteration : int
    residual : float
        RMS density residual relative to its maximum so far [-].
    residuals : tuple of float
        RMS residual of every conserved variable, absolute (per unit volume and time).
    inflow, outflow : float
        ṁ_in and ṁ_out [kg/s].
    imbalance : float
        |ṁ_in − ṁ_out| / ṁ_in [-] (0 without inflow).
    """

    iteration: int
    residual: float
    residuals: tuple[float, ...]
    inflow: float
    outflow: float
    imbalance: float


@dataclass(frozen=True)
class SteadyResult:
    """Outcome of :func:`solve_steady`.

    Attributes
    ----------
    converged : bool
    iterations : int
        Iterations run in this call.
    residual, imbalance : float
        Final relative density residual and mass imbalance [-].
    wall_time_s : float
    history : (iterations, k ≥ 4) array of (iteration, relative residual, imbalance,
        ṁ_in [kg/s], …): the explicit solver stores these four, the implicit one adds the CFL
    criterion : str
        The test that declared convergence: ``"residual"``, ``"mass_flow"``, or ``""``.
    mass_flow_change : float
        (max − min)/ṁ_in of ṁ_in over the last window [-] (NaN before a full window).
    solver : str
        What produced the state: ``explicit``, ``implicit``, or ``implicit+explicit`` (the
        implicit solve did not converge and the explicit one continued from its best state).
    """

    converged: bool
    iterations: int
    residual: float
    imbalance: float
    wall_time_s: float
    history: np.ndarray = field(repr=False)
    criterion: str = ""
    mass_flow_change: float = float("nan")
    solver: str = "explicit"


def mass_flow_test(inflow_history: np.ndarray, window: int, inflow: float) -> float:
    """(max − min)/ṁ_in of the inflow over the last ``window`` iterations [-]; NaN before a
    full window or without inflow."""
    if inflow_history.shape[0] < window or inflow <= 0.0:
        return float("nan")
    recent = inflow_history[-window:]
    return float(recent.max() - recent.min()) / inflow


def solve_steady(
    model: object,
    max_iterations: int | None = None,
    tolerance: float | None = None,
    cfl: float | None = None,
    mass_flow_tolerance: float | None = None,
    callback: Callable[[SteadyProgress], None] | None = None,
    callback_every: int = 50,
    min_iterations: int = 10,
    freeze_limiter_below: float | None = None,
    mass_flow_window: int | None = None,
    mass_flow_change: float | None = None,
) -> SteadyResult:
    """Iterate ``model`` (a :class:`~aajet.gas.model.GasModel`) to a steady state by explicit
    local time stepping (``gas.steady_solver = "explicit"``).

    Parameters
    ----------
    max_iterations, tolerance, cfl, mass_flow_tolerance : optional
        Defaults: ``params.steady_max_iterations``, ``steady_tolerance``, ``steady_cfl``,
        ``steady_mass_flow_tolerance``.
    callback : callable, optional
        Called with a :class:`SteadyProgress` every ``callback_every`` iterations and at the end.
    min_iterations : int
        Iterations before convergence may be declared.
    freeze_limiter_below : float, optional
        Freeze the limiter values ψ once the relative residual is below this value (limiter
        "chatter" at shocks otherwise stalls convergence; Venkatakrishnan 1995, §4). Default
        ``params.steady_limiter_freeze``; 0 never freezes. Unfrozen on return.
    mass_flow_window, mass_flow_change : optional
        The ``mass_flow`` test (module docstring); defaults ``params.steady_mass_flow_window``
        [iterations] and ``params.steady_mass_flow_change`` [-]; a change of 0 disables it.

    Returns
    -------
    SteadyResult
    """
    p = model.params
    max_iterations = p.steady_max_iterations if max_iterations is None else int(max_iterations)
    tolerance = p.steady_tolerance if tolerance is None else float(tolerance)
    cfl = p.steady_cfl if cfl is None else float(cfl)
    mtol = p.steady_mass_flow_tolerance if mass_flow_tolerance is None else mass_flow_tolerance
    freeze = p.steady_limiter_freeze if freeze_limiter_below is None else freeze_limiter_below
    window = p.steady_mass_flow_window if mass_flow_window is None else int(mass_flow_window)
    mchange = p.steady_mass_flow_change if mass_flow_change is None else float(mass_flow_change)
    if window < 2:
        raise ValueError(f"mass_flow_window = {window}; allowed: at least 2 iterations")
    st = model.stencil
    norms = np.zeros(model.n_var)
    sums = np.zeros((len(model.mesh.patches), model.n_var))
    history = np.zeros((max_iterations, 4))
    r_max = 0.0
    rel = 1.0
    imbalance = 0.0
    converged = False
    criterion = ""
    change = float("nan")
    t0 = time.perf_counter()
    it = 0
    progress = None
    for it in range(1, max_iterations + 1):
        model._compute_local_dt(cfl)
        model._q0[:] = model.q
        for s, (a0, a1, b) in enumerate(model._stages):
            model._stage(a0, a1, b)
            if s == 0:
                # residual and boundary fluxes of the iterate q^n
                rms_columns(model._rhs, norms)
                patch_sums(model._flux, st.n_internal, model.bface_patch, sums)
        model.iteration += 1
        r_max = max(r_max, norms[0])
        rel = norms[0] / r_max if r_max > 0.0 else 0.0
        m = sums[:, 0]
        inflow = -float(m[m < 0.0].sum())
        outflow = float(m[m > 0.0].sum())
        imbalance = abs(inflow - outflow) / inflow if inflow > 0.0 else 0.0
        history[it - 1] = (model.iteration, rel, imbalance, inflow)
        if not model.freeze_limiter and rel < freeze:
            model.freeze_limiter = True
            logger.info("limiter frozen at iteration %d (residual %.3g)", it, rel)
        if not np.isfinite(norms[0]):
            logger.error("steady solve diverged at iteration %d", it)
            break
        change = mass_flow_test(history[:it, 3], window, inflow)
        if it >= min_iterations and imbalance < mtol:
            if rel < tolerance:
                criterion = "residual"
            elif mchange > 0.0 and change < mchange:
                criterion = "mass_flow"
        converged = bool(criterion)
        if callback is not None and (it % callback_every == 0 or converged):
            progress = SteadyProgress(
                model.iteration, rel, tuple(float(x) for x in norms), inflow, outflow, imbalance
            )
            callback(progress)
        if converged:
            break
    wall = time.perf_counter() - t0
    model.freeze_limiter = False
    logger.info(
        "steady solve: %s after %d iterations (residual %.3g, imbalance %.3g, mass-flow "
        "change %.3g over %d iterations) in %.1f s",
        f"converged ({criterion})" if converged else "not converged", it, rel, imbalance,
        change, window, wall,
    )  # fmt: skip
    model.evaluate_residual()
    return SteadyResult(converged, it, rel, imbalance, wall, history[:it].copy(), criterion, change)
