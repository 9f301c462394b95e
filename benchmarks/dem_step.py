"""DEM throughput: particle-steps per second for a settled bed and for a nozzle, 1 and 2 threads.

Cases (27 µm alumina, defaults of ``ParticleParams``: Hertz–Mindlin + cdt, Δt = 10 ns):

* ``bed``: 10,000 particles packed on a slightly compressed cubic lattice (spacing 0.999 d,
  coordination 6 like a random settled bed) in a closed box under gravity, relaxed for 100
  steps before timing;
* ``nozzle``: 300 particles in the default 0.28 mm × 7 mm nozzle, moving at 50 m/s ± 5 m/s,
  with the paper's highest injection rate (0.09 g/s) at the inlet. The walls are those of
  ``aajet.mesh.nozzle_mesh()`` (bore, exit wall and free-jet box, ≈ 57,000 triangles); without
  ``aajet.mesh`` a 32-facet tube with 140 axial segments stands in.

Each figure is the median over ``--repeats`` timed runs. With 2 threads the kernels are forced
parallel (``parallel_min_particles = 0``); ``*_auto`` uses the model's default policy (one
thread below 1,000 particles).

Usage::

    python benchmarks/dem_step.py [--json] [--repeats 5]

With ``--json`` the last line of the output is one JSON object with all figures.
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import time

import numba
import numpy as np

from aajet.dem import MassFlowInjector, ParticleModel, ParticleParams, walls_from_mesh
from aajet.dem.wall_shapes import box_walls, tube_walls

D = 27e-6


def make_bed(n_side=(25, 20, 20)) -> ParticleModel:
    """10,000 particles on a compressed cubic lattice filling a closed box."""
    spacing = 0.999 * D
    nx, ny, nz = n_side
    upper = np.array([nx * spacing, ny * spacing, 1.5 * nz * spacing])
    model = ParticleModel(ParticleParams(gravity=(0.0, 0.0, -9.81)), box_walls([0, 0, 0], upper))
    gx, gy, gz = ((np.arange(k) + 0.5) * spacing for k in (nx, ny, nz))
    x = np.stack(np.meshgrid(gx, gy, gz, indexing="ij"), -1).reshape(-1, 3)
    model.insert_particles(x)
    model.run(100)
    return model


_NOZZLE_WALLS = []


def nozzle_walls():
    """Walls of the default nozzle mesh (cached), or a faceted tube without aajet.mesh."""
    if not _NOZZLE_WALLS:
        try:
            from aajet.mesh import nozzle_mesh

            _NOZZLE_WALLS.append(walls_from_mesh(nozzle_mesh()))
        except ImportError:
            _NOZZLE_WALLS.append(tube_walls(0.14e-3, 7e-3, n_facets=32, n_axial=140))
    return _NOZZLE_WALLS[0]


def make_nozzle(n=300, seed=0) -> ParticleModel:
    """300 particles flying through the default nozzle, with an injector at the inlet."""
    rng = np.random.default_rng(seed)
    p = ParticleParams(mass_flow_rate=0.09e-3, injection_velocity=50.0)
    walls = nozzle_walls()
    model = ParticleModel(p, walls)
    model.add_injector(MassFlowInjector.from_params(p, walls))
    r = np.sqrt(rng.uniform(0, 1, n)) * (0.14e-3 * np.cos(np.pi / 32) - D)
    phi = rng.uniform(0, 2 * np.pi, n)
    z = np.sort(rng.uniform(0.1e-3, 6.0e-3, n))
    x = np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)
    keep = [0]
    for i in range(1, n):  # drop overlapping draws
        if np.min(np.linalg.norm(x[keep] - x[i], axis=1)) > D:
            keep.append(i)
    x = x[keep]
    v = np.column_stack([rng.normal(0, 5.0, (len(x), 2)), rng.normal(50.0, 5.0, len(x))])
    model.insert_particles(x, velocity=v)
    model.run(10)
    return model


def throughput(make, n_steps: int, repeats: int, threads: int, forced: bool) -> float:
    """Median particle-steps per second."""
    numba.set_num_threads(threads)
    rates = []
    for _ in range(repeats):
        model = make()
        if forced:
            model.parallel_min_particles = 0
        n0 = model.n
        t0 = time.perf_counter()
        model.run(n_steps)
        elapsed = time.perf_counter() - t0
        rates.append(0.5 * (n0 + model.n) * n_steps / elapsed)
    return statistics.median(rates)


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="print one JSON object last")
    parser.add_argument("--repeats", type=int, default=5, help="timed runs per figure")
    parser.add_argument("--bed-steps", type=int, default=200, help="steps per bed run")
    parser.add_argument("--nozzle-steps", type=int, default=2000, help="steps per nozzle run")
    args = parser.parse_args(argv)
    max_threads = numba.config.NUMBA_NUM_THREADS
    make_nozzle().run(1)  # compile outside the timings
    make_bed((6, 6, 6)).run(1)
    results: dict = {}
    for case, make, steps in (("bed", make_bed, args.bed_steps),
                              ("nozzle", make_nozzle, args.nozzle_steps)):  # fmt: skip
        results[f"{case}_particle_steps_per_second_1_thread"] = throughput(
            make, steps, args.repeats, 1, forced=False
        )
        if max_threads >= 2:
            results[f"{case}_particle_steps_per_second_2_threads"] = throughput(
                make, steps, args.repeats, 2, forced=True
            )
            results[f"{case}_particle_steps_per_second_2_threads_auto"] = throughput(
                make, steps, args.repeats, 2, forced=False
            )
    numba.set_num_threads(max_threads)
    results.update({"nozzle_walls_triangles": nozzle_walls().n_triangles,
                    "machine": platform.processor() or platform.machine(),
                    "numba_threads_available": max_threads,
                    "threading_layer": numba.threading_layer(),
                    "date": time.strftime("%Y-%m-%d"), "repeats": args.repeats})  # fmt: skip
    print(f"{'figure':<56} {'particle-steps/s':>18}")
    for key, value in results.items():
        if isinstance(value, float):
            print(f"{key:<56} {value:>18.3e}")
    if args.json:
        print(json.dumps(results))
    return results


if __name__ == "__main__":
    main()
