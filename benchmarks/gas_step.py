"""Benchmark: cell-steps per second of the time-accurate default gas scheme.

Default case (0.28 mm × 7 mm nozzle + free jet, default 25×25×40 µm mesh, AUSM+-up, linear
least-squares reconstruction with the Venkatakrishnan limiter, k–ε with wall functions,
SSP-RK3, acoustic CFL time step) on 1 thread and on 2 threads, the share of time per kernel,
and optionally (``--steady``) the wall time to reach the steady state of the default case.

A cell-step is one cell advanced by one full time step (all Runge–Kutta stages). Rates are the
median of 5 runs (the machines are shared and noisy), with the best run beside it; kernel
times are medians of repeated calls.

    python benchmarks/gas_step.py [--steps 30] [--cell-size 25e-6] [--steady] [--json]

With ``--json`` the last output line is a JSON object with (at least)
``cell_steps_per_second_1_thread`` and ``cell_steps_per_second_2_threads``.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import time

os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

import numba  # noqa: E402

from aajet.gas import GasModel, GasParams  # noqa: E402
from aajet.gas.boundary import apply_boundary_conditions  # noqa: E402
from aajet.gas.face_fluxes import face_fluxes  # noqa: E402
from aajet.gas.gradients import cell_gradients  # noqa: E402
from aajet.gas.initial import nozzle_initial_guess  # noqa: E402
from aajet.gas.reductions import column_ranges  # noqa: E402
from aajet.gas.turbulence import k_epsilon  # noqa: E402
from aajet.gas.turbulence.wall_functions import wall_function_update  # noqa: E402
from aajet.gas.update import stage_update  # noqa: E402
from aajet.mesh.nozzle import NozzleMeshSpec, nozzle_mesh  # noqa: E402


def build(cell_size: float | None) -> tuple[GasModel, NozzleMeshSpec]:
    spec = (
        NozzleMeshSpec()
        if cell_size is None
        else NozzleMeshSpec(cell_size=(cell_size, cell_size, 1.6 * cell_size))
    )
    model = GasModel(nozzle_mesh(spec), GasParams())
    nozzle_initial_guess(model, spec.nozzle_length)
    return model, spec


def kernel_calls(m: GasModel) -> dict[str, object]:
    """The kernels of one right-hand side evaluation as zero-argument callables."""
    st, p = m.stencil, m.params
    w = m._w
    return {
        "boundary_states": lambda: apply_boundary_conditions(
            w, m.bc_id, m.bc_data, st.bface_cell, st.normal, st.n_internal, p.gamma,
            p.gas_constant, m._ghost, m._w_face),
        "cell_gradients": lambda: (
            column_ranges(w, m._range2),
            cell_gradients(
                w, m._w_face, st.cf_offsets, st.cf_other, st.lsq_weights, st.r_cf,
                m._eps2_scale, m._range2, True, True, p.realisability, True, p.gas_constant,
                m._grad, m._w_min, m._w_max, m._psi, m._mu_t, m._grad_t,
            ),
        ),
        "wall_functions": lambda: wall_function_update(
            w, m._mu, m._wall_cells, m._wall_offsets, m._wall_bfaces, m._wall_y, st.normal,
            st.n_internal, m._mu_t_wall, m._y_plus_wall, m._production_wall),
        "face_fluxes": lambda: face_fluxes(
            w, m._grad, m._psi, m._mu, m._mu_t, m._ghost, m._w_face, m.bc_id, m._mu_t_wall,
            m._void, st.owner, st.neighbour, st.normal, st.area, st.r_owner,
            st.r_neighbour, st.inv_dn, st.t_vec, m._grad_t, m._flux_id, m._second_order, p.viscous,
            p.gamma, p.gas_constant, p.cp, p.prandtl, p.turbulent_prandtl, k_epsilon.SIGMA_K,
            k_epsilon.SIGMA_EPS, p.ausm_mach_cutoff, m._flux),
        "stage_update": lambda: (m._q0.__setitem__(slice(None), m.q), stage_update(
            m.q, m._q0, m._flux, st.cf_offsets, st.cf_faces, st.cf_sign, st.volume, m._dt,
            1.0, 0.0, 0.0, w, m._grad, m._mu_t, m._void, m._void_gradient,
            m._void_rate, m.momentum_source, m.energy_source, m._model_a, m._void_active,
            m._production_wall, m._wall_eps_coef, p.k_floor, p.epsilon_floor, m._rhs,
            m._thermo, m._temperature, m._mu, m._n_floored)),
        "time_step": lambda: m._compute_local_dt(p.cfl),
    }  # fmt: skip


def time_kernels(m: GasModel, repeat: int) -> dict[str, float]:
    """Median time of ``repeat`` calls of every kernel [s]."""
    calls = kernel_calls(m)
    m._dt.fill(0.0)
    out = {}
    for name, fn in calls.items():
        fn()
        times = []
        for _ in range(repeat):
            t0 = time.perf_counter()
            fn()
            times.append(time.perf_counter() - t0)
        out[name] = statistics.median(times)
    return out


def cell_steps_per_second(m: GasModel, steps: int, repeats: int = 5) -> tuple[float, float]:
    """(median, best) cell-steps per second over ``repeats`` runs of ``steps`` steps."""
    m.step()  # compile / warm up
    rates = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(steps):
            m.step()
        rates.append(m.stencil.n_cells * steps / (time.perf_counter() - t0))
    return statistics.median(rates), max(rates)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--steps", type=int, default=30, help="timed steps per thread count")
    ap.add_argument("--cell-size", type=float, default=None, help="transverse cell size [m]")
    ap.add_argument("--steady", action="store_true", help="also time the steady solve")
    ap.add_argument("--steady-iterations", type=int, default=None)
    ap.add_argument("--json", action="store_true", help="print a JSON summary as last line")
    args = ap.parse_args()
    model, spec = build(args.cell_size)
    n = model.stencil.n_cells
    result: dict[str, object] = {
        "cells": n, "machine": platform.processor() or platform.machine(),
        "cpu_count": os.cpu_count(), "numba_threading_layer": None,
        "date": time.strftime("%Y-%m-%d %H:%M"),
    }  # fmt: skip
    print(f"default mesh: {n} cells; {model.params.flux}, {model.params.turbulence}, "
          f"{model.params.time_integration}")  # fmt: skip
    for threads in (1, 2):
        numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))
        rate, best = cell_steps_per_second(model, args.steps)
        kernels = time_kernels(model, max(5, args.steps // 3))
        total = sum(kernels.values())
        key = f"cell_steps_per_second_{threads}_thread{'s' if threads > 1 else ''}"
        result[key] = rate
        result[key + "_best"] = best
        result[f"kernel_share_{threads}"] = {k: v / total for k, v in kernels.items()}
        print(f"{threads} thread(s): {rate:,.0f} cell-steps/s, median of 5 runs of {args.steps} "
              f"steps (best {best:,.0f}); kernel times, medians:")  # fmt: skip
        for k, v in sorted(kernels.items(), key=lambda kv: -kv[1]):
            print(f"   {k:16s} {v * 1e3:8.3f} ms/call  {100 * v / total:5.1f} %")
    result["numba_threading_layer"] = numba.threading_layer()
    if args.steady:
        numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
        nozzle_initial_guess(model, spec.nozzle_length)
        res = model.solve_steady(max_iterations=args.steady_iterations)
        result.update(
            steady_wall_time_s=res.wall_time_s, steady_iterations=res.iterations,
            steady_converged=res.converged, steady_criterion=res.criterion,
            air_mass_flow_rate=-model.mass_flow_rates()["inlet"],
        )  # fmt: skip
        print(f"steady: converged={res.converged} after {res.iterations} iterations in "
              f"{res.wall_time_s:.1f} s")  # fmt: skip
    if args.json:
        print(json.dumps(result))


if __name__ == "__main__":
    main()
