"""Hertz–Mindlin (no-slip) contact, as LIGGGHTS ``src/normal_model_hertz.h``.

Formulas (``docs/physics.md`` §1.2)::

    S_n = 2 Y* sqrt(R* δ_n),   S_t = 8 G* sqrt(R* δ_n)
    k_n = (4/3) Y* sqrt(R* δ_n),  k_t = S_t
    γ_n = -2 sqrt(5/6) β sqrt(S_n m*),   γ_t = -2 sqrt(5/6) β sqrt(S_t m*)
    F_n = k_n δ_n - γ_n v_n

With this damping a head-on collision returns e_out = e_in independent of the impact speed
(the contact ends at δ_n = 0; no force clipping).
"""

from __future__ import annotations

import math

import numba

SQRT_5_6 = math.sqrt(5.0 / 6.0)


@numba.njit(cache=True, inline="always")
def hertz_mindlin_coefficients(overlap, r_star, m_star, y_star, g_star, beta):
    """Elastic normal force and stiffness/damping coefficients of a Hertz–Mindlin contact.

    Parameters
    ----------
    overlap : float
        Normal overlap δ_n > 0 [m].
    r_star, m_star : float
        Effective radius [m] and mass [kg].
    y_star, g_star : float
        Effective Young's and shear moduli [Pa].
    beta : float
        ln e / sqrt(ln²e + π²) [-].

    Returns
    -------
    f_elastic : float
        k_n δ_n [N].
    k_n, gamma_n, k_t, gamma_t : float
        Stiffnesses [N/m] and damping coefficients [kg/s].
    """
    sqrt_rd = math.sqrt(r_star * overlap)
    s_n = 2.0 * y_star * sqrt_rd  # S_n = 2 Y* sqrt(R* δ)
    s_t = 8.0 * g_star * sqrt_rd  # S_t = 8 G* sqrt(R* δ)
    k_n = (4.0 / 3.0) * y_star * sqrt_rd  # k_n = 4/3 Y* sqrt(R* δ)
    # γ_n = -2 sqrt(5/6) β sqrt(S_n m*),  γ_t = -2 sqrt(5/6) β sqrt(S_t m*)
    gamma_n = -2.0 * SQRT_5_6 * beta * math.sqrt(s_n * m_star)
    gamma_t = -2.0 * SQRT_5_6 * beta * math.sqrt(s_t * m_star)
    return k_n * overlap, k_n, gamma_n, s_t, gamma_t


def hertz_contact_time(
    m_star: float, r_star: float, y_star: float, impact_velocity: float
) -> float:
    """Duration of an elastic (e = 1) head-on Hertz impact [s].

    t_c = 2.868 (m*² / (R* Y*² v))^(1/5)  (Johnson, *Contact Mechanics* §11.4, with
    F = (4/3) Y* R*^½ δ^(3/2)).

    Parameters
    ----------
    m_star, r_star, y_star : float
        Effective mass [kg], radius [m] and Young's modulus [Pa].
    impact_velocity : float
        Normal approach speed [m/s].
    """
    return 2.868 * (m_star * m_star / (r_star * y_star * y_star * impact_velocity)) ** 0.2
