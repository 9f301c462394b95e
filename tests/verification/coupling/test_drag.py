"""Drag laws against values computed here from the published formulas.

Each reference below is written out from the paper's formula (not by calling aajet) at three
(Re, ε) points per law; every law must also reduce to its single-sphere form at ε = 1.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from aajet.coupling.drag import DRAG_LAWS, di_felice, drag_coefficient, drag_forces, drag_law_id

RHO = 5.0  # gas density [kg/m³] (nozzle, ~0.4 MPa)
MU = 1.8e-5  # air viscosity [Pa s]
D = 27e-6  # particle diameter [m]
V_P = math.pi / 6.0 * D**3


def slip_for(re: float, eps: float, with_eps: bool = True) -> float:
    """|U_r| giving Re = (ε) ρ d |U_r| / μ."""
    return re * MU / ((eps if with_eps else 1.0) * RHO * D)


# ---------------------------------------------------------------------- references
def ref_di_felice(u, eps, model_a=False, stokes=False):
    """Zhu et al. 2021 Eqs. 11–13 (Di Felice 1994, Dallavalle C_d)."""
    re = eps * RHO * D * u / MU
    cd = 24.0 / re if (stokes and re <= 1.0) else (0.63 + 4.8 / math.sqrt(re)) ** 2
    chi = 3.7 - 0.65 * math.exp(-((1.5 - math.log10(re)) ** 2) / 2.0)
    expo = (2.0 - chi) if model_a else (1.0 - chi)
    return 1.0 / 8.0 * cd * RHO * math.pi * D**2 * u * u * eps**expo


def ref_schiller_naumann(u, eps, model_a=False):
    re = RHO * D * u / MU
    cd = 24.0 / re * (1.0 + 0.15 * re**0.687) if re < 1000.0 else 0.44
    f = math.pi / 8.0 * cd * RHO * D**2 * u * u
    return f if model_a else f / eps


def ref_gidaspow(u, eps, model_a=False):
    """Gidaspow (1994): β_g per mixture volume, force per particle = β_g V_p/(1 − ε) |U_r|."""
    phi = 1.0 - eps
    if eps < 0.8:
        beta_g = 150.0 * phi**2 * MU / (eps * D**2) + 1.75 * phi * RHO * u / D
    else:
        re = eps * RHO * D * u / MU
        cd = 24.0 / re * (1.0 + 0.15 * re**0.687) if re < 1000.0 else 0.44
        beta_g = 0.75 * cd * eps * phi * RHO * u / D * eps**-2.65
    f = beta_g * V_P / phi * u
    return f if model_a else f / eps


def ref_beetstra(u, eps, model_a=False):
    """Beetstra et al. (2007) Eq. 16; F_d = 3π μ d ε F |U_r|."""
    phi = 1.0 - eps
    re = eps * RHO * D * u / MU
    big_f = (
        10.0 * phi / eps**2
        + eps**2 * (1.0 + 1.5 * math.sqrt(phi))
        + 0.413 * re / (24.0 * eps**2)
        * (1.0 / eps + 3.0 * eps * phi + 8.4 * re**-0.343)
        / (1.0 + 10.0 ** (3.0 * phi) * re ** (-(1.0 + 4.0 * phi) / 2.0))
    )  # fmt: skip
    f = 3.0 * math.pi * MU * D * eps * big_f * u
    return f if model_a else f / eps


def ref_koch_hill(u, eps, model_a=False):
    """Koch & Hill (2001) fits; β_g = 18 μ ε² φ (F0 + F3 Re_r)/d², Re_r = radius-based Re."""
    phi = 1.0 - eps
    re_radius = eps * RHO * (D / 2.0) * u / MU
    if phi < 0.4:
        f0 = (1 + 3 * math.sqrt(phi / 2) + 135 / 64 * phi * math.log(phi) + 16.14 * phi) / (
            1 + 0.681 * phi - 8.48 * phi**2 + 8.16 * phi**3
        )
    else:
        f0 = 10.0 * phi / eps**3
    f3 = 0.0673 + 0.212 * phi + 0.0232 / eps**5
    beta_g = 18.0 * MU * eps**2 * phi * (f0 + f3 * re_radius) / D**2
    f = beta_g * V_P / phi * u
    return f if model_a else f / eps


REFERENCES = {
    "di_felice": (ref_di_felice, True),
    "schiller_naumann": (ref_schiller_naumann, False),
    "gidaspow": (ref_gidaspow, True),
    "beetstra": (ref_beetstra, True),
    "koch_hill": (ref_koch_hill, True),
}
# (Re, ε): low Re; the Di Felice χ minimum / Ergun (ε < 0.8) / Koch–Hill φ ≥ 0.4; nozzle Re
POINTS = [(0.5, 0.95), (31.6, 0.55), (1500.0, 0.99)]


@pytest.mark.parametrize("name", list(DRAG_LAWS))
@pytest.mark.parametrize("re, eps", POINTS)
@pytest.mark.parametrize("model_a", [False, True])
def test_drag_against_hand_values(name, re, eps, model_a):
    ref, with_eps = REFERENCES[name]
    u = slip_for(re, eps, with_eps)
    law = drag_law_id(name)
    beta = drag_coefficient(law, u, eps, RHO, MU, D, model_a, False)
    assert beta * u == pytest.approx(ref(u, eps, model_a=model_a), rel=1e-12)


@pytest.mark.parametrize("name", list(DRAG_LAWS))
def test_model_a_is_eps_times_model_b(name):
    law = drag_law_id(name)
    for re, eps in POINTS:
        u = slip_for(re, eps)
        b_a = drag_coefficient(law, u, eps, RHO, MU, D, True, False)
        b_b = drag_coefficient(law, u, eps, RHO, MU, D, False, False)
        assert b_a == pytest.approx(eps * b_b, rel=1e-14)


@pytest.mark.parametrize("re", [0.01, 0.5, 20.0, 300.0, 1500.0])
def test_single_sphere_limit(re):
    """At ε = 1 every law is its own single-sphere law."""
    u = slip_for(re, 1.0)
    stokes = 3.0 * math.pi * MU * D * u
    dallavalle = math.pi / 8.0 * (0.63 + 4.8 / math.sqrt(re)) ** 2 * RHO * D**2 * u * u
    cd_sn = 24.0 / re * (1.0 + 0.15 * re**0.687) if re < 1000.0 else 0.44
    schiller = math.pi / 8.0 * cd_sn * RHO * D**2 * u * u
    beetstra = stokes * (1.0 + 0.413 * re / 24.0 * (1 + 8.4 * re**-0.343) / (1 + re**-0.5))
    koch_hill = stokes * (1.0 + 0.5 * (0.0673 + 0.0232) * re)  # dilute limit of the fit
    expected = {
        "di_felice": dallavalle,
        "schiller_naumann": schiller,
        "gidaspow": schiller,  # Wen–Yu at ε = 1
        "beetstra": beetstra,
        "koch_hill": koch_hill,
    }
    for name, value in expected.items():
        beta = drag_coefficient(drag_law_id(name), u, 1.0, RHO, MU, D, False, False)
        assert beta * u == pytest.approx(value, rel=1e-12), name
    # and the Stokes limit Re → 0 of the laws with a Stokes regime
    u0 = slip_for(1e-7, 1.0)
    for name in ("schiller_naumann", "gidaspow", "beetstra", "koch_hill"):
        beta = drag_coefficient(drag_law_id(name), u0, 1.0, RHO, MU, D, False, False)
        assert beta == pytest.approx(3.0 * math.pi * MU * D, rel=1e-3), name


def test_di_felice_chi_and_stokes_branch():
    assert di_felice.chi(10**1.5) == pytest.approx(3.05, abs=1e-14)
    for re in (1e-4, 1e7):
        assert di_felice.chi(re) == pytest.approx(3.7, abs=1e-6)
    assert 3.05 < di_felice.chi(10.0) < 3.7
    # 24/Re for Re ≤ 1 when switched on; Dallavalle otherwise (29.6 vs 24 at Re = 1)
    eps = 0.9
    for re in (0.2, 1.0, 3.0):
        u = slip_for(re, eps)
        law = drag_law_id("di_felice")
        on = drag_coefficient(law, u, eps, RHO, MU, D, False, True) * u
        assert on == pytest.approx(ref_di_felice(u, eps, stokes=True), rel=1e-12)
    u = slip_for(1.0, eps)
    ratio = drag_coefficient(law, u, eps, RHO, MU, D, False, False) / drag_coefficient(
        law, u, eps, RHO, MU, D, False, True
    )
    assert ratio == pytest.approx((0.63 + 4.8) ** 2 / 24.0, rel=1e-12)


def test_zero_slip_is_finite():
    for name in DRAG_LAWS:
        beta = drag_coefficient(drag_law_id(name), 0.0, 0.9, RHO, MU, D, False, False)
        assert np.isfinite(beta) and beta > 0.0, name


def test_vectorised_forces_and_registry():
    rng = np.random.default_rng(2)
    u_rel = rng.normal(0.0, 100.0, (20, 3))
    eps = rng.uniform(0.5, 1.0, 20)
    for name in DRAG_LAWS:
        law = drag_law_id(name)
        force, beta = drag_forces(law, u_rel, eps, RHO, MU, D)
        for i in range(20):
            b = drag_coefficient(law, np.linalg.norm(u_rel[i]), eps[i], RHO, MU, D, False, False)
            assert beta[i] == pytest.approx(b, rel=1e-14)
        np.testing.assert_allclose(force, beta[:, None] * u_rel, rtol=1e-15)
    with pytest.raises(ValueError, match="di_felice, schiller_naumann, gidaspow"):
        drag_law_id("stokes")
