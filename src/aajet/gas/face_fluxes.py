"""Face kernel: reconstruction, convective flux by registry id, viscous and turbulent fluxes.

For every face f (owner o, neighbour or boundary on the other side) it writes
F_f = ε_f A_f (F_conv − F_visc), the flux of every conserved variable out of the owner [per s].

* Reconstruction: W_L = W_o + ψ_o ∇W_o·r_o, W_R = W_n + ψ_n ∇W_n·r_n (first order when a
  reconstructed density or pressure is not positive).
* Convective flux: :mod:`aajet.gas.fluxes` by id; k and ε ride on the mass flux,
  F_k = ṁ k_{L if ṁ > 0 else R}.
* Walls and slip walls: the Riemann problem between W_L and its mirror image
  (u_R = u_L − 2(u_L·n)n) gives the wall pressure; mass, energy and k, ε fluxes are zero.
* Viscous flux (paper Eq. 6): τ = (μ + μ_t)[∇u + ∇uᵀ − ⅔(∇·u)I], q = −c_p(μ/Pr + μ_t/Pr_t)∇T,
  F_visc = (0, τ·n, (τ·n)·u_f − q·n, (μ + μ_t/σ_k)∂k/∂n, (μ + μ_t/σ_ε)∂ε/∂n), with the face
  gradient corrected for non-orthogonality, ∇φ_f = ∇̄φ + n [(φ_N − φ_P) − ∇̄φ·d]/(d·n)
  (e.g. Jasak, PhD thesis, Imperial College 1996, §3.3.1.3; Blazek 2015, §5.4), ∇̄φ the mean
  of the two cells' gradients; its normal component is ∂φ/∂n = (φ_N − φ_P)/(d·n) + ∇̄φ·t with
  t = n − d/(d·n). ∇T per cell is (∇p − R T ∇ρ)/(ρ R). Walls are adiabatic and use
  μ + μ_t,w (wall function) at the face.
* Pressure work of the particle phase (``particle_work``): the energy flux gains
  A_f p_f s_f·n with s = (1 − ε) u_p the solid volume flux density of the cells, p_f and s_f
  the means of the two cells (the owner's s and the face pressure on open boundaries, zero on
  walls, which particles do not cross). Summed over a cell this is −∇·(p s) V in the energy
  equation, which with the particle continuity ∂(1 − ε)/∂t + ∇·s = 0 equals
  −p ∂ε/∂t − s·∇p: the compression work of the volume the particles take up and the work of
  the pressure gradient on them. In flux form it cancels between cells, so gas + particle
  energy is conserved to round-off in a closed box (:mod:`aajet.gas.update`).
"""

from __future__ import annotations

import numba as nb
import numpy as np

from aajet.gas.boundary import SLIP_ID, WALL_ID
from aajet.gas.fluxes import ausm_plus_up, hllc, rusanov


@nb.njit(cache=True, error_model="numpy", inline="always")
def _convective(
    fid: int, rl: float, ul: float, vl: float, wl: float, pl: float,
    rr: float, ur: float, vr: float, wr: float, pr: float,
    nx: float, ny: float, nz: float, gamma: float, mach_inf: float,
) -> tuple[float, float, float, float, float]:  # fmt: skip
    if fid == ausm_plus_up.ID:
        return ausm_plus_up.flux(
            rl, ul, vl, wl, pl, rr, ur, vr, wr, pr, nx, ny, nz, gamma, mach_inf
        )
    if fid == hllc.ID:
        return hllc.flux(rl, ul, vl, wl, pl, rr, ur, vr, wr, pr, nx, ny, nz, gamma, mach_inf)
    return rusanov.flux(rl, ul, vl, wl, pl, rr, ur, vr, wr, pr, nx, ny, nz, gamma, mach_inf)


@nb.njit(cache=True, error_model="numpy", inline="always")
def _reconstruct(
    w: np.ndarray, grad: np.ndarray, psi: np.ndarray, c: int, rx: float, ry: float, rz: float,
    second_order: bool,
) -> tuple[float, float, float, float, float, float, float]:  # fmt: skip
    """W_c + ψ_c ∇W_c·r as (ρ, u, v, w, p, k, ε) (k = ε = 0 without turbulence)."""
    nv = w.shape[1]
    turb = nv > 5
    if second_order:
        r = w[c, 0] + psi[c, 0] * (grad[c, 0, 0] * rx + grad[c, 0, 1] * ry + grad[c, 0, 2] * rz)
        u = w[c, 1] + psi[c, 1] * (grad[c, 1, 0] * rx + grad[c, 1, 1] * ry + grad[c, 1, 2] * rz)
        v = w[c, 2] + psi[c, 2] * (grad[c, 2, 0] * rx + grad[c, 2, 1] * ry + grad[c, 2, 2] * rz)
        ww = w[c, 3] + psi[c, 3] * (grad[c, 3, 0] * rx + grad[c, 3, 1] * ry + grad[c, 3, 2] * rz)
        p = w[c, 4] + psi[c, 4] * (grad[c, 4, 0] * rx + grad[c, 4, 1] * ry + grad[c, 4, 2] * rz)
        k = 0.0
        e = 0.0
        if turb:
            k = w[c, 5] + psi[c, 5] * (grad[c, 5, 0] * rx + grad[c, 5, 1] * ry + grad[c, 5, 2] * rz)
            e = w[c, 6] + psi[c, 6] * (grad[c, 6, 0] * rx + grad[c, 6, 1] * ry + grad[c, 6, 2] * rz)
            if k <= 0.0 or e <= 0.0:
                k = w[c, 5]
                e = w[c, 6]
        if r > 0.0 and p > 0.0:
            return r, u, v, ww, p, k, e
    if turb:
        return w[c, 0], w[c, 1], w[c, 2], w[c, 3], w[c, 4], w[c, 5], w[c, 6]
    return w[c, 0], w[c, 1], w[c, 2], w[c, 3], w[c, 4], 0.0, 0.0


@nb.njit(cache=True, error_model="numpy", inline="always")
def _mean_gradient(
    grad: np.ndarray, o: int, n: int, internal: bool, v: int
) -> tuple[float, float, float]:  # fmt: skip
    """∇̄φ at a face: mean of the two cells' gradients (the owner's on the boundary)."""
    if internal:
        return (
            0.5 * (grad[o, v, 0] + grad[n, v, 0]),
            0.5 * (grad[o, v, 1] + grad[n, v, 1]),
            0.5 * (grad[o, v, 2] + grad[n, v, 2]),
        )
    return grad[o, v, 0], grad[o, v, 1], grad[o, v, 2]


@nb.njit(cache=True, error_model="numpy", inline="always")
def _normal_derivative(
    delta: float, gx: float, gy: float, gz: float, inv_dn: float, tx: float, ty: float,
    tz: float,
) -> float:  # fmt: skip
    """∂φ/∂n = (φ_N − φ_P)/(d·n) + ∇̄φ·t, t = n − d/(d·n): the normal component of the
    corrected face gradient ∇φ_f = ∇̄φ + n [(φ_N − φ_P) − ∇̄φ·d]/(d·n)."""
    return delta * inv_dn + gx * tx + gy * ty + gz * tz


@nb.njit(cache=True, parallel=True, error_model="numpy")
def face_fluxes(
    w: np.ndarray,
    grad: np.ndarray,
    psi: np.ndarray,
    mu: np.ndarray,
    mu_t: np.ndarray,
    ghost: np.ndarray,
    w_face: np.ndarray,
    bc_id: np.ndarray,
    mu_t_wall: np.ndarray,
    void: np.ndarray,
    owner: np.ndarray,
    neighbour: np.ndarray,
    normal: np.ndarray,
    area: np.ndarray,
    r_owner: np.ndarray,
    r_neighbour: np.ndarray,
    inv_dn: np.ndarray,
    t_vec: np.ndarray,
    grad_t: np.ndarray,
    flux_id: int,
    second_order: bool,
    viscous: bool,
    gamma: float,
    gas_constant: float,
    cp: float,
    prandtl: float,
    prandtl_t: float,
    sigma_k: float,
    sigma_eps: float,
    mach_inf: float,
    solid_flux: np.ndarray,
    particle_work: bool,
    flux_out: np.ndarray,
) -> None:
    """Fill ``flux_out`` (n_faces, n_var) with ε_f A_f (F_conv − F_visc) (module docstring)."""
    n_faces = owner.shape[0]
    n_int = neighbour.shape[0]
    nv = w.shape[1]
    turb = nv > 5
    for f in nb.prange(n_faces):
        o = owner[f]
        nx, ny, nz = normal[f, 0], normal[f, 1], normal[f, 2]
        rl, ul, vl, wl, pl, kl, el = _reconstruct(
            w, grad, psi, o, r_owner[f, 0], r_owner[f, 1], r_owner[f, 2], second_order
        )
        internal = f < n_int
        bc = -1
        b = f - n_int
        if internal:
            nb_ = neighbour[f]
            rr, ur, vr, wr, pr, kr, er = _reconstruct(
                w, grad, psi, nb_, r_neighbour[f, 0], r_neighbour[f, 1], r_neighbour[f, 2],
                second_order,
            )  # fmt: skip
            void_f = 0.5 * (void[o] + void[nb_])
        else:
            nb_ = o
            bc = bc_id[b]
            void_f = void[o]
            if bc == SLIP_ID or bc == WALL_ID:
                # mirror state: u_R = u_L − 2 (u_L·n) n
                qn = ul * nx + vl * ny + wl * nz
                rr, pr, kr, er = rl, pl, kl, el
                ur = ul - 2.0 * qn * nx
                vr = vl - 2.0 * qn * ny
                wr = wl - 2.0 * qn * nz
            else:
                rr, ur, vr, wr, pr = ghost[b, 0], ghost[b, 1], ghost[b, 2], ghost[b, 3], ghost[b, 4]
                kr = ghost[b, 5] if turb else 0.0
                er = ghost[b, 6] if turb else 0.0
        f0, f1, f2, f3, f4 = _convective(
            flux_id, rl, ul, vl, wl, pl, rr, ur, vr, wr, pr, nx, ny, nz, gamma, mach_inf
        )
        fk = 0.0
        fe = 0.0
        is_wall = bc == SLIP_ID or bc == WALL_ID
        if is_wall:
            f0 = 0.0
            f4 = 0.0
        elif turb:
            if f0 >= 0.0:
                fk = f0 * kl
                fe = f0 * el
            else:
                fk = f0 * kr
                fe = f0 * er

        if viscous and bc != SLIP_ID:
            idn = inv_dn[f]
            tx, ty, tz = t_vec[f, 0], t_vec[f, 1], t_vec[f, 2]
            t_o = w[o, 4] / (w[o, 0] * gas_constant)
            if internal:
                d_temp = w[nb_, 4] / (w[nb_, 0] * gas_constant) - t_o
                mu_f = 0.5 * (mu[o] + mu[nb_])
                mut_f = 0.5 * (mu_t[o] + mu_t[nb_]) if turb else 0.0
                uf = 0.5 * (w[o, 1] + w[nb_, 1])
                vf = 0.5 * (w[o, 2] + w[nb_, 2])
                wf = 0.5 * (w[o, 3] + w[nb_, 3])
                du, dv, dw = w[nb_, 1] - w[o, 1], w[nb_, 2] - w[o, 2], w[nb_, 3] - w[o, 3]
            else:
                d_temp = w_face[b, 4] / (w_face[b, 0] * gas_constant) - t_o
                mu_f = mu[o]
                if turb:
                    mut_f = mu_t_wall[b] if bc == WALL_ID else mu_t[o]
                else:
                    mut_f = 0.0
                uf, vf, wf = w_face[b, 1], w_face[b, 2], w_face[b, 3]
                du, dv, dw = uf - w[o, 1], vf - w[o, 2], wf - w[o, 3]
            # mean velocity gradient G_ij = ∂u_i/∂x_j and corrected normal derivatives
            g00, g01, g02 = _mean_gradient(grad, o, nb_, internal, 1)
            g10, g11, g12 = _mean_gradient(grad, o, nb_, internal, 2)
            g20, g21, g22 = _mean_gradient(grad, o, nb_, internal, 3)
            dun = _normal_derivative(du, g00, g01, g02, idn, tx, ty, tz)
            dvn = _normal_derivative(dv, g10, g11, g12, idn, tx, ty, tz)
            dwn = _normal_derivative(dw, g20, g21, g22, idn, tx, ty, tz)
            # face gradient L = G + c ⊗ n with c_i = ∂u_i/∂n − G_i·n, so
            # L·n = ∂u/∂n, Lᵀ·n = Gᵀ·n + (c·n) n, tr L = tr G + c·n
            cn = (
                (dun - (g00 * nx + g01 * ny + g02 * nz)) * nx
                + (dvn - (g10 * nx + g11 * ny + g12 * nz)) * ny
                + (dwn - (g20 * nx + g21 * ny + g22 * nz)) * nz
            )
            tr = g00 + g11 + g22 + cn
            mu_eff = mu_f + mut_f
            # τ·n = μ_eff [L·n + Lᵀ·n − ⅔ tr(L) n]
            s_n = cn - 2.0 / 3.0 * tr
            tau_x = mu_eff * (dun + g00 * nx + g10 * ny + g20 * nz + s_n * nx)
            tau_y = mu_eff * (dvn + g01 * nx + g11 * ny + g21 * nz + s_n * ny)
            tau_z = mu_eff * (dwn + g02 * nx + g12 * ny + g22 * nz + s_n * nz)
            f1 -= tau_x
            f2 -= tau_y
            f3 -= tau_z
            if bc != WALL_ID:
                # heat flux −q·n = c_p (μ/Pr + μ_t/Pr_t) ∂T/∂n, ∇̄T from the cells' ∇T
                if internal:
                    gtx = 0.5 * (grad_t[o, 0] + grad_t[nb_, 0])
                    gty = 0.5 * (grad_t[o, 1] + grad_t[nb_, 1])
                    gtz = 0.5 * (grad_t[o, 2] + grad_t[nb_, 2])
                else:
                    gtx, gty, gtz = grad_t[o, 0], grad_t[o, 1], grad_t[o, 2]
                dtdn = _normal_derivative(d_temp, gtx, gty, gtz, idn, tx, ty, tz)
                kappa = cp * (mu_f / prandtl + mut_f / prandtl_t)
                f4 -= tau_x * uf + tau_y * vf + tau_z * wf + kappa * dtdn
                if turb:
                    dk = (w[nb_, 5] if internal else w_face[b, 5]) - w[o, 5]
                    de = (w[nb_, 6] if internal else w_face[b, 6]) - w[o, 6]
                    gx, gy, gz = _mean_gradient(grad, o, nb_, internal, 5)
                    fk -= (mu_f + mut_f / sigma_k) * _normal_derivative(
                        dk, gx, gy, gz, idn, tx, ty, tz
                    )
                    gx, gy, gz = _mean_gradient(grad, o, nb_, internal, 6)
                    fe -= (mu_f + mut_f / sigma_eps) * _normal_derivative(
                        de, gx, gy, gz, idn, tx, ty, tz
                    )
        scale = void_f * area[f]
        flux_out[f, 0] = scale * f0
        flux_out[f, 1] = scale * f1
        flux_out[f, 2] = scale * f2
        flux_out[f, 3] = scale * f3
        flux_out[f, 4] = scale * f4
        if particle_work and not is_wall:
            # A_f p_f s_f·n: pressure work of the particle phase, −∇·(p s) after the gather
            if internal:
                p_f = 0.5 * (w[o, 4] + w[nb_, 4])
                s_n = 0.5 * (
                    (solid_flux[o, 0] + solid_flux[nb_, 0]) * nx
                    + (solid_flux[o, 1] + solid_flux[nb_, 1]) * ny
                    + (solid_flux[o, 2] + solid_flux[nb_, 2]) * nz
                )
            else:
                p_f = w_face[b, 4]
                s_n = solid_flux[o, 0] * nx + solid_flux[o, 1] * ny + solid_flux[o, 2] * nz
            flux_out[f, 4] += area[f] * p_f * s_n
        if turb:
            flux_out[f, 5] = scale * fk
            flux_out[f, 6] = scale * fe
