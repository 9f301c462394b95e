"""Particle–particle contact forces over the neighbour list (Numba, parallel over rows).

Each listed pair is resolved once, by the thread that owns the row of its lower-id particle,
and its force and the torques on both members are written to ``pair_out``; the per-particle
sums are gathered afterwards (:func:`aajet.dem.integrator.finish_step`), so no two threads
write the same memory.

Kinematics (n from j to i, contact point at the middle of the overlap, lever arms
c_i = R_i - δ/2, c_j = R_j - δ/2)::

    v_rel = v_i - v_j - (c_i ω_i + c_j ω_j) × n,   ω_rel = ω_i - ω_j
    R* = R_i R_j / (R_i + R_j),  m* = m_i m_j / (m_i + m_j)
    torque on i: -c_i n × F_t - T_r,   on j: -c_j n × F_t + T_r
"""

from __future__ import annotations

import math

import numba

from aajet.dem.contact.force import resolve_contact


@numba.njit(cache=True, parallel=True)
def compute_pair_forces(
    n, pos, vel, omega, radius, mass, material, row_start, pair_j, pair_hist, pair_active,
    pair_out, props, model, rolling, settings, dt,
):  # fmt: skip
    """Resolve every listed pair; fill ``pair_out`` and update history and active flags.

    Parameters
    ----------
    n : int
        Live particles.
    pos, vel, omega : (N, 3) float64
        Positions [m], velocities [m/s], angular velocities [rad/s].
    radius, mass : (N,) float64
        Radii [m] and true masses [kg].
    material : (N,) int32
        Material indices.
    row_start, pair_j : CSR of the pair list.
    pair_hist : (P, 6) float64; pair_active : (P,) uint8
        Contact history and flags, updated.
    pair_out : (P, 9) float64
        Output: force on i, torque on i, torque on j.
    props : (M, M, 6) float64
        Contact table.
    model, rolling : int
        Model ids.
    settings : (4,) float64
        Contact settings (see :mod:`aajet.dem.contact.force`).
    dt : float
        Time step [s].
    """
    for i in numba.prange(n):
        ri = radius[i]
        for k in range(row_start[i], row_start[i + 1]):
            j = pair_j[k]
            dx = pos[i, 0] - pos[j, 0]
            dy = pos[i, 1] - pos[j, 1]
            dz = pos[i, 2] - pos[j, 2]
            rj = radius[j]
            rsum = ri + rj
            d2 = dx * dx + dy * dy + dz * dz
            if d2 >= rsum * rsum or d2 == 0.0:
                if pair_active[k]:
                    pair_active[k] = 0
                    for c in range(pair_hist.shape[1]):
                        pair_hist[k, c] = 0.0
                for c in range(9):
                    pair_out[k, c] = 0.0
                continue
            dist = math.sqrt(d2)
            nx, ny, nz = dx / dist, dy / dist, dz / dist
            overlap = rsum - dist
            ci = ri - 0.5 * overlap
            cj = rj - 0.5 * overlap
            # s = c_i ω_i + c_j ω_j ; v_rel = v_i - v_j - s × n
            sx = ci * omega[i, 0] + cj * omega[j, 0]
            sy = ci * omega[i, 1] + cj * omega[j, 1]
            sz = ci * omega[i, 2] + cj * omega[j, 2]
            vrx = vel[i, 0] - vel[j, 0] - (sy * nz - sz * ny)
            vry = vel[i, 1] - vel[j, 1] - (sz * nx - sx * nz)
            vrz = vel[i, 2] - vel[j, 2] - (sx * ny - sy * nx)
            r_star = ri * rj / rsum  # R* = R_i R_j/(R_i + R_j)
            m_star = mass[i] * mass[j] / (mass[i] + mass[j])  # m* = m_i m_j/(m_i + m_j)
            fx, fy, fz, tx, ty, tz, rx, ry, rz = resolve_contact(
                model, rolling, overlap, nx, ny, nz, vrx, vry, vrz,
                omega[i, 0] - omega[j, 0], omega[i, 1] - omega[j, 1], omega[i, 2] - omega[j, 2],
                r_star, m_star, props[material[i], material[j]], settings, dt, pair_hist[k],
            )  # fmt: skip
            pair_active[k] = 1
            pair_out[k, 0] = fx
            pair_out[k, 1] = fy
            pair_out[k, 2] = fz
            pair_out[k, 3] = -ci * tx - rx
            pair_out[k, 4] = -ci * ty - ry
            pair_out[k, 5] = -ci * tz - rz
            pair_out[k, 6] = -cj * tx + rx
            pair_out[k, 7] = -cj * ty + ry
            pair_out[k, 8] = -cj * tz + rz
