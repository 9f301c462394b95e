"""Guess the aajet patch type (inlet, outlet, wall, opening, symmetry) from a patch name."""

from __future__ import annotations

from aajet.mesh.core import PATCH_TYPES

#: Order in which type words are looked for inside a name (``"nozzle_inlet"`` → inlet).
_SEARCH_ORDER: tuple[str, ...] = ("inlet", "outlet", "opening", "symmetry", "wall")


def patch_type_from_name(name: str, default: str | None = "wall") -> str | None:
    """The patch type a name suggests.

    A name starting with a type word (``inlet*``, ``outlet*``, ``wall*``, ``opening*``,
    ``symmetry*``, case-insensitive) has that type; otherwise the first type word contained in
    the name (in the order inlet, outlet, opening, symmetry, wall) decides.

    Parameters
    ----------
    name : str
        Patch or physical-group name.
    default : str or None
        Returned when the name contains no type word.

    Returns
    -------
    str or None
        One of :data:`aajet.mesh.core.PATCH_TYPES`, or ``default``.
    """
    low = name.lower()
    for t in PATCH_TYPES:
        if low.startswith(t):
            return t
    for t in _SEARCH_ORDER:
        if t in low:
            return t
    return default
