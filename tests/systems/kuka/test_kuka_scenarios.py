"""The KUKA 361's scenarios end to end: free motion tracks, a short VDC force regulation touches down,
options are validated, runs are deterministic, the metrics measure what they say (synthetic series)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from scenarios.runner import RunConfig, run
from systems.kuka.metrics import contact_metrics


@pytest.fixture(scope="module")
def free_run():
    return run(RunConfig("kuka-free-motion", write=False, record=False))


def test_free_motion_tracks_the_quintic_move(free_run):
    """Max joint error 1.37 mrad, final 0.39 mrad (measured), no contact, within the current limits."""
    m, s = free_run.metrics, free_run.series
    assert free_run.config.controller == "vdc" and m["controller"] == "pd"  # the PD whatever the default
    assert m["max_joint_error_mrad"] < 4.0  # measured 1.37
    assert m["final_joint_error_mrad"] < 1.5  # measured 0.39 (Coulomb friction against the 3 Hz PD)
    assert m["contact_samples"] == 0.0
    assert m["peak_current_a"] < 5.1
    moved = s["q1"][-1] - s["q1"][0]
    assert moved == pytest.approx(math.radians(30.0), abs=0.01)


def test_runs_are_deterministic_for_a_seed(free_run):
    """Same seed, same run; another seed changes the wrist sensor's noise (the VDC reads it, the PD does not)."""
    again = run(RunConfig("kuka-free-motion", write=False, record=False))
    assert np.array_equal(free_run.series["i1_ref"], again.series["i1_ref"])
    a, b, c = (run(RunConfig("kuka-force-regulation", write=False, record=False, duration_s=0.5, seed=k))
               for k in (3, 3, 4))
    assert np.array_equal(a.series["f_z"], b.series["f_z"]) and np.array_equal(a.series["i3_ref"], b.series["i3_ref"])
    assert not np.array_equal(a.series["f_z"], c.series["f_z"])


def test_force_regulation_with_the_vdc_touches_down_end_to_end():
    """11 s of Fig. 2 with the VDC: approach at A_f·F_d = 10 mm/s, first touch just before 10 s (measured
    10.08 mm/s, 9.56 s); the closed-loop results are session C's tests."""
    r = run(RunConfig("kuka-force-regulation", write=False, record=False, duration_s=11.0))
    m = r.metrics
    assert m["approach_speed_mm_s"] == pytest.approx(10.0, abs=1.0)
    assert 9.0 < m["first_touch_s"] < 10.5
    assert r.series["f_z_true"].max() > 5.0
    for key in ("f_z", "f_z_ref", "x", "y", "z", "fn_ball1", "fn_ball2", "fn_ball3", "balls_in_contact"):
        assert np.all(np.isfinite(r.series[key])), key


def test_options_are_validated():
    with pytest.raises(ValueError, match="timestep_s"):
        RunConfig("kuka-hybrid", plant={"timestep_s": 0.0007})
    with pytest.raises(ValueError, match="tilt_deg"):
        RunConfig("kuka-inclined", options={"tilt_deg": 40.0})
    with pytest.raises(ValueError, match="ramp_end_s"):
        RunConfig("kuka-force-regulation", options={"ramp_start_s": 30.0, "ramp_end_s": 25.0})
    assert RunConfig("kuka-inclined").options.tilt_deg == 5.5


def _synthetic(dt=0.0025, T=30.0):
    """A made-up run: approach at 10 mm/s to t = 9.5 s, ball 1 first, balls 2-3 at 11 s, a 2 N overshoot."""
    t = np.arange(0.0, T, dt)
    z = np.where(t < 9.5, 0.095 - 0.010 * t, 0.0)
    fn = np.zeros((len(t), 3))
    fn[t >= 9.5, 0] = 5.0
    both = t >= 11.0
    f = 20.0 + 2.0 * np.exp(-(t - 11.0)) * both
    fn[both] = f[both, None] / 3
    s = {"t": t, "z_true": z, "f_z_ref": np.full(len(t), 20.0), "f_z_true": fn.sum(axis=1),
         "m_x": np.where((t >= 9.5) & (t < 11.0), -2.5, 0.0), "m_x_true": np.zeros(len(t)),
         "x": np.zeros(len(t)), "y": np.zeros(len(t)), "x_ref": np.full(len(t), 0.001),
         "y_ref": np.full(len(t), -0.002), "m_y": np.zeros(len(t)), "m_x_ref": np.zeros(len(t)),
         "m_y_ref": np.zeros(len(t)), "params_outside_bounds": np.zeros(len(t))}
    for k in range(3):
        s[f"fn_ball{k + 1}"] = fn[:, k]
    for k in range(1, 7):
        s[f"i{k}_applied"] = np.full(len(t), 0.5 * k)
    return s


def test_contact_metrics_on_a_synthetic_run():
    m = contact_metrics(_synthetic(), steady_window_s=(25.0, 28.0), final_window_s=(28.0, 30.0),
                        move_window_s=(20.0, 27.0))
    assert m["approach_speed_mm_s"] == pytest.approx(10.0, rel=1e-9)
    assert m["first_touch_s"] == pytest.approx(9.5, abs=0.003)
    assert m["all_balls_after_first_touch_s"] == pytest.approx(1.5, abs=0.003)
    assert m["overshoot_n"] == pytest.approx(2.0, abs=1e-9)
    assert m["moment_x_at_first_touch_n_m"] == pytest.approx(-2.5)
    assert m["lost_contact_samples"] == 0.0 and m["min_normal_force_after_touch_n"] > 6.6
    assert m["steady_force_error_n"] == pytest.approx(np.mean(2 * np.exp(-(np.arange(25.0, 28.0001, 0.0025) - 11))),
                                                      rel=1e-3)
    assert m["max_x_error_mm"] == pytest.approx(1.0) and m["max_y_error_mm"] == pytest.approx(2.0)
    assert m["peak_current_a"] == pytest.approx(3.0)


def test_contact_metrics_count_a_lifted_ball():
    s = _synthetic()
    s["fn_ball2"] = s["fn_ball2"].copy()
    lifted = (s["t"] > 15.0) & (s["t"] < 15.01)
    s["fn_ball2"][lifted] = 0.0
    m = contact_metrics(s, steady_window_s=(25.0, 28.0), final_window_s=(28.0, 30.0))
    assert m["lost_contact_samples"] == np.count_nonzero(lifted) > 0 and m["min_normal_force_after_touch_n"] == 0.0


def test_contact_arrows_start_at_the_balls_and_scale_with_the_force():
    """The recording's dotted arrows: from the ball's lowest point up by 4 mm/N, nothing while off the plate."""
    import mujoco

    from systems.kuka.model import build_model
    from systems.kuka.params import KukaParams
    from systems.kuka.scenarios import contact_arrows, working_pose

    params = KukaParams()
    q = working_pose(params)
    n = 4
    series = {"t": np.arange(n) * 0.0025, **{f"q{k + 1}": np.full(n, q[k]) for k in range(6)},
              "fn_ball1": np.array((0.0, 10.0, 20.0, 0.0)), "fn_ball2": np.zeros(n), "fn_ball3": np.full(n, 5.0)}
    pts = contact_arrows(params, series, dots=3)
    m = build_model(params)
    d = mujoco.MjData(m)
    d.qpos[:] = q
    mujoco.mj_kinematics(m, d)
    bottom = d.geom("ball1").xpos - (0.0, 0.0, params.end_effector.ball_radius_m)
    assert np.all(np.isnan(pts["world/contact/ball1/f0"][[0, 3]]))
    assert pts["world/contact/ball1/f0"][2] == pytest.approx(bottom, abs=1e-12)
    assert pts["world/contact/ball1/f2"][2] == pytest.approx(bottom + (0.0, 0.0, 20.0 * 0.004), abs=1e-12)
    assert np.all(np.isnan(pts["world/contact/ball2/f1"]))
    assert np.all(np.isfinite(pts["world/contact/ball3/f1"]))


def test_figures_are_made_from_run_outputs(tmp_path):
    """``systems.kuka.studies.figures`` on two short runs (VDC Fig. 2, PD holding the start pose in Fig. 3-4)."""
    from systems.kuka.studies import figures

    runs = []
    for scenario, controller in (("kuka-force-regulation", "vdc"), ("kuka-hybrid", "pd")):
        out = tmp_path / scenario
        r = run(RunConfig(scenario, controller=controller, out_dir=out, record=False, duration_s=0.2))
        assert np.all(np.isfinite(r.series["q2"])) and np.all(np.isfinite(r.series["i2_ref"]))
        runs.append(str(out))
    assert figures.main([*runs, "--out", str(tmp_path / "figs")]) == 0
    for k in (2, 3, 4):
        assert (tmp_path / "figs" / f"fig{k}.png").stat().st_size > 10_000
