"""The VDC on the MuJoCo plant (scenario runner): measurement 1 with the tuned and the thesis sets.

Stability requirements of the tuned set on the nominal and a heavier (72 kg)
plant: in the stroke, pressures in [0, 230] bar, final boom-angle error ≤ 0.1°,
residual tip vibration ≤ 3.5 mm, no valve saturation, at rest at the end.
(The tracking targets are in ``test_vdc_tracking.py``.  The boom angle
*leads* its reference on the path by design — the first-mode feed-forward
bends the beam so that the tip follows —, so the angle error on the path is
no longer a target.)
"""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("mujoco")

from scenarios.runner import RunConfig, run  # noqa: E402
from systems.boom.controllers import VDCSettings  # noqa: E402


def _run(gains, plant=None):
    return run(RunConfig("measurement1", controller="vdc", settings=VDCSettings.named(gains), write=False,
                         record=False, plant=plant))


@pytest.mark.parametrize("plant", [{}, {"tip_mass_kg": 72.0}])
def test_tuned_vdc_meets_the_measurement1_goals(plant):
    r = _run("tuned", plant)
    m = r.metrics
    assert m["finite"] and m["x_min_m"] > -1e-3 and m["x_max_m"] < 0.3
    assert min(m["min_p_a_bar"], m["min_p_b_bar"]) >= 0.0 and max(m["peak_p_a_bar"], m["peak_p_b_bar"]) <= 230.0
    assert abs(m["final_boom_angle_error_deg"]) <= 0.1
    assert m["residual_tip_vibration_p2p_mm"] <= 3.5
    assert m["valve_saturation_fraction"] == 0.0
    t, u = r.series["t"], r.series["u"]
    tail = u[t >= t[-1] - 2.0]
    assert np.std(tail) < 0.1  # at rest at the end, no limit cycle
    assert r.series["ctrl_f_b"].shape == t.shape


def test_thesis_set_still_runs_and_fails_honestly():
    m = _run("thesis").metrics
    assert m["finite"]
    assert m["valve_saturation_fraction"] > 0.5  # Table 6.4 with Table 2's backward differences: see gains.py
