"""Cell kernel: gather the face fluxes, add the sources and advance one Runge–Kutta stage.

Residual of cell c (per unit volume): R_c = −(1/V_c) Σ_f s_cf F_f + S_c with s_cf = +1 when c
owns f. Sources S_c:

* the coupling's momentum source [N/m³] and energy source [W/m³];
* the pressure term with a non-uniform gas fraction ε (the flux carries ∇·(ε p I)):
  model A (−ε∇p): + p ∇ε in momentum; model B (−∇p): + p ∇ε − (1 − ε)∇p in momentum,
  with ∇ε = (1/V) Σ_f s_cf ε_f S_f (so a uniform p exerts no force) and ∇p the cell gradient.
  The energy equation's pressure work of the particle phase, −p ∂ε/∂t − (1 − ε) u_p·∇p
  = −∇·(p (1 − ε) u_p), is a face flux (:mod:`aajet.gas.face_fluxes`, ``particle_work``),
  and the coupling returns the work of the whole fluid force on the particles (model A: the
  drag and −V_p∇p; model B: F_B, which contains the −V_p∇p part), so gas + particle energy is
  conserved by construction. (The −(1 − ε)∇p work is on the particles' volume flux, not on
  the gas velocity: with u in place of u_p the total energy would change by
  ∫(1 − ε)(u_p − u)·∇p dV.)
* k–ε sources (:func:`aajet.gas.turbulence.k_epsilon.sources`), destruction implicit.

Stage update (Shu & Osher, J. Comput. Phys. 77 (1988) 439, form of Gottlieb, Shu & Tadmor,
SIAM Rev. 43 (2001) 89): q ← a₀ q⁰ + a₁ q + b Δt_c R(q); for k and ε
q ← (a₀ q⁰ + a₁ q + b Δt_c S) / (1 + b Δt_c D). In wall cells of a k–ε run ε is then set to the
wall-function value ε_P = coef_c k_P^{3/2}.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from aajet.gas.state import primitive_of_cell
from aajet.gas.turbulence.k_epsilon import sources as k_epsilon_sources


@nb.njit(cache=True, parallel=True, error_model="numpy")
def stage_update(
    q: np.ndarray,
    q0: np.ndarray,
    flux: np.ndarray,
    cf_offsets: np.ndarray,
    cf_faces: np.ndarray,
    cf_sign: np.ndarray,
    volume: np.ndarray,
    dt: np.ndarray,
    a0: float,
    a1: float,
    b: float,
    w: np.ndarray,
    grad: np.ndarray,
    mu_t: np.ndarray,
    void: np.ndarray,
    void_gradient: np.ndarray,
    momentum_source: np.ndarray,
    energy_source: np.ndarray,
    model_a: bool,
    void_active: bool,
    production_wall: np.ndarray,
    wall_eps_coef: np.ndarray,
    k_floor: float,
    eps_floor: float,
    rhs: np.ndarray,
    thermo: np.ndarray,
    temperature: np.ndarray,
    mu: np.ndarray,
    n_floored: np.ndarray,
) -> None:
    """Advance ``q`` in place by one stage and store the residual R (n, n_var) in ``rhs``;
    then update the primitives ``w``, T and μ of the new state.

    ``thermo`` = (γ, R, μ_ref, T_ref, S, ρ_floor, p_floor) of
    :func:`aajet.gas.state.conserved_to_primitive`.

    ``wall_eps_coef[c]`` > 0 marks a wall cell of a k–ε run (ε fixed there, G from
    ``production_wall[c]``).
    """
    n = q.shape[0]
    nv = q.shape[1]
    turb = nv > 5
    for c in nb.prange(n):
        inv_v = 1.0 / volume[c]
        r0 = r1 = r2 = r3 = r4 = r5 = r6 = 0.0
        for j in range(cf_offsets[c], cf_offsets[c + 1]):
            f = cf_faces[j]
            s = cf_sign[j]
            r0 -= s * flux[f, 0]
            r1 -= s * flux[f, 1]
            r2 -= s * flux[f, 2]
            r3 -= s * flux[f, 3]
            r4 -= s * flux[f, 4]
            if turb:
                r5 -= s * flux[f, 5]
                r6 -= s * flux[f, 6]
        r0 *= inv_v
        r1 = r1 * inv_v + momentum_source[c, 0]
        r2 = r2 * inv_v + momentum_source[c, 1]
        r3 = r3 * inv_v + momentum_source[c, 2]
        r4 = r4 * inv_v + energy_source[c]
        if void_active:
            p = w[c, 4]
            # + p ∇ε
            r1 += p * void_gradient[c, 0]
            r2 += p * void_gradient[c, 1]
            r3 += p * void_gradient[c, 2]
            if not model_a:
                # model B: − (1 − ε) ∇p
                solid = 1.0 - void[c]
                r1 -= solid * grad[c, 4, 0]
                r2 -= solid * grad[c, 4, 1]
                r3 -= solid * grad[c, 4, 2]
        h = b * dt[c]
        q[c, 0] = a0 * q0[c, 0] + a1 * q[c, 0] + h * r0
        q[c, 1] = a0 * q0[c, 1] + a1 * q[c, 1] + h * r1
        q[c, 2] = a0 * q0[c, 2] + a1 * q[c, 2] + h * r2
        q[c, 3] = a0 * q0[c, 3] + a1 * q[c, 3] + h * r3
        q[c, 4] = a0 * q0[c, 4] + a1 * q[c, 4] + h * r4
        rhs[c, 0] = r0
        rhs[c, 1] = r1
        rhs[c, 2] = r2
        rhs[c, 3] = r3
        rhs[c, 4] = r4
        if turb:
            wall_cell = wall_eps_coef[c] > 0.0
            g_over = production_wall[c] if wall_cell else -1.0
            s_k, s_e, d_k, d_e = k_epsilon_sources(
                w[c, 0], w[c, 5], w[c, 6], mu_t[c], grad[c], void[c], g_over
            )
            r5 = r5 * inv_v + s_k
            r6 = r6 * inv_v + s_e
            qk = (a0 * q0[c, 5] + a1 * q[c, 5] + h * r5) / (1.0 + h * d_k)
            qe = (a0 * q0[c, 6] + a1 * q[c, 6] + h * r6) / (1.0 + h * d_e)
            rho_v = q[c, 0]
            if qk < rho_v * k_floor:
                qk = rho_v * k_floor
            if wall_cell:
                k_new = qk / rho_v
                qe = rho_v * wall_eps_coef[c] * k_new**1.5
                r6 = 0.0
            if qe < rho_v * eps_floor:
                qe = rho_v * eps_floor
            q[c, 5] = qk
            q[c, 6] = qe
            rhs[c, 5] = r5 - d_k * q[c, 5]
            rhs[c, 6] = r6 - d_e * q[c, 6] if not wall_cell else 0.0
        primitive_of_cell(
            q, void, c, thermo[0], thermo[1], thermo[2], thermo[3], thermo[4], thermo[5],
            thermo[6], k_floor, eps_floor, w, temperature, mu, n_floored,
        )  # fmt: skip
