"""The implicit steady solver on the default case (``aajet run``'s quickstart: the paper's
nozzle and operating point on a coarse mesh, k–ε with wall functions).

Acceptance: the RMS density residual falls to 10⁻⁶ of its maximum within 300 nonlinear
iterations, on its own (no explicit fallback), and the air mass flow is the Fanno value of
physics.md §6 (0.083 g/s at 0.60 MPa gauge) within the 7 % of the explicit solver's checks
(test_gas_paper_nozzle). The explicit solver's own mass flow on this mesh, 0.08144 g/s after
its 5,701 iterations, is compared in benchmarks/gas_steady.py (docs/performance.md), not here:
it takes a minute more.
"""

from __future__ import annotations

import pytest

from aajet.config import load_case
from aajet.gas import GasModel, GasParams
from aajet.gas.initial import nozzle_initial_guess
from aajet.mesh import build_mesh

FANNO_060 = 0.083e-3  # kg/s, physics.md §6
MASS_FLOW_TOLERANCE = 0.07


@pytest.fixture(scope="module")
def quickstart_steady():
    case = load_case("quickstart")
    model = GasModel(build_mesh(case.mesh), GasParams.from_config(case))
    nozzle_initial_guess(model, float(case.mesh.nozzle_length))
    result = model.solve_steady(mass_flow_change=0.0)  # the residual test only
    return model, result


def test_quickstart_reaches_the_residual_tolerance_within_300_iterations(
    quickstart_steady, record_property
):
    # measured 2026-12-22: 250 iterations, 22–28 s on a loaded 2-core machine (301 before the
    # CFL ceiling could rise again after a cut)
    model, result = quickstart_steady
    record_property("iterations", result.iterations)
    record_property("wall_time_s", result.wall_time_s)
    assert result.solver == "implicit"
    assert result.converged and result.criterion == "residual"
    assert result.residual < 1e-6
    assert result.iterations <= 300


def test_quickstart_implicit_mass_flow_against_fanno(quickstart_steady, record_property):
    model, _ = quickstart_steady
    mdot = -model.mass_flow_rates()["inlet"]
    record_property("air_mass_flow_rate", mdot)
    assert abs(mdot / FANNO_060 - 1.0) < MASS_FLOW_TOLERANCE
