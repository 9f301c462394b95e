"""Sweep files: a base case plus the parameters to vary, expanded into validated cases.

A sweep file is TOML::

    [sweep]
    name = "zhu2021_operating_grid"      # optional, default: the file name; letters, digits, _ -
    description = "..."                  # optional
    base = "zhu2021_baseline"            # a bundled case, or a case file relative to this file
    mode = "grid"                        # "grid": Cartesian product; "list": zipped lists
    runner = "aajet.study:run_sweep_case"  # optional, the function that runs one case
    output = "results/sweeps/<name>"     # optional, relative to the working directory

    [parameters]                         # dotted case-file keys -> lists of values
    "gas.inlet_total_pressure" = ["0.43 MPa", "0.60 MPa", "0.69 MPa"]
    "particles.mass_flow_rate" = ["0.02 g/s", "0.04 g/s", "0.09 g/s"]

    [set]                                # optional: fixed overrides for every case
    "run.end_time" = "0.5 ms"

Every problem (unknown keys, unequal lengths, a generated case that :func:`aajet.config.load_case`
or :func:`aajet.study.preflight.preflight` rejects) is collected and raised as one
:class:`~aajet.config.ConfigError` before any work starts.
Case ``i`` is named ``<sweep>_<i>_<slug>``, the slug listing ``key-value`` pairs (``=`` is not
allowed in case names, see :data:`aajet.config.sections.case.NAME_PATTERN`), and runs into
``<output>/cases/<case name>``.
"""

from __future__ import annotations

import itertools
import logging
import re
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

from aajet.config import Case, ConfigError, load_case
from aajet.config.convert import closest
from aajet.config.dump import toml_value
from aajet.config.sections.case import NAME_PATTERN
from aajet.sweep.checks import (
    MODES,
    TABLES,
    check_keys,
    check_settings,
    check_values,
    flatten,
    read_table,
    resolve_base,
    resolve_path_value,
)
from aajet.sweep.keys import case_fingerprint, case_slug, gas_key

logger = logging.getLogger(__name__)

DEFAULT_RUNNER = "aajet.study:run_sweep_case"


@dataclass(frozen=True)
class SweepCase:
    """One generated case of a sweep.

    Attributes
    ----------
    index : position in the sweep (0-based).
    name : ``<sweep>_<index>_<slug>``; also ``case.name`` of :attr:`case`.
    parameters : the varied (key, value) pairs, values as written in the sweep file.
    case : the validated case (``case.name`` and ``output.directory`` set by the sweep).
    out_dir : the case's results folder, ``<output>/cases/<name>``.
    gas_key : :func:`gas_key` of :attr:`case`.
    fingerprint : hash of every resolved value of :attr:`case`; a finished case is only skipped
        on a resumed sweep if its fingerprint is unchanged.
    """

    index: int
    name: str
    parameters: tuple[tuple[str, Any], ...]
    case: Case
    out_dir: Path
    gas_key: str
    fingerprint: str


@dataclass(frozen=True)
class SweepSpec:
    """A validated sweep: its settings and every generated case.

    Attributes
    ----------
    name, description, base, mode, runner : the ``[sweep]`` settings (``base`` resolved: a
        bundled case name or an absolute path).
    output : the sweep's results folder.
    parameters : (key, values) per varied key, in file order.
    fixed : the ``[set]`` (key, value) pairs.
    cases : the generated cases, in order.
    source : the sweep file, if read from one.
    """

    name: str
    description: str
    base: str
    mode: str
    runner: str
    output: Path
    parameters: tuple[tuple[str, tuple[Any, ...]], ...]
    fixed: tuple[tuple[str, Any], ...]
    cases: tuple[SweepCase, ...]
    source: Path | None = None

    @property
    def parameter_keys(self) -> tuple[str, ...]:
        """The varied keys, in file order."""
        return tuple(key for key, _ in self.parameters)


def bundled_sweep_names() -> list[str]:
    """Return the names of the sweep files shipped in ``aajet/cases/sweeps``."""
    folder = resources.files("aajet").joinpath("cases").joinpath("sweeps")
    if not folder.is_dir():
        return []
    return sorted(p.name[: -len(".toml")] for p in folder.iterdir() if p.name.endswith(".toml"))


def resolve_sweep_source(source: str | Path) -> Path:
    """Return the sweep file ``source`` names: a path, or the name of a bundled sweep.

    Raises
    ------
    ConfigError : no such file and no such bundled sweep.
    """
    path = Path(source)
    if path.is_file():
        return path
    text = str(source)
    if "/" not in text and not text.endswith(".toml"):
        candidate = resources.files("aajet").joinpath("cases", "sweeps", f"{text}.toml")
        if candidate.is_file():
            return Path(str(candidate))
    names = bundled_sweep_names()
    hint = closest(text, names)
    raise ConfigError(
        "no sweep file and no bundled sweep of this name"
        + (f" (did you mean '{hint}'?)" if hint else ""),
        key="SWEEP",
        value=text,
        allowed="a path to a .toml sweep file or a bundled sweep: " + ", ".join(names),
    )


def _combinations(
    parameters: Mapping[str, tuple[Any, ...]], mode: str
) -> list[tuple[tuple[str, Any], ...]]:
    keys = list(parameters)
    if mode == "grid":
        rows = itertools.product(*(parameters[k] for k in keys))
    else:
        rows = zip(*(parameters[k] for k in keys), strict=True)
    return [tuple(zip(keys, row, strict=True)) for row in rows]


def _override(key: str, value: Any) -> str:
    return f"{key}={toml_value(value)}"


def _build_cases(
    name: str,
    base: str,
    output: Path,
    combos: list[tuple[tuple[str, Any], ...]],
    fixed: Mapping[str, Any],
) -> tuple[list[SweepCase], list[ConfigError]]:
    """Load every generated case; return the cases and the problems (case named in each)."""
    from aajet.study.preflight import preflight  # not at import: sweep workers need no study

    fixed_overrides = [_override(k, v) for k, v in fixed.items()]
    try:
        load_case(base, fixed_overrides)
    except ConfigError as exc:
        return [], [
            ConfigError(
                f"[set] or base case: {e.reason}", key=e.key, value=e.value, allowed=e.allowed
            )
            for e in exc.errors
        ]
    width = len(str(max(len(combos) - 1, 0)))
    cases, problems = [], {}
    for index, combo in enumerate(combos):
        case_name = f"{name}_{index:0{width}d}" + (f"_{case_slug(combo)}" if combo else "")
        out_dir = output / "cases" / case_name
        overrides = [
            *fixed_overrides,
            *(_override(k, v) for k, v in combo),
            _override("case.name", case_name),
            _override("output.directory", str(out_dir)),
        ]
        try:
            case = load_case(base, overrides)
            preflight(case)
        except ConfigError as exc:
            for error in exc.errors:  # the same bad value in several cases: one line
                key = (error.key, repr(error.value), error.reason, error.allowed)
                problems.setdefault(key, []).append((case_name, error))
            continue
        cases.append(
            SweepCase(index, case_name, combo, case, out_dir, gas_key(case), case_fingerprint(case))
        )
    errors = []
    for entries in problems.values():
        first = entries[0][1]
        names = ", ".join(n for n, _ in entries)
        errors.append(
            ConfigError(
                f"{first.reason} (case{'s' if len(entries) > 1 else ''} {names})",
                key=first.key,
                value=first.value,
                allowed=first.allowed,
            )
        )
    return cases, errors


def sweep_from_dict(
    data: Mapping[str, Any],
    base_dir: Path | None = None,
    default_name: str = "sweep",
    output: str | Path | None = None,
    source: Path | None = None,
) -> SweepSpec:
    """Validate raw sweep data and expand it into cases.

    Parameters
    ----------
    data : the parsed TOML (tables ``sweep``, ``parameters``, ``set``).
    base_dir : folder that relative ``base`` and ``path`` values are taken from (the sweep
        file's); ``None``: the working directory.
    default_name : the sweep name when ``sweep.name`` is not given.
    output : results folder overriding ``sweep.output``.
    source : the sweep file, recorded in the spec.

    Raises
    ------
    ConfigError : carrying every problem found.
    """
    base_dir = Path(base_dir) if base_dir is not None else Path.cwd()
    errors: list[ConfigError] = []
    for table in data:
        if table not in TABLES:
            hint = closest(table, TABLES)
            errors.append(
                ConfigError(
                    f"unknown table [{table}]" + (f" (did you mean [{hint}]?)" if hint else ""),
                    key=table,
                    allowed="the tables " + ", ".join(f"[{t}]" for t in TABLES),
                )
            )
    settings = read_table(data, "sweep", errors)
    parameters = flatten(read_table(data, "parameters", errors))
    fixed = flatten(read_table(data, "set", errors))
    check_settings(settings, errors)
    name = str(settings.get("name", default_name))
    if not re.fullmatch(NAME_PATTERN, name):
        errors.append(
            ConfigError(
                "not a valid name",
                key="sweep.name",
                value=name,
                allowed="letters, digits, '_' and '-' (not starting with '-')",
            )
        )
    mode = settings.get("mode", "grid")
    if mode not in MODES:
        errors.append(
            ConfigError("unknown mode", key="sweep.mode", value=mode, allowed="'grid' or 'list'")
        )
    if not parameters:
        errors.append(
            ConfigError(
                "no parameters to vary",
                key="parameters",
                allowed='e.g. "gas.inlet_total_pressure" = ["0.43 MPa", "0.60 MPa"]',
            )
        )
    specs = check_keys(parameters, fixed, errors)
    checked = check_values(parameters, mode if mode in MODES else "grid", errors)
    base = None
    if isinstance(settings.get("base"), str):
        base = resolve_base(settings["base"], base_dir, errors)
    if errors or base is None:
        raise ConfigError.combine(errors)
    checked = {
        key: tuple(resolve_path_value(specs[key], v, base_dir) for v in values)
        for key, values in checked.items()
    }
    fixed = {key: resolve_path_value(specs[key], v, base_dir) for key, v in fixed.items()}
    out_key = "--output" if output is not None else "sweep.output"
    out_text = str(output) if output is not None else str(settings.get("output", ""))
    out = Path(out_text) if out_text.strip() else Path(f"results/sweeps/{name}")
    if (output is not None or "output" in settings) and not out_text.strip():
        errors.append(ConfigError("empty", key=out_key, value=out_text,
                                  allowed="a folder path (created if missing)"))  # fmt: skip
    elif out.exists() and not out.is_dir():
        errors.append(ConfigError(
            "exists and is not a folder", key=out_key, value=out_text,
            allowed="a folder (created if missing), not an existing file",
        ))  # fmt: skip
    if errors:
        raise ConfigError.combine(errors)
    cases, errors = _build_cases(name, base, out, _combinations(checked, mode), fixed)
    if errors:
        raise ConfigError.combine(errors)
    spec = SweepSpec(
        name=name,
        description=str(settings.get("description", "")),
        base=base,
        mode=mode,
        runner=str(settings.get("runner", DEFAULT_RUNNER)),
        output=out,
        parameters=tuple(checked.items()),
        fixed=tuple(fixed.items()),
        cases=tuple(cases),
        source=source,
    )
    logger.info("sweep %s: %d cases (%s over %s)", name, len(cases), mode, ", ".join(checked))
    return spec


def load_sweep(source: str | Path, output: str | Path | None = None) -> SweepSpec:
    """Read, validate and expand a sweep file.

    Parameters
    ----------
    source : a path to a sweep file, or the name of a bundled sweep
        (``aajet/cases/sweeps/<name>.toml``, e.g. ``"zhu2021_operating_grid"``).
    output : results folder overriding ``sweep.output``.

    Returns
    -------
    The validated :class:`SweepSpec`, every case loaded and checked.

    Raises
    ------
    ConfigError : every problem of the file and of the generated cases at once.
    """
    path = resolve_sweep_source(source)
    try:
        with path.open("rb") as stream:
            data = tomllib.load(stream)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{path}: invalid TOML: {exc}") from None
    except OSError as exc:
        raise ConfigError(f"{path}: cannot be read: {exc.strerror}") from None
    logger.info("reading sweep file %s", path)
    return sweep_from_dict(data, path.parent, path.stem, output, path)
