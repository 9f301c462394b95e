"""Broad phase: pair list equals brute force, history survives rebuilds (neighbor_list)."""

import numpy as np
import pytest
from scipy.spatial.distance import pdist, squareform

from aajet.dem import ParticleModel, ParticleParams
from aajet.dem.cell_grid import TriangleGrid
from aajet.dem.neighbor_list import NeighborList
from aajet.dem.state import ParticleState
from aajet.dem.wall_shapes import tube_walls


def _state(n, rng, box=1e-3, d_lo=20e-6, d_hi=60e-6):
    s = ParticleState(8)
    d = rng.uniform(d_lo, d_hi, n)
    s.append(
        rng.uniform(0, box, (n, 3)),
        np.zeros((n, 3)),
        np.zeros((n, 3)),
        d,
        np.full(n, 3950.0),
        np.zeros(n, np.int32),
        rng.permutation(n).astype(np.int64),
    )
    return s


def test_pairs_equal_brute_force_polydisperse():
    rng = np.random.default_rng(3)
    s = _state(800, rng)
    skin = 10e-6
    nl = NeighborList()
    nl.rebuild(s, skin, np.zeros((0, 3, 3)), TriangleGrid(np.zeros((0, 3, 3)), 1.0))
    n = s.n
    dist = squareform(pdist(s.position[:n]))
    cut = s.radius[:n, None] + s.radius[None, :n] + skin
    ids = s.ids[:n]
    ref = {(i, j) for i, j in zip(*np.nonzero((dist < cut) & (ids[:, None] < ids[None, :])),
                                  strict=True)}  # fmt: skip
    got = {(i, int(nl.pair_j[k])) for i in range(n)
           for k in range(nl.row_start[i], nl.row_start[i + 1])}  # fmt: skip
    assert got == ref and nl.n_pairs == len(ref)
    # the reverse rows list every pair once under its second member
    rev = {(int(nl.col_pairs[m]), j) for j in range(n)
           for m in range(nl.col_start[j], nl.col_start[j + 1])}  # fmt: skip
    assert {(k, int(nl.pair_j[k])) for k in range(nl.n_pairs)} == rev


def test_wall_candidates_equal_brute_force():
    rng = np.random.default_rng(4)
    walls = tube_walls(0.14e-3, 1e-3, n_facets=16, n_axial=8)
    s = ParticleState(8)
    n = 300
    r = rng.uniform(0, 0.14e-3, n)
    phi = rng.uniform(0, 2 * np.pi, n)
    pos = np.stack([r * np.cos(phi), r * np.sin(phi), rng.uniform(-0.05e-3, 1.05e-3, n)], 1)
    s.append(pos, np.zeros((n, 3)), np.zeros((n, 3)), np.full(n, 27e-6), np.full(n, 3950.0),
             np.zeros(n, np.int32), np.arange(n))  # fmt: skip
    skin = 8e-6
    nl = NeighborList()
    nl.rebuild(s, skin, walls.triangles, TriangleGrid(walls.triangles, 13.5e-6 + skin))
    from aajet.dem.geometry import closest_point_on_triangle

    for i in range(n):
        ref = {
            t
            for t in range(walls.n_triangles)
            if np.linalg.norm(pos[i] - closest_point_on_triangle(*pos[i], walls.triangles[t])[:3])
            < 13.5e-6 + skin
        }
        got = set(nl.wtri[nl.wrow_start[i] : nl.wrow_start[i + 1]].tolist())
        assert got == ref


def test_contact_history_survives_rebuilds_and_removals():
    """Two spheres pressed and sheared: ξ is unchanged by rebuilds and by removing others."""
    p = ParticleParams(diameter=1e-3, density=2500.0, youngs_modulus=1e7, gravity=(0, 0, 0),
                       time_step=1e-6, max_impact_velocity=1.0, rolling_model="none")  # fmt: skip
    model = ParticleModel(p)
    d = 1e-3
    model.insert_particles([[5e-3, 0, 0], [0, 0, 0], [0, 0, 0.999 * d]],
                           velocity=[[0, 0, 0], [0, 0, 0], [1e-3, 0, 0]])  # fmt: skip
    model.run(20)
    nl = model.neighbors
    key = (1 << 31) + 2
    k = int(np.nonzero(nl.pair_keys[: nl.n_pairs] == key)[0][0])
    before = nl.pair_hist[k].copy()
    assert np.linalg.norm(before[:3]) > 0
    model._rebuild()
    model.state.remove(np.array([0]))  # particle id 0 leaves: indices shift
    model._rebuild()
    k2 = int(np.nonzero(nl.pair_keys[: nl.n_pairs] == key)[0][0])
    assert nl.pair_hist[k2] == pytest.approx(before, rel=0, abs=0)
    assert nl.pair_active[k2] == 1
