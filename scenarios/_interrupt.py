"""SIGINT / SIGTERM for the command-line entry points, correct in every phase.

Imports nothing but the standard library's ``signal``, ``sys``, ``os`` and
``threading``, so that a handler never runs an import (a handler that
imports inside a half-initialised module raised ``ImportError: cannot
import name 'Interrupted' from partially initialized module``).

* :class:`Interrupted` is what a handler raises (a ``KeyboardInterrupt``
  that says which signal).
* :class:`Signals` installs the handlers.  A signal raises
  :class:`Interrupted` in the main thread, except while

  - an import or a finaliser (``__del__``) is running (a ``KeyboardInterrupt`` inside ``import mujoco``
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
  command the signals are blocked, the exit handlers run and the process
  ends with ``os._exit``; a signal that came meanwhile is one line and
  128 + signum.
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
    """Whether ``frame`` (a handler's) lies inside an import or a finaliser (``__del__``: an exception
    there is printed as "Exception ignored" with a traceback, and lost)."""
    while frame is not None:
        code = frame.f_code
        if code.co_filename.startswith("<frozen importlib._bootstrap") or code.co_name == "__del__":
            return True
        frame = frame.f_back
    return False


class Signals:
    """SIGINT and SIGTERM handlers for one command (see the module docstring).

    ``with Signals() as signals: ...``; :attr:`received` is the first signal
    (or None), :attr:`raised` whether :class:`Interrupted` was raised for it.
    The previous handlers are put back on exit.
    """

    def __init__(self) -> None:
        self._previous: dict = {}
        self.received: int | None = None
        self.raised = False
        self._retry: threading.Timer | None = None

    def __enter__(self) -> Signals:
        if threading.current_thread() is threading.main_thread():
            for signum in _SIGNALS:
                self._previous[signum] = signal.signal(signum, self._handle)
        return self

    def __exit__(self, *exc_info) -> None:
        if self._retry is not None:
            self._retry.cancel()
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
        """The process's own entry point, after the command (exit ``code``): ends the process.

        SIGINT and SIGTERM are blocked from here on; the streams are flushed and the exit handlers run;
        a signal that came meanwhile (or during the command, if it was swallowed) gives one line and
        128 + signum, with what is true of the outputs.  Then ``os._exit``: no signal can come after
        the last check and be lost (the interpreter's own teardown resets the handlers to the
        default, which killed the process silently).
        """
        import atexit

        if threading.current_thread() is threading.main_thread():
            signal.pthread_sigmask(signal.SIG_BLOCK, _SIGNALS)
        if self._retry is not None:
            self._retry.cancel()
        _flush_streams()
        run_exit_handlers = getattr(atexit, "_run_exitfuncs", None)
        if run_exit_handlers is not None:
            # after an interrupt the one line is said: what the libraries' exit handlers print about the
            # work they were cut in (a half-started Dask cluster's traceback) is not shown
            quiet = code >= 128 or self.received is not None
            with _stderr_to_null() if quiet else contextlib.nullcontext():
                run_exit_handlers()
        pending = sorted(set(signal.sigpending()) & set(_SIGNALS)) if hasattr(signal, "sigpending") else []
        received = self.received if self.received is not None else (pending[0] if pending else None)
        if received is not None and code < 128:
            state = "its output is complete" if code == 0 else "after the error above"
            _write_stderr(f"interrupted ({signal_name(received)}) as the command finished; {state}\n")
            code = 128 + int(received)
        _flush_streams()
        os._exit(code)


@contextlib.contextmanager
def _stderr_to_null() -> Iterator[None]:
    try:
        saved = os.dup(2)
        null = os.open(os.devnull, os.O_WRONLY)
    except OSError:
        yield
        return
    try:
        os.dup2(null, 2)
        yield
    finally:
        _flush_streams()
        os.dup2(saved, 2)
        os.close(saved)
        os.close(null)


def _flush_streams() -> None:
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):  # a closed pipe (``| head``): nothing more to say there
            pass


def _write_stderr(text: str) -> None:
    try:
        sys.stderr.write(text)
        sys.stderr.flush()
    except (OSError, ValueError):
        pass
