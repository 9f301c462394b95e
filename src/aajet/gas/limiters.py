"""Slope limiters of the linear reconstruction: ``venkatakrishnan`` and ``none``.

Venkatakrishnan, "Convergence to steady state solutions of the Euler equations on unstructured
grids with limiters", J. Comput. Phys. 118 (1995) 120–130, Eq. (5): for each face f of cell c
with Δ₋ = ∇φ_c·(x_f − x_c) and Δ₊ = φ_max − φ_c (Δ₋ > 0) or φ_min − φ_c (Δ₋ < 0),

    φ_f = (Δ₊² + ε² + 2 Δ₋Δ₊) / (Δ₊² + 2Δ₋² + Δ₋Δ₊ + ε²),   ψ_c = min_f φ_f,

ψ_c ≤ 1, with ε² = (K h_c)³ in variables scaled by the domain size L_ref and the range ΔW of the
variable over the domain: ε² = (K h_c / L_ref)³ ΔW² (dimensionally consistent form).
"""

from __future__ import annotations

import numba as nb
import numpy as np

#: Limiter registry: config name → id used inside the kernels.
LIMITERS: dict[str, int] = {"none": 0, "venkatakrishnan": 1}


def limiter_id(name: str) -> int:
    """Integer id of a limiter; raises ValueError listing the known names."""
    try:
        return LIMITERS[name]
    except KeyError:
        raise ValueError(f"unknown limiter {name!r}; known: {', '.join(LIMITERS)}") from None


@nb.njit(cache=True, error_model="numpy", inline="always")
def venkatakrishnan(delta_minus: float, delta_plus: float, eps2: float) -> float:
    """φ = (Δ₊² + ε² + 2Δ₋Δ₊)/(Δ₊² + 2Δ₋² + Δ₋Δ₊ + ε²) (Venkatakrishnan 1995, Eq. 5)."""
    dp2 = delta_plus * delta_plus
    dm = delta_minus
    num = dp2 + eps2 + 2.0 * dm * delta_plus
    den = dp2 + 2.0 * dm * dm + dm * delta_plus + eps2
    if den <= 0.0:
        return 1.0
    return num / den


@nb.njit(cache=True, error_model="numpy", inline="always")
def cell_limiter(
    gx: float, gy: float, gz: float, up: float, down: float, eps2: float, r_cf: np.ndarray,
    j0: int, j1: int,
) -> float:  # fmt: skip
    """ψ of one variable of one cell: min over its faces j0..j1 of φ(Δ₋, Δ₊), with
    Δ₋ = ∇φ·r_cf[j], Δ₊ = ``up`` (= φ_max − φ_c) or ``down`` (= φ_min − φ_c), ε² = ``eps2``.

    min(1, φ(Δ₋)) does not increase with |Δ₋| at fixed Δ₊ (φ ≥ 1 iff |Δ₊| ≥ 2|Δ₋|), so the
    minimum over the faces is reached at the largest positive and the most negative Δ₋: two
    evaluations per variable instead of one per face.
    """
    dm_pos = 0.0
    dm_neg = 0.0
    for j in range(j0, j1):
        dm = gx * r_cf[j, 0] + gy * r_cf[j, 1] + gz * r_cf[j, 2]
        dm_pos = max(dm_pos, dm)
        dm_neg = min(dm_neg, dm)
    phi = 1.0
    if dm_pos > 0.0:
        phi = min(phi, venkatakrishnan(dm_pos, up, eps2))
    if dm_neg < 0.0:
        phi = min(phi, venkatakrishnan(dm_neg, down, eps2))
    return phi


@nb.njit(cache=True, parallel=True, error_model="numpy")
def limiter_venkatakrishnan(
    w: np.ndarray,
    grad: np.ndarray,
    w_min: np.ndarray,
    w_max: np.ndarray,
    cf_offsets: np.ndarray,
    r_cf: np.ndarray,
    eps2_scale: np.ndarray,
    w_range2: np.ndarray,
    psi: np.ndarray,
) -> None:
    """Fill ``psi`` (n, n_var) with the Venkatakrishnan limiter.

    ``r_cf[j]`` is x_f − x_c of the j-th face of the cell (CSR order of the stencil),
    ``eps2_scale[c]`` = (K h_c / L_ref)³ and ``w_range2[v]`` = ΔW_v², so ε² = their product.
    """
    n = w.shape[0]
    nv = w.shape[1]
    for c in nb.prange(n):
        j0 = cf_offsets[c]
        j1 = cf_offsets[c + 1]
        for v in range(nv):
            psi[c, v] = cell_limiter(
                grad[c, v, 0], grad[c, v, 1], grad[c, v, 2], w_max[c, v] - w[c, v],
                w_min[c, v] - w[c, v], eps2_scale[c] * w_range2[v], r_cf, j0, j1,
            )  # fmt: skip
