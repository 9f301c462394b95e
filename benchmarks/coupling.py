"""Coupling cost: semi-resolved vs unresolved coupled steps on the default AAJ mesh.

Case: ``aajet.mesh.nozzle_mesh()`` (the paper's 0.28 mm × 7 mm nozzle and free-jet box,
≈ 56,000 cells), the default gas (k–ε, AUSM+-up, second order) started from the isentropic
nozzle guess, and 300 particles of 27 µm spread through the nozzle at 50 ± 5 m/s (no injector,
so the count stays fixed). Both variants use the defaults of ``CouplingParams`` (Di Felice,
model B, explicit drag, void-fraction feedback); ``semi_resolved`` uses the double-cosine
kernel with κ = 3 and the wall extension, ``unresolved`` the host cell. One coupled step is
one DEM step (Δt_DEM = 10 ns, below the gas CFL step) and one gas step.

Each repeat builds both models from the same gas state and times ``--steps`` coupled steps of
each, alternating the order; the gas step and the DEM sub-steps are timed inside, the rest of
``CoupledModel.step`` is the coupling (locate, neighbourhoods, weights, void fraction,
interpolation, forces, deposit and the gas's ``set_void_fraction``, also reported alone as
``*_gas_void_update_seconds``). Figures are medians over ``--repeats``.

Usage::

    python benchmarks/coupling.py [--json] [--repeats 5] [--steps 10]

With ``--json`` the last line is one JSON object; ``semi_resolved_over_unresolved`` is the
ratio of the whole coupled-step times (target ≤ 1.2).
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import time

import numba
import numpy as np

from aajet.coupling import CoupledModel, CouplingParams
from aajet.dem import ParticleModel, ParticleParams, walls_from_mesh
from aajet.gas import GasModel, GasParams
from aajet.gas.initial import nozzle_initial_guess
from aajet.mesh import nozzle_mesh

D = 27e-6
N_PARTICLES = 300
VARIANTS = {
    "semi_resolved": {},
    "unresolved": {"method": "unresolved", "kernel": "host_cell"},
}


def particle_positions(n: int = N_PARTICLES, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Non-overlapping centres in the bore and velocities of about 50 m/s along +z."""
    rng = np.random.default_rng(seed)
    r = np.sqrt(rng.uniform(0.0, 1.0, 4 * n)) * (0.14e-3 * np.cos(np.pi / 32) - D)
    phi = rng.uniform(0.0, 2.0 * np.pi, 4 * n)
    z = rng.uniform(0.1e-3, 6.8e-3, 4 * n)
    x = np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)
    keep = [0]
    for i in range(1, x.shape[0]):
        if len(keep) == n:
            break
        if np.min(np.linalg.norm(x[keep] - x[i], axis=1)) > 1.05 * D:
            keep.append(i)
    x = x[keep]
    v = np.column_stack([rng.normal(0.0, 5.0, (len(x), 2)), rng.normal(50.0, 5.0, len(x))])
    return x, v


class Timed:
    """Wraps a bound method and accumulates its wall time [s]."""

    def __init__(self, method) -> None:
        self.method = method
        self.elapsed = 0.0

    def __call__(self, *args, **kwargs):
        t0 = time.perf_counter()
        try:
            return self.method(*args, **kwargs)
        finally:
            self.elapsed += time.perf_counter() - t0


def build(mesh, walls, gas_state, variant: str) -> CoupledModel:
    gas = GasModel(mesh, GasParams())
    gas.set_state(gas_state)
    dem = ParticleModel(ParticleParams(mass_flow_rate=0.0), walls=walls)
    x, v = particle_positions()
    dem.insert_particles(x, velocity=v)
    return CoupledModel(mesh, gas, dem, CouplingParams(**VARIANTS[variant]))


def time_variant(mesh, walls, gas_state, variant: str, n_steps: int) -> dict[str, float]:
    """Per-step times [s] of one run: whole step, gas, DEM, coupling; particles in the step."""
    model = build(mesh, walls, gas_state, variant)
    for _ in range(2):  # first steps: compilation and the initial void fraction
        model.step()
    gas_timer = Timed(model.gas.step)
    dem_timer = Timed(model.particles.advance)
    void_timer = Timed(model.gas.set_void_fraction)
    model.gas.step = gas_timer
    model.particles.advance = dem_timer
    model.gas.set_void_fraction = void_timer
    n0 = model.particles.n
    t0 = time.perf_counter()
    for _ in range(n_steps):
        model.step()
    total = (time.perf_counter() - t0) / n_steps
    gas = gas_timer.elapsed / n_steps
    dem = dem_timer.elapsed / n_steps
    return {
        "step": total, "gas": gas, "dem": dem, "coupling": total - gas - dem,
        "void_update": void_timer.elapsed / n_steps, "particles": 0.5 * (n0 + model.particles.n),
    }  # fmt: skip


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="print one JSON object last")
    parser.add_argument("--repeats", type=int, default=5, help="timed runs per variant")
    parser.add_argument("--steps", type=int, default=10, help="coupled steps per timed run")
    args = parser.parse_args(argv)
    mesh = nozzle_mesh()
    walls = walls_from_mesh(mesh)
    gas = GasModel(mesh, GasParams())
    nozzle_initial_guess(gas, 7e-3)
    state = gas.get_state()
    runs: dict[str, list[dict[str, float]]] = {v: [] for v in VARIANTS}
    for repeat in range(args.repeats):
        order = list(VARIANTS) if repeat % 2 == 0 else list(VARIANTS)[::-1]
        for variant in order:
            runs[variant].append(time_variant(mesh, walls, state, variant, args.steps))
    results: dict = {}
    for variant, rs in runs.items():
        med = {k: statistics.median(r[k] for r in rs) for k in rs[0]}
        results[f"{variant}_step_seconds"] = med["step"]
        results[f"{variant}_gas_seconds"] = med["gas"]
        results[f"{variant}_dem_seconds"] = med["dem"]
        results[f"{variant}_coupling_seconds"] = med["coupling"]
        results[f"{variant}_gas_void_update_seconds"] = med["void_update"]
        results[f"{variant}_coupling_seconds_per_particle"] = med["coupling"] / med["particles"]
        results[f"{variant}_coupling_share"] = med["coupling"] / med["step"]
        results[f"{variant}_particles"] = med["particles"]
    pairs = zip(runs["semi_resolved"], runs["unresolved"], strict=True)
    ratios = [s["step"] / u["step"] for s, u in pairs]
    results["semi_resolved_over_unresolved"] = statistics.median(ratios)
    results["semi_resolved_over_unresolved_coupling"] = (
        results["semi_resolved_coupling_seconds"] / results["unresolved_coupling_seconds"]
    )
    results.update({
        "cells": mesh.n_cells, "machine": platform.processor() or platform.machine(),
        "numba_threads": numba.get_num_threads(), "date": time.strftime("%Y-%m-%d"),
        "repeats": args.repeats, "steps": args.steps,
    })  # fmt: skip
    print(f"{'figure':<50} {'value':>14}")
    for key, value in results.items():
        if isinstance(value, float):
            print(f"{key:<50} {value:>14.4g}")
    if args.json:
        print(json.dumps(results))
    return results


if __name__ == "__main__":
    main()
