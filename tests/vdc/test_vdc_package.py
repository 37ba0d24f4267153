"""Package-level checks: no mujoco, benchmark script runs."""

from __future__ import annotations

import pathlib
import subprocess
import sys

import vdc


def test_vdc_does_not_import_mujoco():
    code = "import sys, vdc, systems.boom.controllers.vdc.bench_foundations; assert 'mujoco' not in sys.modules, 'mujoco imported'"
    subprocess.run([sys.executable, "-c", code], check=True)
    root = pathlib.Path(vdc.__file__).parent
    for path in root.glob("*.py"):
        text = path.read_text()
        assert "import mujoco" not in text and "from mujoco" not in text, path


def test_bench_reports_the_time_it_measured():
    import time

    from systems.boom.controllers.vdc import bench_foundations

    t0 = time.perf_counter()
    out = bench_foundations.run(repeat=3, number=2000)
    elapsed = time.perf_counter() - t0
    us = out["us_per_call"]
    assert set(us) == set(bench_foundations._cases())
    assert all(v > 0.0 for v in us.values())
    # Best of 3 × 2000 calls per case, in µs: all cases together are part of the call (measured 94 %).
    timed = sum(us.values()) * 1e-6 * out["number"] * out["repeat"]
    assert 0.1 * elapsed < timed <= elapsed
