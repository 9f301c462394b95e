"""Run aajet from Python: load a case, change a setting, run it, read the statistics.

The bundled quickstart case (the paper's baseline operating point on a coarse mesh, 0.4 ms of
flow) with half the abrasive mass flow rate, 0.02 g/s instead of 0.04 g/s. About 4 minutes on
2 cores (the steady gas state is cached in results/.gas_cache and reused by later runs)::

    python examples/run_from_python.py                  # into results/example_lower_flow
    python examples/run_from_python.py --out /tmp/run --set 'run.end_time="0.3 ms"'
    python examples/run_from_python.py --overwrite      # again, replacing the earlier run

``--set`` takes further settings as ``aajet run --set`` does (the test suite runs this script
on a tiny mesh for a few microseconds). docs/user_guide.md, "Python API", describes the
functions used here.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence

import aajet


def main(argv: Sequence[str] | None = None) -> aajet.RunResult:
    """Run the example; returns the :class:`aajet.RunResult`."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="results/example_lower_flow", help="run folder")
    parser.add_argument("--set", dest="settings", action="append", default=[],
                        metavar="KEY=VALUE", help="further settings, as aajet run --set")
    parser.add_argument("--max-gas-iterations", type=int, default=None,
                        help="limit of the steady gas solve (default: the case's)")
    parser.add_argument("--overwrite", action="store_true",
                        help="replace an earlier run in --out (a folder holding its checkpoints "
                        "is refused otherwise)")
    args = parser.parse_args(argv)

    # 1. load a bundled case (or a .toml file) and change a setting (units as in case files)
    case = aajet.load_case("quickstart")
    case = aajet.with_settings(case, {"particles.mass_flow_rate": "0.02 g/s"})
    if args.settings:
        case = aajet.with_settings(case, args.settings)
    print(f"case: {case.summary()}")

    # 2. run it: mesh, steady gas (cached), coupled run, statistics, figures, report
    result = aajet.run_case(case, args.out, overwrite=args.overwrite,
                            max_gas_iterations=args.max_gas_iterations)

    # 3. read the statistics: summary.json (SI units) and the tables of statistics/
    s = result.summary
    print(f"{result.status}: {s['simulated_time_s'] * 1e3:.3f} ms simulated, "
          f"{s['particles_injected']} particles injected, "
          f"air {s['air_mass_flow_rate'] * 1e3:.4f} g/s")
    exit_plane = result.exit_plane
    if exit_plane["crossings"]:
        print(f"nozzle exit: {exit_plane['crossings']} crossings, centreline velocity "
              f"{exit_plane['centerline_axial_velocity']:.1f} ± "
              f"{exit_plane['centerline_axial_velocity_sem'] or float('nan'):.1f} m/s")
    else:
        print("nozzle exit: no crossings yet (run longer than the transit time, ~0.14 ms)")
    axial = result.table("axial")  # one row per 0.1 mm along the axis
    print(f"axial profile: {axial['z_m'].size} bins, largest mean particle velocity "
          f"{max(axial['u_z_mean_m_per_s'], default=float('nan')):.1f} m/s")
    monitor = result.monitor()  # the rows written while the run went
    print(f"monitor.csv: {monitor['time_s'].size} rows; report: {result.path / 'report.md'}")
    return result


if __name__ == "__main__":
    main()
