"""The coupled bar's ETA: none while it would be meaningless, then the windowed rate."""

import pytest

from aajet.study.progress import (
    MIN_WINDOW_S,
    RATE_WINDOW_S,
    EtaEstimate,
    format_duration,
)


def test_no_eta_before_the_window_and_the_progress_are_enough():
    eta = EtaEstimate(0.0, 1e-3)
    assert eta.remaining() is None
    eta.add(0.0, 0.0)
    eta.add(MIN_WINDOW_S / 2, 1e-4)  # 10 % done, but only 5 s of data
    assert eta.remaining() is None
    eta = EtaEstimate(0.0, 1e-3)
    eta.add(0.0, 0.0)
    eta.add(2 * MIN_WINDOW_S, 1e-5)  # 20 s of data, but only 1 % done
    assert eta.remaining() is None


def test_eta_follows_the_recent_rate_not_the_compilation_at_the_start():
    """60 s of compilation for the first 1 µs, then 1 µs per second: once the slow start has
    left the window, the ETA is the remaining time at the steady rate."""
    eta = EtaEstimate(0.0, 400e-6)
    eta.add(60.0, 1e-6)
    wall, t = 60.0, 1e-6
    for _ in range(int(2 * RATE_WINDOW_S)):
        wall, t = wall + 1.0, t + 1e-6
        eta.add(wall, t)
    assert eta.remaining() == pytest.approx((400e-6 - t) / 1e-6, rel=1e-9)
    # from the start of this session (a resumed run at 200 µs) the progress test is relative
    resumed = EtaEstimate(200e-6, 400e-6)
    resumed.add(0.0, 200e-6)
    resumed.add(20.0, 210e-6)
    assert resumed.remaining() == pytest.approx(190e-6 / 10e-6 * 20.0, rel=1e-9)


def test_format_duration():
    assert format_duration(37.4) == "37 s"
    assert format_duration(248) == "4 min 08 s"
    assert format_duration(3900) == "1 h 05 min"
