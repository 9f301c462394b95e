"""Observed order of accuracy on a smooth nonlinear simple wave (exact by characteristics)."""

import numpy as np
import pytest

from aajet.gas import GasModel, GasParams
from aajet.gas.reference.simple_wave import SimpleWave

WAVE = SimpleWave(amplitude=0.1, x_a=0.1, x_b=0.5)
T_END = 0.3  # breaking time 0.82
MESHES = (100, 200, 400)
#: acceptance: observed order ≥ 1.8 on three meshes
MIN_ORDER = 1.8


def l1_error(strip, n: int, flux: str, limiter: str) -> float:
    mesh = strip(n)
    params = GasParams(
        viscous=False, turbulence="laminar", flux=flux, limiter=limiter, cfl=0.8,
        ambient_pressure=1.0, ambient_temperature=1.0 / 287.05,
    )  # fmt: skip
    model = GasModel(mesh, params)
    x = model.stencil.cell_centre[:, 0]
    order = np.argsort(x)
    edges = np.linspace(0.0, 1.0, n + 1)
    rho0, u0, p0 = WAVE.cell_averages(edges, 0.0)
    rho, p, u = np.empty(n), np.empty(n), np.zeros((n, 3))
    rho[order], p[order], u[order, 0] = rho0, p0, u0
    model.set_primitive(rho, u, p)
    while model.time < T_END - 1e-14:
        model.step(min(model.stable_time_step(), T_END - model.time))
    rho_exact, _, _ = WAVE.cell_averages(edges, T_END)
    return float(np.abs(model.density[order] - rho_exact).mean())


@pytest.mark.parametrize("flux", ["ausm_plus_up", "hllc", "rusanov"])
def test_observed_order_at_least_1_8(strip, flux, record_property):
    # default scheme (linear LSQ reconstruction, Venkatakrishnan K = 5, SSP-RK3); measured
    # with AUSM+-up: errors 5.1e-4, 1.4e-4, 3.5e-5 → orders 1.87, 2.01
    errors = np.array([l1_error(strip, n, flux, "venkatakrishnan") for n in MESHES])
    orders = np.log2(errors[:-1] / errors[1:])
    record_property("errors", errors.tolist())
    record_property("orders", orders.tolist())
    assert np.all(orders >= MIN_ORDER), (errors, orders)


def test_unlimited_reconstruction_is_second_order(strip):
    errors = np.array([l1_error(strip, n, "ausm_plus_up", "none") for n in MESHES])
    orders = np.log2(errors[:-1] / errors[1:])
    assert np.all(orders >= 1.9), (errors, orders)


def test_first_order_reconstruction_is_first_order(strip):
    # the first-order option converges at order ≈ 1 (0.7–1.2 on these meshes)
    errs = []
    for n in MESHES:
        mesh = strip(n)
        params = GasParams(
            viscous=False, turbulence="laminar", reconstruction="first_order",
            ambient_pressure=1.0, ambient_temperature=1.0 / 287.05,
        )  # fmt: skip
        model = GasModel(mesh, params)
        x = model.stencil.cell_centre[:, 0]
        order = np.argsort(x)
        edges = np.linspace(0.0, 1.0, n + 1)
        rho0, u0, p0 = WAVE.cell_averages(edges, 0.0)
        rho, p, u = np.empty(n), np.empty(n), np.zeros((n, 3))
        rho[order], p[order], u[order, 0] = rho0, p0, u0
        model.set_primitive(rho, u, p)
        while model.time < T_END - 1e-14:
            model.step(min(model.stable_time_step(), T_END - model.time))
        rho_exact, _, _ = WAVE.cell_averages(edges, T_END)
        errs.append(np.abs(model.density[order] - rho_exact).mean())
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all((orders > 0.6) & (orders < 1.3)), orders
