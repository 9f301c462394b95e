"""The block-sparse matrix of the implicit gas step: product and Gauss–Seidel preconditioner.

The matrix of :mod:`aajet.gas.jacobian` has no coupling between the flow variables and the
turbulence variables, so it is two matrices: the flow part acts on Δq[:, :5] (n, 5) with a
5×5 block per cell and face, the turbulence part on Δq[:, 5:7] (n, 2) with one scalar per
cell, face and variable (k and ε are not coupled either). Per internal face f (owner o,
neighbour n) the off-diagonal couplings are

    row o, column n:  + ∂F_f/∂q_n  (``jac_r[f]``, ``tjac_r[f]``)
    row n, column o:  − ∂F_f/∂q_o  (``jac_l[f]``, ``tjac_l[f]``),

gathered through the cell → face CSR of :class:`~aajet.gas.stencil.Stencil`. Each part is
solved on its own (its own Krylov solve, its own norm).

Preconditioner: symmetric block Gauss–Seidel, P = (D + L) D⁻¹ (D + U) with L and U the parts
of the matrix below and above the block diagonal in cell order (the LU-SGS factorisation of
Yoon & Jameson, AIAA J. 26 (1988) 1025, used as a preconditioner as in Luo, Baum & Löhner,
J. Comput. Phys. 146 (1998) 664). Applying P⁻¹ is one forward and one backward sweep:

    y_c = D_c⁻¹ (r_c − Σ_{j<c} A_cj y_j),   c = 0 … n−1
    z_c = y_c − D_c⁻¹ Σ_{j>c} A_cj z_j,     c = n−1 … 0.

It needs only the cells of one process, so on a decomposed mesh it becomes block Jacobi
between the parts with Gauss–Seidel inside each. The sweeps are sequential by nature; the
product is parallel over cells.
"""

from __future__ import annotations

import numba as nb
import numpy as np


@nb.njit(cache=True, parallel=True, error_model="numpy")
def flow_product(
    diag: np.ndarray,
    jac_l: np.ndarray,
    jac_r: np.ndarray,
    cf_offsets: np.ndarray,
    cf_faces: np.ndarray,
    cf_sign: np.ndarray,
    cf_other: np.ndarray,
    x: np.ndarray,
    y: np.ndarray,
) -> None:
    """y = A x of the flow part, x and y (n, 5) distinct arrays."""
    for c in nb.prange(x.shape[0]):
        d = diag[c]
        for a in range(5):
            s = 0.0
            for b in range(5):
                s += d[a, b] * x[c, b]
            y[c, a] = s
        for j in range(cf_offsets[c], cf_offsets[c + 1]):
            o = cf_other[j]
            if o < 0:
                continue
            f = cf_faces[j]
            blk = jac_r[f] if cf_sign[j] > 0.0 else jac_l[f]
            sg = 1.0 if cf_sign[j] > 0.0 else -1.0
            for a in range(5):
                s = 0.0
                for b in range(5):
                    s += blk[a, b] * x[o, b]
                y[c, a] += sg * s


@nb.njit(cache=True, parallel=True, error_model="numpy")
def scalar_product(
    tdiag: np.ndarray,
    tjac_l: np.ndarray,
    tjac_r: np.ndarray,
    cf_offsets: np.ndarray,
    cf_faces: np.ndarray,
    cf_sign: np.ndarray,
    cf_other: np.ndarray,
    x: np.ndarray,
    y: np.ndarray,
) -> None:
    """y = A x of the turbulence part, x and y (n, 2) distinct arrays."""
    for c in nb.prange(x.shape[0]):
        for t in range(2):
            y[c, t] = tdiag[c, t] * x[c, t]
        for j in range(cf_offsets[c], cf_offsets[c + 1]):
            o = cf_other[j]
            if o < 0:
                continue
            f = cf_faces[j]
            if cf_sign[j] > 0.0:
                for t in range(2):
                    y[c, t] += tjac_r[f, t] * x[o, t]
            else:
                for t in range(2):
                    y[c, t] -= tjac_l[f, t] * x[o, t]


@nb.njit(cache=True, error_model="numpy")
def flow_gauss_seidel(
    diag_inv: np.ndarray,
    jac_l: np.ndarray,
    jac_r: np.ndarray,
    cf_offsets: np.ndarray,
    cf_faces: np.ndarray,
    cf_sign: np.ndarray,
    cf_other: np.ndarray,
    r: np.ndarray,
    z: np.ndarray,
) -> None:
    """z = P⁻¹ r of the flow part, P = (D + L) D⁻¹ (D + U); r, z (n, 5)."""
    n = r.shape[0]
    acc = np.empty(5)
    for sweep in range(2):
        forward = sweep == 0
        for k in range(n):
            c = k if forward else n - 1 - k
            for a in range(5):
                acc[a] = r[c, a] if forward else 0.0
            for j in range(cf_offsets[c], cf_offsets[c + 1]):
                o = cf_other[j]
                if o < 0 or (o < c) != forward:
                    continue
                f = cf_faces[j]
                blk = jac_r[f] if cf_sign[j] > 0.0 else jac_l[f]
                sg = 1.0 if cf_sign[j] > 0.0 else -1.0
                for a in range(5):
                    s = 0.0
                    for b in range(5):
                        s += blk[a, b] * z[o, b]
                    acc[a] -= sg * s
            di = diag_inv[c]
            for a in range(5):
                s = 0.0
                for b in range(5):
                    s += di[a, b] * acc[b]
                # forward: y_c = D⁻¹(r_c − Σ_{j<c} A_cj y_j);
                # backward: z_c = y_c − D⁻¹ Σ_{j>c} A_cj z_j
                z[c, a] = s if forward else z[c, a] + s


@nb.njit(cache=True, error_model="numpy")
def scalar_gauss_seidel(
    tdiag: np.ndarray,
    tjac_l: np.ndarray,
    tjac_r: np.ndarray,
    cf_offsets: np.ndarray,
    cf_faces: np.ndarray,
    cf_sign: np.ndarray,
    cf_other: np.ndarray,
    r: np.ndarray,
    z: np.ndarray,
) -> None:
    """z = P⁻¹ r of the turbulence part (symmetric Gauss–Seidel); r, z (n, 2)."""
    n = r.shape[0]
    for sweep in range(2):
        forward = sweep == 0
        for k in range(n):
            c = k if forward else n - 1 - k
            for t in range(2):
                acc = r[c, t] if forward else 0.0
                for j in range(cf_offsets[c], cf_offsets[c + 1]):
                    o = cf_other[j]
                    if o < 0 or (o < c) != forward:
                        continue
                    f = cf_faces[j]
                    if cf_sign[j] > 0.0:
                        acc -= tjac_r[f, t] * z[o, t]
                    else:
                        acc += tjac_l[f, t] * z[o, t]
                z[c, t] = acc / tdiag[c, t] if forward else z[c, t] + acc / tdiag[c, t]
