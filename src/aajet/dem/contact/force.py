"""One contact, resolved: normal model + tangential history + rolling friction.

Shared by the particle–particle and the particle–wall kernels. Conventions: the unit normal
n points from the partner (j, or the wall) towards particle i; the relative velocity is that
of i's surface with respect to j's at the contact point; v_n = v_rel·n is negative while the
surfaces approach. The force on i is F_n n + F_t with (LIGGGHTS ``normal_model_hertz.h``)::

    F_n = k_n δ_n - γ_n v_n        (optionally clipped at 0: LIGGGHTS ``limitForce``)

The kernel returns F_i, the vector n × F_t (the torque on a partner whose contact point is at
distance c along -n is -c n × F_t) and the rolling torque T_r (torque -T_r on i, +T_r on j).
"""

from __future__ import annotations

import numba

from aajet.dem.contact import HERTZ_MINDLIN
from aajet.dem.contact.hertz_mindlin import hertz_mindlin_coefficients
from aajet.dem.contact.linear_spring_dashpot import linear_spring_dashpot_coefficients
from aajet.dem.contact.tangential import tangential_history_force
from aajet.dem.materials import BETA, FRICTION, G_STAR, ROLLING_FRICTION, Y_STAR
from aajet.dem.rolling import ROLLING_CDT, ROLLING_EPSD2
from aajet.dem.rolling.cdt import cdt_torque
from aajet.dem.rolling.epsd2 import epsd2_torque

#: Entries of the ``settings`` array of :func:`resolve_contact`.
SET_LIMIT_FORCE, SET_LINEAR_KN, SET_CHAR_VELOCITY, SET_KT_RATIO = range(4)
N_SETTINGS = 4
#: Doubles of history per contact: tangential spring ξ (3), rolling spring torque (3).
N_HISTORY = 6


@numba.njit(cache=True, inline="always")
def resolve_contact(
    model, rolling, overlap, nx, ny, nz, vrx, vry, vrz, wrx, wry, wrz,
    r_star, m_star, prop, settings, dt, hist,
):  # fmt: skip
    """Force on i, n × F_t and rolling torque of one contact; updates ``hist`` (6,) in place.

    Parameters
    ----------
    model, rolling : int
        Contact and rolling model ids (:data:`aajet.dem.contact.CONTACT_MODELS`,
        :data:`aajet.dem.rolling.ROLLING_MODELS`).
    overlap : float
        δ_n > 0 [m].
    nx, ny, nz : float
        Unit normal from the partner towards i.
    vrx, vry, vrz : float
        Relative velocity of the surfaces at the contact [m/s].
    wrx, wry, wrz : float
        Relative angular velocity ω_i - ω_j [rad/s].
    r_star, m_star : float
        Effective radius [m] and mass [kg].
    prop : (6,) float array
        Pair properties, a row of :attr:`aajet.dem.materials.ContactTable.props`.
    settings : (4,) float array
        limitForce flag, linear k_n [N/m], characteristic velocity [m/s], k_t/k_n.
    dt : float
        Time step [s].
    hist : (6,) float array
        Contact history (ξ, rolling torque), updated.

    Returns
    -------
    tuple of 9 float
        F_i (3) [N], n × F_t (3) [N], T_r (3) [N m].
    """
    if model == HERTZ_MINDLIN:
        f_el, k_n, gamma_n, k_t, gamma_t = hertz_mindlin_coefficients(
            overlap, r_star, m_star, prop[Y_STAR], prop[G_STAR], prop[BETA]
        )
    else:
        f_el, k_n, gamma_n, k_t, gamma_t = linear_spring_dashpot_coefficients(
            overlap, r_star, m_star, prop[Y_STAR], prop[BETA],
            settings[SET_LINEAR_KN], settings[SET_CHAR_VELOCITY], settings[SET_KT_RATIO],
        )  # fmt: skip
    v_n = vrx * nx + vry * ny + vrz * nz
    f_n = f_el - gamma_n * v_n  # F_n = k_n δ_n - γ_n v_n
    if settings[SET_LIMIT_FORCE] > 0.0 and f_n < 0.0:
        f_n = 0.0
    f_abs = abs(f_n)
    vtx = vrx - v_n * nx
    vty = vry - v_n * ny
    vtz = vrz - v_n * nz
    ftx, fty, ftz = tangential_history_force(
        hist, vtx, vty, vtz, nx, ny, nz, k_t, gamma_t, prop[FRICTION] * f_abs, dt
    )
    if rolling == ROLLING_CDT:
        trx, try_, trz = cdt_torque(wrx, wry, wrz, nx, ny, nz, f_el, r_star, prop[ROLLING_FRICTION])
    elif rolling == ROLLING_EPSD2:
        trx, try_, trz = epsd2_torque(
            hist, wrx, wry, wrz, nx, ny, nz, k_t, f_abs, r_star, prop[ROLLING_FRICTION], dt
        )
    else:
        trx, try_, trz = 0.0, 0.0, 0.0
    return (
        f_n * nx + ftx,
        f_n * ny + fty,
        f_n * nz + ftz,
        ny * ftz - nz * fty,  # n × F_t
        nz * ftx - nx * ftz,
        nx * fty - ny * ftx,
        trx,
        try_,
        trz,
    )
