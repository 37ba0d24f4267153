"""Issue 26's adaptation targets at the heavy end: the load reported from one pose when it is far off, and
the 120 kg hold of measurement 2 without its limit cycle (systems.boom.controllers.vdc.observer.load
``early_sigmas``, systems.boom.controllers.vdc.adaptive's k_x schedule).

The whole grid (30-120 kg, measurements 1-2, seeds 0-4) is ``python -m systems.boom.studies.adaptation_grid``;
the slow test here reruns its formerly failing corner (measurement 2 at 120 kg, seeds 0-4).
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from fem.constants import GRAVITY_M_S2
from systems.boom.controllers.vdc.observer.load import LoadEstimatorConfig, StaticShapeTable, TipLoadEstimator
from systems.boom.params import BoomParams, ClosedChainGeometry

BOOM, GEOM = BoomParams(), ClosedChainGeometry()
REST_RAD = math.radians(22.68)
BIAS = np.array([0.09, -0.05, 0.12])  # ~10 mg per axis, the sensors' spec


@pytest.fixture(scope="module")
def table():
    return StaticShapeTable(BOOM, GEOM, (1 / 3, 2 / 3, 1.0), theta_min_rad=math.radians(-5.0),
                            theta_max_rad=math.radians(95.0))


def _rest(table, mass_kg, config=None, seconds=2.0, seed=3):
    """The estimator after ``seconds`` at the rest pose with ``mass_kg`` on the tip (biases :data:`BIAS`)."""
    rng = np.random.default_rng(seed)
    est = TipLoadEstimator(table, 60.0, config=config)
    phi, _ = table.imu_slopes(REST_RAD, mass_kg)
    for _ in range(int(seconds / 0.002)):
        est.update(REST_RAD, 0.0, (0.0, 0.0, 0.0), GRAVITY_M_S2 * np.sin(REST_RAD + phi) + BIAS + rng.normal(0.0, 0.047, 3))
    return est


def test_posterior_sigma_at_one_pose_is_the_bias_prior_over_the_sensitivity(table):
    """σ_m from the fit's normal matrix against the closed form of a linear Gaussian model at one pose.

    One pose, n IMUs: a_k = s_k m + b_k, b_k ~ N(0, σ_b²), bin variance v_k (noise and floor), mass prior σ_p.
    Eliminating each b_k leaves 1/σ_m² = 1/σ_p² + Σ s_k² / (σ_b² + v_k).
    """
    est = _rest(table, 120.0)
    cfg = est.config
    phi, dphi = table.imu_slopes(REST_RAD, est.fit_mass_kg)
    sens = GRAVITY_M_S2 * np.cos(REST_RAD + phi) * dphi
    (cnt, *_), = est._bins.values()
    v = (cfg.accel_noise_std_m_s2 ** 2 / cfg.block_samples) / cnt + np.asarray(cfg.model_floor_m_s2) ** 2
    sigma = 1.0 / math.sqrt(1.0 / cfg.mass_prior_std_kg ** 2 + float(np.sum(sens ** 2 / (cfg.bias_prior_std_m_s2 ** 2 + v))))
    assert est.mass_std_kg == pytest.approx(sigma, rel=0.02)
    assert 2.0 < est.mass_std_kg < 10.0  # a bias-sized error at one pose, not a vacuous bound


def _stay_unsettled(est, table, mass_kg, seconds, theta=math.radians(50.0)):
    """At a new pose, every block rejected (a vibration slope rate above the gate, as in a limit cycle)."""
    phi, _ = table.imu_slopes(theta, mass_kg)
    for _ in range(int(seconds / 0.002)):
        est.update(theta, 0.0, (0.01, 0.01, 0.01), GRAVITY_M_S2 * np.sin(theta + phi) + BIAS)


def test_a_far_load_is_kept_back_at_the_rest_pose(table):
    est = _rest(table, 120.0)
    assert not est.observable and est.mass_kg == 60.0
    assert abs(est.fit_mass_kg - 60.0) > 4.0 * est.mass_std_kg  # the fit itself already sees it


def test_a_far_load_is_reported_when_the_new_pose_never_settles(table):
    est = _rest(table, 120.0)
    _stay_unsettled(est, table, 120.0, 1.5)
    assert not est.observable  # 1.5 s < early_wait_blocks (2 s)
    _stay_unsettled(est, table, 120.0, 1.0)
    assert est.observable and est.early
    assert abs(est.fit_mass_kg - 120.0) <= 3.0 * est.mass_std_kg  # within its own error bar
    _stay_unsettled(est, table, 120.0, 3.0)
    assert abs(est.mass_kg - est.fit_mass_kg) < 0.5  # the smoothed report has followed the fit


def test_a_load_near_the_nominal_waits_for_the_second_pose(table):
    est = _rest(table, 66.0)
    _stay_unsettled(est, table, 66.0, 3.0)
    assert not est.observable and not est.early and est.mass_kg == 60.0


def test_early_report_can_be_switched_off(table):
    est = _rest(table, 120.0, config=LoadEstimatorConfig(early_sigmas=0.0))
    _stay_unsettled(est, table, 120.0, 3.0)
    assert not est.observable and est.mass_kg == 60.0


@pytest.mark.parametrize("bad", [-1.0, math.nan, math.inf])
def test_bad_early_sigmas_is_refused(bad):
    with pytest.raises(ValueError, match="early_sigmas"):
        LoadEstimatorConfig(early_sigmas=bad)


def _run(seed):
    from scenarios.runner import RunConfig, run
    from systems.boom.controllers import default_settings

    settings = default_settings("vdc", adapt=True)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return run(RunConfig("measurement2", controller="vdc", settings=settings, write=False, record=False,
                             plant={"tip_mass_kg": 120.0}, seed=seed))


def _hold_valve_rms(result):
    """Valve RMS (V) over 20-28 s: the hold at 50° between the path and the sine."""
    s = result.series
    w = (s["t"] > 20.0) & (s["t"] < 28.0)
    return float(np.sqrt(np.mean(s["u"][w] ** 2)))


def test_measurement2_120kg_seed1_holds_and_sees_the_load():
    """Formerly: 17 Hz limit cycle in the hold, load never observable, tip estimate 125 mm off."""
    r = _run(1)
    m = r.metrics
    assert m["tip_estimate_rms_error_last5_mm"] <= 5.0
    assert abs(m["tip_mass_estimate_kg"] - 120.0) <= 0.03 * 120.0
    assert _hold_valve_rms(r) < 0.2
    assert m["adaptation_outside_bounds"] == 0


@pytest.mark.slow
def test_without_the_k_x_schedule_the_hold_limit_cycles(monkeypatch):
    """The schedule is what removes the cycle: off, the same run oscillates in the hold."""
    import systems.boom.scenarios as boom_scenarios
    from systems.boom.controllers.vdc.adaptive import AdaptationGains

    monkeypatch.setattr(boom_scenarios, "_adaptation_gains", lambda settings: AdaptationGains(schedule_k_x=False))
    r = _run(1)
    assert _hold_valve_rms(r) > 1.0


@pytest.mark.slow
@pytest.mark.parametrize("seed", range(5))
def test_measurement2_120kg_meets_the_issue_targets(seed):
    m = _run(seed).metrics
    assert m["tip_estimate_rms_error_last5_mm"] <= 5.0
    assert abs(m["tip_mass_estimate_kg"] - 120.0) <= 0.03 * 120.0
