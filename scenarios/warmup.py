"""The first run on a machine: the Python path now, the compiled kernels built in the background.

numba compiles a run's kernels the first time they are called and keeps them
on disk (``cache=True``): the first ``python -m scenarios run`` of the boom on
a fresh machine spends ~45 s of CPU compiling (about 20× the cached run),
every later one loads them.  The interpreted path is the same functions run
by Python, bit for bit (``tests/systems/boom/vdc/test_compiled_step.py``),
slower than compiled but with nothing to build.
So the CLI's run (:func:`prepare`), where this code has not yet run compiled
for this system and controller on this machine:

1. runs the large kernels of :mod:`vdc.jit` (a VDC's whole sample, ~45 s of
   compiling for the boom's) as Python (``FLEXBOOM_PYTHON_KERNELS``;
   ``metrics.json``'s ``controller_step`` says ``python (first run ...)``),
   the small ones (the hydraulics, the plant's sub-steps, the CSV formatter:
   a few seconds) compiled in the run as before;
2. starts one detached background process, the same scenario for
   :data:`WARM_DURATION_S` compiled (:func:`start_warmup`), which fills
   numba's cache and then leaves the marker (:func:`mark_compiled`);

and every later run finds the marker and runs compiled.  A compiled run that
completes leaves the marker too.  The marker (:func:`marker_path`, in
``$FLEXBOOM_CACHE_DIR/first_run`` or ``scenarios/__pycache__/first_run``;
one per system, controller, numba installation and ``NUMBA_CACHE_DIR``)
lists the size and modification time of every source file of the kernels
that run compiled: an edit of one of them makes the next run a first run
again (:func:`is_current`), an edit elsewhere does not.

``FLEXBOOM_FIRST_RUN``: ``python`` (the default: as above), ``compile``
(compile in the run itself, as before; what the test suite uses), ``off``
(the same as ``compile``).
"""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
from pathlib import Path

__all__ = ["ENV", "WARM_DURATION_S", "is_current", "mark_compiled", "marker_path", "prepare", "start_warmup",
           "warming"]

#: The policy's environment variable (module docstring).
ENV = "FLEXBOOM_FIRST_RUN"
#: Simulated seconds of the background run: long enough to reach every kernel a run calls (the CSV
#: formatter, the plant's sub-steps, the controller's step and its periodic blocks).
WARM_DURATION_S = 0.5


def _marker_dir() -> Path | None:
    """``$FLEXBOOM_CACHE_DIR/first_run`` if set, else ``__pycache__/first_run`` beside this module, else
    ``~/.cache/flexboom/first_run``: the first that can be written."""
    from mjcf.solve_cache import project_cache_dir

    return project_cache_dir("first_run", __file__)


def marker_path(system: str, controller: str) -> Path | None:
    """The marker of a compiled run of ``system``/``controller`` with this numba installation and cache
    (``NUMBA_CACHE_DIR``) and Python; None where no directory can be written.  What it holds says which
    sources it is true for (:func:`is_current`)."""
    where = _marker_dir()
    if where is None:
        return None
    import importlib.util

    try:  # numba's installation (not its version: importlib.metadata alone costs more than the rest)
        spec = importlib.util.find_spec("numba")
        numba_install = f"{spec.origin}:{os.stat(spec.origin).st_mtime_ns}" if spec and spec.origin else "none"
    except (ImportError, ValueError, OSError):
        numba_install = "none"
    key = hashlib.sha256("\0".join((numba_install, os.environ.get("NUMBA_CACHE_DIR", ""),
                                    sys.version)).encode()).hexdigest()[:24]
    return where / f"{system}-{controller}-{key}"


def _stats(files) -> dict[str, list[int]]:
    out = {}
    for name in files:
        st = os.stat(name)
        out[name] = [st.st_size, st.st_mtime_ns]
    return out


def mark_compiled(system: str, controller: str) -> None:
    """Leave the marker of a compiled run of ``system``/``controller``: the size and modification time of
    every source file of the :mod:`vdc.jit` kernels this process compiled (numba's cache holds them now)."""
    import json
    import tempfile

    path = marker_path(system, controller)
    if path is None:
        return
    from vdc import jit

    tmp = None
    try:
        text = json.dumps({"files": _stats(jit.compiled_sources())}, indent=0)
        fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.replace(tmp, path)
        path.with_name(path.name + ".pid").unlink(missing_ok=True)  # a background run's: done
    except OSError:
        if tmp is not None:
            Path(tmp).unlink(missing_ok=True)


def is_current(path: Path) -> bool:
    """Whether the marker at ``path`` exists and every source file it lists is as it was (an edit of a
    kernel's source makes the next run a first run again; other files do not matter)."""
    import json

    try:
        files = json.loads(path.read_text(encoding="utf-8"))["files"]
        return _stats(files) == files
    except (OSError, ValueError, KeyError, TypeError):
        return False


def warming(path: Path) -> bool:
    """Whether a background process for ``path``'s marker is alive (its pid file names a live process)."""
    pid_file = path.with_name(path.name + ".pid")
    try:
        pid = int(pid_file.read_text().strip())
    except (OSError, ValueError):
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def start_warmup(path: Path, scenario: str, controller: str) -> int | None:
    """The background process that compiles the kernels of ``scenario``/``controller`` (detached, quiet,
    at low priority); its pid, or None where it could not start."""
    out = path.with_name(path.name + ".run")  # its outputs: one small run directory beside the marker, replaced
    env = dict(os.environ)
    env[ENV] = "compile"
    env.pop("NUMBA_DISABLE_JIT", None)
    env.pop("FLEXBOOM_PYTHON_KERNELS", None)
    argv = [sys.executable, "-m", "scenarios", "run", scenario, "--controller", controller, "--duration",
            str(WARM_DURATION_S), "--no-record", "--no-progress", "--out", os.fspath(out)]
    try:  # what it printed, for when it leaves no marker
        log = open(path.with_name(path.name + ".log"), "wb")
    except OSError:
        log = subprocess.DEVNULL
    kwargs: dict = {"stdin": subprocess.DEVNULL, "stdout": subprocess.DEVNULL, "stderr": log,
                    "env": env, "cwd": os.fspath(out.parent)}
    if os.name == "posix":
        kwargs["start_new_session"] = True  # outlives this run, not killed by its Ctrl-C
        kwargs["preexec_fn"] = lambda: os.nice(10)
    try:
        proc = subprocess.Popen(argv, **kwargs)
    except OSError:
        return None
    finally:
        if log is not subprocess.DEVNULL:
            log.close()
    try:
        path.with_name(path.name + ".pid").write_text(str(proc.pid))
    except OSError:
        pass
    return proc.pid


def prepare(system: str, scenario: str, controller: str) -> str | None:
    """Before a CLI run: the Python path and a background compile where this is a first run (module
    docstring); the note to print, or None (a compiled run)."""
    policy = os.environ.get(ENV, "python").strip().lower()
    if policy in ("compile", "off"):
        return None
    if policy != "python":
        raise ValueError(f"{ENV} must be python, compile or off, got {os.environ.get(ENV)!r}")
    if os.environ.get("NUMBA_DISABLE_JIT", "0") not in ("", "0") or "numba" in sys.modules:
        return None  # the user's own choice, or too late to choose
    try:
        import importlib.util

        if importlib.util.find_spec("numba") is None:
            return None
    except (ImportError, ValueError):
        return None
    path = marker_path(system, controller)
    if path is None or is_current(path):
        return None
    from vdc.jit import PYTHON_ENV

    os.environ[PYTHON_ENV] = "1"
    busy = warming(path)
    if not busy and start_warmup(path, scenario, controller) is None:
        return ("first run of this code on this machine: the controller's kernel runs as Python (the same "
                "equations); the background compile could not start, so the next run compiles")
    return ("first run of this code on this machine: the controller's kernel runs as Python (the same equations) "
            f"while numba compiles it in the background{' (already started)' if busy else ''}; "
            "the runs after it are compiled")
