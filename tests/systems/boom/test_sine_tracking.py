"""The boom's VDC on the governed sines (issue 26): the steady-state tip target and the adaptive feed-forward.

Fast: the reference generator alone (the steady-state tip target against the integrated mode model once
its free oscillation has died out: a second method; the feed-forward against a synthetic loop with a
known gain and lag).  Slow: measurements 2-4 closed loop against the issue's targets (≥ 0.9 of the plant's
open-loop pure-sine limit at 1 and 10 Hz, the requested 2° at 3 Hz; ratio 0.95-1.05; lag; saturation;
no refill, no spill).
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from systems.boom.controllers.vdc.reference import FirstModeModel, ReferenceGenerator, reference_step, sine_adapt
from vdc.trajectory import CubicPath, Sine, Trajectory

H = 0.002
MODE = FirstModeModel(omega_rad_s=2 * math.pi * 1.16, damping_ratio=0.05, tip_compliance_m=0.083,
                      slope_compliance_rad=0.02, boom_length_m=4.5)


def _generator(freq_hz: float, **kw) -> ReferenceGenerator:
    sine = Sine(math.radians(1.0), freq_hz, 1.0, ramp_periods=1.0)
    return ReferenceGenerator(Trajectory(CubicPath(0.5, 0.5, 0.0, 1.0), sine), MODE, sample_time_s=H, invert_path=False, **kw)


def test_steady_tip_target_is_the_integrated_mode_without_its_transient():
    """After 60 s (ζω = 0.36 1/s: the free oscillation down to 4e-10) the integrated mode model is its
    steady state; the analytic one must agree with it there (Tustin's frequency warping at 1 Hz, 2 ms:
    ~1e-5 relative), and differ from it early on, where the integrated one still rings."""
    steady, integ = _generator(1.0, sine_feedforward_rate=0.0), _generator(1.0, sine_response="integrated",
                                                                            sine_feedforward_rate=0.0)
    n = int(61.0 / H)
    ys, yi = np.empty(n), np.empty(n)
    for i in range(n):
        ys[i] = steady.step(i * H).y_dyn
        yi[i] = integ.step(i * H).y_dyn
    late = slice(int(60.0 / H), n)
    scale = np.max(np.abs(ys[late]))
    assert scale > 0.01  # near resonance: centimetres of tip for 1° of joint
    assert np.max(np.abs(ys[late] - yi[late])) < 1e-3 * scale
    early = slice(int(2.0 / H), int(8.0 / H))
    assert np.max(np.abs(ys[early] - yi[early])) > 0.05 * scale


def _synthetic_loop(freq_hz: float, gain: float, lag_deg: float, t_end_s: float):
    """The boom's angle = ``gain`` × the commanded sine delayed by ``lag_deg``: the fitted ratio and lag at the end."""
    gen = _generator(freq_hz)
    w = 2 * math.pi * freq_hz
    delay = math.radians(lag_deg) / w
    cmd_t, cmd = [], []
    ts = np.arange(0.0, t_end_s, H)
    theta = np.zeros_like(ts)
    for i, t in enumerate(ts):
        th_meas = 0.5 + gain * (np.interp(t - delay, cmd_t, cmd) - 0.5) if cmd_t else 0.5
        theta[i] = th_meas
        sine_adapt(gen.p, gen.s, gen.tp, t, th_meas)
        cmd_t.append(t)
        cmd.append(gen.step(t).theta)
    last = ts >= t_end_s - 2.0
    ref = Sine(math.radians(1.0), freq_hz, 1.0, ramp_periods=1.0)
    want = np.array([ref.evaluate(t)[0] for t in ts[last]])
    theta = theta - 0.5  # the hold's angle
    basis = np.column_stack([np.sin(w * ts[last]), np.cos(w * ts[last])])
    cw, cg = np.linalg.lstsq(basis, want, rcond=None)[0], np.linalg.lstsq(basis, theta[last], rcond=None)[0]
    ratio = math.hypot(*cg) / math.hypot(*cw)
    lag = math.degrees(math.atan2(cw[1], cw[0]) - math.atan2(cg[1], cg[0]))
    return ratio, lag


@pytest.mark.parametrize("gain, lag_deg", [(0.93, 6.6), (1.16, 34.0)])
def test_feedforward_removes_a_known_gain_and_lag(gain, lag_deg):
    """The measured closed loops before the feed-forward (1 Hz: 0.933, 6.6°; 10 Hz: 1.156, 34°) as a
    pure gain and delay: the feed-forward must
    bring the boom to the request within 0.5 % and 0.5°."""
    ratio, lag = _synthetic_loop(10.0, gain, lag_deg, 8.0)
    assert ratio == pytest.approx(1.0, abs=5e-3)
    assert abs(lag) < 0.5
    ratio_off, _ = _synthetic_loop_off(gain, lag_deg)
    assert abs(ratio_off - gain) < 5e-3  # without it the loop keeps its gain: the check can fail


def test_feedforward_correction_is_bounded():
    """A loop of gain 0.3 (it would need |δ| ≈ 2.3): the bound holds the correction at SINE_CORRECTION_MAX."""
    from systems.boom.controllers.vdc.reference import SINE_CORRECTION_MAX

    gen = _generator(10.0)
    w = 2 * math.pi * 10.0
    cmd_t, cmd = [], []
    peak = 0.0
    for t in np.arange(0.0, 6.0, H):
        th = 0.5 + 0.3 * (np.interp(t - math.radians(60.0) / w, cmd_t, cmd) - 0.5) if cmd_t else 0.5
        sine_adapt(gen.p, gen.s, gen.tp, t, th)
        cmd_t.append(t)
        cmd.append(gen.step(t).theta)
        peak = max(peak, math.hypot(gen.s[4], gen.s[5]))
    assert SINE_CORRECTION_MAX - 1e-9 <= peak <= SINE_CORRECTION_MAX + 1e-12


def _synthetic_loop_off(gain, lag_deg):
    gen = _generator(10.0, sine_feedforward_rate=0.0)
    ts = np.arange(0.0, 4.0, H)
    cmd = np.array([gen.step(t).theta for t in ts]) - 0.5
    last = ts >= 2.0
    w = 2 * math.pi * 10.0
    basis = np.column_stack([np.sin(w * ts[last]), np.cos(w * ts[last])])
    c = np.linalg.lstsq(basis, gain * cmd[last], rcond=None)[0]
    return math.hypot(*c) / math.radians(1.0), None


def test_bad_options_are_refused():
    with pytest.raises(ValueError, match="sine_response must be 'steady' or 'integrated', got 'odd'"):
        _generator(1.0, sine_response="odd")
    with pytest.raises(ValueError, match="sine_feedforward_rate must be finite and >= 0, got -1"):
        _generator(1.0, sine_feedforward_rate=-1)


def _run(scenario: str, seed: int = 0):
    from scenarios.runner import RunConfig, run

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return run(RunConfig(scenario, controller="vdc", seed=seed, write=False, record=False, options={})).metrics


@pytest.mark.slow
@pytest.mark.parametrize("seed", range(5))
@pytest.mark.parametrize("scenario, freq_hz, target_deg, max_lag_deg",
                         [("measurement2", 1.0, 0.96, 10.0), ("measurement3", 3.0, 2.0, 10.0),
                          ("measurement4", 10.0, 1.31, 30.0)])
def test_vdc_tracks_at_the_limit(scenario, freq_hz, target_deg, max_lag_deg, seed):
    """The issue's targets (0.9 × the open-loop limits 1.07° and 1.46° it measured; the plant's limits now
    are 1.066° and 1.367°, docs/boom.md); the tracked amplitude is the fitted amplitude of the true angle.
    Seeds 0-4 (the sensor noise): at 1 Hz the margin (0.895) is the largest that draws no refill on any."""
    m = _run(scenario, seed)
    assert m["sine_amplitude_deg"] >= target_deg
    assert 0.95 <= m["sine_amplitude_ratio_gov"] <= 1.05
    assert abs(m["sine_lag_gov_deg"]) <= max_lag_deg
    assert m["sine_saturation_fraction"] <= 0.05
    assert m["cavitation_refill_m3"] == 0.0
    assert m["relief_spill_m3"] == 0.0
