"""Two runs compared over a common time window, from their checkpoints.

A run that has not finished (a long reference, hours on 2 cores) still holds, in its newest
checkpoint, every plane crossing so far. :func:`window_comparison` reads the newest valid
checkpoint of each run folder, keeps the crossings of the exit and free-jet planes inside the
window [t₀, t₁] common to both, and computes the statistics the study reports
(:func:`aajet.post.plane_statistics`): mean and centreline axial velocity, region shares and the
number-flux profile, each with its standard error, and the difference between the two runs in
units of the combined standard error √(σ_a² + σ_b²).

    python -m aajet.study.window RUN_A RUN_B [--start 0.3e-3] [--end T] [--json]

prints a markdown table (or JSON).
"""

from __future__ import annotations

import argparse
import json
import math
import tomllib
from pathlib import Path
from typing import Any

import numpy as np

from aajet.config.dimensions import LENGTH
from aajet.config.units import parse_quantity
from aajet.io import CheckpointManager
from aajet.post import plane_statistics
from aajet.post.centreline import CENTRELINE_FRACTION


def _newest(run_dir: Path) -> tuple[dict, float]:
    """(checkpoint data, nozzle radius [m]) of the newest valid checkpoint of a run folder.

    The radius is read from the run's ``case.resolved.toml`` directly (not through
    :func:`aajet.config.load_case`, so that a run of an earlier version, whose case file has
    keys since renamed, is still read)."""
    manager = CheckpointManager(run_dir / "checkpoints", keep_last=1000)
    path = manager.latest_valid()
    if path is None:
        raise FileNotFoundError(f"{run_dir}: no valid checkpoint")
    with (run_dir / "case.resolved.toml").open("rb") as fh:
        mesh = tomllib.load(fh)["mesh"]
    radius = 0.5 * parse_quantity(mesh["nozzle_diameter"], LENGTH)
    return manager.read(path), radius


def _planes(data: dict) -> list[dict]:
    planes = data["particles"]["planes"]
    return [dict(p) for p in (planes.tolist() if hasattr(planes, "tolist") else planes)]


def window_statistics(run_dir: Path | str, start: float, end: float) -> dict[str, Any]:
    """Exit and free-jet statistics of a run over [start, end] [s] from its newest checkpoint."""
    data, radius = _newest(Path(run_dir))
    core = CENTRELINE_FRACTION * radius
    out: dict[str, Any] = {"checkpoint_time_s": float(data["clock"]["time"])}
    names = ("exit", "free_jet")
    for name, crossings in zip(names, _planes(data), strict=False):
        keep = np.asarray(crossings["time"]) <= end
        sel = {k: np.asarray(v)[keep] for k, v in crossings.items() if k not in ("name",)}
        sel = {k: v for k, v in sel.items() if isinstance(v, np.ndarray) and v.ndim >= 1}
        outer = 2.0 * radius if name == "free_jet" else None
        stats = plane_statistics(
            sel, radius, name=name, statistics_start=start, end_time=end, outer_radius=outer,
            centerline_radius=core,
        )  # fmt: skip
        out[name] = {
            "crossings": stats.crossings,
            "mean_u_z": (stats.mean_axial_velocity, stats.mean_axial_velocity_sem),
            "centerline_u_z": (stats.centerline_axial_velocity,
                               stats.centerline_axial_velocity_sem),
            "region_shares": list(zip(stats.regions.fraction.tolist(),
                                      stats.regions.fraction_sem.tolist(), strict=True)),
            "flux_profile": list(zip(stats.concentration.flux.tolist(),
                                     stats.concentration.flux_sem.tolist(), strict=True)),
        }  # fmt: skip
    return out


def _z(a: tuple[float, float], b: tuple[float, float]) -> float:
    """(a − b)/√(σ_a² + σ_b²)."""
    s = math.hypot(a[1], b[1])
    return (a[0] - b[0]) / s if s > 0.0 else math.nan


def window_comparison(run_a: Path | str, run_b: Path | str, start: float,
                      end: float | None = None) -> dict[str, Any]:  # fmt: skip
    """Statistics of both runs over the common window and their differences in standard
    errors (``z``); ``end`` defaults to the earlier of the two newest checkpoints."""
    if end is None:
        end = min(_newest(Path(r))[0]["clock"]["time"] for r in (run_a, run_b))
    a = window_statistics(run_a, start, float(end))
    b = window_statistics(run_b, start, float(end))
    rows = []
    for plane in ("exit", "free_jet"):
        for key in ("mean_u_z", "centerline_u_z"):
            va, vb = a[plane][key], b[plane][key]
            rows.append((plane, key, va, vb, _z(va, vb)))
        for i, (ra, rb) in enumerate(zip(a[plane]["region_shares"], b[plane]["region_shares"],
                                         strict=True)):  # fmt: skip
            rows.append((plane, f"region {i + 1} share", ra, rb, _z(ra, rb)))
        za = [_z(fa, fb) for fa, fb in zip(a[plane]["flux_profile"], b[plane]["flux_profile"],
                                            strict=True)]  # fmt: skip
        finite = [z for z in za if math.isfinite(z)]
        rows.append((plane, "number-flux bins within 2 SE", (sum(abs(z) < 2 for z in finite),
                     len(finite)), None, None))  # fmt: skip
    return {"start_s": start, "end_s": float(end), "a": a, "b": b, "rows": rows,
            "crossings": {p: (a[p]["crossings"], b[p]["crossings"]) for p in ("exit", "free_jet")}}


def _markdown(result: dict[str, Any], name_a: str, name_b: str) -> str:
    lines = [f"window {result['start_s'] * 1e3:.3g}–{result['end_s'] * 1e3:.3g} ms; crossings "
             f"{result['crossings']}", "",
             f"| plane | quantity | {name_a} | {name_b} | difference / SE |",
             "|---|---|---|---|---|"]
    for plane, key, va, vb, z in result["rows"]:
        if vb is None:
            lines.append(f"| {plane} | {key} | {va[0]} of {va[1]} | | |")
            continue
        lines.append(f"| {plane} | {key} | {va[0]:.4g} ± {va[1]:.2g} | {vb[0]:.4g} ± {vb[1]:.2g} "
                     f"| {z:+.2f} |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description="two runs over a common window")
    parser.add_argument("run_a")
    parser.add_argument("run_b")
    parser.add_argument("--start", type=float, default=0.3e-3, help="window start [s]")
    parser.add_argument("--end", type=float, default=None, help="window end [s]")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    result = window_comparison(args.run_a, args.run_b, args.start, args.end)
    if args.json:
        print(json.dumps(result, default=float))
    else:
        print(_markdown(result, Path(args.run_a).name, Path(args.run_b).name))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
