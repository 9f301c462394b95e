"""Case arguments shared by every command that takes a case: ``[CASE] [--set KEY=VALUE ...]``."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TextIO

from aajet.config import Case, ConfigError, load_case

CASE_HELP = (
    "case file (.toml) or name of a bundled case (e.g. quickstart); "
    "default: the built-in quickstart case"
)


def add_case_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the optional positional ``CASE`` and the repeatable ``--set KEY=VALUE`` option."""
    parser.add_argument("case", nargs="?", default=None, metavar="CASE", help=CASE_HELP)
    parser.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help='override one case value, e.g. --set gas.inlet_total_pressure="0.43 MPa" (repeatable)',
    )


def case_label(args: argparse.Namespace) -> str:
    """Return how to name the case given on the command line in messages."""
    return args.case if args.case is not None else "quickstart (built-in)"


def print_config_error(error: ConfigError, label: str, stream: TextIO | None = None) -> None:
    """Print every problem of ``error`` on its own line, under a header naming the case."""
    stream = stream if stream is not None else sys.stderr
    count = len(error.errors)
    print(f"{label}: invalid ({count} problem{'s' if count != 1 else ''})", file=stream)
    for line in error.lines:
        print(f"  {line}", file=stream)


def positive_int(text: str) -> int:
    """An ``argparse`` type: an integer of at least 1."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer >= 1, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected an integer >= 1, got {value}")
    return value


def folder_argument(text: str) -> str:
    """An ``argparse`` type: a folder path, not empty and not naming an existing file.

    An empty text (``--out "$DIR"`` with ``DIR`` unset) would silently mean the default or the
    working directory; an existing file would fail only when the first output is written.
    """
    if not text.strip():
        raise argparse.ArgumentTypeError("expected a folder path, got an empty text")
    if Path(text).exists() and not Path(text).is_dir():
        raise argparse.ArgumentTypeError(
            f"{text!r} exists and is not a folder; allowed: a folder (created if missing)"
        )
    return text


def _looks_like_unit(text: str) -> bool:
    from aajet.config.units import parse_unit

    if not text or text[0].isdigit() or "/" in text and text.endswith(".toml"):
        return False
    try:
        parse_unit(text)
    except ValueError:
        return False
    return True


def unquoted_value_hint(token: str, overrides: list[str]) -> ConfigError | None:
    """The error for a unit split off an unquoted ``--set`` value, or ``None``.

    ``--set gas.inlet_total_pressure=0.43 MPa`` reaches the program as the override
    ``gas.inlet_total_pressure=0.43`` and a stray word ``MPa`` (taken for the CASE, or left
    over). When ``token`` is a unit and some override's value is a bare number, this names it
    and shows the quoted form.
    """
    if not _looks_like_unit(token):
        return None
    for text in overrides:
        key, sep, value = text.partition("=")
        try:
            float(value)
        except ValueError:
            continue
        if sep:
            return ConfigError(
                f"'{token}' looks like the unit of --set {text}, split off because the value "
                "was not quoted",
                key="--set",
                value=f"{text} {token}",
                allowed=f'the value in quotes: --set {key}="{value} {token}"',
            )
    return None


def case_from_args(args: argparse.Namespace) -> Case:
    """Load the case named by ``args.case`` with ``args.overrides``.

    On invalid input, print every problem to stderr and exit with status 2
    (``raise SystemExit(2)``).
    """
    try:
        return load_case(args.case, getattr(args, "overrides", ()) or ())
    except ConfigError as error:
        shown = with_unquoted_hint(error, args)
        label = case_label(args) if shown is error else f"aajet {args.command}"
        print_config_error(shown, label)
        raise SystemExit(2) from None


def with_unquoted_hint(error: ConfigError, args: argparse.Namespace) -> ConfigError:
    """``error``, with the CASE problem replaced by :func:`unquoted_value_hint` where it fits."""
    if args.case is None or error.key != "CASE":
        return error
    hint = unquoted_value_hint(args.case, list(getattr(args, "overrides", ()) or ()))
    if hint is None:
        return error
    return ConfigError.combine([hint if e.key == "CASE" else e for e in error.errors])
