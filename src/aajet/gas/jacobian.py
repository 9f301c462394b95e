"""Approximate Jacobian of the gas residual for the implicit solvers: first-order Rusanov blocks.

The implicit pseudo-time step (:mod:`aajet.gas.implicit`) solves, per cell c (integrated over
the cell volume V_c),

    (V_c/Δτ_c) Δq_c + Σ_f s_cf (∂F_f/∂q_c Δq_c + ∂F_f/∂q_nb Δq_nb) + V_c D_c Δq_c = V_c R_c,

where R is the residual of the full second-order scheme (defect correction: the matrix is only
the linearisation of a first-order, more dissipative scheme; at convergence R = 0 whatever the
matrix). The face flux is linearised as the local Lax–Friedrichs (Rusanov) flux of the cell
states (e.g. Blazek, *Computational Fluid Dynamics: Principles and Applications*, 3rd ed.,
§6.2.3 and §6.2.4 for the implicit operator; Luo, Baum & Löhner, J. Comput. Phys. 146 (1998)
664 for the matrix-free variant)::

    F_f ≈ ε_f A_f ½ [F(q̂_L) + F(q̂_R) − λ_f (q̂_R − q̂_L)],   q̂ = q/ε,
    ∂F_f/∂q_L = (ε_f/ε_L) A_f ½ (A(q̂_L) + λ_f I),  ∂F_f/∂q_R = (ε_f/ε_R) A_f ½ (A(q̂_R) − λ_f I),
    λ_f = max(|u_L·n| + a_L, |u_R·n| + a_R) + 2 λ_v,f,  λ_v,f = max(4/3, γ/Pr) μ_eff/(ρ d·n),

A(q̂) the exact Euler flux Jacobian ∂(F·n)/∂q̂ (Blazek, App. A.9), λ_v the viscous spectral
radius (so that the viscous flux enters as the diffusion −λ_v (q̂_R − q̂_L)).

Boundary faces: the ghost state of an inlet, outlet or opening depends on the interior state
(Riemann invariants, :mod:`aajet.gas.boundary`), and freezing it misses most of the boundary
flux's derivative (checked against finite differences of the residual: 50–95 % error at
openings and outlets), which makes the implicit iteration diverge at large CFL. So
∂F_b/∂q_c is the finite-difference derivative of the first-order boundary flux itself, the
boundary condition included: F_b(q_c) = A_b F_conv(W(q_c), ghost(W(q_c))) with the mirror
state at walls (mass and energy flux zero), one-sided differences with steps of 10⁻⁷ of the
variable's magnitude, plus the viscous λ_v on the momentum diagonal (no-slip walls with the
wall-function viscosity).

k and ε (with k–ε) are scalars riding on the flow: convection by the face normal velocity
u_n = ½ (u_L + u_R)·n, upwinded, plus diffusion (μ + μ_t/σ)/(ρ d·n), plus the point-implicit
destruction rates D_k, D_ε of :func:`aajet.gas.turbulence.k_epsilon.sources` on the diagonal;
the flow–turbulence cross terms are dropped (k and ε are solved in the same linear system but
decoupled from the flow rows). In wall cells ε is fixed by the wall function: its row is the
identity with a zero right-hand side.

Storage: per face the flow blocks ``jac_l`` (n_faces, 5, 5), ``jac_r`` (n_internal, 5, 5) and
the turbulence coefficients ``tjac_l`` (n_faces, 2), ``tjac_r`` (n_internal, 2); per cell the
diagonal blocks ``diag`` (n, 5, 5) and ``tdiag`` (n, 2). Face kernels write per face, cell
kernels gather over the cell → face CSR, so every loop is parallel without races.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from aajet.gas.boundary import (
    SLIP_ID,
    WALL_ID,
    opening,
    pressure_outlet,
    slip,
    total_pressure_inlet,
    wall,
)
from aajet.gas.face_fluxes import _convective
from aajet.gas.turbulence.k_epsilon import SIGMA_EPS, SIGMA_K
from aajet.gas.turbulence.k_epsilon import sources as k_epsilon_sources


@nb.njit(cache=True, error_model="numpy", inline="always")
def euler_jacobian(
    rho: float, u: float, v: float, w: float, p: float, nx: float, ny: float, nz: float,
    gamma: float, out: np.ndarray, scale: float,
) -> None:  # fmt: skip
    """out += scale · ∂(F·n)/∂q̂ at the state (ρ, u, p), q̂ = (ρ, ρu, ρv, ρw, ρE).

    With q_n = u·n, φ² = ½ (γ−1)|u|² and H = (ρE + p)/ρ (Blazek 2015, Eq. A.9)::

        row 0:   (0, n_x, n_y, n_z, 0)
        row 1+i: (φ² n_i − u_i q_n, u_i n_j − (γ−1) u_j n_i + q_n δ_ij, (γ−1) n_i)
        row 4:   (q_n (φ² − H), H n_j − (γ−1) u_j q_n, γ q_n)
    """
    g1 = gamma - 1.0
    qn = u * nx + v * ny + w * nz
    phi2 = 0.5 * g1 * (u * u + v * v + w * w)
    h = gamma / g1 * p / rho + 0.5 * (u * u + v * v + w * w)
    vel = (u, v, w)
    nrm = (nx, ny, nz)
    out[0, 1] += scale * nx
    out[0, 2] += scale * ny
    out[0, 3] += scale * nz
    for i in range(3):
        out[1 + i, 0] += scale * (phi2 * nrm[i] - vel[i] * qn)
        for j in range(3):
            val = vel[i] * nrm[j] - g1 * vel[j] * nrm[i]
            if i == j:
                val += qn
            out[1 + i, 1 + j] += scale * val
        out[1 + i, 4] += scale * g1 * nrm[i]
    out[4, 0] += scale * qn * (phi2 - h)
    for j in range(3):
        out[4, 1 + j] += scale * (h * nrm[j] - g1 * vel[j] * qn)
    out[4, 4] += scale * gamma * qn


@nb.njit(cache=True, error_model="numpy", inline="always")
def _add_identity(out: np.ndarray, value: float) -> None:
    for i in range(5):
        out[i, i] += value


@nb.njit(cache=True, error_model="numpy", inline="always")
def _conserved(wc: np.ndarray, gamma: float, qh: np.ndarray) -> None:
    """q̂ = (ρ, ρu, ρv, ρw, ρE) of the primitives ``wc``."""
    rho = wc[0]
    qh[0] = rho
    qh[1] = rho * wc[1]
    qh[2] = rho * wc[2]
    qh[3] = rho * wc[3]
    qh[4] = wc[4] / (gamma - 1.0) + 0.5 * rho * (wc[1] ** 2 + wc[2] ** 2 + wc[3] ** 2)


@nb.njit(cache=True, error_model="numpy", inline="always")
def _primitive(qh: np.ndarray, gamma: float) -> tuple[float, float, float, float, float]:
    """(ρ, u, v, w, p) of q̂."""
    rho = qh[0]
    u = qh[1] / rho
    v = qh[2] / rho
    w = qh[3] / rho
    return rho, u, v, w, (gamma - 1.0) * (qh[4] - 0.5 * rho * (u * u + v * v + w * w))


@nb.njit(cache=True, error_model="numpy", inline="always")
def _step_size(qh: np.ndarray, gamma: float, j: int) -> float:
    """Finite-difference step of component j of q̂: 10⁻⁷ of its scale (ρ; ρ(|u| + a); ρE)."""
    rho, u, v, w, p = _primitive(qh, gamma)
    if j == 0:
        return 1e-7 * rho
    if j < 4:
        return 1e-7 * rho * (abs(u) + abs(v) + abs(w) + math.sqrt(gamma * p / rho))
    return 1e-7 * qh[4]


@nb.njit(cache=True, error_model="numpy")
def _convective_derivatives(
    wl: np.ndarray, wr: np.ndarray, nx: float, ny: float, nz: float, gamma: float,
    flux_id: int, mach_inf: float, scale_l: float, scale_r: float, jl: np.ndarray,
    jr: np.ndarray,
) -> None:  # fmt: skip
    """jl += scale_l ∂F/∂q̂_L and jr += scale_r ∂F/∂q̂_R of the first-order convective flux
    F(W_L, W_R) of scheme ``flux_id``, by one-sided finite differences."""
    ql = np.empty(5)
    qr = np.empty(5)
    _conserved(wl, gamma, ql)
    _conserved(wr, gamma, qr)
    base = _convective(flux_id, wl[0], wl[1], wl[2], wl[3], wl[4], wr[0], wr[1], wr[2],
                       wr[3], wr[4], nx, ny, nz, gamma, mach_inf)  # fmt: skip
    for side in range(2):
        q = ql if side == 0 else qr
        out = jl if side == 0 else jr
        sc = scale_l if side == 0 else scale_r
        for j in range(5):
            h = _step_size(q, gamma, j)
            keep = q[j]
            q[j] = keep + h
            r, u, v, w, p = _primitive(q, gamma)
            q[j] = keep
            if side == 0:
                f = _convective(flux_id, r, u, v, w, p, wr[0], wr[1], wr[2], wr[3], wr[4],
                                nx, ny, nz, gamma, mach_inf)  # fmt: skip
            else:
                f = _convective(flux_id, wl[0], wl[1], wl[2], wl[3], wl[4], r, u, v, w, p,
                                nx, ny, nz, gamma, mach_inf)  # fmt: skip
            for i in range(5):
                out[i, j] += sc * (f[i] - base[i]) / h


@nb.njit(cache=True, parallel=True, error_model="numpy")
def face_jacobians(
    w: np.ndarray,
    bc_id: np.ndarray,
    void: np.ndarray,
    mu: np.ndarray,
    mu_t: np.ndarray,
    owner: np.ndarray,
    neighbour: np.ndarray,
    normal: np.ndarray,
    area: np.ndarray,
    inv_dn: np.ndarray,
    gamma: float,
    prandtl: float,
    viscous: bool,
    jac_l: np.ndarray,
    jac_r: np.ndarray,
    tjac_l: np.ndarray,
    tjac_r: np.ndarray,
    flux_id: int,
    mach_inf: float,
    exact: bool,
) -> None:
    """Fill the per-face blocks ∂F_f/∂q_L, ∂F_f/∂q_R of the internal faces and the
    turbulence coefficients of every face (module docstring) from the cell primitives ``w``;
    the flow blocks of the boundary faces are :func:`boundary_jacobians`'."""
    n_faces = owner.shape[0]
    n_int = neighbour.shape[0]
    turb = w.shape[1] > 5
    coef_v = max(4.0 / 3.0, gamma / prandtl)
    for f in nb.prange(n_faces):
        o = owner[f]
        nx, ny, nz = normal[f, 0], normal[f, 1], normal[f, 2]
        a_f = area[f]
        jl = jac_l[f]
        jl[:, :] = 0.0
        rl, ul, vl, wl, pl = w[o, 0], w[o, 1], w[o, 2], w[o, 3], w[o, 4]
        cl = math.sqrt(gamma * pl / rl)
        qnl = ul * nx + vl * ny + wl * nz
        mu_l = mu[o] + (mu_t[o] if turb else 0.0)
        if f < n_int:
            nb_ = neighbour[f]
            jr = jac_r[f]
            jr[:, :] = 0.0
            rr, ur, vr, wr, pr = w[nb_, 0], w[nb_, 1], w[nb_, 2], w[nb_, 3], w[nb_, 4]
            cr = math.sqrt(gamma * pr / rr)
            qnr = ur * nx + vr * ny + wr * nz
            void_f = 0.5 * (void[o] + void[nb_])
            mu_f = 0.5 * (mu_l + mu[nb_] + (mu_t[nb_] if turb else 0.0))
            rho_f = 0.5 * (rl + rr)
            lam_v = coef_v * mu_f / rho_f * inv_dn[f] if viscous else 0.0
            lam = max(abs(qnl) + cl, abs(qnr) + cr) + 2.0 * lam_v
            sl = 0.5 * a_f * void_f / void[o]
            sr = 0.5 * a_f * void_f / void[nb_]
            if exact:
                _convective_derivatives(
                    w[o], w[nb_], nx, ny, nz, gamma, flux_id, mach_inf, 2.0 * sl, 2.0 * sr,
                    jl, jr,
                )  # fmt: skip
                _add_identity(jl, 2.0 * sl * lam_v)
                _add_identity(jr, -2.0 * sr * lam_v)
            else:
                euler_jacobian(rl, ul, vl, wl, pl, nx, ny, nz, gamma, jl, sl)
                _add_identity(jl, sl * lam)
                euler_jacobian(rr, ur, vr, wr, pr, nx, ny, nz, gamma, jr, sr)
                _add_identity(jr, -sr * lam)
            if turb:
                un = 0.5 * (qnl + qnr)
                mu0 = 0.5 * (mu[o] + mu[nb_])
                mt = 0.5 * (mu_t[o] + mu_t[nb_])
                for t in range(2):
                    sigma = SIGMA_K if t == 0 else SIGMA_EPS
                    dif = (mu0 + mt / sigma) / rho_f * inv_dn[f]
                    tjac_l[f, t] = a_f * void_f / void[o] * (max(un, 0.0) + dif)
                    tjac_r[f, t] = a_f * void_f / void[nb_] * (min(un, 0.0) - dif)
            continue
        b = f - n_int
        if turb:
            lam_t = max(qnl, 0.0) if bc_id[b] != WALL_ID and bc_id[b] != SLIP_ID else -1.0
            for t in range(2):
                sigma = SIGMA_K if t == 0 else SIGMA_EPS
                dif = (mu[o] + mu_t[o] / sigma) / rl * inv_dn[f] if viscous else 0.0
                tjac_l[f, t] = 0.0 if lam_t < 0.0 else a_f * (lam_t + dif)


@nb.njit(cache=True, error_model="numpy", inline="always")
def _boundary_state(
    bc: int, wc: np.ndarray, nx: float, ny: float, nz: float, data: np.ndarray, gamma: float,
    gas_constant: float, ghost: np.ndarray, face: np.ndarray,
) -> None:  # fmt: skip
    """Ghost and face state of one boundary face (the dispatch of
    :func:`aajet.gas.boundary.apply_boundary_conditions`)."""
    if bc == slip.ID:
        slip.apply(wc, nx, ny, nz, data, gamma, gas_constant, ghost, face)
    elif bc == wall.ID:
        wall.apply(wc, nx, ny, nz, data, gamma, gas_constant, ghost, face)
    elif bc == total_pressure_inlet.ID:
        total_pressure_inlet.apply(wc, nx, ny, nz, data, gamma, gas_constant, ghost, face)
    elif bc == pressure_outlet.ID:
        pressure_outlet.apply(wc, nx, ny, nz, data, gamma, gas_constant, ghost, face)
    else:
        opening.apply(wc, nx, ny, nz, data, gamma, gas_constant, ghost, face)


@nb.njit(cache=True, error_model="numpy", inline="always")
def _boundary_flux(
    qh: np.ndarray, wc: np.ndarray, bc: int, nx: float, ny: float, nz: float,
    data: np.ndarray, gamma: float, gas_constant: float, flux_id: int, mach_inf: float,
    ghost: np.ndarray, face: np.ndarray, out: np.ndarray,
) -> None:  # fmt: skip
    """First-order convective flux per unit area of a boundary face from the owner's
    q̂ = (ρ, ρu, ρv, ρw, ρE) (``wc`` holds its other variables, k and ε)."""
    rho = qh[0]
    u = qh[1] / rho
    v = qh[2] / rho
    w = qh[3] / rho
    p = (gamma - 1.0) * (qh[4] - 0.5 * rho * (u * u + v * v + w * w))
    wc[0], wc[1], wc[2], wc[3], wc[4] = rho, u, v, w, p
    if bc == WALL_ID or bc == SLIP_ID:
        qn = u * nx + v * ny + w * nz
        f0, f1, f2, f3, f4 = _convective(
            flux_id, rho, u, v, w, p, rho, u - 2.0 * qn * nx, v - 2.0 * qn * ny,
            w - 2.0 * qn * nz, p, nx, ny, nz, gamma, mach_inf,
        )  # fmt: skip
        f0 = 0.0
        f4 = 0.0
    else:
        _boundary_state(bc, wc, nx, ny, nz, data, gamma, gas_constant, ghost, face)
        f0, f1, f2, f3, f4 = _convective(
            flux_id, rho, u, v, w, p, ghost[0], ghost[1], ghost[2], ghost[3], ghost[4],
            nx, ny, nz, gamma, mach_inf,
        )  # fmt: skip
    out[0], out[1], out[2], out[3], out[4] = f0, f1, f2, f3, f4


@nb.njit(cache=True, parallel=True, error_model="numpy")
def boundary_jacobians(
    w: np.ndarray,
    bc_id: np.ndarray,
    bc_data: np.ndarray,
    bface_cell: np.ndarray,
    mu: np.ndarray,
    mu_t: np.ndarray,
    mu_t_wall: np.ndarray,
    normal: np.ndarray,
    area: np.ndarray,
    inv_dn: np.ndarray,
    n_internal: int,
    gamma: float,
    gas_constant: float,
    prandtl: float,
    viscous: bool,
    flux_id: int,
    mach_inf: float,
    jac_l: np.ndarray,
) -> None:
    """∂F_b/∂q_c of every boundary face by finite differences of the first-order boundary
    flux, the boundary condition included (module docstring), into ``jac_l[n_internal:]``."""
    nv = w.shape[1]
    turb = nv > 5
    coef_v = max(4.0 / 3.0, gamma / prandtl)
    for b in nb.prange(bc_id.shape[0]):
        c = bface_cell[b]
        f = n_internal + b
        nx, ny, nz = normal[f, 0], normal[f, 1], normal[f, 2]
        bc = bc_id[b]
        wc = w[c].copy()
        ghost = np.empty(nv)
        face = np.empty(nv)
        qh = np.empty(5)
        f_base = np.empty(5)
        f_pert = np.empty(5)
        rho, u, v, ww, p = w[c, 0], w[c, 1], w[c, 2], w[c, 3], w[c, 4]
        qh[0] = rho
        qh[1] = rho * u
        qh[2] = rho * v
        qh[3] = rho * ww
        qh[4] = p / (gamma - 1.0) + 0.5 * rho * (u * u + v * v + ww * ww)
        mom = abs(qh[1]) + abs(qh[2]) + abs(qh[3]) + rho * math.sqrt(gamma * p / rho)
        _boundary_flux(qh, wc, bc, nx, ny, nz, bc_data[b], gamma, gas_constant, flux_id,
                       mach_inf, ghost, face, f_base)  # fmt: skip
        jl = jac_l[f]
        a_f = area[f]
        for j in range(5):
            ref = rho if j == 0 else (mom if j < 4 else qh[4])
            h = 1e-7 * ref
            keep = qh[j]
            qh[j] = keep + h
            _boundary_flux(qh, wc, bc, nx, ny, nz, bc_data[b], gamma, gas_constant, flux_id,
                           mach_inf, ghost, face, f_pert)  # fmt: skip
            qh[j] = keep
            for i in range(5):
                jl[i, j] = a_f * (f_pert[i] - f_base[i]) / h
        if viscous and bc != SLIP_ID:
            if bc == WALL_ID:
                lam_v = (mu[c] + (mu_t_wall[b] if turb else 0.0)) / rho * inv_dn[f]
                if bc_data[b, 0] > 0.5:
                    for i in range(1, 4):
                        jl[i, i] += a_f * lam_v
            else:
                lam_v = coef_v * (mu[c] + (mu_t[c] if turb else 0.0)) / rho * inv_dn[f]
                for i in range(5):
                    jl[i, i] += a_f * lam_v


@nb.njit(cache=True, parallel=True, error_model="numpy")
def assemble_diagonal(
    jac_l: np.ndarray,
    jac_r: np.ndarray,
    tjac_l: np.ndarray,
    tjac_r: np.ndarray,
    cf_offsets: np.ndarray,
    cf_faces: np.ndarray,
    cf_sign: np.ndarray,
    n_internal: int,
    volume: np.ndarray,
    dtau: np.ndarray,
    w: np.ndarray,
    grad: np.ndarray,
    mu_t: np.ndarray,
    void: np.ndarray,
    production_wall: np.ndarray,
    wall_eps_coef: np.ndarray,
    diag: np.ndarray,
    tdiag: np.ndarray,
) -> None:
    """Diagonal blocks V/Δτ I + Σ_f s_cf ∂F_f/∂q_c (+ V D for k and ε) of every cell."""
    n = diag.shape[0]
    turb = w.shape[1] > 5
    for c in nb.prange(n):
        d = diag[c]
        d[:, :] = 0.0
        tk = 0.0
        te = 0.0
        for j in range(cf_offsets[c], cf_offsets[c + 1]):
            f = cf_faces[j]
            if cf_sign[j] > 0.0:
                for a in range(5):
                    for b in range(5):
                        d[a, b] += jac_l[f, a, b]
                if turb:
                    tk += tjac_l[f, 0]
                    te += tjac_l[f, 1]
            else:
                for a in range(5):
                    for b in range(5):
                        d[a, b] -= jac_r[f, a, b]
                if turb:
                    tk -= tjac_r[f, 0]
                    te -= tjac_r[f, 1]
        vt = volume[c] / dtau[c]
        for a in range(5):
            d[a, a] += vt
        if turb:
            wall_cell = wall_eps_coef[c] > 0.0
            g_over = production_wall[c] if wall_cell else -1.0
            _, _, d_k, d_e = k_epsilon_sources(
                w[c, 0], w[c, 5], w[c, 6], mu_t[c], grad[c], void[c], g_over
            )
            tdiag[c, 0] = tk + vt + volume[c] * d_k
            # ε of a wall cell is fixed by the wall function: identity row
            tdiag[c, 1] = 1.0 if wall_cell else te + vt + volume[c] * d_e


@nb.njit(cache=True, error_model="numpy")
def _invert5(a: np.ndarray, out: np.ndarray) -> bool:
    """out = a⁻¹ of a 5×5 block by Gauss–Jordan elimination with partial pivoting."""
    m = np.empty((5, 10))
    for i in range(5):
        for j in range(5):
            m[i, j] = a[i, j]
            m[i, 5 + j] = 1.0 if i == j else 0.0
    for col in range(5):
        piv = col
        best = abs(m[col, col])
        for r in range(col + 1, 5):
            if abs(m[r, col]) > best:
                best = abs(m[r, col])
                piv = r
        if best == 0.0 or not math.isfinite(best):
            return False
        if piv != col:
            for j in range(10):
                tmp = m[col, j]
                m[col, j] = m[piv, j]
                m[piv, j] = tmp
        inv = 1.0 / m[col, col]
        for j in range(10):
            m[col, j] *= inv
        for r in range(5):
            if r != col:
                fac = m[r, col]
                if fac != 0.0:
                    for j in range(10):
                        m[r, j] -= fac * m[col, j]
    for i in range(5):
        for j in range(5):
            out[i, j] = m[i, 5 + j]
    return True


@nb.njit(cache=True, parallel=True, error_model="numpy")
def invert_diagonal(diag: np.ndarray, diag_inv: np.ndarray) -> int:
    """diag_inv[c] = diag[c]⁻¹ for every cell; returns the number of singular blocks."""
    n = diag.shape[0]
    bad = np.zeros(n, dtype=np.int64)
    for c in nb.prange(n):
        if not _invert5(diag[c], diag_inv[c]):
            bad[c] = 1
    return int(bad.sum())
