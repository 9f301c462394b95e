"""Linear spring–dashpot contact, as LIGGGHTS ``src/normal_model_hooke.h``.

Formulas::

    k_n = (16/15) sqrt(R*) Y* [15 m* v_c² / (16 sqrt(R*) Y*)]^(1/5)   (unless given)
    k_t = r_t k_n   (r_t = 1 in LIGGGHTS, 2/7 with ``ktToKnUser``)
    γ_n = γ_t = sqrt(4 m* k_n / (1 + (π/ln e)²)) = -2 β sqrt(m* k_n)
    F_n = k_n δ_n - γ_n v_n

The stiffness from the characteristic velocity v_c gives the same peak overlap as Hertz at
v_c. The contact lasts Δt_c = sqrt(m* (π² + ln²e) / k_n) (paper Eq. 18).
"""

from __future__ import annotations

import math

import numba


@numba.njit(cache=True, inline="always")
def linear_normal_stiffness(r_star, m_star, y_star, characteristic_velocity):
    """LIGGGHTS Hooke stiffness k_n [N/m] from the characteristic velocity [m/s]."""
    sqrt_r = math.sqrt(r_star)
    # k_n = 16/15 sqrt(R*) Y* (15 m* v_c² / (16 sqrt(R*) Y*))^(1/5)
    return (
        (16.0 / 15.0)
        * sqrt_r
        * y_star
        * (
            15.0
            * m_star
            * characteristic_velocity
            * characteristic_velocity
            / (16.0 * sqrt_r * y_star)
        )
        ** 0.2
    )


@numba.njit(cache=True, inline="always")
def linear_spring_dashpot_coefficients(
    overlap, r_star, m_star, y_star, beta, k_n_given, characteristic_velocity, tangential_ratio
):
    """Elastic normal force and coefficients of a linear spring–dashpot contact.

    Parameters
    ----------
    overlap : float
        Normal overlap δ_n > 0 [m].
    r_star, m_star, y_star : float
        Effective radius [m], mass [kg] and Young's modulus [Pa].
    beta : float
        ln e / sqrt(ln²e + π²) [-].
    k_n_given : float
        Normal stiffness [N/m]; ≤ 0 derives it from ``characteristic_velocity`` [m/s].
    tangential_ratio : float
        k_t / k_n [-].

    Returns
    -------
    f_elastic, k_n, gamma_n, k_t, gamma_t : float
        k_n δ_n [N], stiffnesses [N/m] and damping coefficients [kg/s].
    """
    if k_n_given > 0.0:
        k_n = k_n_given
    else:
        k_n = linear_normal_stiffness(r_star, m_star, y_star, characteristic_velocity)
    gamma_n = -2.0 * beta * math.sqrt(m_star * k_n)  # γ_n = sqrt(4 m* k_n / (1 + (π/ln e)²))
    return k_n * overlap, k_n, gamma_n, tangential_ratio * k_n, gamma_n


def linear_contact_time(m_star: float, k_n: float, restitution: float) -> float:
    """Contact duration of the linear spring–dashpot, paper Eq. 18 [s].

    Δt_c = sqrt(m* (π² + ln²e) / k_n).
    """
    log_e = math.log(restitution)
    return math.sqrt(m_star * (math.pi**2 + log_e * log_e) / k_n)
