"""The cluster user's path: a ``dask scheduler`` and a ``dask worker`` started as their own processes on
127.0.0.1, and a small sweep run through ``python -m scenarios sweep --scheduler``."""

from __future__ import annotations

import csv
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytest.importorskip("distributed")

ROOT = Path(__file__).resolve().parents[2]


def _dask() -> list[str]:
    exe = Path(sys.executable).with_name("dask")
    if exe.exists():
        return [str(exe)]
    found = shutil.which("dask")
    if found is None:
        pytest.skip("the dask command is not installed")
    return [found]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _stop(proc: subprocess.Popen) -> None:
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def test_sweep_through_a_separate_scheduler_and_worker(tmp_path):
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    logs = [open(tmp_path / "scheduler.log", "w"), open(tmp_path / "worker.log", "w")]
    scheduler = subprocess.Popen(_dask() + ["scheduler", "--host", "127.0.0.1", "--port", str(port),
                                            "--no-dashboard"], cwd=ROOT, env=env, stdout=logs[0],
                                 stderr=subprocess.STDOUT)
    worker = None
    try:
        worker = subprocess.Popen(_dask() + ["worker", address, "--nworkers", "1", "--nthreads", "1",
                                             "--no-dashboard", "--host", "127.0.0.1"], cwd=ROOT, env=env,
                                  stdout=logs[1], stderr=subprocess.STDOUT)
        from distributed import Client

        deadline = time.time() + 60
        while True:
            try:
                with Client(address, timeout="5s") as c:
                    if c.scheduler_info()["workers"]:
                        break
            except OSError:
                pass
            if time.time() > deadline:
                pytest.fail("scheduler/worker did not come up: " + (tmp_path / "worker.log").read_text()[-2000:])
            time.sleep(0.5)
        out = tmp_path / "sweep"
        proc = subprocess.run([sys.executable, "-m", "scenarios", "sweep", "smoke", "--out", str(out),
                               "--scheduler", address, "--samples", "1", "--no-progress"],
                              cwd=ROOT, env=env, capture_output=True, text=True, timeout=120)
        assert proc.returncode == 0, proc.stderr
        with open(out / "results.csv", newline="") as fh:
            rows = list(csv.DictReader(fh))
        assert len(rows) == 4 and {r["status"] for r in rows} == {"ok"}
        assert (out / "summary.json").exists()
    finally:
        if worker is not None:
            _stop(worker)
        _stop(scheduler)
        for f in logs:
            f.close()
