"""Measurement 1 in closed loop: VDC against the P baseline (issue: VDC controller).

Stated bounds: the VDC's residual tip vibration (peak-to-peak of the
detrended tip height 2-4 s after the path) is at most half the P
controller's; its final boom-angle error is at most 0.1°; the observer's
tip-arc estimate stays within 2 mm RMS and 6 mm max of the truth over the
run (nominal tip load; with a plant heavier than the observer's model the
estimate is biased by the unmodelled sag, which rate sensors cannot see).
Both also with a 20 % heavier tip load and with doubled sensor noise, no
retuning.
"""

import numpy as np
import pytest

from scenarios.runner import RunConfig, run


def _m1(controller, plant=None, options=None):
    return run(RunConfig("measurement1", controller=controller, write=False, record=False, plant=plant,
                         options=options))


@pytest.fixture(scope="module")
def p_nominal():
    return _m1("p")


@pytest.mark.parametrize("plant, options", [({}, {}), ({"tip_mass_kg": 72.0}, {}), ({}, {"sensor_noise_scale": 2.0})],
                         ids=["nominal", "tip+20%", "noise×2"])
def test_vdc_damps_better_than_p_and_settles(plant, options, p_nominal):
    vdc = _m1("vdc", plant, options).metrics
    p = _m1("p", plant, options).metrics if (plant or options) else p_nominal.metrics
    for m in (vdc, p):
        assert m["finite"]
        assert -1e-3 < m["x_min_m"] and m["x_max_m"] < 0.3
        assert min(m["min_p_a_bar"], m["min_p_b_bar"]) > -1.0  # gauge, above the cavitation floor
        assert max(m["peak_p_a_bar"], m["peak_p_b_bar"]) <= 230.0 + 1e-6
    assert vdc["residual_tip_vibration_p2p_mm"] <= 0.5 * p["residual_tip_vibration_p2p_mm"]
    assert abs(vdc["final_boom_angle_error_deg"]) <= 0.1


def test_observer_tip_estimate_error_bound():
    r = _m1("vdc")
    err = r.series["tip_est"] - r.series["tip_true"]
    settled = r.series["t"] >= 1.0
    assert np.sqrt(np.mean(err[settled] ** 2)) < 2e-3
    assert np.max(np.abs(err[settled])) < 6e-3


def test_controller_sees_only_sensors():
    """The VDC's inputs are the Measurements record; the loop never hands it MuJoCo state."""
    import inspect

    from systems.boom.controllers.vdc.controller import VDCController

    params = list(inspect.signature(VDCController.step).parameters)
    assert params == ["self", "t_s", "meas"]
