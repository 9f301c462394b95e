"""The run-time estimate of ``aajet check`` reproduces the measurements it is built from
(docs/performance.md) within its stated ± 50 %."""

import pytest

from aajet.config import load_case
from aajet.study.estimate import estimate_run_time, estimate_text


def test_quickstart_estimate_matches_the_measured_run():
    """Fresh install, 2 cores, 2026-12-22: 277 s (kernels compiled in ≈ 130 s, steady gas
    10 s, coupled run ≈ 125 s)."""
    case = load_case("quickstart")
    e = estimate_run_time(case, 4820, gas_cached=False, kernels_cached=False)
    assert e.coupling_steps == 8000  # 0.4 ms / (5 × 10 ns)
    assert e.total_s == pytest.approx(277.0, rel=0.5)
    cached = estimate_run_time(case, 4820, gas_cached=True, kernels_cached=True)
    assert cached.gas_s == 0.0 and cached.compile_s == 0.0
    assert cached.coupled_s == pytest.approx(125.0, rel=0.5)


def test_paper_case_estimate_counts_its_coupling_steps():
    """zhu2021_baseline: 1.5 ms in coupling steps of 10 DEM steps of 10 ns (100 ns)."""
    e = estimate_run_time(load_case("zhu2021_baseline"), 55692)
    assert e.coupling_steps == 15000


def test_paper_case_estimate_matches_a_measured_run():
    """zhu2021_baseline, 2026-12-22 on the shared 2-core machine (load 3–5): the steady gas
    349 s (262 implicit iterations); with it cached, the whole run 22 min 00 s (1,316 s inside
    aajet: 15,000 coupling steps, 750 gas updates)."""
    e = estimate_run_time(load_case("zhu2021_baseline"), 55692)
    assert e.gas_s == pytest.approx(349.0, rel=0.5)
    cached = estimate_run_time(load_case("zhu2021_baseline"), 55692, gas_cached=True)
    assert cached.total_s == pytest.approx(1316.0, rel=0.5)


def test_time_accurate_gas_costs_a_gas_step_per_cfl_step():
    """Explicit gas on the paper mesh: the CFL step (12.6 ns) holds one DEM step of 10 ns, so
    150,000 coupling steps with one gas step each, ≈ 3 h (performance.md)."""
    case = load_case("zhu2021_baseline", ['coupling.gas_stepping="time_accurate"'])
    e = estimate_run_time(case, 55692, gas_cached=True)
    assert e.coupling_steps == 150_000
    assert e.coupled_s == pytest.approx(3 * 3600, rel=0.5)
    assert "steady gas cached" in estimate_text(e)
