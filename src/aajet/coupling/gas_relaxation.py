"""The quasi-steady gas of a coupled run: time-filtered particle sources, implicit relaxation.

The k–ε gas is a Reynolds-averaged flow, and its response time (acoustic, L/c ≈ 20 µs over the
7 mm nozzle) is short against the time over which the particle loading it responds to changes
(the particle transit time, ≈ 135 µs). With ``coupling.gas_stepping = "quasi_steady"`` the gas
is therefore not advanced in physical time: it is driven toward the steady state of

    R(U) + S̄ = 0,

where S̄ is the particle source filtered in physical time with a stated time constant τ_f
(``coupling.source_filter_time``, independent of the mesh). The filter is a reservoir of
impulse per unit volume B (and of energy), exact in time for a source held over a coupled
step Δt::

    B ← B + S Δt                       (what the particles gave during the step)
    G = B (1 − e^{−Δt/τ_f}),  B ← B − G   (what the gas receives during the step)
    S̄ = G/Δt

so that Σ G + B = Σ S Δt to round-off at every step: nothing the particles give is lost or
created, and B, the impulse still in transit, decays as e^{−t/τ_f}. For a constant S,
S̄ → S with the time constant τ_f; in continuous form dS̄/dt = (S − S̄)/τ_f
(the quasi-steady kind of docs/physics.md §10 R4). The gas volume fraction ε and the
particles' solid volume flux (1 − ε) u_p are filtered alike (exponential averages with the
same τ_f).

Every ``coupling.gas_update_interval`` of simulated time the gas receives S̄, ε̄ and s̄ and is
relaxed by implicit pseudo-time iterations (:class:`aajet.gas.implicit.ImplicitStepper`, at
the CFL ``coupling.gas_cfl``) until the RMS residual of its momentum equation, which contains
S̄, is below ``coupling.gas_tolerance`` × the RMS of S̄ (at most
``coupling.gas_max_iterations``): the gas lags the filtered source by that tolerance, the
filtered source lags the particles by τ_f, and both are stated numbers. The achieved ratio of
every update is recorded (:attr:`GasRelaxation.last_ratio`, mean and maximum).

The CFL of the updates is controlled (:class:`UpdateCfl`): the defect-correction iteration has
a stability limit of its own (a lateral mode of the free jet), and on the paper mesh at CFL 20
that mode grew slowly through 270 updates and then diverged (from 550 µs of flow, the density
residual ×1.35 per update, the outflow oscillating between −0.2 and 0.25 g/s). The first
density residual of every update is compared with the smallest of the last updates'; a rise
by more than ``rise`` cuts the CFL by half and puts the gas back to its state after the last
update at the recent level (cutting alone, down to CFL 1.25, left the grown mode in place:
the residual stayed 40 times its earlier level), and the CFL comes back after a quiet spell.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class RelaxationSettings:
    """Settings of :class:`GasRelaxation` (SI units).

    Attributes
    ----------
    filter_time : float
        τ_f of the source filter [s].
    update_interval : float
        Simulated time between two gas updates [s].
    cfl : float
        Pseudo-time CFL number of the gas iterations [-].
    tolerance : float
        Target of RMS(R_momentum + S̄)/RMS(S̄) per update [-].
    max_iterations : int
        Largest number of gas iterations per update.
    jacobian_every : int
        Updates between two assemblies of the implicit matrix (1: every update, reused by
        the iterations within it). Keep 1: on the paper mesh (55,692 cells, from the steady
        state at a relative residual of 5e-2, no particles) a matrix reused over 10 updates
        let the free jet diverge within 18 updates at CFL 20 (outflow 0.08 → 0.86 g/s, then
        a non-finite residual) and grow at CFL 10, while a fresh matrix each update held the
        residual steady at CFL 20 (measured 2026-12-22; ``docs/performance.md``).
    """

    filter_time: float = 10e-6
    update_interval: float = 1e-6
    cfl: float = 20.0
    tolerance: float = 0.1
    max_iterations: int = 3
    jacobian_every: int = 1

    def __post_init__(self) -> None:
        if not self.filter_time > 0.0:
            raise ValueError(f"coupling.source_filter_time must be > 0 s, got {self.filter_time}")
        if not self.update_interval > 0.0:
            raise ValueError(
                f"coupling.gas_update_interval must be > 0 s, got {self.update_interval}"
            )
        if not self.cfl > 0.0 or not self.tolerance > 0.0 or self.max_iterations < 1:
            raise ValueError(
                "coupling.gas_cfl and gas_tolerance must be > 0, gas_max_iterations ≥ 1"
            )


class UpdateCfl:
    """The CFL number of the quasi-steady gas updates: cut when the residual grows, recovered
    after a quiet spell.

    The residual of a quasi-steady gas does not converge (the source changes), so the steady
    solver's rules (a new best residual, a stall) do not apply; what marks the unstable mode
    is growth against the recent level. After every update's first iteration, its density
    residual r is compared with the smallest of the last ``window`` updates'; if
    r > ``rise`` × that, the CFL is cut by ``cut`` (not below ``cfl_min``), the ceiling set to
    the cut value, and the level forgotten (a further cut needs growth from the new level,
    at least ``window`` // 2 updates later). After ``recover`` updates without a cut the ceiling
    is raised by 1/``cut`` (at most ``cfl_max``); the CFL grows by ``growth`` per update up to
    the ceiling.

    Parameters
    ----------
    cfl_max : float
        The configured CFL (``coupling.gas_cfl``) [-].
    cfl_min, rise, cut, growth : float
        Smallest CFL, residual rise that cuts, cut and growth factors [-].
    window, recover : int
        Updates of the reference level; quiet updates before the ceiling rises.
    """

    def __init__(
        self,
        cfl_max: float,
        cfl_min: float = 1.0,
        rise: float = 2.0,
        cut: float = 0.5,
        growth: float = 1.1,
        window: int = 10,
        recover: int = 50,
    ) -> None:
        self.cfl_max, self.cfl_min = float(cfl_max), min(float(cfl_min), float(cfl_max))
        self.rise, self.cut, self.growth = float(rise), float(cut), float(growth)
        self.window, self.recover = int(window), int(recover)
        self.cfl = self.ceiling = self.lowest = self.cfl_max
        self.cuts = 0
        #: the last :meth:`update` cut the CFL
        self.last_cut = False
        #: the last :meth:`update` saw a residual at the recent level (≤ 1.2 × the smallest)
        self.last_healthy = True
        self._recent: list[float] = []
        self._since_cut = self.recover  # updates since the last cut (or ceiling raise)

    def update(self, residual: float) -> float:
        """Record the first density residual of an update; returns the CFL of the next."""
        reference = min(self._recent) if self._recent else math.inf
        self._since_cut += 1
        grew = not math.isfinite(residual) or residual > self.rise * reference
        self.last_healthy = math.isfinite(residual) and residual <= 1.2 * reference
        self.last_cut = grew and self._since_cut > self.window // 2 and self.cfl > self.cfl_min
        if self.last_cut:
            self.cfl = max(self.cut * self.cfl, self.cfl_min)
            self.ceiling = self.cfl
            self.lowest = min(self.lowest, self.cfl)
            self.cuts += 1
            self._since_cut = 0
            self._recent = []
            logger.warning(
                "quasi-steady gas: density residual rose %.3g-fold over the recent updates; "
                "CFL cut to %.3g", residual / reference if reference > 0 else math.inf, self.cfl,
            )  # fmt: skip
        else:
            if self._since_cut >= self.recover and self.ceiling < self.cfl_max:
                self.ceiling = min(self.ceiling / self.cut, self.cfl_max)
                self._since_cut = 0
            self.cfl = min(self.growth * self.cfl, self.ceiling)
        if math.isfinite(residual):
            self._recent = (self._recent + [float(residual)])[-self.window :]
        return self.cfl

    def state(self) -> np.ndarray:
        """CFL, ceiling, lowest CFL, cuts, updates since the last cut, then the recent
        residuals, as one array."""
        head = [self.cfl, self.ceiling, self.lowest, self.cuts, self._since_cut]
        return np.array(head + self._recent, dtype=np.float64)

    def set_state(self, state: np.ndarray) -> None:
        """Restore :meth:`state`."""
        state = np.asarray(state, dtype=np.float64)
        self.cfl, self.ceiling, self.lowest = (float(x) for x in state[:3])
        self.cuts, self._since_cut = int(state[3]), int(state[4])
        self._recent = [float(x) for x in state[5:]]


class GasRelaxation:
    """Source filter and implicit gas relaxation of the quasi-steady coupled gas.

    Parameters
    ----------
    gas : aajet.gas.GasModel
    settings : RelaxationSettings
    """

    def __init__(self, gas: object, settings: RelaxationSettings) -> None:
        from aajet.gas.implicit import ImplicitStepper

        self.gas, self.settings = gas, settings
        n = gas.stencil.n_cells
        self.momentum_reservoir = np.zeros((n, 3))  # B [N s/m³]
        self.energy_reservoir = np.zeros(n)  # [J/m³]
        self.momentum_source = np.zeros((n, 3))  # S̄ [N/m³]
        self.energy_source = np.zeros(n)  # [W/m³]
        self.void_fraction = np.asarray(gas.void_fraction).copy()  # ε̄
        self.solid_flux = np.zeros((n, 3))  # s̄ [m/s]
        #: Σ S Δt V over the cells: what the particles gave [N s, J]
        self.given = np.zeros(4)
        #: Σ G V over the cells: what the gas received [N s, J]
        self.received = np.zeros(4)
        self.last_update = -math.inf
        self.updates = 0
        self.iterations = 0
        self.last_ratio = math.nan
        self.ratio_sum = 0.0
        self.ratio_max = 0.0
        self._stepper = ImplicitStepper(gas)
        self._volume = np.asarray(gas.stencil.volume)
        #: the CFL of the updates (:class:`UpdateCfl`)
        self.cfl_control = UpdateCfl(settings.cfl)
        #: the gas state after the last update whose residual was at the recent level: a cut
        #: goes back to it (the unstable mode has grown in the updates since)
        self.good_state = np.asarray(gas.q).copy()

    # ------------------------------------------------------------ filter
    def add(
        self,
        dt: float,
        momentum_source: np.ndarray,
        energy_source: np.ndarray,
        void_fraction: np.ndarray | None,
        solid_flux: np.ndarray | None,
    ) -> None:
        """Pass one coupled step of the instantaneous sources (held over ``dt`` [s]) through
        the filter: S [N/m³], energy [W/m³], ε [-] and (1 − ε) u_p [m/s] per cell."""
        decay = math.exp(-dt / self.settings.filter_time)
        keep = 1.0 - decay
        vol = self._volume
        self.momentum_reservoir += momentum_source * dt  # B ← B + S Δt
        self.energy_reservoir += energy_source * dt
        released_m = self.momentum_reservoir * keep  # G = B (1 − e^{−Δt/τ})
        released_e = self.energy_reservoir * keep
        self.momentum_reservoir -= released_m
        self.energy_reservoir -= released_e
        np.divide(released_m, dt, out=self.momentum_source)  # S̄ = G/Δt
        np.divide(released_e, dt, out=self.energy_source)
        self.given[:3] += (momentum_source * dt).T @ vol
        self.given[3] += float((energy_source * dt) @ vol)
        self.received[:3] += released_m.T @ vol
        self.received[3] += float(released_e @ vol)
        if void_fraction is not None:
            self.void_fraction *= decay  # ε̄ ← ε̄ e^{−Δt/τ} + ε (1 − e^{−Δt/τ})
            self.void_fraction += keep * void_fraction
        if solid_flux is not None:
            self.solid_flux *= decay
            self.solid_flux += keep * solid_flux

    def in_transit(self) -> np.ndarray:
        """Σ_j B_j V_j: impulse [N s] (3) and energy [J] still in the filter."""
        vol = self._volume
        return np.concatenate([self.momentum_reservoir.T @ vol, [self.energy_reservoir @ vol]])

    # ------------------------------------------------------------ gas
    def due(self, time: float) -> bool:
        """True when a gas update is due at simulated time ``time`` [s]."""
        return time - self.last_update >= self.settings.update_interval * (1.0 - 1e-9)

    def update_gas(self, time: float, void_feedback: bool) -> int:
        """Give the gas S̄, ε̄, s̄ and relax it (module docstring); returns the iterations."""
        gas, st = self.gas, self.settings
        gas.momentum_source[:] = self.momentum_source
        gas.energy_source[:] = self.energy_source
        if void_feedback:
            gas.solid_flux[:] = self.solid_flux
            gas.set_void_fraction(self.void_fraction, keep="primitive")
        target = math.sqrt(float(np.mean(np.sum(self.momentum_source**2, axis=1))))
        done = 0
        ratio = math.nan
        cfl = self.cfl_control.cfl
        changed = self._stepper.assembly.get("cfl") != cfl
        for done in range(1, st.max_iterations + 1):
            fresh = done == 1 and (changed or self.updates % st.jacobian_every == 0)
            info = self._stepper.iterate(cfl, reuse=not fresh)
            if done == 1:  # the CFL of the next update
                self.cfl_control.update(info.density_residual)
                if self.cfl_control.last_cut:  # back to the last healthy state
                    gas.q[:] = self.good_state
                    gas._update_primitives()
                    self._stepper.assembly = {}
                    break
            # RMS of the momentum residual of the state just iterated from, against RMS S̄
            mom = math.sqrt(sum(r * r for r in info.residuals[1:4]))
            ratio = mom / target if target > 0.0 else math.inf
            if ratio <= st.tolerance:
                break
        if self.cfl_control.last_healthy and not self.cfl_control.last_cut:
            self.good_state[:] = gas.q
        self.last_update = time
        self.updates += 1
        self.iterations += done
        self.last_ratio = ratio
        gas.last_residual = ratio if math.isfinite(ratio) else None
        if math.isfinite(ratio):
            self.ratio_sum += ratio
            self.ratio_max = max(self.ratio_max, ratio)
        return done

    @property
    def ratio_mean(self) -> float:
        """Mean of the update residual ratio over the updates with particle sources [-]."""
        return self.ratio_sum / max(self.updates, 1)

    # ------------------------------------------------------------ checkpoints
    def state_dict(self) -> dict:
        """Everything needed to continue (reservoirs, filtered fields, bookkeeping)."""
        return {
            "momentum_reservoir": self.momentum_reservoir.copy(),
            "energy_reservoir": self.energy_reservoir.copy(),
            "momentum_source": self.momentum_source.copy(),
            "energy_source": self.energy_source.copy(),
            "void_fraction": self.void_fraction.copy(),
            "solid_flux": self.solid_flux.copy(),
            "given": self.given.copy(),
            "received": self.received.copy(),
            "last_update": self.last_update,
            "updates": self.updates,
            "iterations": self.iterations,
            "ratio_sum": self.ratio_sum,
            "ratio_max": self.ratio_max,
            "assembly": dict(self._stepper.assembly),
            "cfl_control": self.cfl_control.state(),
            "good_state": self.good_state.copy(),
        }

    def load_state_dict(self, data: dict) -> None:
        """Restore :meth:`state_dict`."""
        for key in ("momentum_reservoir", "energy_reservoir", "momentum_source", "energy_source",
                    "void_fraction", "solid_flux", "given", "received"):  # fmt: skip
            getattr(self, key)[...] = np.asarray(data[key], dtype=np.float64).reshape(
                getattr(self, key).shape
            )
        self.last_update = float(data["last_update"])
        self.updates = int(data["updates"])
        self.iterations = int(data["iterations"])
        self.ratio_sum = float(data["ratio_sum"])
        self.ratio_max = float(data["ratio_max"])
        if data.get("assembly"):
            self._stepper.restore_assembly(data["assembly"])
        if "cfl_control" in data:  # (checkpoints before the CFL control: its start)
            self.cfl_control.set_state(data["cfl_control"])
            self.good_state[...] = np.asarray(data["good_state"], dtype=np.float64)
        else:
            self.good_state[...] = self.gas.q
