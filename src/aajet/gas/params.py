"""Parameters of the gas solver: one frozen dataclass of SI values (:class:`GasParams`).

The config layer's ``[gas]`` section maps onto it with :meth:`GasParams.from_config`; tests and
scripts construct it directly. Mesh patch types map to boundary conditions by
:data:`DEFAULT_BOUNDARY_CONDITIONS` unless ``boundary_conditions`` overrides a patch by name.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import Any

logger = logging.getLogger(__name__)

#: Boundary condition used for each mesh patch type unless overridden.
DEFAULT_BOUNDARY_CONDITIONS: dict[str, str] = {
    "inlet": "total_pressure_inlet",
    "outlet": "pressure_outlet",
    "opening": "opening",
    "wall": "wall",
    "symmetry": "slip",
}

PRESSURE_TERMS: tuple[str, ...] = ("model_b", "model_a")
RECONSTRUCTIONS: tuple[str, ...] = ("linear", "first_order")
LIMITERS: tuple[str, ...] = ("venkatakrishnan", "none")
TIME_INTEGRATORS: tuple[str, ...] = ("ssp_rk3", "ssp_rk2")
STEADY_SOLVERS: tuple[str, ...] = ("implicit", "explicit")
IMPLICIT_JACOBIANS: tuple[str, ...] = ("first_order", "rusanov")


def _check_choice(name: str, value: str, allowed: tuple[str, ...]) -> None:
    if value not in allowed:
        raise ValueError(f"gas.{name} = {value!r} is unknown; known: {', '.join(allowed)}")


@dataclass(frozen=True)
class GasParams:
    """Physical and numerical parameters of the compressible gas solver (SI units).

    Parameters
    ----------
    inlet_total_pressure : float
        Absolute total pressure p₀ at ``total_pressure_inlet`` patches [Pa].
    total_temperature : float
        Total temperature T₀ at the inlet [K].
    ambient_pressure, ambient_temperature : float
        Static pressure [Pa] and temperature [K] at outlets and openings.
    flux : str
        Inviscid flux: ``ausm_plus_up`` (Liou 2006), ``hllc`` or ``rusanov``.
    reconstruction : str
        ``linear`` (least squares, limited) or ``first_order``.
    limiter : str
        ``venkatakrishnan`` or ``none``.
    limiter_constant : float
        Venkatakrishnan's K [-]; ε² = (K h / L_ref)³ ΔW², L_ref the largest extent of the mesh
        and ΔW the range of the variable over the domain.
    turbulence : str
        ``k_epsilon`` (standard, wall functions) or ``laminar``.
    viscous : bool
        False solves the Euler equations (walls become slip walls).
    inlet_turbulence_intensity : float
        I at the inlet: k = 1.5 (I |u|)² [-].
    inlet_length_scale : float
        ℓ at the inlet: ε = C_μ^¾ k^{3/2} / ℓ [m].
    ambient_turbulence_kinetic_energy, ambient_dissipation_rate : float
        k [m²/s²] and ε [m²/s³] of air entering through outlets and openings.
    pressure_term : str
        ``model_b`` (−∇p, the paper) or ``model_a`` (−ε∇p).
    time_integration : str
        ``ssp_rk3`` or ``ssp_rk2``.
    cfl, steady_cfl : float
        Acoustic CFL numbers of time-accurate and local time stepping [-].
    steady_solver : str
        ``implicit`` (Newton–Krylov in pseudo-time, :mod:`aajet.gas.implicit`) or
        ``explicit`` (local time stepping, :mod:`aajet.gas.steady`).
    steady_max_iterations : int
        Iteration limit of the explicit steady solver.
    implicit_max_iterations : int
        Iteration limit of the implicit steady solver.
    implicit_cfl_start, implicit_cfl_max : float
        First and largest pseudo-time CFL number of the implicit solver [-].
    implicit_mass_flow_window : int
        Iterations of the implicit solver's mass-flow convergence test.
    implicit_newton_switch : float
        Relative density residual below which the implicit solver's linear systems use the
        Jacobian of the full second-order scheme (matrix-free) instead of the assembled
        first-order Jacobian [-]; 0 never does.
    implicit_limiter_freeze : float
        Relative residual below which the implicit steady solver freezes the limiter (0:
        never); lower than the explicit solver's, because an implicit iteration moves the
        solution much further and a limiter frozen early leaves it far from converged.
    implicit_explicit_fallback : bool
        When the implicit steady solve has not converged within its iterations, continue
        with the explicit solver from its best iterate.
    implicit_jacobian : str
        The matrix of the implicit solver: ``first_order`` (finite-difference derivative of
        the scheme's own first-order flux) or ``rusanov`` (analytic, more dissipative).
    steady_tolerance : float
        Converged when the RMS density residual has dropped below this fraction of its maximum.
    steady_mass_flow_tolerance : float
        ... and |ṁ_in − ṁ_out| / ṁ_in is below this value (when there is inflow).
    steady_mass_flow_window, steady_mass_flow_change : int, float
        ... or the inflow ṁ_in has varied by less than ``steady_mass_flow_change`` × ṁ_in
        over the last ``steady_mass_flow_window`` iterations (0 disables this test).
    steady_limiter_freeze : float
        Relative residual below which the steady solver freezes the limiter (0: never).
    gamma, gas_constant : float
        Ideal-gas γ [-] and R [J/(kg K)].
    prandtl, turbulent_prandtl : float
        Pr and Pr_t [-].
    sutherland_reference_viscosity, sutherland_reference_temperature, sutherland_constant
        μ_ref [Pa s], T_ref [K] and S [K] of Sutherland's law.
    ausm_mach_cutoff : float
        M_∞ of AUSM+-up's low-Mach scaling M_o² = min(1, max(M̄², M_∞²)) [-]; 1 gives f_a = 1
        (no scaling, the choice for explicit time stepping without preconditioning).
    realisability : bool
        Bound ν_t ≤ k / (3 λ_max) with λ_max the largest eigenvalue of the deviatoric strain
        rate (non-negative normal Reynolds stresses).
    boundary_conditions : tuple of (patch name, condition name)
        Per-patch overrides of :data:`DEFAULT_BOUNDARY_CONDITIONS`.
    density_floor, pressure_floor : float, optional
        Lower bounds applied when recovering primitives [kg/m³, Pa]; by default 10⁻⁶ of the
        ambient density and pressure.
    k_floor, epsilon_floor : float
        Lower bounds of k [m²/s²] and ε [m²/s³].
    """

    inlet_total_pressure: float = 0.60e6 + 101325.0
    total_temperature: float = 293.15
    ambient_pressure: float = 101325.0
    ambient_temperature: float = 293.15
    flux: str = "ausm_plus_up"
    reconstruction: str = "linear"
    limiter: str = "venkatakrishnan"
    limiter_constant: float = 5.0
    turbulence: str = "k_epsilon"
    viscous: bool = True
    inlet_turbulence_intensity: float = 0.05
    inlet_length_scale: float = 0.07 * 0.28e-3
    ambient_turbulence_kinetic_energy: float = 1e-2
    ambient_dissipation_rate: float = 1.0
    pressure_term: str = "model_b"
    time_integration: str = "ssp_rk3"
    cfl: float = 0.8
    steady_cfl: float = 0.8
    steady_solver: str = "implicit"
    steady_max_iterations: int = 20000
    implicit_max_iterations: int = 500
    implicit_cfl_start: float = 10.0
    implicit_cfl_max: float = 40.0
    implicit_mass_flow_window: int = 50
    implicit_newton_switch: float = 0.0
    implicit_jacobian: str = "first_order"
    implicit_limiter_freeze: float = 1e-3
    implicit_explicit_fallback: bool = True
    steady_tolerance: float = 1e-6
    steady_mass_flow_tolerance: float = 1e-3
    steady_mass_flow_window: int = 1000
    steady_mass_flow_change: float = 1e-4
    steady_limiter_freeze: float = 1e-2
    gamma: float = 1.4
    gas_constant: float = 287.05
    prandtl: float = 0.71
    turbulent_prandtl: float = 0.9
    sutherland_reference_viscosity: float = 1.716e-5
    sutherland_reference_temperature: float = 273.15
    sutherland_constant: float = 110.4
    ausm_mach_cutoff: float = 1.0
    realisability: bool = True
    boundary_conditions: tuple[tuple[str, str], ...] = field(default_factory=tuple)
    density_floor: float | None = None
    pressure_floor: float | None = None
    k_floor: float = 1e-10
    epsilon_floor: float = 1e-10

    def __post_init__(self) -> None:
        from aajet.gas.boundary import boundary_id
        from aajet.gas.fluxes import flux_id
        from aajet.gas.turbulence import turbulence_id

        flux_id(self.flux)
        turbulence_id(self.turbulence)
        _check_choice("reconstruction", self.reconstruction, RECONSTRUCTIONS)
        _check_choice("limiter", self.limiter, LIMITERS)
        _check_choice("pressure_term", self.pressure_term, PRESSURE_TERMS)
        _check_choice("time_integration", self.time_integration, TIME_INTEGRATORS)
        _check_choice("steady_solver", self.steady_solver, STEADY_SOLVERS)
        _check_choice("implicit_jacobian", self.implicit_jacobian, IMPLICIT_JACOBIANS)
        bcs = tuple((str(p), str(b)) for p, b in dict(self.boundary_conditions).items())
        object.__setattr__(self, "boundary_conditions", bcs)
        for _, name in bcs:
            boundary_id(name)
        for name in ("cfl", "steady_cfl", "gamma", "gas_constant", "prandtl", "turbulent_prandtl"):
            if not getattr(self, name) > 0.0:
                raise ValueError(f"gas.{name} must be > 0, got {getattr(self, name)}")
        if self.gamma <= 1.0:
            raise ValueError(f"gas.gamma must be > 1, got {self.gamma}")

    # ----------------------------------------------------------------- derived
    @property
    def ambient_density(self) -> float:
        """ρ at the ambient pressure and temperature [kg/m³]."""
        return self.ambient_pressure / (self.gas_constant * self.ambient_temperature)

    @property
    def floors(self) -> tuple[float, float]:
        """(density floor, pressure floor) actually applied [kg/m³, Pa]."""
        rho = 1e-6 * self.ambient_density if self.density_floor is None else self.density_floor
        p = 1e-6 * self.ambient_pressure if self.pressure_floor is None else self.pressure_floor
        return rho, p

    @property
    def steady_iteration_limit(self) -> int:
        """Iteration limit of the configured steady solver (explicit or implicit)."""
        if self.steady_solver == "implicit":
            return self.implicit_max_iterations
        return self.steady_max_iterations

    @property
    def cp(self) -> float:
        """Specific heat at constant pressure c_p = γR/(γ−1) [J/(kg K)]."""
        return self.gamma * self.gas_constant / (self.gamma - 1.0)

    @property
    def turbulent(self) -> bool:
        """True when a two-equation model is solved (k–ε and viscous)."""
        return self.viscous and self.turbulence != "laminar"

    def boundary_condition_of(self, patch_name: str, patch_type: str) -> str:
        """The boundary condition name applied to a patch (override, else by type)."""
        overrides = dict(self.boundary_conditions)
        if patch_name in overrides:
            return overrides[patch_name]
        try:
            return DEFAULT_BOUNDARY_CONDITIONS[patch_type]
        except KeyError:
            known = ", ".join(DEFAULT_BOUNDARY_CONDITIONS)
            raise ValueError(
                f"patch {patch_name!r}: type {patch_type!r} unknown; known: {known}"
            ) from None

    def with_changes(self, **changes: Any) -> GasParams:
        """A copy with some fields replaced."""
        return replace(self, **changes)

    # ------------------------------------------------------------------ config
    @classmethod
    def from_config(
        cls, case: Any, boundary_conditions: Mapping[str, str] | None = None, **overrides: Any
    ) -> GasParams:
        """Map a validated :class:`aajet.config.Case` (its ``gas`` and ``mesh`` sections).

        Parameters
        ----------
        case : aajet.config.Case
            The case; ``case.gas`` carries the keys of the ``[gas]`` table in SI units.
        boundary_conditions : mapping patch name → condition, optional
            Per-patch overrides.
        **overrides
            Any other :class:`GasParams` field.
        """
        gas = case.gas
        diameter = float(getattr(case.mesh, "nozzle_diameter", 0.28e-3))
        values: dict[str, Any] = {
            "inlet_total_pressure": float(gas.inlet_total_pressure_absolute),
            "total_temperature": float(gas.total_temperature),
            "ambient_pressure": float(gas.ambient_pressure),
            "ambient_temperature": float(gas.ambient_temperature),
            "flux": gas.flux,
            "reconstruction": gas.reconstruction,
            "limiter": gas.limiter,
            "limiter_constant": float(gas.limiter_constant),
            "turbulence": gas.turbulence,
            "inlet_turbulence_intensity": float(gas.inlet_turbulence_intensity),
            "inlet_length_scale": float(gas.inlet_length_scale_ratio) * diameter,
            "pressure_term": gas.pressure_term,
            "time_integration": gas.time_integration,
            "cfl": float(gas.cfl),
            "steady_cfl": float(gas.steady_cfl),
            "steady_solver": gas.steady_solver,
            "steady_max_iterations": int(gas.steady_max_iterations),
            "implicit_max_iterations": int(gas.implicit_max_iterations),
            "implicit_cfl_start": float(gas.implicit_cfl_start),
            "implicit_cfl_max": float(gas.implicit_cfl_max),
            "steady_tolerance": float(gas.steady_tolerance),
            "steady_mass_flow_window": int(gas.steady_mass_flow_window),
            "steady_mass_flow_change": float(gas.steady_mass_flow_change),
            "gamma": float(gas.gamma),
            "gas_constant": float(gas.gas_constant),
            "prandtl": float(gas.prandtl),
            "turbulent_prandtl": float(gas.turbulent_prandtl),
            "sutherland_reference_viscosity": float(gas.sutherland_reference_viscosity),
            "sutherland_reference_temperature": float(gas.sutherland_reference_temperature),
            "sutherland_constant": float(gas.sutherland_constant),
        }
        if boundary_conditions:
            values["boundary_conditions"] = tuple(boundary_conditions.items())
        values.update(overrides)
        return cls(**values)
