"""The pendulum's scenarios end to end: settling, the CLI, options, determinism, its docs page."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from scenarios.runner import RunConfig, run
from systems.pendulum.metrics import SETTLING_BAND_RAD

REPO = Path(__file__).resolve().parents[3]


def test_step_settles_on_the_reference():
    """Within ±0.5° by 0.3 s after the step (measured 0.15 s), to within one encoder count at the end."""
    r = run(RunConfig("pendulum-step", write=False, record=False))
    m, s = r.metrics, r.series
    assert m["settling_time_s"] < 0.3
    assert abs(m["final_error_deg"]) < 360 / 4096
    assert 0.0 < m["overshoot_pct"] < 5.0  # ζ = 0.8: 1.5 % for the continuous loop
    held = s["t"] >= 0.5 + 0.3
    assert np.max(np.abs(s["theta"][held] - math.radians(30))) < SETTLING_BAND_RAD
    assert np.max(np.abs(s["theta"][s["t"] < 0.5])) < 1e-4  # at rest until the step (tachometer noise via K_d)
    assert m["saturation_fraction"] == 0.0 and m["peak_voltage_v"] < 12.0


def test_fast_gains_saturate_at_the_amplifier_limit():
    from systems.pendulum.controllers import settings

    r = run(RunConfig("pendulum-step", write=False, record=False, settings=settings("pd", "fast")))
    assert r.metrics["peak_voltage_v"] == pytest.approx(12.0) and r.metrics["saturation_fraction"] > 0
    assert np.max(r.series["voltage_pd"]) > 12.0
    assert r.metrics["settling_time_s"] < 0.3


def test_runs_are_deterministic_for_a_seed():
    a, b, c = (run(RunConfig("pendulum-swing", duration_s=0.5, write=False, record=False, seed=k))
               for k in (3, 3, 4))
    assert np.array_equal(a.series["voltage"], b.series["voltage"])
    assert not np.array_equal(a.series["voltage"], c.series["voltage"])


def test_options_are_validated():
    with pytest.raises(ValueError, match="whole number of physics steps"):
        RunConfig("pendulum-step", plant={"timestep_s": 0.0003})
    with pytest.raises(ValueError, match="amplitude_deg"):
        RunConfig("pendulum-step", options={"amplitude_deg": 120.0})
    with pytest.raises(ValueError, match="unknown option"):
        RunConfig("pendulum-swing", options={"freq": 1.0})


def _cli(*args):
    env = dict(os.environ, PYTHONPATH=str(REPO))
    return subprocess.run([sys.executable, "-m", "scenarios", *args], capture_output=True, text=True,
                          env=env, timeout=300)


@pytest.mark.parametrize("scenario", ["pendulum-step", "pendulum-swing"])
def test_cli_runs_the_scenario(tmp_path, scenario):
    out = _cli("run", scenario, "--no-record", "--no-progress", "--out", str(tmp_path / "run"))
    assert out.returncode == 0, out.stderr
    assert "peak motor voltage" in out.stdout
    header = (tmp_path / "run" / "timeseries.csv").read_text().splitlines()[0].split(",")
    assert header[:4] == ["t", "theta", "theta_ref", "theta_dot"]
    metrics = json.loads((tmp_path / "run" / "metrics.json").read_text())
    assert metrics["system"] == "pendulum" and metrics["gains"] == "default"


def test_cli_refuses_an_unknown_gain_set(tmp_path):
    out = _cli("run", "pendulum-step", "--gains", "nope", "--no-record", "--out", str(tmp_path / "run"))
    assert out.returncode != 0 and "unknown gain set 'nope'" in out.stderr


def test_docs_page_signal_table_is_current():
    from scenarios.docs import render

    text = (REPO / "docs" / "pendulum.md").read_text(encoding="utf-8")
    assert "<!-- generated:signals:pendulum -->" in text
    assert render(text)[1] == []
