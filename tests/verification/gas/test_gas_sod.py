"""Sod's shock tube against the exact Riemann solution (Toro 2009, ch. 4), every flux."""

import numpy as np
import pytest

from aajet.gas import GasModel, GasParams
from aajet.gas.reference.exact_riemann import RiemannState, cell_averages

LEFT = RiemannState(1.0, 0.0, 1.0)
RIGHT = RiemannState(0.125, 0.0, 0.1)
T_END = 0.2
#: acceptance: L1 density error below 1 % at 400 cells
TOLERANCE = 0.01


def run_sod(strip, n: int, flux: str) -> tuple[float, float]:
    """Relative and absolute L1 density errors at t = 0.2 on n cells of [0, 1]."""
    mesh = strip(n)
    params = GasParams(
        viscous=False, turbulence="laminar", flux=flux, cfl=0.8,
        ambient_pressure=1.0, ambient_temperature=1.0 / 287.05,
    )  # fmt: skip
    model = GasModel(mesh, params)
    x = model.stencil.cell_centre[:, 0]
    left = x < 0.5
    model.set_primitive(
        np.where(left, LEFT.rho, RIGHT.rho), np.zeros((n, 3)), np.where(left, LEFT.p, RIGHT.p)
    )
    while model.time < T_END - 1e-14:
        model.step(min(model.stable_time_step(), T_END - model.time))
    order = np.argsort(x)
    rho_exact, _, _ = cell_averages(LEFT, RIGHT, 1.4, np.linspace(0.0, 1.0, n + 1), 0.5, T_END)
    diff = np.abs(model.density[order] - rho_exact)
    return float(diff.sum() / rho_exact.sum()), float(diff.mean())


@pytest.mark.parametrize("flux", ["ausm_plus_up", "hllc", "rusanov"])
def test_sod_l1_density_error_below_one_percent(strip, flux, record_property):
    # relative L1 = ∫|ρ − ρ_exact| dx / ∫ρ_exact dx; measured 0.31 % (AUSM+-up), 0.28 % (HLLC),
    # 0.37 % (Rusanov) with the default linear reconstruction and Venkatakrishnan limiter
    rel, absolute = run_sod(strip, 400, flux)
    record_property("l1_relative", rel)
    record_property("l1_absolute", absolute)
    assert rel < TOLERANCE


def test_sod_first_order_is_worse(strip):
    # sanity of the reconstruction switch: first order is more diffusive than linear
    params_err = {}
    for recon in ("linear", "first_order"):
        mesh = strip(100)
        params = GasParams(
            viscous=False, turbulence="laminar", reconstruction=recon,
            ambient_pressure=1.0, ambient_temperature=1.0 / 287.05,
        )  # fmt: skip
        model = GasModel(mesh, params)
        x = model.stencil.cell_centre[:, 0]
        left = x < 0.5
        model.set_primitive(
            np.where(left, 1.0, 0.125), np.zeros((100, 3)), np.where(left, 1.0, 0.1)
        )
        while model.time < T_END - 1e-14:
            model.step(min(model.stable_time_step(), T_END - model.time))
        rho_exact, _, _ = cell_averages(LEFT, RIGHT, 1.4, np.linspace(0.0, 1.0, 101), 0.5, T_END)
        params_err[recon] = np.abs(model.density[np.argsort(x)] - rho_exact).mean()
    assert params_err["first_order"] > 1.5 * params_err["linear"]
