"""Turbulent dispersion: discrete random walk (eddy-interaction model) driven by k–ε.

Each particle sees the mean gas velocity plus a fluctuation u′ that is constant while it
interacts with one eddy and re-sampled when the interaction ends (A. D. Gosman, E.
Ioannides, "Aspects of computer simulation of liquid-fuelled combustors", J. Energy 7 (1983)
482–490; the discrete random walk of the ANSYS Fluent Theory Guide §12.2.2.1)::

    u′_a = ζ_a √(2k/3),  ζ_a ~ N(0, 1) independent per component a    (isotropic)
    T_L  = C_L k / ε,     C_L = 0.15 (Fluent's value for k–ε models)   Lagrangian time scale
    τ_e  = 2 T_L                          (constant lifetime, default)
    τ_e  = −T_L ln r,  r ~ U(0, 1]        (``random_lifetime``)
    L_e  = C_μ^{3/4} k^{3/2} / ε,  C_μ = 0.09                           eddy size
    t_cr = −τ_p ln[1 − L_e / (τ_p |U_p − U_g|)]   (∞ when L_e ≥ τ_p |U_p − U_g|)
    t_int = min(τ_e, t_cr)

Both lifetime options give the Lagrangian autocorrelation integral T_L, so tracers
(τ_p → 0) spread with the Taylor dispersion coefficient D = u′² T_L = (2k/3) C_L k/ε per
component (G. I. Taylor, Proc. London Math. Soc. 20 (1921) 196): σ²(t) → 2 D t for t ≫ T_L.

State per particle (:class:`RandomWalkState`): the current fluctuation and the interaction time
left. Random numbers come from a caller-owned ``numpy.random.Generator``, drawn only for the
particles whose eddy has ended, so a run is reproducible from its seed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba as nb
import numpy as np

#: C_L of T_L = C_L k/ε (Fluent Theory Guide, discrete random walk with k–ε).
C_L = 0.15
#: C_μ of the eddy length scale L_e = C_μ^{3/4} k^{3/2}/ε (standard k–ε).
C_MU = 0.09


@dataclass
class RandomWalkState:
    """Per-particle state of the discrete random walk (mutable plain arrays).

    Attributes
    ----------
    fluctuation : (n, 3) float64
        Current u′ [m/s].
    time_left : (n,) float64
        Interaction time left with the current eddy [s]; ≤ 0 means "sample a new eddy".
    """

    fluctuation: np.ndarray
    time_left: np.ndarray

    @classmethod
    def new(cls, n: int) -> RandomWalkState:
        """State of n particles that all start a new eddy at the next step."""
        return cls(np.zeros((n, 3)), np.zeros(n))

    def resize(self, keep: np.ndarray, n_new: int) -> RandomWalkState:
        """State of the particles ``keep`` (indices or mask) followed by ``n_new`` new ones."""
        return RandomWalkState(
            np.concatenate([self.fluctuation[keep], np.zeros((n_new, 3))]),
            np.concatenate([self.time_left[keep], np.zeros(n_new)]),
        )


def lagrangian_time_scale(
    k: np.ndarray | float, eps: np.ndarray | float, c_l: float = C_L
) -> np.ndarray:
    """T_L = C_L k/ε [s] for k [m²/s²] and ε [m²/s³]."""
    return c_l * np.asarray(k, dtype=np.float64) / np.asarray(eps, dtype=np.float64)


def taylor_diffusivity(
    k: np.ndarray | float, eps: np.ndarray | float, c_l: float = C_L
) -> np.ndarray:
    """Tracer dispersion coefficient per component D = u′² T_L = (2k/3) C_L k/ε [m²/s]."""
    return 2.0 / 3.0 * np.asarray(k, dtype=np.float64) * lagrangian_time_scale(k, eps, c_l)


@nb.njit(cache=True)
def _renew(idx, zeta, uni, k, eps, slip, tau_p, c_l, random_lifetime, fluct, time_left):
    for j in range(idx.shape[0]):
        i = idx[j]
        if not (k[i] > 0.0 and eps[i] > 0.0):
            fluct[i, :] = 0.0
            time_left[i] = 0.0  # laminar: no eddy, try again next step
            continue
        u_rms = math.sqrt(2.0 * k[i] / 3.0)  # u′ = ζ √(2k/3)
        for a in range(3):
            fluct[i, a] = zeta[j, a] * u_rms
        t_l = c_l * k[i] / eps[i]  # T_L = C_L k/ε
        if random_lifetime:
            tau_e = -t_l * math.log(uni[j])  # τ_e = −T_L ln r
        else:
            tau_e = 2.0 * t_l  # τ_e = 2 T_L
        t_int = tau_e
        s = tau_p[i] * slip[i]
        l_e = C_MU**0.75 * k[i] ** 1.5 / eps[i]  # L_e = C_μ^{3/4} k^{3/2}/ε
        if s > l_e:
            t_int = min(tau_e, -tau_p[i] * math.log(1.0 - l_e / s))  # t_cr
        time_left[i] += t_int  # keeps the mean interaction time exact for Δt > t_int


def random_walk_step(
    state: RandomWalkState,
    k: np.ndarray,
    eps: np.ndarray,
    slip: np.ndarray | float,
    tau_p: np.ndarray | float,
    dt: float,
    rng: np.random.Generator,
    c_l: float = C_L,
    random_lifetime: bool = False,
) -> np.ndarray:
    """Advance the random walk by one step and return the fluctuation seen by each particle.

    Parameters
    ----------
    state : RandomWalkState
        Updated in place.
    k : (n,) float64
        Turbulent kinetic energy at the particles [m²/s²].
    eps : (n,) float64
        Dissipation rate at the particles [m²/s³].
    slip : float or (n,) float64
        |U_p − U_g| [m/s] (for the eddy-crossing time).
    tau_p : float or (n,) float64
        Particle relaxation time τ_p [s]; 0 for tracers.
    dt : float
        Time step [s]; the returned u′ holds over [t, t + dt].
    rng : numpy.random.Generator
        Source of ζ and r.
    c_l : float
        C_L of T_L = C_L k/ε.
    random_lifetime : bool
        Exponentially distributed τ_e instead of τ_e = 2 T_L.

    Returns
    -------
    (n, 3) float64
        u′ [m/s] (a view of ``state.fluctuation``; add it to the interpolated mean velocity).
    """
    n = state.time_left.shape[0]
    k = np.ascontiguousarray(np.broadcast_to(np.asarray(k, dtype=np.float64), (n,)))
    eps = np.ascontiguousarray(np.broadcast_to(np.asarray(eps, dtype=np.float64), (n,)))
    slip = np.ascontiguousarray(np.broadcast_to(np.asarray(slip, dtype=np.float64), (n,)))
    tau_p = np.ascontiguousarray(np.broadcast_to(np.asarray(tau_p, dtype=np.float64), (n,)))
    idx = np.flatnonzero(state.time_left <= 0.0)
    if idx.size:
        zeta = rng.standard_normal((idx.size, 3))
        uni = 1.0 - rng.random(idx.size) if random_lifetime else np.ones(idx.size)  # r ∈ (0, 1]
        _renew(
            idx, zeta, uni, k, eps, slip, tau_p, float(c_l), bool(random_lifetime),
            state.fluctuation, state.time_left,
        )  # fmt: skip
    state.time_left -= dt
    return state.fluctuation
