"""Fixed packed bed: pressure gradient of the coupled model vs the Ergun equation.

About 1,000 spheres (d = 1 mm) on a jittered lattice fill a 5 d × 5 d duct over 38 d at
ε = 0.45 and are held in place (ρ_p = 10¹² kg/m³, no gravity). Air enters through a
total-pressure inlet and leaves at ambient pressure; the gas is inviscid (slip side walls), so
the only resistance is the particle drag returned by the semi-resolved coupling (model B: the
gas carries −∇p, so in the steady bed −dp/dx = Σ_i F_B,i / V). Reference (S. Ergun, Chem. Eng.
Prog. 48 (1952) 89)::

    −dp/dx = 150 μ (1 − ε)² U / (ε³ d²) + 1.75 ρ (1 − ε) U² / (ε³ d)

with U the superficial velocity ṁ/(ρ A). The gas starts from an Ergun-like guess (uniform
mass flux, linear pressure) to shorten the acoustic transient; dp/dx (linear fit over the
middle half of the bed) and U are averaged over the second half of the run. Gidaspow's law is
Ergun's below ε = 0.8, so it must agree (tolerance 10 %); Di Felice's voidage function is a
different correlation, which at ε = 0.45 lies 12–15 % below Ergun at all three velocities
(xfail; a property of the closure, not of the coupling: the measured gradient matches the
Di Felice prediction itself to 3 %, the slowest case still relaxing from the Ergun guess).
"""

from __future__ import annotations

import numpy as np
import pytest

from aajet.coupling import CoupledModel, CouplingParams, drag_forces, drag_law_id
from aajet.dem import ParticleModel, ParticleParams, walls_from_mesh
from aajet.gas import GasModel, GasParams
from aajet.mesh.box import box_mesh

ERGUN_TOLERANCE = 0.10
CLOSURE_TOLERANCE = 0.03
D = 1e-3
EPS_BED = 0.45
N_SIDE, N_LAYERS = 5, 40
WIDTH = N_SIDE * D
BED_LENGTH = N_LAYERS * N_SIDE**2 * np.pi / 6.0 * D**3 / ((1.0 - EPS_BED) * WIDTH**2)
BED_START = 8 * D
N_STEPS = 700
P_AMBIENT = 101325.0
SIDES = {
    "x_min": ("inlet", "inlet"), "x_max": ("outlet", "outlet"),
    "y_min": ("side", "symmetry"), "y_max": ("side", "symmetry"),
    "z_min": ("side", "symmetry"), "z_max": ("side", "symmetry"),
}  # fmt: skip


def ergun(u_s: float, rho: float, mu: float, eps: float = EPS_BED, d: float = D) -> float:
    """−dp/dx [Pa/m] of the Ergun equation at superficial velocity ``u_s`` [m/s]."""
    viscous = 150.0 * mu * (1.0 - eps) ** 2 * u_s / (eps**3 * d**2)
    inertial = 1.75 * rho * (1.0 - eps) * u_s**2 / (eps**3 * d)
    return viscous + inertial


def closure(law: str, u_s: float, rho: float, mu: float, eps: float = EPS_BED) -> float:
    """−dp/dx [Pa/m] = n F_B(U/ε, ε) of a drag law in a uniform bed, n = (1 − ε)/V_p."""
    f, _ = drag_forces(drag_law_id(law), np.array([[u_s / eps, 0.0, 0.0]]), eps, rho, mu, D)
    return float(f[0, 0]) * (1.0 - eps) / (np.pi / 6.0 * D**3)


@pytest.fixture(scope="module")
def mesh():
    n_x = int(round((BED_START + BED_LENGTH + 8 * D) / D))
    return box_mesh([0.0, 0.0, 0.0], [n_x * D, WIDTH, WIDTH], (n_x, 2, 2), sides=SIDES)


def run_bed(mesh, law: str, u_target: float) -> dict[str, float]:
    rho, mu = 1.204, 1.813e-5
    gradient = ergun(u_target, rho, mu)
    p_in = P_AMBIENT + gradient * BED_LENGTH
    params = GasParams(
        viscous=False, turbulence="laminar",
        inlet_total_pressure=p_in + 0.5 * rho * (u_target / EPS_BED) ** 2,
    )  # fmt: skip
    gas = GasModel(mesh, params)
    rng = np.random.default_rng(3)
    ix, iy, iz = np.meshgrid(
        np.arange(N_LAYERS), np.arange(N_SIDE), np.arange(N_SIDE), indexing="ij"
    )
    pitch = BED_LENGTH / N_LAYERS
    pos = np.c_[BED_START + (ix.ravel() + 0.5) * pitch, (iy.ravel() + 0.5) * D,
                (iz.ravel() + 0.5) * D]  # fmt: skip
    pos += rng.uniform(-0.1, 0.1, pos.shape) * D
    pp = ParticleParams(
        diameter=D, density=1e12, gravity=(0.0, 0.0, 0.0), time_step=1e-6, mass_flow_rate=0.0,
        added_mass_coefficient=0.0,
    )  # fmt: skip
    dem = ParticleModel(pp, walls=walls_from_mesh(mesh), check_time_step=False)
    dem.insert_particles(pos)
    model = CoupledModel(mesh, gas, dem, CouplingParams(drag=law))
    model.initialise()
    x = mesh.cell_centres[:, 0]
    p0 = np.where(x < BED_START, p_in, p_in - gradient * (x - BED_START))
    p0 = np.where(x > BED_START + BED_LENGTH, P_AMBIENT, p0)
    u0 = np.zeros((mesh.n_cells, 3))
    u0[:, 0] = u_target / gas.void_fraction  # uniform mass flux ρ ε u
    gas.set_primitive(p0 / (params.gas_constant * params.ambient_temperature), u0, p0)
    core = (x > BED_START + 0.25 * BED_LENGTH) & (x < BED_START + 0.75 * BED_LENGTH)
    samples = []
    for step in range(N_STEPS):
        model.step()
        if step >= N_STEPS // 2:
            rho_core = float(gas.density[core].mean())
            u_s = -gas.mass_flow_rates()["inlet"] / (rho_core * WIDTH**2)
            slope = np.polyfit(x[core], gas.pressure[core], 1)[0]
            samples.append((u_s, -slope, rho_core))
    u_s, dpdx, rho_core = np.mean(samples, axis=0)
    mu_core = float(gas.viscosity[core].mean())
    return {
        "U": u_s, "dpdx": dpdx, "ergun": ergun(u_s, rho_core, mu_core),
        "closure": closure(law, u_s, rho_core, mu_core), "n_clipped": model.n_clipped_cells,
        "eps_gas": float(gas.void_fraction[core].mean()),
    }  # fmt: skip


VELOCITIES = (0.05, 0.3, 1.5)


@pytest.mark.parametrize("u_target", VELOCITIES)
@pytest.mark.parametrize("law", ["gidaspow", "di_felice"])
def test_packed_bed_pressure_drop(mesh, law, u_target, request):
    # measured vs Ergun: gidaspow +0.8 %, +0.4 %, +0.7 % (U = 0.055, 0.32, 1.57 m/s);
    # di_felice −13.9 %, −12.5 %, −11.2 % (U = 0.063, 0.36, 1.71 m/s), vs its own closure
    # +1.9 %, +0.7 %, +0.8 % (the closure itself is −15 %, −13 %, −12 % off Ergun)
    r = run_bed(mesh, law, u_target)
    assert r["n_clipped"] == 0
    assert abs(r["eps_gas"] - EPS_BED) < 0.01
    assert abs(r["dpdx"] / r["closure"] - 1.0) < CLOSURE_TOLERANCE, r
    if law == "di_felice" and abs(r["closure"] / r["ergun"] - 1.0) > ERGUN_TOLERANCE:
        request.applymarker(
            pytest.mark.xfail(
                reason="Di Felice's voidage function departs from Ergun by more than 10 % at "
                "ε = 0.45 at this Reynolds number (closure, not coupling)",
                strict=True,
            )
        )
    assert abs(r["dpdx"] / r["ergun"] - 1.0) < ERGUN_TOLERANCE, r
