"""Fault trials of ``python -m scenarios run`` in real processes (issue 27).

* Signals at random moments of a run's life (start-up and its lazy imports, the simulation, the
  writing, the swap, the teardown): the exit is 0, 130 or 143 with at most one line and no traceback;
  the target holds the old whole run or the new whole run, the message says which; nothing is left
  beside it.  A few trials in the default suite, more under ``-m slow``.
* A small file system (a tmpfs, where this process may mount one: root): a full disk while writing
  and recording is one line and exit 3 within a bound, nothing left behind (the recording's flush
  used to hang for good).

The moments are drawn from a seeded generator over the length of an uninterrupted run measured
first, so that they cover every phase on any machine.
"""

from __future__ import annotations

import contextlib
import json
import os
import random
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
RUN = ["-m", "scenarios", "run", "pendulum-step", "--duration", "0.3", "--no-progress"]
RUN_FILES = {"timeseries.csv", "columns.json", "metrics.json", "recording.rrd"}


def _env() -> dict:
    return dict(os.environ, PYTHONPATH=str(REPO))


def _complete_run(out: Path) -> str:
    """The run id of the whole run in ``out`` (every file there, the CSV complete)."""
    names = {p.name for p in out.iterdir()}
    assert names == RUN_FILES, names
    m = json.loads((out / "metrics.json").read_text())
    rows = (out / "timeseries.csv").read_text().splitlines()
    assert len(rows) >= 2 and all(r.count(",") == rows[0].count(",") for r in rows)
    return m["run_id"]


@pytest.fixture(scope="module")
def run_length_s() -> float:
    """Wall time of one uninterrupted run (start-up to exit) on this machine."""
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.monotonic()
        proc = subprocess.run([sys.executable, *RUN, "--out", str(Path(tmp) / "out")], env=_env(), cwd=REPO,
                              capture_output=True, text=True, timeout=300)
        assert proc.returncode == 0, proc.stderr
        return time.monotonic() - t0


def _trial(tmp_path: Path, delay_s: float, signum: int) -> None:
    out = tmp_path / "out"
    proc = subprocess.run([sys.executable, *RUN, "--out", str(out)], env=_env(), cwd=REPO, capture_output=True,
                          text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    old = _complete_run(out)
    proc = subprocess.Popen([sys.executable, *RUN, "--out", str(out)], env=_env(), cwd=REPO,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        time.sleep(delay_s)  # a random moment is this trial's subject (the deterministic tests use events)
        with contextlib.suppress(ProcessLookupError):
            proc.send_signal(signum)
        _, err = proc.communicate(timeout=120)
    finally:
        proc.kill()
    code = proc.returncode
    assert code in (0, 128 + signum), (code, err)
    assert "Traceback" not in err and "Error" not in err.replace("error:", ""), err
    now = _complete_run(out)
    lines = [ln for ln in err.splitlines() if not ln.startswith("warning: ")]
    if code == 0:
        assert now != old and lines[-1] == f"wrote {out}/"
        return _no_leftovers(tmp_path)
    # one line for the interrupt, after the run's own "wrote" line where it had finished
    *before, line = lines
    assert before in ([], [f"wrote {out}/"]), err
    assert line.startswith(f"interrupted ({signal.Signals(signum).name})"), line
    if now == old:  # the message says the old run is there
        assert not before and "holds it" not in line and "complete" not in line, line
    else:  # the new run is there, and the message says so
        assert "holds it" in line or "complete" in line, line
    _no_leftovers(tmp_path)


def _no_leftovers(tmp_path: Path) -> None:
    assert {p.name for p in tmp_path.iterdir()} == {"out"}, list(tmp_path.iterdir())


def _moments(n: int, seed: int, length_s: float) -> list[tuple[float, int]]:
    rng = random.Random(seed)
    return [(rng.uniform(0.0, 1.05 * length_s), rng.choice([signal.SIGINT, signal.SIGTERM])) for _ in range(n)]


@pytest.mark.parametrize("k", range(3))
def test_a_signal_at_a_random_moment(k, tmp_path, run_length_s):
    delay, signum = _moments(3, 27, run_length_s)[k]
    _trial(tmp_path, delay, signum)


@pytest.mark.slow
@pytest.mark.parametrize("k", range(24))
def test_a_signal_at_a_random_moment_many(k, tmp_path, run_length_s):
    delay, signum = _moments(24, 2027, run_length_s)[k]
    _trial(tmp_path, delay, signum)


# ---- a small file system ----------------------------------------------------------------------------------


@pytest.fixture
def small_fs(tmp_path):
    """A 256 kB tmpfs (root only; skipped with the reason elsewhere)."""
    if os.geteuid() != 0:
        pytest.skip("mounting a small tmpfs needs root")
    mount = tmp_path / "small"
    mount.mkdir()
    proc = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=256k", "tmpfs", str(mount)], capture_output=True,
                          text=True)
    if proc.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {' '.join(proc.stderr.split())}")
    try:
        yield mount
    finally:
        subprocess.run(["umount", "-l", str(mount)], capture_output=True)


def test_a_full_disk_is_one_line_and_no_hang(small_fs):
    out = small_fs / "out"
    t0 = time.monotonic()
    proc = subprocess.run([sys.executable, "-m", "scenarios", "run", "pendulum-swing", "--duration", "2",
                           "--no-progress", "--out", str(out)], env=_env(), cwd=REPO, capture_output=True,
                          text=True, timeout=120)
    assert time.monotonic() - t0 < 100
    assert proc.returncode == 3, proc.stderr
    line = proc.stderr.strip()
    assert "\n" not in line and ("No space left" in line or "disk full" in line), line
    assert list(small_fs.iterdir()) == []  # no temporary directory, no lock, no half file


@pytest.mark.slow
def test_a_full_disk_while_recording_the_boom(tmp_path):
    """The issue's case: measurement 1 into a 2 MB tmpfs (3 of 7 tries hung in Rerun's flush)."""
    if os.geteuid() != 0:
        pytest.skip("mounting a small tmpfs needs root")
    mount = tmp_path / "small"
    mount.mkdir()
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=2m", "tmpfs", str(mount)]).returncode != 0:
        pytest.skip("cannot mount a tmpfs here")
    try:
        for _ in range(3):
            proc = subprocess.run([sys.executable, "-m", "scenarios", "run", "measurement1", "--duration", "3",
                                   "--no-progress", "--out", str(mount / "out")], env=_env(), cwd=REPO,
                                  capture_output=True, text=True, timeout=150)
            assert proc.returncode == 3 and "\n" not in proc.stderr.strip(), proc.stderr
            assert list(mount.iterdir()) == []
    finally:
        subprocess.run(["umount", "-l", str(mount)], capture_output=True)
