"""The VDC's static model against the MuJoCo plant: holding force at several strokes.

The controller itself never imports mujoco; this test only uses the plant
(``systems.boom.model.static_state``, virtual work on the full plant) as the
reference for the controller's required cylinder force f_cr when it holds
the boom at rest on its target.
"""

from __future__ import annotations

import math

import pytest

pytest.importorskip("mujoco")

from hydraulics.params import HydraulicsParams  # noqa: E402
from systems.boom.model import build_plant, static_state  # noqa: E402
from systems.boom.params import ClosedChainBodies  # noqa: E402
from systems.boom.controllers.vdc.controller import VDCController  # noqa: E402
from systems.boom.controllers.vdc.gains import VDCGains  # noqa: E402
from systems.boom.measurements import Measurements  # noqa: E402
from vdc.trajectory import CubicPath, Trajectory  # noqa: E402


class _StaticObserver:
    def __init__(self, table, theta):
        self.est = (*table.lookup(theta)[:2], 0.0, 0.0)

    def reset(self, meas):
        return self.est

    def update(self, meas):
        return self.est


@pytest.fixture(scope="module")
def plant():
    return build_plant()


@pytest.mark.parametrize("x_m", [0.02, 0.15, 0.28])
@pytest.mark.parametrize("n_sections, rel", [(5, 0.03), (100, 0.015)])
def test_static_f_cr_matches_plant_holding_force(plant, x_m, n_sections, rel):
    cfg = plant.config
    geo = cfg.geometry
    th = geo.theta_at_stroke(x_m)
    _, f_plant = static_state(plant, x_m)
    c = VDCController(cfg.boom, geo, ClosedChainBodies(), HydraulicsParams(), VDCGains(n_sections=n_sections),
                      Trajectory(CubicPath(th, th, 0.0, 1.0)), None)
    c.observer = _StaticObserver(c.flex.table, th)
    meas = Measurements(0.0, th, (0.0, 0.0, 0.0), ((0.0, 9.81),) * 3, 60e5, 20e5, 200e5)
    c.reset(meas)
    for k in range(40):
        c.step(k * 0.002, meas)
    assert math.isfinite(c.record["f_cr"])
    assert c.record["f_cr"] == pytest.approx(f_plant, rel=rel)
