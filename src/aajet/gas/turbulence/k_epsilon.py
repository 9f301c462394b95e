"""``k_epsilon``: the standard k–ε model (paper Eqs. 7, 9, 10; Eq. 9's sink read as −ε_g ρ ε).

Launder & Spalding, Comput. Methods Appl. Mech. Eng. 3 (1974) 269; constants and the
compressible source terms as OpenFOAM ``kEpsilon.C`` (OpenFOAM-2.3.x,
src/TurbulenceModels/turbulenceModels/RAS/kEpsilon): C_μ = 0.09, C₁ = 1.44, C₂ = 1.92,
C₃ = 0, σ_k = 1.0, σ_ε = 1.3, with ε_g the gas volume fraction:

    μ_t = ρ C_μ k²/ε                                                    (Eq. 7)
    G = μ_t (2 S:S − ⅔ (∇·u)²)     (= μ_t dev(2 sym ∇u) : ∇u)
    ∂(ε_gρk)/∂t + ∇·(ε_gρku) = ∇·[ε_g(μ + μ_t/σ_k)∇k] + ε_g(G − ⅔ρk∇·u − ρε)      (Eq. 9)
    ∂(ε_gρε)/∂t + ∇·(ε_gρεu) = ∇·[ε_g(μ + μ_t/σ_ε)∇ε]
                               + ε_g[C₁Gε/k − (⅔C₁ − C₃)ρε∇·u − C₂ρε²/k]        (Eq. 10)

Positivity: the destruction terms (−ρε, −C₂ρε²/k and the compressive parts of the ∇·u terms)
are integrated point-implicitly in the stage update, q_new = q*/(1 + b Δt D), and k, ε are
bounded below by floors. Realisability: ν_t ≤ k/(3 λ_max), λ_max the largest eigenvalue of the
deviatoric strain rate, so that the Boussinesq normal stresses ⅔k − 2ν_t λ stay ≥ 0
(Schumann, Phys. Fluids 20 (1977) 721). Since λ_max ≤ √(2/3) |S_dev|, this is never stricter
than Durbin's time-scale bound ν_t ≤ α k/(√6 |S_dev|) with α = 1 (Int. J. Heat Fluid Flow 17
(1996) 89). In simple shear (λ_max = S/2) it acts only when S k/ε > 2/(3 C_μ) = 7.4, i.e. not
in equilibrium shear layers, where S k/ε = C_μ^{-1/2} = 3.3.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

NAME = "k_epsilon"
ID = 1
N_EQUATIONS = 2

C_MU = 0.09
C1 = 1.44
C2 = 1.92
C3 = 0.0
SIGMA_K = 1.0
SIGMA_EPS = 1.3


@nb.njit(cache=True, error_model="numpy", inline="always")
def strain_invariants(g: np.ndarray) -> tuple[float, float, float]:
    """(2 S:S − ⅔(∇·u)², ∇·u, λ_max of dev S) from the velocity gradient rows g[1..3].

    ``g`` is one cell's gradient array (n_var, 3); rows 1–3 hold ∇u_x, ∇u_y, ∇u_z.
    λ_max by the trigonometric eigenvalue formula of a symmetric 3×3 matrix (Smith,
    Commun. ACM 4 (1961) 168).
    """
    s11 = g[1, 0]
    s22 = g[2, 1]
    s33 = g[3, 2]
    s12 = 0.5 * (g[1, 1] + g[2, 0])
    s13 = 0.5 * (g[1, 2] + g[3, 0])
    s23 = 0.5 * (g[2, 2] + g[3, 1])
    div = s11 + s22 + s33
    third = div / 3.0
    d11 = s11 - third
    d22 = s22 - third
    d33 = s33 - third
    off2 = s12 * s12 + s13 * s13 + s23 * s23
    # 2 S_dev : S_dev = 2 S:S − ⅔ (∇·u)²
    two_dd = 2.0 * (d11 * d11 + d22 * d22 + d33 * d33 + 2.0 * off2)
    p2 = d11 * d11 + d22 * d22 + d33 * d33 + 2.0 * off2
    if p2 <= 1e-300:
        return two_dd, div, 0.0
    p = math.sqrt(p2 / 6.0)
    b11 = d11 / p
    b22 = d22 / p
    b33 = d33 / p
    b12 = s12 / p
    b13 = s13 / p
    b23 = s23 / p
    det = (
        b11 * (b22 * b33 - b23 * b23)
        - b12 * (b12 * b33 - b23 * b13)
        + b13 * (b12 * b23 - b22 * b13)
    )
    r = min(max(0.5 * det, -1.0), 1.0)
    phi = math.acos(r) / 3.0
    return two_dd, div, 2.0 * p * math.cos(phi)


@nb.njit(cache=True, error_model="numpy", inline="always")
def cell_eddy_viscosity(
    rho: float, k: float, e: float, g: np.ndarray, realisability: bool
) -> float:
    """μ_t = ρ C_μ k²/ε [Pa s] of one cell, bounded by ρ k/(3 λ_max) when ``realisability``
    (``g`` the cell's gradient array, see :func:`strain_invariants`)."""
    mt = rho * C_MU * k * k / e
    if realisability and mt > 0.0:
        # λ_max ≤ √(2/3)|S_dev|, so ρk/(3√(2/3)|S_dev|) ≤ the bound: when μ_t is below
        # it, i.e. 6 |S_dev|² μ_t² ≤ (ρk)² (0.999: margin for round-off), the bound
        # cannot act and the eigenvalue (acos, cos) is not needed
        s12 = 0.5 * (g[1, 1] + g[2, 0])
        s13 = 0.5 * (g[1, 2] + g[3, 0])
        s23 = 0.5 * (g[2, 2] + g[3, 1])
        third = (g[1, 0] + g[2, 1] + g[3, 2]) / 3.0
        d11 = g[1, 0] - third
        d22 = g[2, 1] - third
        d33 = g[3, 2] - third
        sdev2 = d11 * d11 + d22 * d22 + d33 * d33 + 2.0 * (s12 * s12 + s13 * s13 + s23 * s23)
        if 6.0 * sdev2 * mt * mt <= 0.999 * (rho * k) ** 2:
            return mt
        _, _, lam = strain_invariants(g)
        if lam > 0.0:
            bound = rho * k / (3.0 * lam)
            if mt > bound:
                mt = bound
    return mt


@nb.njit(cache=True, parallel=True, error_model="numpy")
def eddy_viscosity(w: np.ndarray, grad: np.ndarray, realisability: bool, mu_t: np.ndarray) -> None:
    """μ_t [Pa s] of every cell (:func:`cell_eddy_viscosity`)."""
    for c in nb.prange(w.shape[0]):
        mu_t[c] = cell_eddy_viscosity(w[c, 0], w[c, 5], w[c, 6], grad[c], realisability)


@nb.njit(cache=True, error_model="numpy", inline="always")
def sources(
    rho: float, k: float, eps: float, mu_t: float, g: np.ndarray, void: float,
    production_override: float,
) -> tuple[float, float, float, float]:  # fmt: skip
    """Explicit sources and implicit destruction rates of ε_gρk and ε_gρε.

    Returns (S_k, S_ε, D_k, D_ε): R_k = S_k − D_k q_k, R_ε = S_ε − D_ε q_ε, with
    q = ε_gρ(k, ε), S in kg/(m s³) and kg/(m s⁴), D in 1/s. ``production_override`` ≥ 0
    replaces G (the wall-function production of wall cells).
    """
    two_dd, div, _ = strain_invariants(g)
    prod = mu_t * two_dd if production_override < 0.0 else production_override
    ratio = eps / k
    ck = 2.0 / 3.0 * div  # ⅔∇·u
    ce = (2.0 / 3.0 * C1 - C3) * div  # (⅔C₁ − C₃)∇·u
    s_k = void * (prod + max(-ck, 0.0) * rho * k)
    s_e = void * (C1 * prod * ratio + max(-ce, 0.0) * rho * eps)
    d_k = ratio + max(ck, 0.0)
    d_e = C2 * ratio + max(ce, 0.0)
    return s_k, s_e, d_k, d_e
