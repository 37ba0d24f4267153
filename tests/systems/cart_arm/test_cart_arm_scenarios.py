"""The cart-arm system end to end: CSV columns, recording, metrics, options (short runs)."""

from __future__ import annotations

import csv
import json
import math

import numpy as np
import pytest

from scenarios.runner import RunConfig, run
from systems.cart_arm.metrics import settling_time


def _header(path):
    with open(path, newline="") as fh:
        return next(csv.reader(fh))


@pytest.mark.parametrize("scenario, articulated", [("cart-arm-maneuver", False), ("cart-arm-articulated-pm", True)])
def test_run_writes_the_issue_columns(tmp_path, scenario, articulated):
    # Articulated on the blend: its shaped default takes ~15 s of CPU to build (the slow
    # test_articulated_maneuvers_settle_within_nine_seconds runs it).
    options = {"reference": "blend", "reference_s": 6.0} if articulated else {}
    r = run(RunConfig(scenario, duration_s=0.2, out_dir=tmp_path, record=True, options=options))
    header = _header(tmp_path / "timeseries.csv")
    for col in ("t", "cart_x", "theta1", "tip_deflection1", "v0", "v1"):
        assert col in header
    assert ("theta2" in header) == articulated and ("v2" in header) == articulated
    assert (tmp_path / "recording.rrd").stat().st_size > 0
    m = json.loads((tmp_path / "metrics.json").read_text())
    assert m["system"] == "cart-arm" and m["controller"] == "fl" and m["segments"] == 16
    # the start state of the paper's maneuver: cart 1.5 m, arm 60°
    assert r.series["cart_x"][0] == pytest.approx(1.5) and r.series["theta1"][0] == pytest.approx(math.radians(60))
    # the reference starts at the start state and heads for the origin: one arm (the default) the
    # 2.5 s blend shaped (ZVD on the 4.28 rad/s zero-dynamics mode, ZV on 26.8 rad/s: 4.085 s
    # in all), articulated the 6 s blend asked for
    ref = r.series["cart_x_ref"]
    assert ref[0] == pytest.approx(1.5) and 1.4 < ref[-1] < 1.5
    info = json.loads((tmp_path / "metrics.json").read_text())
    if articulated:
        assert info["reference"] == "blend" and info["reference_s"] == 6.0 and info["reference_duration_s"] == 6.0
    else:
        assert info["reference"] == "shaped" and info["reference_s"] == 2.5
        assert info["reference_duration_s"] == pytest.approx(2.5 + 2 * np.pi / 4.2800 + np.pi / 26.822, abs=2e-3)
    # the paper's step: the motors push the cart back (v0 < 0) at once
    step = run(RunConfig(scenario, duration_s=0.04, write=False, record=False, options={"reference_s": 0.0}))
    assert np.min(step.series["v0"]) < -1.0 and np.all(step.series["cart_x_ref"] == 0.0)


def test_options_are_checked():
    with pytest.raises(ValueError, match="theta2_0_deg"):
        run(RunConfig("cart-arm-maneuver", duration_s=0.01, write=False, record=False,
                      options={"theta2_0_deg": 10.0}))
    with pytest.raises(ValueError, match="unknown option"):
        RunConfig("cart-arm-maneuver", options={"theta_0": 1.0})
    with pytest.raises(ValueError, match="controller must be one of"):
        RunConfig("cart-arm-maneuver", controller="vdc")
    with pytest.raises(ValueError, match="divide the 0.002 s control period"):
        RunConfig("cart-arm-maneuver", plant={"timestep_s": 0.0015})


def test_settling_time_needs_a_hold():
    t = np.arange(0.0, 5.0, 0.5)
    inside = t >= 2.0
    assert settling_time(t, inside) == 2.0
    assert math.isnan(settling_time(t, t >= 4.5))  # inside only for the last 0.5 s
    assert math.isnan(settling_time(t, t < 3.0))  # leaves the band again
    assert settling_time(t, np.ones_like(t, dtype=bool)) == 0.0
