"""Parameters of the gas–particle coupling: one frozen dataclass (:class:`CouplingParams`).

The ``[coupling]`` section of the case file maps onto it with :meth:`CouplingParams.from_config`
(plus ``gas.pressure_term`` for the model-A/B convention and ``run.gas_time_step``); tests and
scripts construct it directly. Names are validated against the registries of
:mod:`aajet.coupling.kernels` and :mod:`aajet.coupling.drag`, so an unknown name fails with the
list of known names.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

from aajet.coupling.drag import drag_law_id
from aajet.coupling.kernels import HOST_CELL, kernel_id

#: Coupling methods: kernel over a support of radius κd, or the host cell.
METHODS: tuple[str, ...] = ("semi_resolved", "unresolved")
#: Shear-lift laws.
LIFT_LAWS: tuple[str, ...] = ("none", "saffman_mei")
#: Solid volume per cell used in Eq. 17: kernel-spread, or particle-centre (host) assignment.
PARTICLE_VOID_SOURCES: tuple[str, ...] = ("kernel", "host")
#: How the gas advances during the coupled run.
GAS_STEPPINGS: tuple[str, ...] = ("time_accurate", "quasi_steady")


@dataclass(frozen=True)
class CouplingParams:
    """Settings of :class:`aajet.coupling.model.CoupledModel` (SI units).

    Parameters
    ----------
    method : str
        ``semi_resolved`` (kernel over the cells within H = κd, Zhu et al. 2021 §3.1) or
        ``unresolved`` (host cell only).
    kernel : str
        ``double_cosine``, ``gaussian`` (semi-resolved) or ``host_cell`` (unresolved).
    support_factor : float
        κ: unextended support radius H₀ = κ d [-] (paper: 3).
    support_cap_factor : float
        Largest wall-extended support radius as a multiple of κd [-] (spec §2.4: 2).
    support_increment : float
        Growth step of the wall extension as a multiple of d [-] (spec §2.4: 0.05).
    drag : str
        Drag law (:data:`aajet.coupling.drag.DRAG_LAWS`).
    stokes_branch : bool
        Di Felice only: C_d = 24/Re_p for Re_p ≤ 1 (paper Eq. 12).
    model_a : bool
        Model-A convention (gas carries −ε∇p; particles feel F_A − V_p∇p) instead of model B
        (gas carries −∇p; F_B = F_A/ε includes the pressure-gradient part; spec §1.1). Must
        match the gas model's ``pressure_term``.
    min_void_fraction : float
        Lower clip ε_min of the cell void fraction and of ε̃ [-] (spec §2.6: 0.4).
    coupling_interval : int
        DEM steps per coupled step (the largest; fewer when the gas CFL step is shorter).
    gas_time_step : float or None
        Fixed coupled (gas) step [s], an integer multiple of the DEM step; None: from the gas
        CFL limit and ``coupling_interval`` (``quasi_steady``: ``coupling_interval`` DEM steps).
    gas_stepping : str
        ``time_accurate``: the gas advances Δt in time with the explicit SSP-RK scheme (the
        coupled step is bounded by the gas CFL step). ``quasi_steady``: the gas is the steady
        RANS flow of the particle sources filtered in time (:mod:`aajet.coupling.gas_relaxation`);
        each coupled step is ``coupling_interval`` DEM steps.
    source_filter_time : float
        ``quasi_steady``: time constant τ_f of the source filter [s].
    gas_update_interval : float
        ``quasi_steady``: simulated time between two gas relaxations [s].
    gas_cfl, gas_tolerance : float
        ``quasi_steady``: pseudo-time CFL number of the relaxation iterations, and the target of
        RMS(momentum residual)/RMS(filtered source) per update [-].
    gas_max_iterations : int
        ``quasi_steady``: most relaxation iterations per update.
    implicit_drag : bool
        Semi-implicit drag: the constant force over the coupled step is the one that gives
        the exact exponential relaxation of the particle velocity (see
        :mod:`aajet.coupling.model`), stable for τ_p ≪ Δt.
    lift : str
        ``none`` or ``saffman_mei``.
    magnus : bool
        Magnus (rotation) lift.
    turbulent_dispersion : bool
        Discrete random walk driven by the gas k and ε (:mod:`aajet.coupling.dispersion`).
    random_eddy_lifetime : bool
        Random walk: exponentially distributed eddy lifetimes instead of 2 T_L.
    particle_void_source : str
        Solid volume per cell in Eq. 17: ``kernel`` (spread with the weights, the same field
        the gas sees) or ``host`` (particle-centre assignment, the spec's simple form).
    void_fraction_feedback : bool
        Pass the cell void fraction to the gas (volume coupling). False keeps the gas at ε = 1
        (momentum and energy coupling only; the drag still uses ε̃).
    added_mass_reaction : bool
        Return to the gas the fluid force *including* the added-mass part of paper Eq. 3,
        F_fluid = F − C_A ρ_g V_p Δu_p/Δt, so that gas + particle momentum is conserved with
        C_A > 0; False returns the drag and extra forces alone (paper Eq. 8).
    """

    method: str = "semi_resolved"
    kernel: str = "double_cosine"
    support_factor: float = 3.0
    support_cap_factor: float = 2.0
    support_increment: float = 0.05
    drag: str = "di_felice"
    stokes_branch: bool = False
    model_a: bool = False
    min_void_fraction: float = 0.4
    coupling_interval: int = 1
    gas_time_step: float | None = None
    gas_stepping: str = "time_accurate"
    source_filter_time: float = 10e-6
    gas_update_interval: float = 1e-6
    gas_cfl: float = 20.0
    gas_tolerance: float = 0.1
    gas_max_iterations: int = 3
    implicit_drag: bool = False
    lift: str = "none"
    magnus: bool = False
    turbulent_dispersion: bool = False
    random_eddy_lifetime: bool = False
    particle_void_source: str = "kernel"
    void_fraction_feedback: bool = True
    added_mass_reaction: bool = True

    def __post_init__(self) -> None:
        if self.method not in METHODS:
            raise ValueError(f"coupling.method {self.method!r} is unknown; known: {METHODS}")
        kid = kernel_id(self.kernel)
        if self.method == "unresolved" and kid != HOST_CELL:
            raise ValueError("coupling.method 'unresolved' requires kernel 'host_cell'")
        if self.method == "semi_resolved" and kid == HOST_CELL:
            raise ValueError("coupling.method 'semi_resolved' needs a smoothing kernel")
        drag_law_id(self.drag)
        if self.lift not in LIFT_LAWS:
            raise ValueError(f"coupling.lift {self.lift!r} is unknown; known: {LIFT_LAWS}")
        if self.particle_void_source not in PARTICLE_VOID_SOURCES:
            raise ValueError(
                f"coupling.particle_void_source {self.particle_void_source!r} is unknown; "
                f"known: {PARTICLE_VOID_SOURCES}"
            )
        if not self.support_factor > 0.0:
            raise ValueError(f"coupling.support_factor must be > 0, got {self.support_factor}")
        if not self.support_cap_factor >= 1.0:
            raise ValueError(
                f"coupling.support_cap_factor must be ≥ 1, got {self.support_cap_factor}"
            )
        if not self.support_increment > 0.0:
            raise ValueError(
                f"coupling.support_increment must be > 0, got {self.support_increment}"
            )
        if not 0.0 < self.min_void_fraction <= 1.0:
            raise ValueError(
                f"coupling.min_void_fraction must lie in (0, 1], got {self.min_void_fraction}"
            )
        if int(self.coupling_interval) != self.coupling_interval or self.coupling_interval < 1:
            raise ValueError(
                f"coupling.coupling_interval must be an integer ≥ 1, got {self.coupling_interval}"
            )
        object.__setattr__(self, "coupling_interval", int(self.coupling_interval))
        if self.gas_stepping not in GAS_STEPPINGS:
            raise ValueError(
                f"coupling.gas_stepping {self.gas_stepping!r} is unknown; known: {GAS_STEPPINGS}"
            )
        if self.quasi_steady:
            _ = self.relaxation  # validates the relaxation settings
        if self.gas_time_step is not None and not self.gas_time_step > 0.0:
            raise ValueError(f"run.gas_time_step must be > 0 s, got {self.gas_time_step}")

    # ----------------------------------------------------------------- derived
    @property
    def kernel_id(self) -> int:
        """Dispatch id of the kernel (:func:`aajet.coupling.kernels.kernel_id`)."""
        return kernel_id(self.kernel)

    @property
    def drag_id(self) -> int:
        """Dispatch id of the drag law (:func:`aajet.coupling.drag.drag_law_id`)."""
        return drag_law_id(self.drag)

    @property
    def quasi_steady(self) -> bool:
        """True when the gas is the steady flow of the time-filtered particle sources."""
        return self.gas_stepping == "quasi_steady"

    @property
    def relaxation(self):  # noqa: ANN201 - RelaxationSettings
        """:class:`~aajet.coupling.gas_relaxation.RelaxationSettings` of the quasi-steady gas."""
        from aajet.coupling.gas_relaxation import RelaxationSettings

        return RelaxationSettings(
            filter_time=self.source_filter_time, update_interval=self.gas_update_interval,
            cfl=self.gas_cfl, tolerance=self.gas_tolerance,
            max_iterations=self.gas_max_iterations,
        )  # fmt: skip

    @property
    def semi_resolved(self) -> bool:
        """True for the kernel method."""
        return self.method == "semi_resolved"

    def with_changes(self, **changes: Any) -> CouplingParams:
        """A copy with some fields replaced."""
        return replace(self, **changes)

    # ------------------------------------------------------------------ config
    @classmethod
    def from_config(cls, case: Any, **overrides: Any) -> CouplingParams:
        """Map a validated :class:`aajet.config.Case` (``coupling``, ``gas``, ``run``).

        Parameters
        ----------
        case : aajet.config.Case
            The case; ``case.coupling`` carries the ``[coupling]`` keys, ``case.gas`` the
            ``pressure_term`` and ``case.run`` the ``gas_time_step`` (None: auto).
        **overrides
            Any other :class:`CouplingParams` field.
        """
        c = case.coupling
        values: dict[str, Any] = {
            "method": c.method,
            "kernel": c.kernel,
            "support_factor": float(c.support_factor),
            "support_cap_factor": float(c.support_cap_factor),
            "drag": c.drag,
            "stokes_branch": bool(c.stokes_branch),
            "model_a": getattr(case.gas, "pressure_term", "model_b") == "model_a",
            "min_void_fraction": float(c.min_void_fraction),
            "coupling_interval": int(c.coupling_interval),
            "gas_time_step": getattr(case.run, "gas_time_step", None),
            "gas_stepping": c.gas_stepping,
            "source_filter_time": float(c.source_filter_time),
            "gas_update_interval": float(c.gas_update_interval),
            "gas_cfl": float(c.gas_cfl),
            "gas_tolerance": float(c.gas_tolerance),
            "gas_max_iterations": int(c.gas_max_iterations),
            "implicit_drag": bool(c.implicit_drag),
            "lift": c.lift,
            "magnus": bool(c.magnus),
            "turbulent_dispersion": bool(c.turbulent_dispersion),
        }
        values.update(overrides)
        return cls(**values)
