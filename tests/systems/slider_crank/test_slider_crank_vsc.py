"""The reaching-law VSC of seed 003 (eqs. 28, 30-32) on the one-mode model, in the MuJoCo mechanism."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from scenarios.runner import RunConfig, run
from systems.slider_crank.params import SliderCrankParams

P = SliderCrankParams()


@pytest.mark.parametrize("theta", [0.0, 0.7, 2.0, 4.0])
def test_one_mode_model_inertia_against_mujoco(theta):
    """The model's rigid inertia M_θθ(θ) (energies A14, A20, A21) against MuJoCo's kinetic energy of the same motion."""
    from systems.slider_crank.controllers.one_mode import OneModeModel
    from systems.slider_crank.model import rigid_pose
    from systems.slider_crank.plant import SliderCrankPlant

    plant = SliderCrankPlant(P)
    m, d = plant.model, plant.data
    pose = rigid_pose(P, theta, 1.0)
    for name in ("crank", "rod_pin_a", "slider"):
        d.joint(name).qpos[0], d.joint(name).qvel[0] = pose[name]
    mujoco.mj_forward(m, d)
    dense = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, dense)
    two_t = float(d.qvel @ dense @ d.qvel)
    model = OneModeModel(P, 2 * math.pi * 550.5, 0.105)
    # MuJoCo's segments carry their rotary inertia m ℓ²/12 + m d²/16, which the one-mode energy leaves out
    assert model.mass(theta, 0.0)[0, 0] == pytest.approx(two_t, rel=2e-3)


@pytest.fixture(scope="module")
def speed_runs():
    return {dist: run(RunConfig("slider-crank-vsc-speed", write=False, record=False, options={"disturbance": dist}))
            for dist in (False, True)}


def test_speed_vsc_holds_the_speed_with_and_without_the_disturbance(speed_runs):
    for dist, r in speed_runs.items():
        m = r.metrics
        assert m["speed_error_pct"] < 1.0  # measured 0.023 % (no F), 0.039 % (F = 49 N)
        assert m["max_speed_error_pct"] < 1.0  # instantaneous, τ ≥ 20: measured 0.28 %, 0.51 % with F
        assert m["max_loop_gap_um"] < 1.0
        assert m["s_outside_boundary_fraction"] == 0.0  # |S| ≤ 1e-3 ≪ Δ = 0.5: sat never switches
        assert m["rms_i_q_step_a"] < 0.1 * m["rms_i_q_a"]  # chattering: 2.9 A steps on a 38 A RMS current
    assert np.max(speed_runs[True].series["disturbance"]) == pytest.approx(49.0)


def test_speed_vsc_does_not_reduce_the_deflection(speed_runs):
    """The paper's gains barely weigh the rod (C_g + π C_Ψ = -0.11 against 0.5 on the speed): the steady
    deflection is the inertia-forced one, controlled/uncontrolled measured 1.004 (the paper's reduction is
    not reproduced)."""
    uncontrolled = run(RunConfig("slider-crank-constant-speed", write=False, record=False)).metrics
    ratio = speed_runs[False].metrics["peak_v_mid_over_l"] / uncontrolled["peak_v_mid_over_l"]
    assert ratio == pytest.approx(1.0, abs=0.02)


def test_tracking_vsc_follows_the_trapezoid():
    for dist, bound in ((False, 0.015), (True, 0.025)):
        m = run(RunConfig("slider-crank-vsc-track", write=False, record=False, options={"disturbance": dist})).metrics
        assert m["max_tracking_error_rad"] < bound  # measured 0.0108 rad, 0.0167 rad with F
        assert abs(m["final_tracking_error_rad"]) < 1e-3  # measured 2e-5 rad
        assert m["theta_at_tau150_rad"] == pytest.approx(22.0, abs=0.05)
        assert m["max_loop_gap_um"] < 1.0 and m["s_outside_boundary_fraction"] == 0.0


def test_strain_gauge_estimate_of_g1():
    r = run(RunConfig("slider-crank-vsc-speed", write=False, record=False, duration_s=0.02))
    s = r.series
    err = np.max(np.abs(s["g1_est"] - s["g1"])) / np.max(np.abs(s["g1"]))
    assert err < 0.02  # measured 0.8 % (higher modes seen by the gauges)


def test_speed_vsc_with_the_current_loop_lag():
    """The FOC current loop as a 2 kHz first-order lag instead of ideal: the law still holds the speed."""
    m = run(RunConfig("slider-crank-vsc-speed", write=False, record=False, plant={"current_loop": True})).metrics
    assert m["speed_error_pct"] < 1.0 and m["max_speed_error_pct"] < 1.0  # measured 0.033 %, 0.57 %
