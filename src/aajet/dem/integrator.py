"""Velocity Verlet for translation and rotation, with Guo's effective mass (paper Eq. 3).

Per step (Allen & Tildesley §3.2.1)::

    v += ½Δt F/m_eff,  ω += ½Δt T/I,  x += Δt v        (begin_step)
    F, T ← forces at the new positions                     (contact kernels)
    v += ½Δt F/m_eff,  ω += ½Δt T/I                       (finish_step)

with m_eff = (ρp + C_A ρg) V = m + C_A ρg V (C_A = 2, Guo 2011) and I = m d²/10 (true mass).
The body force (ρp - ρg) V g is added by :mod:`aajet.dem.wall_contact`. The damping forces
see the half-step velocities, as in LIGGGHTS.
"""

from __future__ import annotations

import math

import numba


@numba.njit(cache=True, parallel=True)
def begin_step(
    n, pos, vel, omega, force, torque, mass, inertia, radius, gas_density, added_mass,
    pos_old, pos_build, dt,
):  # fmt: skip
    """First half kick and drift; returns the largest squared displacement since the build."""
    max_d2 = 0.0
    h = 0.5 * dt
    for i in numba.prange(n):
        vol = math.pi / 6.0 * (2.0 * radius[i]) ** 3
        inv_m = 1.0 / (mass[i] + added_mass * gas_density[i] * vol)  # m_eff = (ρp + C_A ρg) V
        inv_i = 1.0 / inertia[i]
        d2 = 0.0
        for a in range(3):
            vel[i, a] += h * force[i, a] * inv_m  # v += ½Δt F/m_eff
            omega[i, a] += h * torque[i, a] * inv_i  # ω += ½Δt T/I
            pos_old[i, a] = pos[i, a]
            pos[i, a] += dt * vel[i, a]  # x += Δt v
            da = pos[i, a] - pos_build[i, a]
            d2 += da * da
        max_d2 = max(max_d2, d2)
    return max_d2


@numba.njit(cache=True, parallel=True)
def finish_step(
    n, vel, omega, force, torque, mass, inertia, radius, gas_density, added_mass,
    row_start, col_start, col_pairs, pair_out, dt,
):  # fmt: skip
    """Gather the pair forces into force/torque, then the second half kick."""
    h = 0.5 * dt
    for i in numba.prange(n):
        fx, fy, fz = force[i, 0], force[i, 1], force[i, 2]
        tx, ty, tz = torque[i, 0], torque[i, 1], torque[i, 2]
        for k in range(row_start[i], row_start[i + 1]):  # pairs (i, j): force on i
            fx += pair_out[k, 0]
            fy += pair_out[k, 1]
            fz += pair_out[k, 2]
            tx += pair_out[k, 3]
            ty += pair_out[k, 4]
            tz += pair_out[k, 5]
        for m in range(col_start[i], col_start[i + 1]):  # pairs (j, i): reaction
            k = col_pairs[m]
            fx -= pair_out[k, 0]
            fy -= pair_out[k, 1]
            fz -= pair_out[k, 2]
            tx += pair_out[k, 6]
            ty += pair_out[k, 7]
            tz += pair_out[k, 8]
        force[i, 0], force[i, 1], force[i, 2] = fx, fy, fz
        torque[i, 0], torque[i, 1], torque[i, 2] = tx, ty, tz
        vol = math.pi / 6.0 * (2.0 * radius[i]) ** 3
        inv_m = 1.0 / (mass[i] + added_mass * gas_density[i] * vol)
        inv_i = 1.0 / inertia[i]
        vel[i, 0] += h * fx * inv_m
        vel[i, 1] += h * fy * inv_m
        vel[i, 2] += h * fz * inv_m
        omega[i, 0] += h * tx * inv_i
        omega[i, 1] += h * ty * inv_i
        omega[i, 2] += h * tz * inv_i
