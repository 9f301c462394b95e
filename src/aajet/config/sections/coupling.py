"""``[coupling]``: gas-particle coupling method, smoothing kernel, drag and other forces."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from aajet.config.dimensions import DIMENSIONLESS, TIME
from aajet.config.errors import ConfigError
from aajet.config.schema import Section, choice, flag, integer, quantity

METHODS = ("semi_resolved", "unresolved")
KERNELS = ("double_cosine", "gaussian", "host_cell")
DRAG_LAWS = ("di_felice", "schiller_naumann", "gidaspow", "beetstra", "koch_hill")
LIFT_LAWS = ("none", "saffman_mei")
GAS_STEPPINGS = ("time_accurate", "quasi_steady")


@dataclass(frozen=True)
class CouplingSection(Section):
    """Coupling between the gas and the particles."""

    NAME: ClassVar[str] = "coupling"
    TITLE: ClassVar[str] = (
        "Gas-particle coupling: semi-resolved (kernel over a support radius kappa*d) or "
        "unresolved (host cell), drag law and optional forces."
    )
    RULES: ClassVar[tuple[str, ...]] = (
        "quasi_steady: gas_update_interval <= source_filter_time",
        'method = "unresolved" requires kernel = "host_cell"',
        'method = "semi_resolved" requires a smoothing kernel (double_cosine or gaussian), '
        "not host_cell",
    )

    method: str = choice("semi_resolved", METHODS, "coupling method")
    kernel: str = choice(
        "double_cosine", KERNELS, "smoothing kernel that interpolates and deposits"
    )
    support_factor: float = quantity(
        3.0,
        DIMENSIONLESS,
        "",
        "kappa: kernel support radius = kappa * particle diameter (paper: 3)",
        ge=1.0,
        le=6.0,
    )
    support_cap_factor: float = quantity(
        2.0,
        DIMENSIONLESS,
        "",
        "cap of the wall-extended support radius, as a multiple of kappa * d",
        ge=1.0,
        le=4.0,
    )
    drag: str = choice("di_felice", DRAG_LAWS, "drag law")
    stokes_branch: bool = flag(
        False, "Di Felice: use C_d = 24/Re for Re <= 1 (as in the paper) instead of Dallavalle"
    )
    min_void_fraction: float = quantity(
        0.4,
        DIMENSIONLESS,
        "",
        "lower clip of the gas void fraction seen by the gas and drag",
        gt=0.0,
        le=1.0,
    )
    coupling_interval: int = integer(1, "DEM steps per coupling step", ge=1, le=100000)
    gas_stepping: str = choice(
        "time_accurate",
        GAS_STEPPINGS,
        "gas during the coupled run: time_accurate (explicit SSP-RK in physical time, step "
        "bounded by the gas CFL) or quasi_steady (the steady RANS gas of the particle sources "
        "filtered in time with source_filter_time, relaxed implicitly every gas_update_interval; "
        "docs/physics.md section 10, R4)",
    )
    source_filter_time: float = quantity(
        10e-6,
        TIME,
        "us",
        "quasi_steady: time constant tau_f of the exponential filter of the particle sources "
        "(impulse and energy conserved exactly; lag of the gas behind the particle loading)",
        gt=0.0,
        le=1e-3,
    )
    gas_update_interval: float = quantity(
        1e-6,
        TIME,
        "us",
        "quasi_steady: simulated time between two implicit relaxations of the gas",
        gt=0.0,
        le=1e-3,
    )
    gas_cfl: float = quantity(
        20.0,
        DIMENSIONLESS,
        "",
        "quasi_steady: pseudo-time CFL number of the gas relaxation iterations",
        gt=0.0,
        le=1000.0,
    )
    gas_tolerance: float = quantity(
        0.1,
        DIMENSIONLESS,
        "",
        "quasi_steady: a gas update iterates until the RMS momentum residual (which contains "
        "the filtered particle source) is below this fraction of the RMS source",
        gt=0.0,
        le=1.0,
    )
    gas_max_iterations: int = integer(
        3, "quasi_steady: most implicit gas iterations per update", ge=1, le=100
    )
    implicit_drag: bool = flag(
        False,
        "exponential drag integrator: the force held over a coupling step is the one that "
        "reproduces the exact relaxation of the particle velocity over the step (stable for "
        "any coupling_interval)",
    )
    lift: str = choice("none", LIFT_LAWS, "shear lift force")
    magnus: bool = flag(False, "include the Magnus (rotation) lift force")
    turbulent_dispersion: bool = flag(
        False, "add turbulent velocity fluctuations (from k) to the gas velocity seen by particles"
    )

    def issues(self) -> list[ConfigError]:
        """Return the violated rules (see ``RULES``)."""
        quasi = self.gas_stepping == "quasi_steady"
        if quasi and self.gas_update_interval > self.source_filter_time:
            return [
                self.error(
                    "gas_update_interval",
                    f"must not exceed {self.shown('source_filter_time')} (the gas would be "
                    "updated less often than the filter it follows changes)",
                )
            ]
        if self.method == "unresolved" and self.kernel != "host_cell":
            return [
                self.error(
                    "kernel",
                    f"{self.shown('method')} requires kernel = 'host_cell'",
                    allowed='"host_cell" with method "unresolved"',
                )
            ]
        if self.method == "semi_resolved" and self.kernel == "host_cell":
            return [
                self.error(
                    "kernel",
                    f"{self.shown('method')} needs a smoothing kernel",
                    allowed='"double_cosine" or "gaussian" with method "semi_resolved"',
                )
            ]
        return []
