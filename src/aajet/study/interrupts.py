"""Ctrl-C and SIGTERM during a run: stop at a consistent point, checkpoint, then exit.

A batch scheduler ends a job with SIGTERM (then SIGKILL after a grace period); a user presses
Ctrl-C (SIGINT). Both should end a run the same way: at the next point where the state is
consistent, with a checkpoint, the statistics collected so far and a summary whose status is
``interrupted``. Two pieces do that:

* :func:`sigterm_as_interrupt` (for the whole run): SIGTERM is handed to whatever handles
  SIGINT at that moment, so it behaves exactly as Ctrl-C: during the coupled run the
  :class:`aajet.simulation.Simulation` lets the current step finish; elsewhere a
  :class:`KeyboardInterrupt` is raised. It records which signal came, for the exit status
  (128 + signal number, the shell convention).
* :class:`DeferredInterrupt` (for loops without a step boundary of their own, the steady gas):
  the first signal only sets :attr:`DeferredInterrupt.requested`; the loop checks it where the
  state is consistent, checkpoints and raises :class:`RunInterrupted`. A second signal raises
  at once.
"""

from __future__ import annotations

import contextlib
import logging
import signal
import threading
from collections.abc import Iterator
from types import FrameType
from typing import Any

logger = logging.getLogger(__name__)


class RunInterrupted(KeyboardInterrupt):
    """A run stopped by Ctrl-C or SIGTERM after writing its checkpoint and outputs.

    Parameters
    ----------
    message : str
        What was saved and how to continue.
    signum : int
        The signal (``signal.SIGINT`` or ``signal.SIGTERM``).
    """

    def __init__(self, message: str, signum: int = signal.SIGINT) -> None:
        super().__init__(message)
        self.signum = int(signum)

    @property
    def exit_status(self) -> int:
        """128 + the signal number: 130 for Ctrl-C, 143 for SIGTERM."""
        return 128 + self.signum


_last_signal = threading.local()


def last_signal() -> int:
    """The signal that interrupted the run in this thread (SIGINT when none was recorded)."""
    return int(getattr(_last_signal, "value", signal.SIGINT))


def _record(signum: int) -> None:
    _last_signal.value = int(signum)


def _in_main_thread() -> bool:
    return threading.current_thread() is threading.main_thread()


@contextlib.contextmanager
def sigterm_as_interrupt() -> Iterator[None]:
    """Within the block, SIGTERM acts as SIGINT (Ctrl-C); the main thread only.

    The signal that arrives first is recorded (:func:`last_signal`).
    """
    _record(signal.SIGINT)
    if not _in_main_thread():
        yield
        return

    def on_sigint(signum: int, frame: FrameType | None) -> None:
        _record(signum)
        signal.default_int_handler(signum, frame)

    def on_sigterm(signum: int, frame: FrameType | None) -> None:
        _record(signum)
        handler = signal.getsignal(signal.SIGINT)
        if callable(handler) and handler not in (signal.default_int_handler, on_sigint):
            handler(signal.SIGINT, frame)  # e.g. the Simulation's: stop after this step
            return
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGTERM, on_sigterm)
    previous_int = signal.getsignal(signal.SIGINT)

    if previous_int is signal.default_int_handler:
        signal.signal(signal.SIGINT, on_sigint)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)
        if previous_int is signal.default_int_handler:
            signal.signal(signal.SIGINT, previous_int)


class DeferredInterrupt:
    """Context: the first SIGINT / SIGTERM is remembered, a second one interrupts at once.

    Attributes
    ----------
    requested : bool
        A signal came and the loop should stop at its next consistent point.
    signum : int
        The signal that came.
    """

    def __init__(self) -> None:
        self.requested = False
        self.signum = int(signal.SIGINT)
        self._previous: dict[int, Any] = {}

    def _handler(self, signum: int, frame: FrameType | None) -> None:  # noqa: ARG002
        if self.requested:
            raise KeyboardInterrupt
        self.requested = True
        self.signum = int(signum)
        _record(signum)
        logger.warning(
            "%s: stopping at the next checkpoint of the steady gas (again to stop at once)",
            signal.Signals(signum).name,
        )

    def __enter__(self) -> DeferredInterrupt:
        if _in_main_thread():
            for signum in (signal.SIGINT, signal.SIGTERM):
                self._previous[signum] = signal.signal(signum, self._handler)
        return self

    def __exit__(self, *exc: object) -> None:
        for signum, handler in self._previous.items():
            signal.signal(signum, handler)
        self._previous.clear()
