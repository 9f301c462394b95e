"""The one exception of the configuration layer: :class:`ConfigError`."""

from __future__ import annotations

from collections.abc import Sequence

NO_VALUE = object()
"""Sentinel: the error concerns a key or a section, not a value."""


class ConfigError(Exception):
    """Invalid case input: a bad value, an unknown key, an inconsistent combination.

    One instance describes one problem, or carries several in :attr:`errors` (a case file is
    checked completely, so that every problem is reported at once).

    Attributes
    ----------
    key : the dotted key path, e.g. ``"gas.inlet_total_pressure"`` (``None`` for file-level
        problems such as a missing file or a TOML syntax error).
    value : the offending value as given (``NO_VALUE`` if none applies).
    allowed : what would be accepted, in words (``None`` if not applicable).
    reason : why the value was rejected.
    errors : the individual problems; ``[self]`` for a single one. For a combined error,
        ``key``, ``value``, ``allowed`` and ``reason`` are those of the first problem.
    """

    def __init__(
        self,
        reason: str,
        *,
        key: str | None = None,
        value: object = NO_VALUE,
        allowed: str | None = None,
        errors: Sequence[ConfigError] | None = None,
    ) -> None:
        self.reason = reason
        self.key = key
        self.value = value
        self.allowed = allowed
        self.errors: list[ConfigError] = list(errors) if errors else [self]
        super().__init__(self._text())

    @property
    def line(self) -> str:
        """This problem on one line: ``key = 'value': reason; allowed: ...``."""
        head = ""
        if self.key is not None:
            head = self.key if self.value is NO_VALUE else f"{self.key} = {self.value!r}"
            head += ": "
        tail = f"; allowed: {self.allowed}" if self.allowed else ""
        return f"{head}{self.reason}{tail}"

    @property
    def lines(self) -> list[str]:
        """Every problem carried, one line each."""
        return [error.line for error in self.errors]

    def _text(self) -> str:
        if len(self.errors) == 1:
            return self.line
        return f"{len(self.errors)} problems:\n" + "\n".join(f"  {line}" for line in self.lines)

    @classmethod
    def combine(cls, errors: Sequence[ConfigError]) -> ConfigError:
        """Return one error carrying all of ``errors`` (flattened); the error itself if only one."""
        flat = [item for error in errors for item in error.errors]
        if len(flat) == 1:
            return flat[0]
        first = flat[0]
        return cls(
            first.reason, key=first.key, value=first.value, allowed=first.allowed, errors=flat
        )
