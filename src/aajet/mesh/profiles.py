"""Radius profiles r(z) of axisymmetric nozzles (cylindrical, converging, converging–diverging).

The nozzle runs from its inlet at z = 0 to its exit at z = L. Three kinds are supported:

``cylindrical``
    r(z) = r_e.
``converging``
    Linear taper (a cone frustum) from the inlet radius r_i to the exit radius r_e:
    r(z) = r_i + (r_e − r_i) z / L.
``converging_diverging``
    Two cosine-blended sections joined at the throat z_t = s_t L (s_t = ``throat_position``):
    r(z) = r_t + (r_i − r_t) (1 + cos(π z / z_t)) / 2 for z ≤ z_t and
    r(z) = r_t + (r_e − r_t) (1 − cos(π (z − z_t)/(L − z_t))) / 2 for z ≥ z_t.
    The profile is C¹ (dr/dz = 0 at the inlet, the throat and the exit).

The volume ∫₀ᴸ π r² dz is analytic for every kind (used to verify meshes).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: Profile kinds understood by :class:`RadiusProfile`.
PROFILE_KINDS: tuple[str, ...] = ("cylindrical", "converging", "converging_diverging")


@dataclass(frozen=True)
class RadiusProfile:
    """Radius r(z) of an axisymmetric nozzle bore.

    Parameters
    ----------
    kind : str
        One of :data:`PROFILE_KINDS`.
    length : float
        Nozzle length L [m]; the inlet is at z = 0, the exit at z = L.
    exit_diameter : float
        Exit diameter d_e = 2 r_e [m].
    inlet_diameter : float, optional
        Inlet diameter d_i [m] (converging and converging–diverging); defaults to ``exit_diameter``.
    throat_diameter : float, optional
        Throat diameter d_t [m] (converging–diverging only); must not exceed d_i or d_e.
    throat_position : float
        Throat position as a fraction s_t of L, 0 < s_t < 1 (converging–diverging only).

    Raises
    ------
    ValueError
        For an unknown kind or non-physical dimensions.
    """

    kind: str = "cylindrical"
    length: float = 7.0e-3
    exit_diameter: float = 0.28e-3
    inlet_diameter: float | None = None
    throat_diameter: float | None = None
    throat_position: float = 0.5

    def __post_init__(self) -> None:
        if self.kind not in PROFILE_KINDS:
            raise ValueError(
                f"unknown nozzle profile kind {self.kind!r}; known: {', '.join(PROFILE_KINDS)}"
            )
        if not (self.length > 0.0 and self.exit_diameter > 0.0):
            raise ValueError(
                f"nozzle length and exit diameter must be > 0, got {self.length}, "
                f"{self.exit_diameter}"
            )
        if self.inlet_diameter is not None and not self.inlet_diameter > 0.0:
            raise ValueError(f"inlet_diameter must be > 0, got {self.inlet_diameter}")
        if self.kind == "converging_diverging":
            if self.throat_diameter is None or not self.throat_diameter > 0.0:
                raise ValueError(
                    f"a converging_diverging nozzle needs throat_diameter > 0, got "
                    f"{self.throat_diameter}"
                )
            if self.throat_diameter > min(self.inlet_radius, self.exit_radius) * 2.0:
                raise ValueError(
                    f"throat_diameter {self.throat_diameter} exceeds the inlet or exit diameter"
                )
            if not 0.0 < self.throat_position < 1.0:
                raise ValueError(f"throat_position must be in (0, 1), got {self.throat_position}")

    # ---------------------------------------------------------------- constructors
    @classmethod
    def cylindrical(cls, diameter: float, length: float) -> RadiusProfile:
        """Straight bore of the given diameter [m] and length [m]."""
        return cls("cylindrical", length, diameter)

    @classmethod
    def converging(
        cls, inlet_diameter: float, exit_diameter: float, length: float
    ) -> RadiusProfile:
        """Linear taper from ``inlet_diameter`` to ``exit_diameter`` [m] over ``length`` [m]."""
        return cls("converging", length, exit_diameter, inlet_diameter=inlet_diameter)

    @classmethod
    def converging_diverging(
        cls,
        inlet_diameter: float,
        throat_diameter: float,
        exit_diameter: float,
        length: float,
        throat_position: float = 0.5,
    ) -> RadiusProfile:
        """Cosine-blended inlet → throat → exit bore (all diameters and the length in m)."""
        return cls(
            "converging_diverging",
            length,
            exit_diameter,
            inlet_diameter=inlet_diameter,
            throat_diameter=throat_diameter,
            throat_position=throat_position,
        )

    # ------------------------------------------------------------------ radii
    @property
    def exit_radius(self) -> float:
        """r_e [m]."""
        return 0.5 * self.exit_diameter

    @property
    def inlet_radius(self) -> float:
        """r_i = r(0) [m]."""
        if self.kind == "cylindrical" or self.inlet_diameter is None:
            return self.exit_radius
        return 0.5 * self.inlet_diameter

    @property
    def throat_radius(self) -> float:
        """Smallest radius of the bore [m] (r_t for converging–diverging)."""
        if self.kind == "converging_diverging":
            return 0.5 * float(self.throat_diameter)
        return min(self.inlet_radius, self.exit_radius)

    @property
    def max_radius(self) -> float:
        """Largest radius of the bore [m] (at the inlet or the exit)."""
        return max(self.inlet_radius, self.exit_radius)

    def __call__(self, z: np.ndarray | float) -> np.ndarray:
        """Radius r(z) [m] at axial positions z [m]; z is clipped to [0, L]."""
        z = np.clip(np.asarray(z, dtype=np.float64), 0.0, self.length)
        r_i, r_e, L = self.inlet_radius, self.exit_radius, self.length
        if self.kind == "cylindrical":
            return np.full_like(z, r_e)
        if self.kind == "converging":
            return r_i + (r_e - r_i) * z / L  # r = r_i + (r_e − r_i) z/L
        r_t = self.throat_radius
        z_t = self.throat_position * L
        up = r_t + (r_i - r_t) * 0.5 * (1.0 + np.cos(np.pi * z / z_t))
        down = r_t + (r_e - r_t) * 0.5 * (1.0 - np.cos(np.pi * (z - z_t) / (L - z_t)))
        return np.where(z <= z_t, up, down)

    # ----------------------------------------------------------------- volume
    def volume(self) -> float:
        """Analytic bore volume V = ∫₀ᴸ π r(z)² dz [m³].

        Frustum: V = π L (r_i² + r_i r_e + r_e²)/3. Cosine section r = a + b c(s) with
        c = (1 ± cos π s)/2 over length ℓ: ⟨c⟩ = 1/2, ⟨c²⟩ = 3/8, so
        V = π ℓ (a² + a b + 3 b²/8).
        """
        r_i, r_e, L = self.inlet_radius, self.exit_radius, self.length
        if self.kind == "cylindrical":
            return math.pi * r_e**2 * L
        if self.kind == "converging":
            return math.pi * L * (r_i**2 + r_i * r_e + r_e**2) / 3.0
        r_t = self.throat_radius
        z_t = self.throat_position * L

        def section(length: float, a: float, b: float) -> float:
            return math.pi * length * (a * a + a * b + 0.375 * b * b)

        return section(z_t, r_t, r_i - r_t) + section(L - z_t, r_t, r_e - r_t)

    def wall_area(self, n: int = 4096) -> float:
        """Lateral area ∫ 2π r √(1 + r′²) dz [m²] (composite Simpson rule on ``n`` intervals)."""
        n += n % 2
        z = np.linspace(0.0, self.length, n + 1)
        r = self(z)
        dr = np.gradient(r, z, edge_order=2)
        f = 2.0 * np.pi * r * np.sqrt(1.0 + dr * dr)
        w = np.ones(n + 1)
        w[1:-1:2], w[2:-1:2] = 4.0, 2.0
        return float((self.length / n) / 3.0 * np.dot(w, f))
