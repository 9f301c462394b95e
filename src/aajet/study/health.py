"""The full health check of a coupled run: gas and particles finite, particles inside the mesh,
contact overlaps bounded.

:func:`health_check` runs every few dozen coupled steps (and before a checkpoint); the cheap
per-step check for a numerical blow-up is :func:`aajet.study.blowup.blowup_check`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from aajet.simulation import SimulationError

#: A contact whose overlap exceeds this fraction of the (smaller) particle diameter stops the
#: run: the time step is too large for the impact velocities (the contact "explodes").
MAX_OVERLAP_RATIO = 0.2


def _point(x: np.ndarray) -> str:
    """``(x, y, z)`` with 6 significant digits."""
    return "(" + ", ".join(f"{float(v):.6g}" for v in x) + ")"


def _largest_overlap(particles: Any) -> tuple[float, int, str]:
    """(overlap / diameter, particle index, "wall" or "pair") of the deepest contact now.

    Wall overlaps come from the last force evaluation of the DEM (``wall_new_overlap`` of the
    ``wall_count`` merged contacts); pair overlaps are computed from the positions of the
    pairs of the neighbour list.
    """
    s, nl = particles.state, particles.neighbors
    n = s.n
    best, where, kind = 0.0, -1, "wall"
    if n == 0:
        return best, where, kind
    count = np.asarray(s.wall_count[:n])
    if count.max(initial=0) > 0:
        slots = np.arange(s.wall_new_overlap.shape[1])[None, :] < count[:, None]
        overlap = np.where(slots, s.wall_new_overlap[:n], 0.0).max(axis=1)
        ratio = overlap / (2.0 * s.radius[:n])
        i = int(np.argmax(ratio))
        best, where = float(ratio[i]), i
    n_rows = min(n, len(nl.row_start) - 1, int(getattr(nl, "n_built", n)))
    if n_rows > 0:
        starts = np.asarray(nl.row_start[: n_rows + 1], dtype=np.int64)
        n_pairs = int(starts[-1])
        if n_pairs > 0:
            i = np.repeat(np.arange(n_rows), np.diff(starts))
            j = np.asarray(nl.pair_j[:n_pairs], dtype=np.int64)
            ok = j < n
            i, j = i[ok], j[ok]
            dist = np.linalg.norm(s.position[i] - s.position[j], axis=1)
            rsum = s.radius[i] + s.radius[j]
            ratio = (rsum - dist) / (2.0 * np.minimum(s.radius[i], s.radius[j]))
            if ratio.size:
                k = int(np.argmax(ratio))
                if ratio[k] > best:
                    best, where, kind = float(ratio[k]), int(i[k]), "pair"
    return best, where, kind


def health_check(model: Any, max_overlap_ratio: float = MAX_OVERLAP_RATIO) -> None:
    """Check the gas and particle state of ``model``; raise SimulationError on a failure.

    Checked: finite, positive gas density and pressure; finite particle positions and
    velocities; every particle inside the gas mesh (a particle outside that was not removed
    has tunnelled through a wall); contact overlaps below ``max_overlap_ratio`` × diameter.

    Parameters
    ----------
    model : CoupledModel
        The coupled model, between two steps.
    max_overlap_ratio : float
        Largest admissible overlap / diameter of a particle–wall or particle–particle contact.

    Raises
    ------
    SimulationError
        Naming the quantity and the cell or particle (id and position).
    """
    gas = model.gas
    for name in ("density", "pressure"):
        field = np.asarray(getattr(gas, name))
        bad = np.flatnonzero(~np.isfinite(field) | (field <= 0.0))
        if bad.size:
            c = int(bad[0])
            where = f"cell {c} at {_point(gas.mesh.cell_centres[c])} m"
            raise SimulationError(
                f"non-positive or non-finite gas {name} ({float(field[c])!r})", where
            )
    p = model.particles
    n = p.n
    if not n:
        return
    s = p.state

    def particle(i: int) -> str:
        return f"particle id {int(s.ids[i])} at {_point(s.position[i])} m"

    for name in ("position", "velocity"):
        bad = np.flatnonzero(~np.all(np.isfinite(getattr(s, name)[:n]), axis=1))
        if bad.size:
            raise SimulationError(f"non-finite particle {name}", particle(int(bad[0])))
    from aajet.coupling.locate import locate_particles

    host = locate_particles(model.locator, s.position[:n], s.host_cell[:n].copy()).host
    bad = np.flatnonzero(host < 0)
    if bad.size:
        raise SimulationError(
            f"{bad.size} particle(s) outside the gas mesh (tunnelled through a wall; "
            "reduce particles.time_step)", particle(int(bad[0])),
        )  # fmt: skip
    ratio, i, kind = _largest_overlap(p)
    if ratio > max_overlap_ratio:
        raise SimulationError(
            f"{kind} contact overlap {ratio:.3g} × diameter > {max_overlap_ratio:g} (the "
            "contact exploded; reduce particles.time_step)", particle(i),
        )  # fmt: skip
