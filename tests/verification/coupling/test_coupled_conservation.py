"""Momentum and energy of gas + particles in a closed box over 1,000 coupled steps.

Three particles (d = 20 µm, ρ_p = 100 kg/m³, C_A = 0, no gravity) move at 1–10 m/s through air
at rest in a closed 120 × 4 × 4-cell box of inviscid (slip) walls. What is conserved and why
(docs/validation.md, Coupling):

* Energy: slip walls do no work, so the gas total energy Σ ε ρ E V plus the particle kinetic
  energy is constant when the exchange is exact: the gas receives −F·ū_p with ū_p = Δx_p/Δt,
  which equals the work F·Δx_p of the constant force over the velocity-Verlet sub-steps.
* Momentum along x: the walls push on the gas only through the pressure, and with a gas step
  of 1/10 of the CFL step the pressure disturbance travels ~27 cells in 1,000 steps, so the
  x-walls (60 cells from the particles) see the ambient pressure from both sides and exert no
  net x-force; the y/z walls exert none in x. So Σ m_p u_p,x + Σ ε ρ u_x V is conserved, the
  y and z components are not (their walls are reached).

With the void fraction fed back to the gas (the default), the pressure work of the particle
phase is the face flux −∇·(p s), s = (1 − ε) ū_p (:mod:`aajet.gas.face_fluxes`), and the energy
exchanged is the work of the whole fluid force (model A: drag and −V_p∇p), so the energy of
gas + particles is conserved to round-off in both models; the check fails when the drag-work
source is removed (the particles' kinetic-energy change then appears as an error of ~2e-7 of
the total, 10⁵ times the tolerance). x-momentum holds to ~4e-11 in model B; in model A it is
not conserved discretely (3e-5: the particles' interpolated −V_p∇p and the gas's −ε∇p are
different discretisations) and is guarded only.
"""

from __future__ import annotations

import numpy as np
import pytest

from aajet.coupling import CoupledModel, CouplingParams
from aajet.dem import ParticleModel, ParticleParams, walls_from_mesh
from aajet.gas import GasModel, GasParams
from aajet.mesh.box import box_mesh

TOLERANCE = 1e-10
DX = 30e-6
N_X = 120
N_STEPS = 1000


def setup(feedback: bool, pressure_term: str = "model_b"):
    mesh = box_mesh([0.0, 0.0, 0.0], [N_X * DX, 4 * DX, 4 * DX], (N_X, 4, 4))
    gas = GasModel(
        mesh, GasParams(viscous=False, turbulence="laminar", pressure_term=pressure_term)
    )
    dt = 0.1 * gas.stable_time_step()
    pp = ParticleParams(
        diameter=20e-6, density=100.0, added_mass_coefficient=0.0, gravity=(0.0, 0.0, 0.0),
        time_step=dt, mass_flow_rate=0.0,
    )  # fmt: skip
    dem = ParticleModel(pp, walls=walls_from_mesh(mesh), check_time_step=False)
    x_mid = 0.5 * N_X * DX
    dem.insert_particles(
        np.array(
            [
                [x_mid, 2.0 * DX, 2.0 * DX],
                [x_mid + 3 * DX, 1.7 * DX, 2.2 * DX],
                [x_mid - 3 * DX, 2.3 * DX, 1.9 * DX],
            ]
        ),  # fmt: skip
        velocity=np.array([[10.0, 1.0, 0.5], [-5.0, 0.3, -1.0], [7.0, -2.0, 0.2]]),
    )
    params = CouplingParams(
        gas_time_step=dt, void_fraction_feedback=feedback, model_a=pressure_term == "model_a"
    )
    model = CoupledModel(mesh, gas, dem, params)
    model.initialise()  # the particles' volume is part of the initial state
    return mesh, gas, dem, model


def totals(mesh, gas, dem):
    s, vol = dem.state, np.abs(mesh.cell_volumes)
    n = s.n
    momentum = (s.mass[:n, None] * s.velocity[:n]).sum(axis=0) + gas.q[:, 1:4].T @ vol
    return momentum, dem.kinetic_energy() + float(gas.q[:, 4] @ vol), float(gas.q[:, 0] @ vol)


def run(feedback: bool, pressure_term: str = "model_b") -> dict[str, float]:
    mesh, gas, dem, model = setup(feedback, pressure_term)
    vol = np.abs(mesh.cell_volumes)
    p0, e0, m0 = totals(mesh, gas, dem)
    k0 = dem.kinetic_energy()
    source_work = 0.0
    for _ in range(N_STEPS):
        dt = model.step()
        source_work += float(gas.energy_source @ vol) * dt  # energy returned to the gas [J]
    p1, e1, m1 = totals(mesh, gas, dem)
    dk = dem.kinetic_energy() - k0
    return {
        "momentum_x": abs(p1[0] - p0[0]) / abs(p0[0]),
        "energy": abs(e1 - e0) / e0,
        "energy_vs_exchange": abs(e1 - e0) / abs(dk),
        "exchange": abs(source_work + dk) / abs(dk),
        "mass": abs(m1 - m0) / m0,
        "exchanged_fraction": abs(dk) / k0,
    }


def test_closed_box_exchange_conserves_momentum_and_energy():
    # measured: x-momentum 6.4e-12, energy 4.9e-14 of the total (2.3e-7 of the energy
    # exchanged: the gas's own round-off on its internal energy), exchange bookkeeping 5.5e-14,
    # mass 3.7e-14; 7 % of the particles' kinetic energy goes to the gas
    r = run(feedback=False)
    assert r["exchanged_fraction"] > 0.01  # the coupling did transfer something
    assert r["momentum_x"] < TOLERANCE, r
    assert r["energy"] < TOLERANCE, r
    assert r["exchange"] < TOLERANCE, r
    assert r["mass"] < 1e-12, r


@pytest.mark.parametrize("pressure_term", ["model_b", "model_a"])
def test_closed_box_with_void_fraction_feedback(pressure_term):
    # measured model B: x-momentum 3.9e-11, energy 4.9e-14 of the total (2.3e-7 of the
    # exchange), exchange 5.5e-15, mass 3.9e-14; model A: x-momentum 3.2e-5, energy 5.0e-14
    r = run(feedback=True, pressure_term=pressure_term)
    assert r["exchanged_fraction"] > 0.01
    assert r["exchange"] < TOLERANCE, r
    assert r["mass"] < 1e-12, r
    assert r["energy"] < 1e-12, r
    assert r["momentum_x"] < (1e-9 if pressure_term == "model_b" else 1e-3), r


@pytest.mark.parametrize("pressure_term", ["model_b", "model_a"])
def test_energy_check_fails_without_the_drag_work(monkeypatch, pressure_term):
    import aajet.coupling.model as coupled

    def no_work(offsets, cells, weights, forces, velocities, volumes):
        return np.zeros(np.asarray(volumes).shape[0])

    monkeypatch.setattr(coupled, "drag_work_source", no_work)
    r = run(feedback=True, pressure_term=pressure_term)
    assert r["energy"] > 1e3 * 1e-12, r  # the particles' kinetic energy is then unaccounted
