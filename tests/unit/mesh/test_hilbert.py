"""3-D Hilbert curve (Skilling 2004): continuity, bijection, octant recursion, inverse."""

from __future__ import annotations

import numpy as np
import pytest

from aajet.mesh.hilbert import (
    MAX_BITS,
    hilbert_coordinates,
    hilbert_index,
    hilbert_index_of_points,
    hilbert_order,
)


def full_grid(bits):
    n = 1 << bits
    return np.stack(np.meshgrid(*[np.arange(n)] * 3, indexing="ij"), -1).reshape(-1, 3)


@pytest.mark.parametrize("bits", [1, 2, 3, 4, 5])
def test_consecutive_indices_are_face_neighbours(bits):
    g = full_grid(bits)
    h = hilbert_index(g, bits)
    assert np.array_equal(np.sort(h), np.arange(8**bits))  # a bijection onto [0, 8^b)
    path = g[np.argsort(h)]
    steps = np.abs(np.diff(path, axis=0))
    assert np.all(steps.sum(axis=1) == 1)  # unit step along exactly one axis
    assert np.all(steps.max(axis=1) == 1)
    # start at the origin, end on a corner one cube edge away (Hilbert, not a generic snake)
    assert np.array_equal(path[0], [0, 0, 0])
    end = path[-1]
    assert set(end.tolist()) <= {0, (1 << bits) - 1} and np.count_nonzero(end) == 1
    # recursion: each eighth of the curve fills one octant sub-cube
    if bits > 1:
        octant = path // (1 << (bits - 1))
        blocks = octant.reshape(8, -1, 3)
        assert np.all(blocks == blocks[:, :1])
        assert len({tuple(b[0]) for b in blocks}) == 8


@pytest.mark.parametrize("bits", [3, 10, MAX_BITS])
def test_inverse(bits):
    rng = np.random.default_rng(bits)
    c = rng.integers(0, 1 << bits, (2000, 3))
    h = hilbert_index(c, bits)
    assert h.min() >= 0 and h.max() < 2 ** (3 * bits)
    assert np.array_equal(hilbert_coordinates(h, bits), c)


def test_points_order_is_local():
    rng = np.random.default_rng(0)
    p = rng.random((20000, 3)) * [1e-3, 2e-3, 7e-3]
    order = hilbert_order(p, bits=16)
    assert np.array_equal(np.sort(order), np.arange(p.shape[0]))
    jump = np.linalg.norm(np.diff(p[order], axis=0), axis=1).mean()
    random_jump = np.linalg.norm(np.diff(p, axis=0), axis=1).mean()
    assert jump < 0.05 * random_jump
    assert hilbert_index_of_points(np.zeros((0, 3))).shape == (0,)
    assert hilbert_index_of_points(np.ones((3, 3))).tolist() == [0, 0, 0]  # degenerate box


def test_bad_arguments():
    with pytest.raises(ValueError):
        hilbert_index([[0, 0, 4]], 2)
    with pytest.raises(ValueError):
        hilbert_index([[0, 0, 0]], MAX_BITS + 1)
    with pytest.raises(ValueError):
        hilbert_coordinates([64], 2)
