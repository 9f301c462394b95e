"""Timing of the default nozzle mesh: build, wall distance, quality, point location, radius search.

Usage::

    python benchmarks/mesh.py [--json] [--repeat N]

Prints a table of median wall-clock times over N repeats (after one untimed warm-up, so Numba
compilation is excluded), then with ``--json`` one JSON object as the last line. The search rows
appear when :mod:`aajet.mesh.search` is available: 10,000 random points located from scratch and
again with their previous host cells as guesses after a small move (as in the time loop), and
1,000 radius searches with R = 81 µm (κd for d = 27 µm, κ = 3).
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import statistics
import time
from collections.abc import Callable

import numpy as np

from aajet.mesh.nozzle import NozzleMeshSpec, nozzle_mesh
from aajet.mesh.quality import quality_report

N_LOCATE = 10_000
N_RADIUS = 1_000
RADIUS = 81e-6


def _median_time(func: Callable[[], object], repeat: int) -> tuple[float, object]:
    """Median seconds of ``repeat`` calls after one warm-up; returns (median, last result)."""
    result = func()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        result = func()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), result


def _random_points(mesh, n: int, rng: np.random.Generator, jitter: float) -> np.ndarray:
    """Cell centres of n random cells, moved by up to ±jitter [m] per axis."""
    cells = rng.integers(0, mesh.n_cells, n)
    return mesh.cell_centres[cells] + rng.uniform(-jitter, jitter, (n, 3))


def run(repeat: int) -> dict:
    """Run every timing; return the results as a dict (times in s)."""
    spec = NozzleMeshSpec()
    results: dict = {
        "benchmark": "mesh",
        "date": datetime.datetime.now().astimezone().isoformat(timespec="seconds"),
        "machine": f"{platform.machine()} {platform.processor() or platform.platform()}",
        "cpus": os.cpu_count(),
        "numba_threads": int(os.environ.get("NUMBA_NUM_THREADS", "0")) or None,
        "repeat": repeat,
    }
    results["build_s"], mesh = _median_time(lambda: nozzle_mesh(spec), repeat)

    def wall_distance():
        m = nozzle_mesh(spec)
        t0 = time.perf_counter()
        _ = m.wall_distance
        return time.perf_counter() - t0

    wall_distance()
    results["wall_distance_s"] = statistics.median(wall_distance() for _ in range(repeat))
    results["quality_s"], report = _median_time(lambda: quality_report(mesh), repeat)
    results.update(
        cells=mesh.n_cells,
        faces=mesh.n_faces,
        points=mesh.n_points,
        max_non_orthogonality_deg=report.max_non_orthogonality,
        max_skewness=report.max_skewness,
    )
    try:
        from aajet.mesh.search import locate_points, radius_search
    except ImportError:
        results["search"] = "aajet.mesh.search not available"
        return results
    rng = np.random.default_rng(2021)
    pts = _random_points(mesh, N_LOCATE, rng, 10e-6)
    results["locate_10k_s"], hosts = _median_time(lambda: locate_points(mesh, pts), repeat)
    moved = pts + rng.uniform(-5e-6, 5e-6, pts.shape)
    results["locate_10k_guess_s"], _ = _median_time(
        lambda: locate_points(mesh, moved, guess=np.maximum(hosts, 0)), repeat
    )
    results["located_fraction"] = float(np.mean(hosts >= 0))
    centres = _random_points(mesh, N_RADIUS, rng, 10e-6)
    results["radius_1k_s"], (offsets, _) = _median_time(
        lambda: radius_search(mesh, centres, RADIUS), repeat
    )
    results["radius_mean_cells"] = float(np.diff(offsets).mean())
    return results


def _print_table(r: dict) -> None:
    print(f"aajet mesh benchmark ({r['machine']}, {r['cpus']} CPUs, median of {r['repeat']})")
    print(f"  default nozzle mesh: {r['cells']:,} cells, {r['faces']:,} faces")
    rows = [
        ("build mesh + geometry", "build_s"),
        ("wall distance", "wall_distance_s"),
        ("quality report", "quality_s"),
        (f"locate {N_LOCATE:,} points", "locate_10k_s"),
        (f"locate {N_LOCATE:,} points, with guess", "locate_10k_guess_s"),
        (f"radius search {N_RADIUS:,} points, R = 81 µm", "radius_1k_s"),
    ]
    print(f"  {'step':<44} {'time [ms]':>10}")
    for label, key in rows:
        if key in r:
            print(f"  {label:<44} {1e3 * r[key]:>10.2f}")
    if "radius_mean_cells" in r:
        print(f"  mean cells per radius query: {r['radius_mean_cells']:.1f}")
    if "search" in r:
        print(f"  ({r['search']})")


def main() -> None:
    """Command-line entry point."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="end with one JSON object line")
    parser.add_argument("--repeat", type=int, default=5, help="timed repeats (default 5)")
    args = parser.parse_args()
    results = run(max(1, args.repeat))
    _print_table(results)
    if args.json:
        print(json.dumps(results))


if __name__ == "__main__":
    main()
