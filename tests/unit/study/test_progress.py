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


def test_convergence_text_names_the_criterion_met_and_the_iterations():
    from aajet.study.progress import convergence_text

    residual = {"iterations": 274, "converged": True, "convergence_criterion": "residual",
                "residual": 9.88e-7, "steady_tolerance": 1e-6}  # fmt: skip
    assert convergence_text(residual) == (
        "converged after 274 iterations: density residual 9.9e-07 below "
        "gas.steady_tolerance = 1e-06"
    )
    assert convergence_text(residual, 23.2).startswith("converged after 274 iterations in 23 s:")
    flow = {"iterations": 5702, "converged": True, "convergence_criterion": "mass_flow",
            "residual": 2e-5, "mass_flow_change": 8.2e-5,
            "steady_mass_flow_change": 1e-4}  # fmt: skip
    assert convergence_text(flow) == (
        "converged after 5,702 iterations: inlet mass flow change 8.2e-05 below "
        "gas.steady_mass_flow_change = 0.0001"
    )
    limit = {"iterations": 500, "converged": False, "residual": 2.3e-5, "steady_tolerance": 1e-6}
    assert convergence_text(limit) == (
        "NOT converged after 500 iterations (the limit): density residual 2.3e-05, "
        "gas.steady_tolerance = 1e-06"
    )


def test_gas_bar_has_no_eta_and_ends_with_the_outcome(capsys):
    from types import SimpleNamespace

    from aajet.study.progress import GasProgress

    bar = GasProgress(500, True)
    bar(SimpleNamespace(iteration=20, residual=1e-3, imbalance=1e-4))
    bar.bar.refresh()  # tqdm skips redraws within 0.1 s
    bar.finish({"iterations": 274, "converged": True, "convergence_criterion": "residual",
                "residual": 9.88e-7, "steady_tolerance": 1e-6})  # fmt: skip
    err = capsys.readouterr().err
    frames = [frame.strip() for frame in err.replace("\r", "\n").splitlines() if frame.strip()]
    assert "20 of at most 500 iterations" in err and "density residual 1.00e-03" in err
    assert "ETA" not in err and "<" not in err  # no time to the limit
    assert frames[-1].startswith(
        "gas steady state converged after 274 iterations: density residual 9.9e-07 below "
        "gas.steady_tolerance = 1e-06 ["
    )
    bar.close()  # idempotent
    silent = GasProgress(500, False)
    silent(SimpleNamespace(iteration=20, residual=1e-3, imbalance=1e-4))
    silent.finish({"iterations": 20, "converged": False, "residual": 1e-3})
    assert capsys.readouterr().err == ""
