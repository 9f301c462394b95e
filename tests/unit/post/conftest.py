"""Synthetic plane crossings with known statistics for the aajet.post tests."""

import numpy as np
import pytest

R_PAPER = 0.14e-3  # 0.28 mm nozzle radius [m]


def uniform_disk_crossings(
    n: int,
    radius: float,
    u0: float = 100.0,
    noise: float = 0.0,
    t0: float = 0.3e-3,
    t1: float = 1.5e-3,
    seed: int = 1,
    radial_sigma: float = 0.0,
) -> dict[str, np.ndarray]:
    """n crossings uniform over the disc area (r = R √U), u_z = u0 (1 − (r/R)²) + N(0, noise).

    Times uniform in [t0, t1); radial velocity N(0, radial_sigma); random azimuth.
    """
    rng = np.random.default_rng(seed)
    r = radius * np.sqrt(rng.random(n))
    phi = 2.0 * np.pi * rng.random(n)
    pos = np.column_stack([r * np.cos(phi), r * np.sin(phi), np.full(n, 7e-3)])
    ur = radial_sigma * rng.standard_normal(n)
    uz = u0 * (1.0 - (r / radius) ** 2) + noise * rng.standard_normal(n)
    vel = np.column_stack([ur * np.cos(phi), ur * np.sin(phi), uz])
    time = t0 + (t1 - t0) * rng.random(n)
    direction = np.ones(n, dtype=np.int8)  # recorder sign: all along +z
    ids = np.arange(n, dtype=np.int64)
    return {"id": ids, "time": time, "position": pos, "velocity": vel, "direction": direction}


@pytest.fixture
def disk_crossings():
    """The generator :func:`uniform_disk_crossings`."""
    return uniform_disk_crossings
