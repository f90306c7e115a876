"""How a single command stops on a signal: SIGINT (Ctrl-C), SIGTERM (``kill``, a scheduler's time-out), SIGHUP.

Each is turned into :class:`Stopped`, raised in the main thread: it unwinds every ``with`` block, so that
the atomic writers of :mod:`ffplan.output` remove their temporary files, and the command line answers it
with one line on stderr and exit 128 + the signal number: 130 ``ffplan: interrupted`` (SIGINT), 143 and
129 ``ffplan: terminated by signal N`` (SIGTERM, SIGHUP), as a shell reports a process a signal ended.

:class:`Stopped` is not a KeyboardInterrupt: typer turns that into a silent exit 130 before the
application's handler sees it. A signal the parent process ignores stays ignored (``nohup`` ignores
SIGHUP; a background job of a non-interactive shell, SIGINT). ``ffplan batch`` handles its own signals
(its workers, its output): :func:`release` gives them back to it.

This module imports nothing of ffplan, so that the console script can install the handlers before the
command line's own imports (a quarter of a second, during which Ctrl-C printed a traceback).
"""

from __future__ import annotations

import signal

__all__ = ["Stopped", "install", "release", "settle"]

_NAMES = ("SIGINT", "SIGTERM", "SIGHUP")


class Stopped(BaseException):
    """A signal asked the program to stop: unwinds like KeyboardInterrupt, then exit 128 + ``signum``."""

    def __init__(self, signum: int) -> None:
        super().__init__(signum)
        self.signum = signum

    @property
    def exit_code(self) -> int:
        return 128 + self.signum

    @property
    def message(self) -> str:
        """The line for stderr (without ``ffplan: ``)."""
        return "interrupted" if self.signum == signal.SIGINT else f"terminated by signal {self.signum}"


def _stop(signum: int, _frame: object) -> None:
    raise Stopped(signum)


def _signals() -> list[int]:
    return [getattr(signal, name) for name in _NAMES if hasattr(signal, name)]


def install() -> None:
    """Raise :class:`Stopped` on SIGINT, SIGTERM and SIGHUP, except where the parent has them ignored."""
    for sig in _signals():
        if signal.getsignal(sig) != signal.SIG_IGN:
            signal.signal(sig, _stop)


def settle() -> None:
    """Ignore the signals :func:`install` handles from now on: the command has answered (or failed) and is
    on its way out; a second Ctrl-C must not turn a clean exit into a traceback."""
    for sig in _signals():
        if signal.getsignal(sig) is _stop:
            signal.signal(sig, signal.SIG_IGN)


def release() -> None:
    """Give the signals back their defaults (SIGINT: KeyboardInterrupt) where :func:`install` took them."""
    for sig in _signals():
        if signal.getsignal(sig) is _stop:
            signal.signal(sig, signal.default_int_handler if sig == signal.SIGINT else signal.SIG_DFL)
