"""A run directory is always one whole run (issue 14).

The target is replaced as a whole, only once every file is complete; an
interrupted run (SIGINT, SIGTERM) leaves the previous results and, with
``--keep-partial``, what it simulated beside them; a second run into a
target another run holds is refused before it simulates; a full disk is
one line.  Short horizons keep this fast (the subprocess checks interrupt
long runs after about a second).
"""

from __future__ import annotations

import errno
import json
import os
import select
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import scenarios.output as output
import scenarios.runner as runner
from scenarios.cli import EXIT_BUSY, EXIT_OUTPUT, EXIT_SIGINT, EXIT_SIGTERM, main
from scenarios.output import OutputBusy, OutputError, RunDirectory
from scenarios.runner import RunConfig, RunInterrupted, run
from short_runs import one_line

REPO = Path(__file__).resolve().parents[2]


def _previous(out: Path, *, record: bool = False) -> str:
    """A complete earlier run in ``out``; its run id."""
    run(RunConfig("valve-step", duration_s=0.1, out_dir=out, record=record))
    return json.loads((out / "metrics.json").read_text())["run_id"]


def _snapshot(out: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(out.iterdir())}


def _no_leftovers(parent: Path, keep: set[str]) -> None:
    assert {p.name for p in parent.iterdir()} == keep


def _cli(args, capsys) -> tuple[int, str, str]:
    try:
        code = main(list(args))
    except SystemExit as exc:
        code = exc.code
    captured = capsys.readouterr()
    return code, captured.out, captured.err


#: The child of :func:`_spawn`: ``python -m scenarios`` whose run says ``simulating`` on stdout once 0.1 s
#: is simulated (> 10 control samples), from the loop's progress reports (passed on to any bar).  It wraps
#: the runner's ``run``, not ``Simulation.run``, whose frame the runner reads for what was simulated.
_REPORTING_CHILD = """
import runpy, sys
import scenarios.runner as runner
_run = runner.run
def run(config, *args, progress=None, **kwargs):
    told = []
    def report(fraction):
        if progress is not None:
            progress(fraction)
        if not told and fraction * config.duration_s >= 0.1:
            told.append(True)
            print("simulating", flush=True)
    return _run(config, *args, progress=report, **kwargs)
runner.run = run
runpy.run_module("scenarios", run_name="__main__", alter_sys=True)
"""


def _spawn(*args: str) -> subprocess.Popen:
    env = dict(os.environ, PYTHONPATH=str(REPO))
    return subprocess.Popen([sys.executable, "-c", _REPORTING_CHILD, "run", *args, "--no-progress"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)


def _wait_simulating(proc: subprocess.Popen, out: Path) -> None:
    """Until ``proc`` has simulated 0.1 s (its ``simulating`` line) in its temporary directory beside
    ``out``: an event, not a guess of how long the start takes on a loaded machine."""
    ready, _, _ = select.select([proc.stdout], [], [], 120.0)
    assert ready, "the run never started simulating"
    line = proc.stdout.readline()
    assert line == "simulating\n", (line, proc.communicate())
    assert any(p.name.startswith(f".{out.name}.new-") for p in out.parent.iterdir())
    assert proc.poll() is None, "the run ended before the signal"


# ---- whole-directory replacement ----------------------------------------------


def test_a_run_replaces_the_directory_as_a_whole(tmp_path):
    out = tmp_path / "out"
    first = _previous(out, record=True)
    assert (out / "recording.rrd").is_file()
    result = run(RunConfig("valve-step", duration_s=0.1, seed=7, out_dir=out, record=False))
    m = json.loads((out / "metrics.json").read_text())
    assert m["run_id"] == result.run_id != first and m["seed"] == 7 and m["partial"] is False
    assert sorted(p.name for p in out.iterdir()) == ["columns.json", "metrics.json", "timeseries.csv"]
    _no_leftovers(tmp_path, {"out"})  # no temporary directory, no lock file


def test_the_recording_carries_the_run_id(tmp_path):
    from rerun.chunk import RrdReader

    result = run(RunConfig("valve-step", duration_s=0.1, out_dir=tmp_path / "out", record=True))
    (entry,) = RrdReader(tmp_path / "out" / "recording.rrd").recordings()
    assert entry.recording_id == result.run_id == result.metrics["run_id"]


def test_no_record_into_an_old_directory_leaves_no_recording(tmp_path, capsys):
    out = tmp_path / "out"
    _previous(out, record=True)
    code, _, err = _cli(["run", "valve-step", "--duration", "0.1", "--out", str(out), "--no-record",
                         "--no-progress"], capsys)
    assert code == 0 and not (out / "recording.rrd").exists(), err


def test_the_two_rename_swap_where_exchange_is_unavailable(tmp_path, monkeypatch):
    monkeypatch.setattr(output, "_exchange", lambda a, b: False)
    out = tmp_path / "out"
    _previous(out, record=True)
    second = run(RunConfig("valve-step", duration_s=0.1, out_dir=out, record=False))
    assert json.loads((out / "metrics.json").read_text())["run_id"] == second.run_id
    assert not (out / "recording.rrd").exists()
    _no_leftovers(tmp_path, {"out"})


def test_a_crash_inside_the_swap_window_is_repaired_by_the_next_run(tmp_path):
    """Killed between the two renames: no target, the old run aside, the new one beside it."""
    out = tmp_path / "out"
    first = _previous(out)
    old = _snapshot(out)
    os.rename(out, tmp_path / ".out.old-0123456789ab")
    (tmp_path / ".out.new-ba9876543210").mkdir()
    (tmp_path / "out.lock").write_text("99999\n")  # a lock file nobody holds
    with RunDirectory(out, "f" * 32):  # what the next run does first
        assert _snapshot(out) == old
    assert json.loads((out / "metrics.json").read_text())["run_id"] == first
    _no_leftovers(tmp_path, {"out"})


def test_a_directory_with_other_files_is_refused_untouched(tmp_path, capsys):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "notes.txt").write_text("keep me")
    code, _, err = _cli(["run", "valve-step", "--duration", "0.1", "--out", str(out), "--no-progress"], capsys)
    assert code == EXIT_OUTPUT and "notes.txt" in one_line(err)
    assert (out / "notes.txt").read_text() == "keep me" and len(list(out.iterdir())) == 1


# ---- the lock -----------------------------------------------------------------


def test_a_second_run_into_a_held_target_is_refused_before_simulating(tmp_path, capsys, monkeypatch):
    out = tmp_path / "out"
    previous = _previous(out)

    def never(*args, **kwargs):
        raise AssertionError("simulated although the target is held")

    with RunDirectory(out, "a" * 32):  # another run holds the lock
        with pytest.raises(OutputBusy):
            RunDirectory(out, "b" * 32).__enter__()
        monkeypatch.setattr(runner.Simulation, "run", never)
        code, _, err = _cli(["run", "valve-step", "--duration", "0.1", "--out", str(out), "--no-progress"], capsys)
    assert code == EXIT_BUSY
    assert "in use by another run" in one_line(err) and f"pid {os.getpid()}" in err
    assert json.loads((out / "metrics.json").read_text())["run_id"] == previous


def test_sigterm_and_a_concurrent_run(tmp_path, capsys):
    """A real second process: refused (exit 5, one line) while the first runs; SIGTERM then ends the first
    with 143 and one line, the previous results intact."""
    out = tmp_path / "out"
    previous = _previous(out)
    before = _snapshot(out)
    proc = _spawn("measurement1", "--duration", "60", "--out", str(out))
    try:
        _wait_simulating(proc, out)
        code, _, err = _cli(["run", "valve-step", "--duration", "0.1", "--out", str(out), "--no-progress"], capsys)
        assert code == EXIT_BUSY and "in use by another run" in one_line(err)
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=60)
    finally:
        proc.kill()
    assert proc.returncode == EXIT_SIGTERM
    assert one_line(err).startswith("interrupted (SIGTERM) after ") and "left as it was" in err
    assert _snapshot(out) == before and json.loads((out / "metrics.json").read_text())["run_id"] == previous
    _no_leftovers(tmp_path, {"out"})


# ---- interrupts -----------------------------------------------------------------


def test_sigint_leaves_the_previous_results(tmp_path):
    out = tmp_path / "out"
    _previous(out)
    before = _snapshot(out)
    proc = _spawn("measurement1", "--duration", "60", "--out", str(out))
    try:
        _wait_simulating(proc, out)
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=60)
    finally:
        proc.kill()
    assert proc.returncode == EXIT_SIGINT
    line = one_line(err)
    assert line.startswith("interrupted (SIGINT) after ") and "left as it was" in line and "Traceback" not in err
    assert _snapshot(out) == before
    _no_leftovers(tmp_path, {"out"})


def test_keep_partial_keeps_what_was_simulated(tmp_path):
    out = tmp_path / "out"
    _previous(out)
    before = _snapshot(out)
    proc = _spawn("measurement1", "--duration", "60", "--out", str(out), "--keep-partial")
    try:
        _wait_simulating(proc, out)
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=60)
    finally:
        proc.kill()
    assert proc.returncode == EXIT_SIGINT
    (partial,) = [p for p in tmp_path.iterdir() if p.name.startswith("out.partial-")]
    assert str(partial.name) in one_line(err)
    assert _snapshot(out) == before
    m = json.loads((partial / "metrics.json").read_text())
    assert m["partial"] is True and m["interrupted_by"] == "SIGINT" and m["samples"] > 10
    assert partial.name == f"out.partial-{m['run_id'][:12]}"
    rows = (partial / "timeseries.csv").read_text().splitlines()
    assert len(rows) == m["samples"] + 1 and (partial / "columns.json").is_file()
    t = np.genfromtxt(partial / "timeseries.csv", delimiter=",", names=True)["t"]
    assert t[-1] == pytest.approx(m["simulated_s"]) and np.all(np.diff(t) > 0)
    assert not (partial / "recording.rrd").exists()
    _no_leftovers(tmp_path, {"out", partial.name})


def _interrupt_at(fraction: float):
    def progress(f: float) -> None:
        if f >= fraction:
            raise KeyboardInterrupt

    return progress


def test_an_interrupted_api_run_raises_run_interrupted(tmp_path):
    out = tmp_path / "out"
    _previous(out)
    before = _snapshot(out)
    config = RunConfig("valve-step", duration_s=1.0, out_dir=out, record=True)
    with pytest.raises(RunInterrupted) as info:
        run(config, progress=_interrupt_at(0.5))
    assert isinstance(info.value, KeyboardInterrupt) and info.value.signum == signal.SIGINT
    assert 0.4 < info.value.simulated_s < 0.6 and info.value.partial_dir is None
    assert _snapshot(out) == before
    _no_leftovers(tmp_path, {"out"})
    with pytest.raises(RunInterrupted) as info:
        run(runner.replace(config, keep_partial=True), progress=_interrupt_at(0.5))
    partial = info.value.partial_dir
    m = json.loads((partial / "metrics.json").read_text())
    assert m["partial"] is True and m["samples"] == len((partial / "timeseries.csv").read_text().splitlines()) - 1
    assert "extend_speed_m_s" in m  # the scenario's metrics, of the part simulated
    assert _snapshot(out) == before


def test_an_interrupt_into_a_new_directory_leaves_nothing(tmp_path):
    out = tmp_path / "a" / "b" / "out"
    with pytest.raises(RunInterrupted):
        run(RunConfig("valve-step", duration_s=1.0, out_dir=out, record=False), progress=_interrupt_at(0.2))
    assert list(tmp_path.iterdir()) == []  # the parents it made are gone too


# ---- a full disk ------------------------------------------------------------------


def _enospc_on(name: str, real):
    def write(path, *args, **kwargs):
        if Path(path).name == name:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(path))
        return real(path, *args, **kwargs)

    return write


def test_disk_full_mid_write_is_one_line_and_keeps_the_old_run(tmp_path, capsys, monkeypatch):
    out = tmp_path / "out"
    _previous(out, record=True)
    before = _snapshot(out)
    # timeseries.csv and columns.json are written, metrics.json hits the full disk
    monkeypatch.setattr(runner, "write_json", _enospc_on("metrics.json", runner.write_json))
    code, _, err = _cli(["run", "valve-step", "--duration", "0.1", "--out", str(out), "--no-progress"], capsys)
    assert code == EXIT_OUTPUT
    assert one_line(err) == f"error: cannot write {out / 'metrics.json'}: No space left on device"
    assert _snapshot(out) == before
    _no_leftovers(tmp_path, {"out"})


def test_a_failing_rerun_writer_isone_line(tmp_path, capsys, monkeypatch):
    out = tmp_path / "out"
    _previous(out)
    before = _snapshot(out)

    def broken(*args, **kwargs):
        raise RuntimeError("File-writer thread shut down prematurely")

    monkeypatch.setattr(runner, "write_run_recording", broken)
    code, _, err = _cli(["run", "valve-step", "--duration", "0.1", "--out", str(out), "--no-progress"], capsys)
    assert code == EXIT_OUTPUT
    assert one_line(err).startswith(f"error: cannot write {out / 'recording.rrd'}: the Rerun file writer failed "
                                     f"(File-writer thread shut down prematurely)")
    assert _snapshot(out) == before
    _no_leftovers(tmp_path, {"out"})


def test_no_recording_is_started_on_a_full_disk(tmp_path, monkeypatch):
    """Rerun's file sink can hang when the disk is already full: the runner does not start it."""
    real = runner.shutil.disk_usage
    monkeypatch.setattr(runner.shutil, "disk_usage", lambda p: real(p)._replace(free=4096))
    with pytest.raises(OutputError, match="recording.rrd: No space left on device"):
        run(RunConfig("valve-step", duration_s=0.1, out_dir=tmp_path / "out", record=True))
    assert list(tmp_path.iterdir()) == []


def test_an_unwritable_parent_isone_line(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(output.os, "access", lambda path, mode: False)  # as for a user without write access
    code, _, err = _cli(["run", "valve-step", "--duration", "0.1", "--out", str(tmp_path / "a" / "out"),
                         "--no-progress"], capsys)
    assert code == EXIT_OUTPUT
    assert one_line(err) == f"error: cannot create output directory {str(tmp_path / 'a' / 'out')!r}: {tmp_path}: Permission denied"
    assert list(tmp_path.iterdir()) == []


@pytest.mark.skipif(os.name != "posix" or os.geteuid() == 0, reason="root may write anywhere")
def test_permission_denied_isone_line(tmp_path, capsys):
    locked = tmp_path / "locked"
    locked.mkdir(mode=0o500)
    try:
        code, _, err = _cli(["run", "valve-step", "--duration", "0.1", "--out", str(locked / "out"),
                             "--no-progress"], capsys)
    finally:
        locked.chmod(0o700)
    assert code == EXIT_OUTPUT and "Permission denied" in one_line(err)
