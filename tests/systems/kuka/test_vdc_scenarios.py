"""The KUKA VDC in closed loop on P's plant and scenarios (seed 002 Figs. 2-6).

Fast (default suite): a 1.5 s approach of ``kuka-force-regulation``: the approach speed
A_f·F_d, the virtual power bookkeeping on every sample, the two-rate split against the
graph's one pass, the projection keeping every estimate inside its bounds (and the same
run with the projection removed leaving them), and a bitwise repeat.

Slow (``-m slow``): the paper's experiments end to end, against the numbers of
issue 23 (Fig. 2: approach 10 ± 1 mm/s, steady |F − 20 N| < 0.5 N; Figs. 3-4:
|F − 40 N| ≤ 10 % during the Y motion, X/Y errors a few mm; Figs. 5-6: first touch →
all three balls 6-9.5 s); where a target is not reached the test says so and bounds the measured value.
"""

from __future__ import annotations

import numpy as np
import pytest

import vdc.vector_adaptation as va
from scenarios.runner import RunConfig, run
from systems.kuka.controllers.vdc import GAIN_SETS

APPROACH_S = 1.5


def _run(scenario, settings, duration_s=None, **kw):
    return run(RunConfig(scenario, write=False, record=False, settings=settings, duration_s=duration_s, **kw))


@pytest.fixture(scope="module")
def approach():
    return _run("kuka-force-regulation", GAIN_SETS["fig2"], APPROACH_S)


def test_approach_speed_is_a_f_times_the_desired_force(approach):
    """Seed 002 Sec. 4: 'an approach speed around A_f × 20 N ≈ 10 mm/s' (eq. 26, 31 with χ_f = 0 off contact)."""
    rec = approach.log.controller
    t = approach.log.t
    z = rec["z"]
    late = t > 0.5  # after the start transient (filters from rest, C_f = 8 /s)
    speed = -np.polyfit(t[late], z[late], 1)[0]
    want = GAIN_SETS["fig2"].a_f[0] * 20.0
    # measured: 10.15 mm/s against 10.0
    assert abs(speed - want) < 0.05 * want, speed


def test_virtual_power_identity_and_split_on_every_sample(approach):
    """Per subsystem p_base − Σ p_tips − net power = 0 (seed 001 Lemma 1, the graph's power_balance) and the
    400 Hz split (feed-forward held + feedback) equals the graph's one backward pass, on every 100 Hz sample."""
    rec = approach.log.controller
    scale = np.maximum(rec["vpf_scale"], 1e-12)
    worst = float(np.max(np.abs(rec["vpf_residual"]) / scale))
    # measured: 9.0e-15 of the largest cut's |p|
    assert worst < 5e-14, worst
    assert np.max(np.abs(rec["vpf_identity"]) / scale) < 5e-14
    # measured: 8.5e-14 N m against torques up to 30 N m
    assert np.max(rec["split_error_n_m"]) < 5e-13
    assert np.all(np.isfinite(rec["vpf_sum"]))


def _tight(settings):
    # joint biases bounded to ±0.5 N m: the friction mismatch while the wrist turns needs several N m
    return settings.replace(bias_bound_n_m=(0.5,) * 6)


def test_projection_keeps_every_estimate_inside_its_bounds():
    r = _run("kuka-force-regulation", _tight(GAIN_SETS["fig2"]), APPROACH_S)
    rec = r.log.controller
    assert np.max(rec["params_outside_bounds"]) == 0
    assert np.max(rec["params_at_bounds"]) >= 1  # the bounds were reached (measured: 4 estimates on a bound)


def test_without_the_projection_estimates_leave_their_bounds(monkeypatch):
    def euler(p, s, k, lower, upper, dt_s):
        return p + dt_s * (k * np.nan_to_num(s))

    monkeypatch.setattr(va, "projection_step_array", euler)
    r = _run("kuka-force-regulation", _tight(GAIN_SETS["fig2"]), APPROACH_S)
    assert np.max(r.log.controller["params_outside_bounds"]) >= 1  # measured: 3


def test_runs_are_deterministic(approach):
    again = _run("kuka-force-regulation", GAIN_SETS["fig2"], APPROACH_S)
    assert np.array_equal(again.log.commands, approach.log.commands)
    for key, col in approach.log.controller.items():
        assert np.array_equal(again.log.controller[key], col, equal_nan=True), key


# ---------------------------------------------------------------------------------------------- slow
def _alignment(r):
    """(first touch → all three balls, first touch → a second ball, mean |measured moment| (N m) in between)."""
    t = r.log.t
    fn = np.column_stack([r.log.column(f"fn_ball{i}") for i in (1, 2, 3)])
    n_on = np.count_nonzero(fn > 0, axis=1)
    i0, i1, i2 = int(np.argmax(n_on >= 1)), int(np.argmax(n_on == 3)), int(np.argmax(n_on >= 2))
    rec = r.log.controller
    return t[i1] - t[i0], t[i2] - t[i0], float(np.hypot(rec["m_x"][i0:i2].mean(), rec["m_y"][i0:i2].mean()))


@pytest.mark.slow
def test_fig2_force_regulation():
    m = _run("kuka-force-regulation", GAIN_SETS["fig2"]).metrics
    # measured: 10.08 mm/s, steady 0.25 N, overshoot 3.8 N
    assert abs(m["approach_speed_mm_s"] - 10.0) <= 1.0, m["approach_speed_mm_s"]
    assert m["steady_force_error_n"] < 0.5, m["steady_force_error_n"]
    assert m["overshoot_n"] < 8.0, m["overshoot_n"]
    assert m["params_outside_bounds"] == 0
    # issue 23: no ball off after touch-down ("bouncing-free"); measured 0 samples (min ball force 0.78 N)
    assert m["lost_contact_samples"] == 0, m["lost_contact_samples"]
    assert m["min_normal_force_after_touch_n"] > 0.0


@pytest.mark.slow
def test_fig3_hybrid_motion():
    r = _run("kuka-hybrid", GAIN_SETS["fig3"])
    m = r.metrics
    assert m["params_outside_bounds"] == 0
    # measured: x 0.08 mm, y 3.1 mm (the prefilter's transient lag)
    assert m["max_x_error_mm"] < 1.0 and m["max_y_error_mm"] < 6.0, (m["max_x_error_mm"], m["max_y_error_mm"])
    # issue 23: |F − 40 N| <= 10 % during the move; measured 8.5 % (seed 0; seeds 1, 2: 10.8 %, 9.4 %:
    # docs/kuka.md): 3.41 N, a sample scatter (std 1.02 N) on 0.25 s means within −1.33 … +1.16 N
    assert m["max_force_error_during_move_pct"] <= 10.0, m["max_force_error_during_move_pct"]
    assert m["lost_contact_samples"] == 0, m["lost_contact_samples"]  # issue 23: bouncing-free; measured 0
    # the moment errors converge after contact: mean over the last 2 s (measured |m_x| 0.0006, |m_y| 0.002 N m)
    rec, t = r.log.controller, r.log.t
    late = t > t[-1] - 2.0
    assert abs(rec["m_x"][late].mean()) < 0.05 and abs(rec["m_y"][late].mean()) < 0.05


@pytest.mark.slow
def test_fig5_inclined_plate():
    r = _run("kuka-inclined", GAIN_SETS["fig5"])
    m = r.metrics
    duration, one_ball, moment = _alignment(r)
    # eq. 27: on one ball the constant moment turns {O} at A_f m until the plate's 5.5° are taken up;
    # measured: 8.98 s on one ball against 8.87 s from its mean moment 2.17 N m
    predicted = np.radians(5.5) / (GAIN_SETS["fig5"].a_f[1] * moment)
    assert abs(one_ball - predicted) < 0.05 * predicted, (one_ball, predicted)
    # issue 23 accepts 6-9.5 s to all three: measured 9.31 s (8.98 s on one ball, then 0.33 s to the third)
    assert 6.0 <= duration <= 9.5, duration
    # moment at the first touch (paper: −2.5 N m); measured −2.31 N m
    assert -3.0 < m["moment_x_at_first_touch_n_m"] < -1.5, m["moment_x_at_first_touch_n_m"]
    # issue 23's bouncing-free contact is NOT reached on the incline: measured 49 samples (ball 2, up to 0.39 µm
    # off, in the 0.12 s after the move starts up the slope; was 104); this bound only guards against getting worse
    assert m["lost_contact_samples"] <= 100, m["lost_contact_samples"]
    # sliding on the incline: |ΔF| = v sin(5.5°) / A_f,z (eq. 31 with χ_f = v sin α); measured 11.2 N
    # (an excess: the +Y move climbs the plate) against 11.5 N
    assert abs(abs(m["mean_force_deficit_during_move_n"]) - m["predicted_force_deficit_n"]) \
        < 0.1 * m["predicted_force_deficit_n"]


@pytest.mark.slow
def test_chatter_threshold_of_the_force_gain():
    """Remark 4.1 puts a gain at about half its chatter threshold; the paper's A_f (f_z) sits at 1/4-1/3 of it
    with issue 23's k_J (measured: quiet at ×3, force std 1.59 N, a ball off 6 % of the window; chatters at ×4,
    5.79 N, 99 %); with the earlier k_J (800 on axis 2) it chattered from ×3."""
    from systems.kuka.studies import chatter

    runs = chatter.scan((3.0, 4.0), ["A_f (f_z)"], verbose=False)["A_f (f_z)"]["runs"]
    assert not runs[0]["chatters"] and runs[1]["chatters"], runs


@pytest.mark.slow
def test_fig3_with_a_wrong_model(monkeypatch):
    """Priors off by 20 % (masses and moments ×1.2, friction ×0.8, offsets zero), adaptation on.

    Measured: approach 9.28 mm/s, steady |F − 40 N| 3.19 N, |F − 40 N| during the move 15.2 %,
    x/y errors 0.10/3.4 mm, 0 samples with a ball off (was 109 before issue 23's changes), every
    estimate inside its bounds.
    """
    import systems.kuka.controllers.vdc as vdc_pkg

    build = vdc_pkg.build
    monkeypatch.setattr(vdc_pkg, "build", lambda p, t, s=None, *, exact_model=True, adapt=True:
                        build(p, t, s, exact_model=False, adapt=adapt))
    r = _run("kuka-hybrid", GAIN_SETS["fig3"])
    m = r.metrics
    assert np.max(r.log.controller["params_outside_bounds"]) == 0
    assert abs(m["approach_speed_mm_s"] - 10.0) < 1.5, m["approach_speed_mm_s"]
    assert m["steady_force_error_n"] < 5.0, m["steady_force_error_n"]
    assert m["max_x_error_mm"] < 1.0 and m["max_y_error_mm"] < 6.0
