"""Carry particle–particle contact history across neighbour-list rebuilds.

History lives in arrays parallel to the pair list (one row per listed pair). A pair is keyed
by the unique ids of its particles, ``key = id_low · 2³¹ + id_high`` (ids < 2³¹). At a
rebuild the active contacts of the old list go into an open-addressing hash table (linear
probing, size a power of two ≥ 2 × entries); each pair of the new list looks its key up and
copies the history, so history survives rebuilds, insertions and the compaction after
removals.
"""

from __future__ import annotations

import numba
import numpy as np

ID_SHIFT = 31
#: ids must stay below this for the pair keys to be unique.
MAX_ID = 1 << ID_SHIFT
_EMPTY = -1


@numba.njit(cache=True, inline="always")
def pair_key(id_low, id_high):
    """Unique int64 key of a pair with id_low < id_high."""
    return (id_low << ID_SHIFT) + id_high


@numba.njit(cache=True, inline="always")
def _slot(key, mask):
    h = key * -7046029254386353131  # Fibonacci hashing: 0x9E3779B97F4A7C15 as int64, wraps
    h ^= h >> 29
    return h & mask


@numba.njit(cache=True)
def build_table(keys, active, n_pairs, table_keys, table_vals):
    """Insert the active pairs (key → row) into the table; returns the number inserted."""
    mask = table_keys.shape[0] - 1
    table_keys[:] = _EMPTY
    count = 0
    for k in range(n_pairs):
        if not active[k]:
            continue
        s = _slot(keys[k], mask)
        while table_keys[s] != _EMPTY:
            s = (s + 1) & mask
        table_keys[s] = keys[k]
        table_vals[s] = k
        count += 1
    return count


@numba.njit(cache=True, inline="always")
def lookup(table_keys, table_vals, key):
    """Row stored for ``key``, or -1."""
    mask = table_keys.shape[0] - 1
    s = _slot(key, mask)
    while table_keys[s] != _EMPTY:
        if table_keys[s] == key:
            return table_vals[s]
        s = (s + 1) & mask
    return -1


@numba.njit(cache=True, parallel=True)
def remap_history(
    new_keys, n_new, new_hist, new_active, table_keys, table_vals, old_hist, old_active
):
    """Copy the history of every new pair found in the table; zero the others."""
    for k in numba.prange(n_new):
        r = lookup(table_keys, table_vals, new_keys[k])
        if r >= 0:
            for c in range(new_hist.shape[1]):
                new_hist[k, c] = old_hist[r, c]
            new_active[k] = old_active[r]
        else:
            for c in range(new_hist.shape[1]):
                new_hist[k, c] = 0.0
            new_active[k] = 0


def table_size(n_entries: int) -> int:
    """Power of two ≥ 2 n_entries (at least 16)."""
    size = 16
    while size < 2 * n_entries:
        size *= 2
    return size


def empty_table(size: int) -> tuple[np.ndarray, np.ndarray]:
    """Key and value arrays of an empty table of ``size`` slots."""
    return np.full(size, _EMPTY, dtype=np.int64), np.zeros(size, dtype=np.int64)
