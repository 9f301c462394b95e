"""Double cosine smoothing kernel (Yang, Peng & Liu 2014), in corrected form.

With H the support radius and s = r/H ∈ [0, 1] (docs/physics.md §2.2)::

    W(r; H) = α_D [4 cos(π s) + cos(2π s) + 3],   s ≤ 1;   W = 0 for s > 1
    α_1D = 1/(6H),   α_2D = π/[(3π² − 16) H²],   α_3D = π/[(4π² − 30) H³]

Source: X. F. Yang, S. L. Peng, M. B. Liu, "A new kernel function for SPH with applications to
free surface flows", Appl. Math. Model. 38 (2014) 3822–3833. The paper we follow (Zhu et al.
2021, Eq. 15) prints α = π/[(4π² − 30)(κd)²] and the argument (π/κ)|r − r_j|/(κd); both are
typos (the first mixes the 3-D numerator with a 2-D power, the second makes W vanish at κ²d
instead of κd). docs/physics.md §2.2 gives the corrected constants used here, which make
∫W dV = 1 exactly and W, W′, W″ vanish at r = H.
"""

from __future__ import annotations

import math

import numba

NAME = "double_cosine"
ID = 0

_PI = math.pi
_A1 = 1.0 / 6.0  # α_1D H
_A2 = _PI / (3.0 * _PI * _PI - 16.0)  # α_2D H²
_A3 = _PI / (4.0 * _PI * _PI - 30.0)  # α_3D H³


@numba.njit(cache=True, inline="always")
def alpha(support, dim):
    """Normalisation α_D of the double cosine kernel [m^-dim].

    Parameters
    ----------
    support : float
        Support radius H [m].
    dim : int
        Space dimension 1, 2 or 3.
    """
    if dim == 1:
        return _A1 / support  # α_1D = 1/(6H)
    if dim == 2:
        return _A2 / (support * support)  # α_2D = π/[(3π² − 16)H²]
    return _A3 / (support * support * support)  # α_3D = π/[(4π² − 30)H³]


@numba.njit(cache=True, inline="always")
def value(r, support, dim):
    """W(r; H) [m^-dim]; zero for r > H.

    Parameters
    ----------
    r : float
        Distance from the particle centre [m], ≥ 0.
    support : float
        Support radius H [m].
    dim : int
        Space dimension 1, 2 or 3.
    """
    if r > support:
        return 0.0
    s = r / support
    return alpha(support, dim) * (4.0 * math.cos(_PI * s) + math.cos(2.0 * _PI * s) + 3.0)


@numba.njit(cache=True, inline="always")
def derivative(r, support, dim):
    """dW/dr [m^-(dim+1)]: α [−4π sin(πs) − 2π sin(2πs)]/H; zero for r > H."""
    if r > support:
        return 0.0
    s = r / support
    return (
        alpha(support, dim)
        * (-4.0 * _PI * math.sin(_PI * s) - 2.0 * _PI * math.sin(2.0 * _PI * s))
        / support
    )


@numba.njit(cache=True, inline="always")
def second_derivative(r, support, dim):
    """d²W/dr² [m^-(dim+2)]: −4π² α [cos(πs) + cos(2πs)]/H²; zero for r > H."""
    if r > support:
        return 0.0
    s = r / support
    return (
        -4.0
        * _PI
        * _PI
        * alpha(support, dim)
        * (math.cos(_PI * s) + math.cos(2.0 * _PI * s))
        / (support * support)
    )
