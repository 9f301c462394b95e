"""Benchmark: the steady gas of a case by the implicit and by the explicit solver, one invocation.

Both solvers start from the same initial guess (:func:`aajet.gas.initial.nozzle_initial_guess`)
on the same mesh, threads and machine, one after the other; each stops on its own
convergence tests (the case's ``gas.steady_tolerance``, the mass-flow plateau) or its iteration
limit (``gas.implicit_max_iterations``, ``gas.steady_max_iterations``). The implicit solve is
timed after a warm-up call that compiles its kernels; the explicit solver's kernels are those
of the time-accurate gas, compiled by the same warm-up. The speedup is the ratio of the two wall
times of this invocation.

    python benchmarks/gas_steady.py [CASE] [--set KEY=VALUE ...] [--json]

CASE defaults to the bundled default case (quickstart). With ``--json`` the last line is a
JSON object with ``implicit_iterations``, ``implicit_wall_time_s``, ``explicit_iterations``,
``explicit_wall_time_s``, ``speedup`` and the air mass flows of both.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time

from aajet.config import load_case
from aajet.gas import GasModel, GasParams
from aajet.gas.initial import nozzle_initial_guess
from aajet.mesh import build_mesh


def solve(case, mesh, solver: str) -> dict:
    """Steady gas of ``case`` by ``solver``; its iterations, wall time and mass flow."""
    model = GasModel(mesh, GasParams.from_config(case))
    nozzle_initial_guess(model, float(case.mesh.nozzle_length))
    t0 = time.perf_counter()
    result = model.solve_steady(solver=solver)
    wall = time.perf_counter() - t0
    return {
        "iterations": int(result.iterations),
        "wall_time_s": wall,
        "converged": bool(result.converged),
        "criterion": result.criterion,
        "solver": result.solver,
        "residual": float(result.residual),
        "air_mass_flow_rate": -model.mass_flow_rates()["inlet"],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("case", nargs="?", default=None)
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    case = load_case(args.case, args.set)
    mesh = build_mesh(case.mesh)
    warm = GasModel(mesh, GasParams.from_config(case))
    nozzle_initial_guess(warm, float(case.mesh.nozzle_length))
    warm.solve_steady(solver="implicit", max_iterations=2)
    warm.solve_steady(solver="explicit", max_iterations=2)
    implicit = solve(case, mesh, "implicit")
    print(f"implicit: {implicit}")
    explicit = solve(case, mesh, "explicit")
    print(f"explicit: {explicit}")
    result = {
        "case": case.case.name,
        "cells": int(mesh.n_cells),
        "implicit_iterations": implicit["iterations"],
        "implicit_wall_time_s": implicit["wall_time_s"],
        "implicit_converged": implicit["converged"],
        "implicit_criterion": implicit["criterion"],
        "implicit_solver": implicit["solver"],
        "implicit_air_mass_flow_rate": implicit["air_mass_flow_rate"],
        "explicit_iterations": explicit["iterations"],
        "explicit_wall_time_s": explicit["wall_time_s"],
        "explicit_converged": explicit["converged"],
        "explicit_criterion": explicit["criterion"],
        "explicit_air_mass_flow_rate": explicit["air_mass_flow_rate"],
        "mass_flow_difference": implicit["air_mass_flow_rate"] / explicit["air_mass_flow_rate"]
        - 1.0,
        "speedup": explicit["wall_time_s"] / implicit["wall_time_s"],
        "threads": int(os.environ.get("NUMBA_NUM_THREADS", os.cpu_count() or 1)),
        "load_average": os.getloadavg()[0],
        "machine": platform.machine(),
        "date": time.strftime("%Y-%m-%d %H:%M"),
    }
    if args.json:
        print(json.dumps(result))


if __name__ == "__main__":
    main()
