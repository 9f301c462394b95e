"""``[gas]``: operating point, numerics, turbulence and properties of the gas (air)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from aajet.config.dimensions import (
    DIMENSIONLESS,
    DYNAMIC_VISCOSITY,
    PRESSURE,
    SPECIFIC_GAS_CONSTANT,
    TEMPERATURE,
)
from aajet.config.errors import ConfigError
from aajet.config.schema import Section, choice, integer, quantity
from aajet.config.units import format_quantity

FLUXES = ("ausm_plus_up", "hllc", "rusanov")
RECONSTRUCTIONS = ("linear", "first_order")
LIMITERS = ("venkatakrishnan", "none")
TURBULENCE_MODELS = ("k_epsilon", "laminar")
PRESSURE_TERMS = ("model_b", "model_a")
TIME_INTEGRATORS = ("ssp_rk3", "ssp_rk2")
STEADY_SOLVERS = ("implicit", "explicit")


@dataclass(frozen=True)
class GasSection(Section):
    """Gas phase (pressures in Pa, temperatures in K)."""

    NAME: ClassVar[str] = "gas"
    TITLE: ClassVar[str] = (
        "Gas phase: operating point, finite-volume numerics, turbulence and air properties "
        "(ideal gas, Sutherland viscosity)."
    )
    RULES: ClassVar[tuple[str, ...]] = (
        "the absolute inlet total pressure (inlet_total_pressure + ambient_pressure when "
        'pressure_reference = "gauge") exceeds ambient_pressure',
        "implicit_cfl_start ≤ implicit_cfl_max",
    )

    inlet_total_pressure: float = quantity(
        0.60e6,
        PRESSURE,
        "MPa",
        "total (stagnation) pressure at the nozzle inlet, gauge or absolute per "
        "pressure_reference (paper: 0.43, 0.60, 0.69 MPa, gauge ASSUMED)",
        gt=0.0,
        le=10e6,
    )
    pressure_reference: str = choice(
        "gauge", ("gauge", "absolute"), "whether inlet_total_pressure is gauge or absolute"
    )
    ambient_pressure: float = quantity(
        101325.0, PRESSURE, "Pa", "ambient (outlet) static pressure", gt=0.0, le=1e6
    )
    total_temperature: float = quantity(
        293.15, TEMPERATURE, "K", "total temperature at the nozzle inlet", ge=100.0, le=1500.0
    )
    ambient_temperature: float = quantity(
        293.15, TEMPERATURE, "K", "ambient temperature (outlet backflow)", ge=100.0, le=1500.0
    )
    flux: str = choice("ausm_plus_up", FLUXES, "inviscid flux scheme")
    reconstruction: str = choice(
        "linear", RECONSTRUCTIONS, "face reconstruction: least-squares linear or first order"
    )
    limiter: str = choice("venkatakrishnan", LIMITERS, "slope limiter of linear reconstruction")
    limiter_constant: float = quantity(
        5.0, DIMENSIONLESS, "", "Venkatakrishnan limiter constant K", gt=0.0, le=100.0
    )
    turbulence: str = choice(
        "k_epsilon", TURBULENCE_MODELS, "turbulence model (standard k-epsilon, wall functions)"
    )
    inlet_turbulence_intensity: float = quantity(
        0.05, DIMENSIONLESS, "%", "turbulence intensity I at the inlet (ASSUMED)", gt=0.0, le=0.5
    )
    inlet_length_scale_ratio: float = quantity(
        0.07,
        DIMENSIONLESS,
        "",
        "inlet turbulence length scale as a multiple of nozzle_diameter (ASSUMED)",
        gt=0.0,
        le=1.0,
    )
    pressure_term: str = choice(
        "model_b",
        PRESSURE_TERMS,
        "volume-averaged momentum equation: model_b (-grad p, drag with eps^(1-chi)) or "
        "model_a (-eps grad p, drag with eps^(2-chi))",
    )
    time_integration: str = choice(
        "ssp_rk3", TIME_INTEGRATORS, "explicit strong-stability-preserving Runge-Kutta scheme"
    )
    cfl: float = quantity(0.8, DIMENSIONLESS, "", "CFL number of the coupled run", gt=0.0, le=2.0)
    steady_solver: str = choice(
        "implicit",
        STEADY_SOLVERS,
        "solver of the gas-only steady phase: implicit (backward Euler in local pseudo-time, "
        "Newton-Krylov with a first-order Jacobian) or explicit (local time stepping)",
    )
    steady_cfl: float = quantity(
        0.8,
        DIMENSIONLESS,
        "",
        "CFL number of the explicit steady solver (local time stepping)",
        gt=0.0,
        le=2.0,
    )
    steady_max_iterations: int = integer(
        20000, "iteration limit of the explicit steady solver", ge=1, le=10_000_000
    )
    implicit_max_iterations: int = integer(
        500, "iteration limit of the implicit steady solver", ge=1, le=1_000_000
    )
    implicit_cfl_start: float = quantity(
        10.0,
        DIMENSIONLESS,
        "",
        "first pseudo-time CFL number of the implicit steady solver, also its smallest "
        "after a cut when below 10 (2 on the paper meshes: a start at 10 left cells at the "
        "exit-wall corner stuck near 0 K there)",
        ge=0.5,
        le=1000.0,
    )
    implicit_cfl_max: float = quantity(
        40.0,
        DIMENSIONLESS,
        "",
        "largest pseudo-time CFL number of the implicit steady solver (it starts at "
        "implicit_cfl_start and grows while the residual falls)",
        ge=1.0,
        le=1e6,
    )
    steady_tolerance: float = quantity(
        1e-6,
        DIMENSIONLESS,
        "",
        "convergence threshold of the steady phase (density residual relative to its maximum)",
        gt=0.0,
        lt=1.0,
    )
    steady_mass_flow_window: int = integer(
        1000,
        "iterations over which the steady phase watches the inlet mass flow",
        ge=2,
        le=1_000_000,
    )
    steady_mass_flow_change: float = quantity(
        1e-4,
        DIMENSIONLESS,
        "",
        "the steady phase has also converged when the inlet mass flow varies by less than "
        "this fraction over the window (0 disables this test)",
        ge=0.0,
        lt=1.0,
    )
    gamma: float = quantity(
        1.4, DIMENSIONLESS, "", "ratio of specific heats (air: 1.4)", gt=1.0, le=1.67
    )
    gas_constant: float = quantity(
        287.05,
        SPECIFIC_GAS_CONSTANT,
        "J/(kg K)",
        "specific gas constant R (air: 287.05)",
        gt=0.0,
        le=10000.0,
    )
    prandtl: float = quantity(0.71, DIMENSIONLESS, "", "laminar Prandtl number", gt=0.0, le=10.0)
    turbulent_prandtl: float = quantity(
        0.9, DIMENSIONLESS, "", "turbulent Prandtl number", gt=0.0, le=10.0
    )
    sutherland_reference_viscosity: float = quantity(
        1.716e-5,
        DYNAMIC_VISCOSITY,
        "Pa s",
        "Sutherland's law: viscosity at the reference temperature",
        gt=0.0,
        le=1.0,
    )
    sutherland_reference_temperature: float = quantity(
        273.15, TEMPERATURE, "K", "Sutherland's law: reference temperature", gt=0.0, le=2000.0
    )
    sutherland_constant: float = quantity(
        110.4, TEMPERATURE, "K", "Sutherland's law: Sutherland temperature S", ge=0.0, le=2000.0
    )

    @property
    def steady_iteration_limit(self) -> int:
        """Iteration limit of the configured steady solver."""
        if self.steady_solver == "implicit":
            return self.implicit_max_iterations
        return self.steady_max_iterations

    @property
    def inlet_total_pressure_absolute(self) -> float:
        """Absolute inlet total pressure p0, Pa (gauge value + ``ambient_pressure`` if gauge)."""
        if self.pressure_reference == "gauge":
            return self.inlet_total_pressure + self.ambient_pressure
        return self.inlet_total_pressure

    @property
    def inlet_total_pressure_gauge(self) -> float:
        """Gauge inlet total pressure p0 - p_ambient, Pa."""
        return self.inlet_total_pressure_absolute - self.ambient_pressure

    def issues(self) -> list[ConfigError]:
        """Return the violated rules (see ``RULES``)."""
        absolute = self.inlet_total_pressure_absolute
        found = []
        if absolute <= self.ambient_pressure:
            found.append(
                self.error(
                    "inlet_total_pressure",
                    f"the absolute inlet total pressure ({format_quantity(absolute, 'Pa')}) must "
                    f"exceed {self.shown('ambient_pressure')} "
                    f"(pressure_reference = '{self.pressure_reference}')",
                )
            )
        if self.implicit_cfl_start > self.implicit_cfl_max:
            found.append(
                self.error(
                    "implicit_cfl_start",
                    f"implicit_cfl_start = {self.implicit_cfl_start:g} must not exceed "
                    f"implicit_cfl_max = {self.implicit_cfl_max:g}",
                )
            )
        return found
