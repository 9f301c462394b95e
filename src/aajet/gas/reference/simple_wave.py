"""Exact nonlinear simple wave of the 1-D Euler equations (smooth, before wave breaking).

A right-running isentropic simple wave into gas at rest (ρ₀, p₀, a₀) keeps the Riemann
invariant J₋ = u − 2a/(γ−1) = −2a₀/(γ−1) uniform, so a = a₀ + (γ−1)u/2,
ρ = ρ₀ (a/a₀)^{2/(γ−1)}, p = p₀ (a/a₀)^{2γ/(γ−1)}; u is constant along the C₊ characteristics
dx/dt = u + a: u(x, t) = u₀(ξ) with x = ξ + (u₀(ξ) + a(ξ)) t (e.g. Whitham, *Linear and Nonlinear
Waves* (1974), §6.8). The initial velocity here is u₀ = A sin⁴(π (x − x_a)/(x_b − x_a)) on
[x_a, x_b], zero outside.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq


@dataclass(frozen=True)
class SimpleWave:
    """The wave's parameters (SI or any consistent units)."""

    amplitude: float = 0.1
    x_a: float = 0.1
    x_b: float = 0.5
    rho0: float = 1.0
    p0: float = 1.0
    gamma: float = 1.4

    @property
    def a0(self) -> float:
        """Sound speed of the gas at rest."""
        return math.sqrt(self.gamma * self.p0 / self.rho0)

    def u0(self, x: np.ndarray) -> np.ndarray:
        """Initial velocity u₀(x)."""
        x = np.asarray(x, dtype=float)
        s = (x - self.x_a) / (self.x_b - self.x_a)
        inside = (s > 0.0) & (s < 1.0)
        return np.where(inside, self.amplitude * np.sin(np.pi * np.clip(s, 0.0, 1.0)) ** 4, 0.0)

    def from_velocity(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(ρ, u, p) of the simple wave with velocity u."""
        g = self.gamma
        a = self.a0 + 0.5 * (g - 1.0) * np.asarray(u, dtype=float)
        ratio = a / self.a0
        return (
            self.rho0 * ratio ** (2.0 / (g - 1.0)),
            np.asarray(u, float),
            self.p0 * ratio ** (2.0 * g / (g - 1.0)),
        )

    def breaking_time(self) -> float:
        """t_b = −1 / min_ξ d(u + a)/dξ, the first crossing of characteristics."""
        xi = np.linspace(self.x_a, self.x_b, 20001)
        slope = np.gradient(0.5 * (self.gamma + 1.0) * self.u0(xi), xi)
        return -1.0 / slope.min()

    def velocity(self, x: np.ndarray, t: float) -> np.ndarray:
        """u(x, t) for t below the breaking time."""
        if t >= self.breaking_time():
            raise ValueError("the simple wave has broken (shock) before this time")
        g = self.gamma
        x = np.asarray(x, dtype=float)
        out = np.zeros_like(x)
        speed0 = self.a0  # characteristics outside the pulse move with a₀
        lo = self.x_a + speed0 * t
        hi = self.x_b + speed0 * t
        for i, xv in np.ndenumerate(x):
            if xv <= lo or xv >= hi:
                continue

            def residual(xi: float, xv: float = xv) -> float:
                u = float(self.u0(xi))
                return xi + (u + self.a0 + 0.5 * (g - 1.0) * u) * t - xv

            xi = brentq(residual, self.x_a, self.x_b, xtol=1e-14)
            out[i] = float(self.u0(xi))
        return out

    def cell_averages(
        self, edges: np.ndarray, t: float, n_sub: int = 16
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Cell averages of (ρ, u, p) over [edges[i], edges[i+1]] at time t (Gauss–Legendre)."""
        edges = np.asarray(edges, dtype=float)
        nodes, weights = np.polynomial.legendre.leggauss(n_sub)
        half = 0.5 * (edges[1:] - edges[:-1])
        mid = 0.5 * (edges[1:] + edges[:-1])
        x = mid[:, None] + half[:, None] * nodes[None, :]
        rho, u, p = self.from_velocity(self.velocity(x, t))
        w = 0.5 * weights[None, :]
        return (rho * w).sum(axis=1), (u * w).sum(axis=1), (p * w).sum(axis=1)
