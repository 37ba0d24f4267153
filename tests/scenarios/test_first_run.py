"""scenarios.warmup: the CLI's first run on a machine runs the Python path while a background process compiles.

The unit tests drive :func:`scenarios.warmup.prepare` with the process start replaced; the slow test runs the
CLI twice on an empty numba cache: the first run is the Python path and starts the compile, the second (after
the background process has left its marker) is compiled, and both give the same CSV bytes.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from scenarios import warmup

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def fresh(tmp_path, monkeypatch):
    """A policy of ``python``, markers in ``tmp_path``, numba not yet imported, no process started."""
    monkeypatch.setenv("FLEXBOOM_CACHE_DIR", str(tmp_path))
    monkeypatch.setenv(warmup.ENV, "python")
    for name in ("NUMBA_DISABLE_JIT", "FLEXBOOM_PYTHON_KERNELS"):  # what prepare() sets is undone after the test
        monkeypatch.setenv(name, "")
        monkeypatch.delenv(name)
    monkeypatch.delitem(sys.modules, "numba", raising=False)
    started = []
    monkeypatch.setattr(warmup, "start_warmup", lambda path, scenario, controller: started.append(
        (path, scenario, controller)) or 4242)
    return tmp_path, started


def test_a_first_run_takes_the_python_path_and_starts_one_compile(fresh):
    tmp_path, started = fresh
    note = warmup.prepare("boom", "measurement1", "vdc")
    assert "runs as Python" in note and "background" in note
    assert os.environ["FLEXBOOM_PYTHON_KERNELS"] == "1" and "NUMBA_DISABLE_JIT" not in os.environ
    (path, scenario, controller), = started
    assert (scenario, controller) == ("measurement1", "vdc")
    assert path.parent == tmp_path / "first_run" and path.name.startswith("boom-vdc-")


def test_a_marked_system_runs_compiled(fresh):
    tmp_path, started = fresh
    warmup.mark_compiled("boom", "vdc")
    assert warmup.prepare("boom", "measurement1", "vdc") is None
    assert "FLEXBOOM_PYTHON_KERNELS" not in os.environ and not started
    # another controller of the same system has not run compiled yet
    assert warmup.prepare("boom", "measurement1", "p") is not None


def test_a_live_background_compile_is_not_started_twice(fresh):
    tmp_path, started = fresh
    path = warmup.marker_path("boom", "vdc")
    path.with_name(path.name + ".pid").write_text(str(os.getpid()))  # a live process
    assert "already started" in warmup.prepare("boom", "measurement1", "vdc")
    assert not started


def test_a_dead_background_compile_is_started_again(fresh):
    tmp_path, started = fresh
    path = warmup.marker_path("boom", "vdc")
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    path.with_name(path.name + ".pid").write_text(dead.stdout.strip())
    assert "already started" not in warmup.prepare("boom", "measurement1", "vdc")
    assert len(started) == 1


@pytest.mark.parametrize("policy", ["compile", "off"])
def test_the_compile_policy_never_takes_the_python_path(fresh, monkeypatch, policy):
    monkeypatch.setenv(warmup.ENV, policy)
    assert warmup.prepare("boom", "measurement1", "vdc") is None
    assert "FLEXBOOM_PYTHON_KERNELS" not in os.environ


def test_a_bad_policy_is_named(fresh, monkeypatch):
    monkeypatch.setenv(warmup.ENV, "sometimes")
    with pytest.raises(ValueError, match="FLEXBOOM_FIRST_RUN must be python, compile or off, got 'sometimes'"):
        warmup.prepare("boom", "measurement1", "vdc")


def test_the_users_own_numba_setting_is_kept(fresh, monkeypatch):
    monkeypatch.setenv("NUMBA_DISABLE_JIT", "1")
    assert warmup.prepare("boom", "measurement1", "vdc") is None
    monkeypatch.setenv("NUMBA_DISABLE_JIT", "0")
    monkeypatch.setitem(sys.modules, "numba", object())  # already imported: too late to choose
    assert warmup.prepare("boom", "measurement1", "vdc") is None


def test_an_edited_kernel_source_makes_the_marker_stale_and_no_other_file_does(fresh, monkeypatch):
    tmp_path, started = fresh
    kernel, other = tmp_path / "kernel.py", tmp_path / "other.py"
    kernel.write_text("x = 1\n")
    other.write_text("y = 1\n")
    from vdc import jit

    monkeypatch.setattr(jit, "compiled_sources", lambda: (str(kernel),))
    warmup.mark_compiled("boom", "vdc")
    path = warmup.marker_path("boom", "vdc")
    assert warmup.is_current(path)
    other.write_text("y = 2  # an edit outside the kernels\n")
    assert warmup.is_current(path) and warmup.prepare("boom", "measurement1", "vdc") is None
    kernel.write_text("x = 2  # an edit of a kernel's source\n")
    assert not warmup.is_current(path)
    assert warmup.prepare("boom", "measurement1", "vdc") is not None and len(started) == 1
    path.write_text("not json")
    assert not warmup.is_current(path)


def test_a_compiled_run_lists_its_kernels_sources():
    from systems.boom.controllers.vdc import wiring
    from vdc import jit, kernel

    if not jit.available():
        pytest.skip("numba is not available")
    kernel.kernel_functions(wiring.WIRING, True)
    files = jit.compiled_sources()
    assert jit.__file__ in files and any(f.endswith("boom_kernel.py") for f in files)
    assert any(f.endswith("flexible_link.py") for f in files)


@pytest.mark.slow
def test_first_run_python_then_compiled_same_csv(tmp_path):
    """The CLI on an empty numba cache: Python path + background compile, then compiled; the same bytes."""
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "numba"), FLEXBOOM_CACHE_DIR=str(tmp_path / "cache"))
    env[warmup.ENV] = "python"
    env.pop("NUMBA_DISABLE_JIT", None)
    env.pop("FLEXBOOM_PYTHON_KERNELS", None)
    env["PYTHONPATH"] = str(ROOT)

    def run(out):
        got = subprocess.run([sys.executable, "-m", "scenarios", "run", "measurement1", "--controller", "vdc",
                              "--duration", "0.4", "--no-record", "--no-progress", "--out", str(tmp_path / out)],
                             capture_output=True, text=True, env=env, cwd=tmp_path, timeout=600)
        assert got.returncode == 0, got.stderr
        return got.stderr, json.loads((tmp_path / out / "metrics.json").read_text())

    err, first = run("first")
    assert "first run of this code on this machine" in err
    assert first["controller_step"].startswith("python (first run")
    (log,) = (tmp_path / "cache" / "first_run").glob("*.log")  # the background run's stderr, beside its marker
    marker, pid_file = log.with_suffix(""), log.with_suffix(".pid")
    deadline = time.monotonic() + 540
    while not marker.exists():  # the background compile's event: its marker (or its end without one)
        try:
            os.kill(int(pid_file.read_text()), 0)
        except (ProcessLookupError, FileNotFoundError, ValueError):
            break  # it ended (it writes its marker before removing its pid file)
        assert time.monotonic() < deadline, "the background compile did not finish in 540 s"
        time.sleep(0.5)
    assert marker.exists(), "the background compile ended without leaving its marker"
    err, second = run("second")
    assert "first run" not in err
    assert second["controller_step"] == "compiled"
    assert (tmp_path / "first" / "timeseries.csv").read_bytes() == (tmp_path / "second" / "timeseries.csv").read_bytes()
