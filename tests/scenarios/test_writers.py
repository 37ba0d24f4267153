"""One writer discipline for every command that writes (issue 27).

Beside the target and renamed into place; a link or a special file is never followed or replaced;
``/``, the home directory and a directory that is not the command's own are refused; every output
directory is locked without following a link; nothing is left behind on a failure; leftovers are
removed only when they are provably a run's.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from scenarios.cli import EXIT_OUTPUT, main
from scenarios.output import (
    OutputBusy,
    OutputError,
    OutputLock,
    RunDirectory,
    check_output_directory,
    file_beside,
    write_file,
)
from short_runs import one_line


def _cli(args, capsys) -> tuple[int, str]:
    try:
        code = main(list(args))
    except SystemExit as exc:
        code = exc.code
    return code, capsys.readouterr().err


def test_a_file_is_written_beside_and_renamed(tmp_path):
    target = tmp_path / "f.txt"
    target.write_text("old")
    with pytest.raises(RuntimeError, match="boom"):
        with file_beside(target) as tmp:
            tmp.write_text("half")
            raise RuntimeError("boom")
    assert target.read_text() == "old" and sorted(p.name for p in tmp_path.iterdir()) == ["f.txt"]
    write_file(target, "new")
    assert target.read_text() == "new" and sorted(p.name for p in tmp_path.iterdir()) == ["f.txt"]


@pytest.mark.parametrize("kind", ["link", "dangling", "fifo", "directory"])
def test_a_link_or_a_special_file_is_refused_untouched(tmp_path, kind):
    victim = tmp_path / "victim"
    victim.write_text("keep")
    target = tmp_path / "target"
    if kind == "link":
        target.symlink_to(victim)
    elif kind == "dangling":
        target.symlink_to(tmp_path / "nowhere")
    elif kind == "fifo":
        os.mkfifo(target)
    else:
        target.mkdir()
    with pytest.raises(OutputError) as err:
        write_file(target, "x")
    assert "\n" not in str(err.value) and str(target) in str(err.value)
    assert victim.read_text() == "keep" and not (tmp_path / "nowhere").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["target", "victim"]


def test_a_device_is_never_replaced():
    for device in ("/dev/null", "/dev/full"):
        if os.path.exists(device):
            with pytest.raises(OutputError, match="not a regular file"):
                write_file(device, "x")
            assert Path(device).is_char_device()


def test_a_lock_that_is_a_symlink_is_not_followed(tmp_path, capsys):
    victim = tmp_path / "victim.txt"
    victim.write_text("keep")
    (tmp_path / "out.lock").symlink_to(victim)
    code, err = _cli(["run", "pendulum-step", "--duration", "0.01", "--out", str(tmp_path / "out"), "--no-record",
                      "--no-progress"], capsys)
    assert code == EXIT_OUTPUT and "is a symbolic link" in one_line(err)
    assert victim.read_text() == "keep" and (tmp_path / "out.lock").is_symlink()
    assert not (tmp_path / "out").exists()
    with pytest.raises(OutputError, match="symbolic link"):
        with OutputLock(tmp_path / "out"):
            pass


def test_a_run_directory_that_is_a_link_is_refused(tmp_path, capsys):
    real = tmp_path / "real"
    real.mkdir()
    (tmp_path / "out").symlink_to(real)
    code, err = _cli(["run", "pendulum-step", "--duration", "0.01", "--out", str(tmp_path / "out"), "--no-record",
                      "--no-progress"], capsys)
    assert code == EXIT_OUTPUT and "symbolic link" in one_line(err)
    assert list(real.iterdir()) == []


@pytest.mark.parametrize("where", ["/", "~"])
def test_the_root_and_the_home_directory_are_refused(where):
    path = os.path.expanduser(where)
    with pytest.raises(OutputError, match="root|home"):
        RunDirectory(path, "a" * 32).check()
    with pytest.raises(OutputError, match="root|home"):
        check_output_directory(path, ".flexboom-sweep", "sweep")


def test_a_sweep_refuses_a_directory_that_is_not_its_own(tmp_path):
    run_dir = tmp_path / "run"
    run_dir.mkdir()
    (run_dir / "metrics.json").write_text("{}")
    with pytest.raises(OutputError, match="not a sweep's output"):
        check_output_directory(run_dir, ".flexboom-sweep", "sweep")
    own = tmp_path / "sweep"
    own.mkdir()
    (own / ".flexboom-sweep").write_text("")
    (own / "results.csv").write_text("")
    assert check_output_directory(own, ".flexboom-sweep", "sweep") == own


def test_two_holders_of_one_output_lock(tmp_path):
    with OutputLock(tmp_path / "out", "sweep"):
        assert (tmp_path / "out.lock").read_text().strip() == str(os.getpid())
    assert not (tmp_path / "out.lock").exists()


def test_a_second_process_is_refused_the_lock(tmp_path):
    import subprocess
    import sys

    code = ("import sys; from scenarios.output import OutputLock, OutputBusy\n"
            f"try:\n    OutputLock({str(tmp_path / 'out')!r}).__enter__()\nexcept OutputBusy:\n    sys.exit(5)\n")
    with OutputLock(tmp_path / "out", "sweep"):
        proc = subprocess.run([sys.executable, "-c", code], cwd=Path(__file__).resolve().parents[2], timeout=60)
    assert proc.returncode == 5
    assert OutputBusy.__mro__[1] is OutputError


def test_leftovers_are_removed_only_when_provably_a_runs(tmp_path):
    """``.out.old-*`` / ``.out.new-*`` holding anything but a run's files are left alone."""
    out = tmp_path / "out"
    foreign = tmp_path / ".out.old-deadbeef0000"
    foreign.mkdir()
    (foreign / "thesis.tex").write_text("years of work")
    own = tmp_path / ".out.new-0123456789ab"
    own.mkdir()
    (own / "timeseries.csv").write_text("t\n")
    linked = tmp_path / ".out.new-cafe00000000"
    linked.symlink_to(foreign)
    with RunDirectory(out, "f" * 32):
        pass
    assert (foreign / "thesis.tex").read_text() == "years of work"
    assert not own.exists() and linked.is_symlink()


def test_sweep_resume_keeps_only_this_sweeps_rows(tmp_path):
    from scenarios.sweep import _read_jsonl

    path = tmp_path / "results.jsonl"
    path.write_text("\n".join([json.dumps({"variant": 0, "worst_goal_ratio": None}), "[1, 2]", '"text"',
                               json.dumps({"variant": "3"}), json.dumps({"variant": True}), "{cut"]) + "\n")
    rows = _read_jsonl(path)
    assert [r["variant"] for r in rows] == [0] and rows[0]["worst_goal_ratio"] == float("inf")


def test_a_signal_while_the_run_directory_opens_leaves_nothing(tmp_path, monkeypatch):
    """SIGTERM inside the lock-and-mkdir section is raised as it ends: the lock and the fresh directory are
    undone there (``__exit__`` is not called for a failed ``__enter__``)."""
    import signal

    import scenarios.output as output
    from scenarios._interrupt import Interrupted, Signals

    real = output.RunDirectory._clean_leftovers

    def signalled(self):
        os.kill(os.getpid(), signal.SIGTERM)
        real(self)

    monkeypatch.setattr(output.RunDirectory, "_clean_leftovers", signalled)
    with Signals(), pytest.raises(Interrupted) as err:
        with RunDirectory(tmp_path / "out", "a" * 32):
            raise AssertionError("the block ran although the signal came first")
    assert err.value.signum == signal.SIGTERM and list(tmp_path.iterdir()) == []
