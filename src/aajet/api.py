"""The Python interface of aajet: load a case, change settings, run it, read the results.

Everything ``aajet run`` does is available from Python, with the same case files, validation
and outputs (docs/user_guide.md, "Python API")::

    import aajet

    case = aajet.load_case("quickstart")                                   # or a .toml file
    case = aajet.with_settings(case, {"particles.mass_flow_rate": "0.02 g/s"})
    result = aajet.run_case(case, "results/lower_flow")                    # a run folder
    print(result.summary["exit_plane"]["centerline_axial_velocity"])      # m/s
    axial = result.table("axial")                                          # dict of arrays
    later = aajet.read_results("results/lower_flow")                      # read it back

Values are SI inside (m, s, kg, Pa, K); settings take unit strings (``"0.02 g/s"``,
``"0.43 MPa"``) or bare SI numbers. Invalid settings raise :class:`aajet.config.ConfigError`
listing every problem, before any work starts.
"""

from __future__ import annotations

import json
import os
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from aajet.config import Case, ConfigError, case_to_toml, parse_override
from aajet.config import load_case as _load_case
from aajet.config.loader import case_from_dict

#: A case setting: ``"section.key"`` → value, or ``"section.key=value"`` strings (as ``--set``).
Settings = Mapping[str, Any] | Sequence[str]


def _pairs(settings: Settings) -> list[tuple[str, str, Any]]:
    """(section, key, value) of every setting."""
    if isinstance(settings, Mapping):
        out = []
        for dotted, value in settings.items():
            section, _, key = str(dotted).partition(".")
            if not section or not key or "." in key:
                example = 'e.g. {"particles.mass_flow_rate": "0.02 g/s"}'
                raise ConfigError(f"setting '{dotted}' is not of the form section.key",
                                  key=str(dotted), value=value, allowed=example)  # fmt: skip
            out.append((section, key, value))
        return out
    if isinstance(settings, str):
        settings = [settings]
    return [parse_override(text) for text in settings]


def _plain(value: Any) -> Any:
    """A Python value as the case loader reads TOML values (tuples → lists, NumPy → Python)."""
    if isinstance(value, tuple | list):
        return [_plain(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    return value


def with_settings(case: Case, settings: Settings) -> Case:
    """A copy of ``case`` with some settings changed, validated as a case file would be.

    Parameters
    ----------
    case : Case
        The case to start from (:func:`load_case`).
    settings : mapping or sequence of str
        ``{"section.key": value}`` with values as in a case file (unit strings such as
        ``"0.02 g/s"``, bare numbers only where a case file takes them: SI display unit, see
        docs/case_file.md; lists such as ``["50 um", "50 um", "100 um"]``, names of models), or
        ``["section.key=value", ...]`` strings as ``aajet run --set`` takes them.

    Returns
    -------
    Case
        The new, validated case (``case`` itself is unchanged: cases are frozen).

    Raises
    ------
    ConfigError
        Every invalid setting (unknown key, wrong unit, value out of range), at once.
    """
    data = tomllib.loads(case_to_toml(case))
    for section, key, value in _pairs(settings):
        table = data.setdefault(section, {})
        if isinstance(table, dict):
            table[key] = _plain(value)
    return case_from_dict(data)


def load_case(source: str | os.PathLike | None = None, settings: Settings = ()) -> Case:
    """Load and validate a case: a bundled case, a case file, or the default (quickstart).

    Parameters
    ----------
    source : str or path, optional
        A bundled case name (``"quickstart"``, ``"zhu2021_baseline"``; ``aajet cases`` lists
        them), a ``.toml`` case file, or None for the built-in default ``quickstart``.
    settings : mapping or sequence of str, optional
        Settings changed on top of the file (see :func:`with_settings`).

    Returns
    -------
    Case
        The validated, frozen case, every value in SI units.

    Raises
    ------
    ConfigError
        Every problem of the file and the settings, at once.
    """
    name = None if source is None else str(source)
    if isinstance(settings, str):
        settings = [settings]
    if not isinstance(settings, Mapping):  # "section.key=value" strings: exactly as --set
        return _load_case(name, list(settings))
    case = _load_case(name)
    return with_settings(case, settings) if settings else case


@dataclass(frozen=True)
class RunResult:
    """A run folder of ``aajet run`` (or :func:`run_case`) and its statistics.

    Attributes
    ----------
    path : Path
        The run folder.
    summary : dict
        ``statistics/summary.json``: status, times [s], particle counts, and per plane
        (``exit_plane``, ``free_jet_plane``) the velocities [m/s] with standard errors, region
        shares and G* (keys documented in docs/user_guide.md).
    case : Case
        The resolved case of the run (``case.resolved.toml``).
    """

    path: Path
    summary: dict[str, Any] = field(repr=False)
    case: Case = field(repr=False)

    @property
    def status(self) -> str:
        """``completed``, ``interrupted`` or ``failed``."""
        return str(self.summary.get("status", "unknown"))

    @property
    def exit_plane(self) -> dict[str, Any]:
        """The statistics of the nozzle-exit plane (a ``summary.json`` sub-dict)."""
        return dict(self.summary.get("exit_plane") or {})

    @property
    def free_jet_plane(self) -> dict[str, Any]:
        """The statistics of the free-jet section (a ``summary.json`` sub-dict)."""
        return dict(self.summary.get("free_jet_plane") or {})

    def table(self, name: str) -> dict[str, np.ndarray]:
        """A table of ``statistics/`` as columns, e.g. ``"axial"``, ``"exit_plane"``,
        ``"regions"``, ``"monitor"`` (column names carry the units, ``z_m``, ``u_z_mean_m_per_s``).

        Raises
        ------
        FileNotFoundError
            If the run folder has no such table (the message lists the ones it has).
        """
        from aajet.io import read_csv

        path = self.path / "statistics" / f"{name.removesuffix('.csv')}.csv"
        if not path.is_file():
            have = sorted(p.stem for p in (self.path / "statistics").glob("*.csv"))
            raise FileNotFoundError(f"{path} does not exist; the run has: {', '.join(have)}")
        return read_csv(path)

    def monitor(self) -> dict[str, np.ndarray]:
        """``statistics/monitor.csv``: the rows written while the run went (time series)."""
        return self.table("monitor")


def read_results(run_dir: str | os.PathLike) -> RunResult:
    """Read a finished (or stopped) run folder.

    Parameters
    ----------
    run_dir : str or path
        A folder written by ``aajet run`` or :func:`run_case`.

    Raises
    ------
    FileNotFoundError
        If the folder has no ``statistics/summary.json`` or ``case.resolved.toml``.
    """
    path = Path(run_dir)
    missing = [n for n in ("statistics/summary.json", "case.resolved.toml")
               if not (path / n).is_file()]  # fmt: skip
    if missing:
        raise FileNotFoundError(f"{path}: not a run folder of aajet; missing {', '.join(missing)}")
    summary = json.loads((path / "statistics" / "summary.json").read_text(encoding="utf-8"))
    return RunResult(path, summary, _load_case(str(path / "case.resolved.toml")))


def run_case(
    case: Case,
    out_dir: str | os.PathLike | None = None,
    *,
    gas_cache: str | os.PathLike | None = None,
    progress: bool = False,
    resume: bool = False,
    overwrite: bool = False,
    from_run: str | os.PathLike | None = None,
    max_gas_iterations: int | None = None,
) -> RunResult:
    """Run the AAJ study of ``case``, as ``aajet run`` does, and return its results.

    Mesh → steady gas (cached) → coupled gas–particle run → statistics, figures, report, all
    written to ``out_dir`` (see docs/user_guide.md, "The outputs of a run"); the library logs
    its progress (``logging``), and ``log.txt`` and ``statistics/monitor.csv`` follow the run.

    Parameters
    ----------
    case : Case
        The validated case (:func:`load_case`, :func:`with_settings`).
    out_dir : str or path, optional
        The run folder (default: ``output.directory`` of the case, or ``results/<case name>``).
    gas_cache : str or path, optional
        Cache of steady gas states (default: ``<out_dir>/../.gas_cache``).
    progress : bool
        Progress bars on stderr.
    resume : bool
        Continue the run in ``out_dir`` from its newest checkpoint.
    overwrite : bool
        Delete the checkpoints of an earlier run in ``out_dir`` and start again from t = 0; a
        folder holding checkpoints (that of a completed run too) is refused without it or
        ``resume``.
    from_run : str or path, optional
        Start at t = 0 from the final state (gas and particles) of this run folder
        (same mesh and gas settings).
    max_gas_iterations : int, optional
        Limit of the steady gas solve (default ``gas.steady_max_iterations``).

    Returns
    -------
    RunResult
        The run folder and its statistics.

    Raises
    ------
    aajet.simulation.SimulationError
        The run failed (its outputs and a checkpoint of the last good state are written).
    aajet.config.ConfigError
        The case fails the checks before any work, or ``out_dir`` holds checkpoints and
        neither ``resume`` nor ``overwrite`` is given.
    aajet.io.CheckpointError
        ``resume`` without a checkpoint of this case, or ``from_run`` without a usable state.
    KeyboardInterrupt
        Interrupted by Ctrl-C or SIGTERM (:class:`aajet.study.interrupts.RunInterrupted`; a
        checkpoint and the outputs so far are written; continue with ``resume=True``).
    """
    from aajet.study import run_case as _run

    out = Path(out_dir) if out_dir is not None else Path(case.output_directory)
    _run(case, out, gas_cache, progress, max_gas_iterations, resume=resume, overwrite=overwrite,
         from_run=from_run,
         command=f"Python: aajet.run_case({case.case.name!r}, {str(out)!r})")  # fmt: skip
    return read_results(out)
