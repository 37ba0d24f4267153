"""SIGINT / SIGTERM for the command-line entry points, correct in every phase.

Imports nothing but the standard library's ``signal``, ``sys``, ``os`` and
``threading``, so that a handler never runs an import (a handler that
imports inside a half-initialised module raised ``ImportError: cannot
import name 'Interrupted' from partially initialized module``).

* :class:`Interrupted` is what a handler raises (a ``KeyboardInterrupt``
  that says which signal).
* :class:`Signals` installs the handlers.  A signal raises
  :class:`Interrupted` in the main thread, except while

  - an import is running (a ``KeyboardInterrupt`` inside ``import mujoco``
    leaves ``ImportError: initialization failed``, and an ``except
    ImportError`` around an optional import swallowed it): the signal is
    kept and delivered again a few milliseconds later, until the import is
    over;
  - a critical section (:func:`uninterrupted`, e.g. a run directory's
    swap) is running: the section raises it when it is over.

  The first signal is never lost: :attr:`Signals.received` keeps it, and
  the entry point reports it even when the command finished (or something
  swallowed the exception).  Later signals are ignored once one has been
  raised, so that the clean-up runs.
* :meth:`Signals.late` (the process's own entry point only): after the
  command, a signal during the interpreter's teardown prints one line and
  ends the process with 128 + signum at once.
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys
import threading
from collections.abc import Iterator

#: Seconds between deliveries of a signal held back while an import runs.
RETRY_S = 0.02

_SIGNALS = (signal.SIGINT, signal.SIGTERM)


class Interrupted(KeyboardInterrupt):
    """SIGINT or SIGTERM, as raised by a signal handler (``signum`` says which)."""

    def __init__(self, signum: int) -> None:
        super().__init__(signum)
        self.signum = int(signum)


def signal_name(signum: int) -> str:
    try:
        return signal.Signals(signum).name
    except ValueError:
        return str(signum)


class _Critical:
    """The depth of :func:`uninterrupted` sections and the signal held back during them (per process)."""

    depth = 0
    pending: int | None = None


def interrupt_deferred(signum: int) -> bool:
    """For a signal handler: inside :func:`uninterrupted`, keep ``signum`` and return True (the
    section raises :class:`Interrupted` when it is over); else False."""
    if _Critical.depth > 0:
        if _Critical.pending is None:
            _Critical.pending = int(signum)
        return True
    return False


@contextlib.contextmanager
def uninterrupted() -> Iterator[None]:
    """A section a signal does not cut: a signal during it is raised when it is over."""
    _Critical.depth += 1
    try:
        yield
    finally:
        _Critical.depth -= 1
        if _Critical.depth == 0 and _Critical.pending is not None:
            signum, _Critical.pending = _Critical.pending, None
            raise Interrupted(signum)


def _importing(frame) -> bool:
    """Whether ``frame`` (a handler's) lies inside an import."""
    while frame is not None:
        name = frame.f_code.co_filename
        if name.startswith("<frozen importlib._bootstrap"):
            return True
        frame = frame.f_back
    return False


class Signals:
    """SIGINT and SIGTERM handlers for one command (see the module docstring).

    ``with Signals() as signals: ...``; :attr:`received` is the first signal
    (or None), :attr:`raised` whether :class:`Interrupted` was raised for it.
    The previous handlers are put back on exit, unless :meth:`late` was called.
    """

    def __init__(self) -> None:
        self._previous: dict = {}
        self.received: int | None = None
        self.raised = False
        self._retry: threading.Timer | None = None
        self._late_code: int | None = None

    def __enter__(self) -> Signals:
        if threading.current_thread() is threading.main_thread():
            for signum in _SIGNALS:
                self._previous[signum] = signal.signal(signum, self._handle)
        return self

    def __exit__(self, *exc_info) -> None:
        if self._retry is not None:
            self._retry.cancel()
        if self._late_code is not None:
            return
        for signum, handler in self._previous.items():
            signal.signal(signum, handler)

    def _handle(self, signum, frame) -> None:
        if self.received is None:
            self.received = int(signum)
        if self.raised:
            return  # the clean-up of the first one runs
        if interrupt_deferred(self.received):
            return
        if _importing(frame):
            self._deliver_later(self.received)
            return
        self.raised = True
        raise Interrupted(self.received)

    def _deliver_later(self, signum: int) -> None:
        if self._retry is not None and self._retry.is_alive():
            return
        self._retry = threading.Timer(RETRY_S, os.kill, (os.getpid(), signum))
        self._retry.daemon = True
        self._retry.start()

    def late(self, code: int) -> int:
        """After the command (exit ``code``): the code to exit with, and from now on a signal ends the
        process with one line and 128 + signum at once (the outputs are complete)."""
        if self.received is not None and code < 128:
            print(f"interrupted ({signal_name(self.received)}) as the command finished; its output is complete",
                  file=sys.stderr)
            code = 128 + self.received
        self._late_code = code
        if self._retry is not None:
            self._retry.cancel()
        if threading.current_thread() is threading.main_thread():
            state = "its output is complete" if code == 0 else "after the message above"

            def teardown(signum, frame) -> None:
                try:
                    sys.stdout.flush()
                except Exception:  # noqa: BLE001 - a closed pipe: nothing more to say there
                    pass
                try:
                    os.write(2, f"interrupted ({signal_name(signum)}) while exiting, {state}\n".encode())
                except OSError:
                    pass
                os._exit(128 + int(signum))

            for signum in _SIGNALS:
                signal.signal(signum, teardown)
        return code
