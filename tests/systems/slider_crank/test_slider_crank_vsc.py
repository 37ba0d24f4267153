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


def test_one_mode_model_against_mujoco_under_a_constant_current():
    """The controller's model (q = [θ, g], its sign of g included) integrated by scipy from the same start and the
    same constant current as MuJoCo: g1 correlates 0.993 (same sign: the switching function's rod entries act
    the way the model says), the speed within 0.03 %; the one-mode g1 runs 16 % larger (RMS difference 12 %)."""
    from scipy.integrate import solve_ivp

    from systems.slider_crank.controllers.one_mode import OneModeModel

    r = run(RunConfig("slider-crank-constant-speed", write=False, record=False,
                      options={"drive": "constant_current", "duration_tau": 60.0}))
    s, m = r.series, r.metrics
    i_q = m["constant_current_a"]
    model = OneModeModel(P, 2 * math.pi * m["fe_frequencies_hz"][0], m["rod_damping_ratios"][0])

    def rhs(t, x):
        a, b = model.ab(x[:2], x[2:])
        return np.r_[x[2:], a + b * i_q]

    w0 = 0.2 * P.omega_t_rad_s
    sol = solve_ivp(rhs, (0.0, s["t"][-1]), [0.0, 0.0, w0, 0.0], t_eval=s["t"], rtol=1e-8, atol=1e-10,
                    method="DOP853")
    g = sol.y[1]
    assert np.corrcoef(g, s["g1"])[0, 1] > 0.98
    assert np.max(np.abs(sol.y[2] - s["theta_dot"])) / w0 < 1e-3
    assert np.sqrt(np.mean((g - s["g1"]) ** 2)) / np.sqrt(np.mean(s["g1"] ** 2)) < 0.2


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


@pytest.fixture(scope="module")
def uncontrolled_speed_runs():
    """The prescribed-speed runs of Fig. 6 (the paper's 'uncontrolled'), with and without F."""
    return {dist: run(RunConfig("slider-crank-constant-speed", write=False, record=False,
                                options={"disturbance": dist})) for dist in (False, True)}


def test_speed_vsc_deflection_ratio_is_pinned(speed_runs, uncontrolled_speed_runs):
    """Controlled / uncontrolled steady peak |v_mid|: measured 1.0042 with and without F (the paper's reduction
    is not reproduced); this pins it so that it fails if it gets worse."""
    for dist in (False, True):
        ratio = speed_runs[dist].metrics["peak_v_mid_over_l"] / uncontrolled_speed_runs[dist].metrics["peak_v_mid_over_l"]
        assert 0.99 < ratio < 1.008
        # over the whole run, the start transient included: measured 1.0082 (9.03e-3 against 8.96e-3)
        whole = np.max(np.abs(speed_runs[dist].series["v_mid"])) / np.max(np.abs(uncontrolled_speed_runs[dist].series["v_mid"]))
        assert 0.99 < whole < 1.012


def test_no_speed_law_within_its_ripple_can_beat_the_quasi_static_bound(speed_runs, uncontrolled_speed_runs):
    """The deflection is inertia-forced: a crank held within ±D of its speed can lower the quasi-static peak to
    1 - 2D at best (linear program over speed profiles, ``reference.least_deflection_with_speed_ripple``).
    The VSC's own ripple (0.28 %) allows 0.9944; it gets 1.0042.  The dynamic part the bound leaves out is
    1.4 % (MuJoCo over the quasi-static peak at constant speed)."""
    from systems.slider_crank.reference import least_deflection_with_speed_ripple

    w = 0.2 * P.omega_t_rad_s
    for dist in (False, True):
        r, u = speed_runs[dist], uncontrolled_speed_runs[dist]
        tau = r.series["tau"]
        last = tau >= tau[-1] - 2 * 2 * math.pi / 0.2
        ripple = float(np.max(np.abs(r.series["theta_dot"][last] / w - 1.0)))
        bound = least_deflection_with_speed_ripple(P, w, ripple)["ratio"]
        assert bound == pytest.approx(1.0 - 2.0 * ripple, abs=1e-3)
        ratio = r.metrics["peak_v_mid_over_l"] / u.metrics["peak_v_mid_over_l"]
        assert ratio > bound - 0.005


def test_the_dropped_h_and_f_entries_could_not_reduce_the_deflection(uncontrolled_speed_runs):
    """Had the axially flexible paper model fed back h and f (C_j = 0.65, 0.8, the entries the one-mode law
    drops), S = 0 would ask at most (0.65 max|h'| + 0.8 max|f1'|)/0.5 of extra dθ/dτ (measured h' ≤ 5.3e-5,
    f1' ≤ 2.9e-6 per τ in the prescribed run): a 0.035 % speed ripple, worth ≤ 0.07 % of deflection."""
    from systems.slider_crank.controllers.vsc import SPEED_GAINS
    from systems.slider_crank.reference import least_deflection_with_speed_ripple

    s = uncontrolled_speed_runs[False].series
    tau = s["tau"]
    last = tau >= tau[-1] - 2 * 2 * math.pi / 0.2
    dh = float(np.max(np.abs(np.gradient(s["h"], tau)[last])))
    df = float(np.max(np.abs(np.gradient(s["f1"], tau)[last])))
    c_j = SPEED_GAINS.c_j
    ripple = (abs(c_j[1]) * dh + abs(c_j[2]) * df) / abs(c_j[0]) / 0.2
    assert 1e-4 < ripple < 1e-3  # measured 3.5e-4
    assert least_deflection_with_speed_ripple(P, 0.2 * P.omega_t_rad_s, ripple)["ratio"] > 0.998


def test_the_paper_rod_entries_imply_a_speed_ripple_too_small_to_matter(speed_runs, uncontrolled_speed_runs):
    """With |S| ≪ Δ the law holds S ≈ 0, so the speed error follows the rod: e ≈ -(C_g + π C_Ψ)/C_θ g'
    (the integral term is slow).  With max|g1'| = 1.56e-3 per τ (prescribed run) that is a 0.18 % ripple of
    0.2; the VSC's measured ripple (last two turns) is of that order (measured 0.28 %), and the bound at
    either allows at most a 0.6 % reduction."""
    from systems.slider_crank.controllers.vsc import SPEED_GAINS
    from systems.slider_crank.reference import least_deflection_with_speed_ripple

    s = uncontrolled_speed_runs[False].series
    tau = s["tau"]
    last = tau >= tau[-1] - 2 * 2 * math.pi / 0.2
    dg = float(np.max(np.abs(np.gradient(s["g1"], tau)[last])))
    lo, hi = SPEED_GAINS.rows("speed")
    implied = abs(hi[1] / hi[0]) * dg / 0.2
    assert 1e-3 < implied < 3e-3  # measured 1.76e-3
    w = 0.2 * P.omega_t_rad_s
    r = speed_runs[False].series
    measured = float(np.max(np.abs(r["theta_dot"][r["tau"] >= r["tau"][-1] - 4 * math.pi / 0.2] / w - 1.0)))
    assert 0.5 * implied < measured < 3.0 * implied
    assert least_deflection_with_speed_ripple(P, w, max(implied, measured))["ratio"] > 0.99


def test_least_deflection_linear_program_against_a_hand_profile():
    """The LP's optimum is at least as good as a feasible hand profile δ = -D cos(θ - θ*) (slowest where the
    constant-speed deflection peaks, θ*), which gives 1 - 2D to first order; and a 10 % reduction needs ±5 %."""
    from systems.slider_crank.reference import least_deflection_with_speed_ripple, quasi_static_midspan_varying

    w = 0.2 * P.omega_t_rad_s
    th = np.linspace(0.0, 2 * math.pi, 720, endpoint=False)
    v0 = quasi_static_midspan_varying(P, th, np.full_like(th, w), np.zeros_like(th))
    peak_at = th[np.argmax(np.abs(v0))]
    for ripple in (0.003, 0.05):
        delta = -ripple * np.cos(th - peak_at)
        ww = w * (1 + delta)
        hand = np.max(np.abs(quasi_static_midspan_varying(P, th, ww, ww * w * ripple * np.sin(th - peak_at))))
        hand /= np.max(np.abs(v0))
        best = least_deflection_with_speed_ripple(P, w, ripple)
        assert best["ratio"] <= hand + 1e-3
        assert np.max(np.abs(best["delta"])) <= ripple * (1 + 1e-6)
    assert least_deflection_with_speed_ripple(P, w, 0.05)["ratio"] == pytest.approx(0.90, abs=0.01)  # measured 0.9025


def test_quasi_static_reference_with_a_varying_speed_against_mujoco(uncontrolled_speed_runs, speed_runs):
    """The constant-current drive (an uncontrolled motor) lets the speed vary ±4 % over a turn; the quasi-static
    load of its measured θ̇(t), θ̈(t) predicts MuJoCo's steady peak (measured -2.3 %), and the drop against the
    prescribed speed (MuJoCo 0.900, predicted 0.934)."""
    from systems.slider_crank.reference import quasi_static_midspan_varying

    cc = run(RunConfig("slider-crank-constant-speed", write=False, record=False, options={"drive": "constant_current"}))
    l = P.rod.length_m
    peaks, predicted = [], []
    for r in (cc, uncontrolled_speed_runs[False]):
        s = r.series
        last = s["tau"] >= s["tau"][-1] - 2 * 2 * math.pi / 0.2
        alpha = np.gradient(s["theta_dot"], s["t"])
        v = quasi_static_midspan_varying(P, s["theta"][last], s["theta_dot"][last], alpha[last])
        peaks.append(float(np.max(np.abs(s["v_mid"][last]))))
        predicted.append(float(np.max(np.abs(v))))
    assert peaks[0] == pytest.approx(predicted[0], rel=0.05)
    assert peaks[0] / peaks[1] == pytest.approx(predicted[0] / predicted[1], abs=0.06)
    assert cc.metrics["peak_v_mid_over_l"] == pytest.approx(peaks[0] / l)
    # against the constant-current drive the VSC's deflection is larger, not smaller: 8.22e-3 / 7.37e-3 = 1.116
    assert peaks[0] / l < 0.95 * uncontrolled_speed_runs[False].metrics["peak_v_mid_over_l"]
    assert speed_runs[False].metrics["peak_v_mid_over_l"] / cc.metrics["peak_v_mid_over_l"] == pytest.approx(1.116, abs=0.03)


@pytest.mark.slow
def test_gain_readings_do_not_reduce_the_deflection(uncontrolled_speed_runs):
    """Other readings of the printed rows (``VSCSettings.mapping``, ``rod_gain_scale``): reversing the rod
    entries' sign gives 0.9934 (steady); ten times the paper's sign 1.062.  A reversed rod weight five times the
    paper's (+0.57 on dg/dτ against 0.5 on dθ/dτ, a retuning, not the paper's) lowers the whole-run peak (the
    start transient) to 0.948, the steady one to 0.989, at a 1.24 % speed ripple; C1 = C_i (swapped) or a rod
    weight of ±30 or more lose the crank (unstable)."""
    from systems.slider_crank.controllers import VSCSettings

    uncontrolled = uncontrolled_speed_runs[False]
    base = uncontrolled.metrics["peak_v_mid_over_l"]
    whole0 = np.max(np.abs(uncontrolled.series["v_mid"]))
    for settings, low, high, whole_high in ((VSCSettings(mapping="flipped"), 0.985, 0.998, 1.0),
                                            (VSCSettings(rod_gain_scale=10.0), 1.03, 1.10, 1.15),
                                            (VSCSettings(rod_gain_scale=-5.0), 0.980, 0.998, 0.96)):
        r = run(RunConfig("slider-crank-vsc-speed", write=False, record=False, settings=settings))
        m = r.metrics
        assert low < m["peak_v_mid_over_l"] / base < high
        assert np.max(np.abs(r.series["v_mid"])) / whole0 < whole_high
        assert m["speed_error_pct"] < 1.0


@pytest.fixture(scope="module")
def track_runs():
    return {dist: run(RunConfig("slider-crank-vsc-track", write=False, record=False, options={"disturbance": dist}))
            for dist in (False, True)}


def test_tracking_vsc_follows_the_trapezoid(track_runs):
    for dist, bound in ((False, 0.015), (True, 0.025)):
        m = track_runs[dist].metrics
        assert m["max_tracking_error_rad"] < bound  # measured 0.0108 rad, 0.0167 rad with F
        assert abs(m["final_tracking_error_rad"]) < 1e-3  # measured 2e-5 rad
        assert m["theta_at_tau150_rad"] == pytest.approx(22.0, abs=0.05)
        assert m["max_loop_gap_um"] < 1.0 and m["s_outside_boundary_fraction"] == 0.0


def test_tracking_vsc_deflection_ratio_is_pinned(track_runs):
    """Controlled / prescribed-trapezoid (Fig. 7, case 1) peak |v_mid| over the run: measured 0.9965 (no F),
    0.9929 (F = 49 N) -- below 1, but by under 1 %, not the paper's visible suppression."""
    for dist, (low, high) in ((False, (0.985, 1.0)), (True, (0.980, 0.998))):
        open_loop = run(RunConfig("slider-crank-trapezoid", write=False, record=False, options={"disturbance": dist}))
        ratio = np.max(np.abs(track_runs[dist].series["v_mid"])) / np.max(np.abs(open_loop.series["v_mid"]))
        assert low < ratio < high


def test_strain_gauge_estimate_of_g1():
    r = run(RunConfig("slider-crank-vsc-speed", write=False, record=False, duration_s=0.02))
    s = r.series
    err = np.max(np.abs(s["g1_est"] - s["g1"])) / np.max(np.abs(s["g1"]))
    assert err < 0.02  # measured 0.8 % (higher modes seen by the gauges)


def test_speed_vsc_with_the_current_loop_lag():
    """The FOC current loop as a 2 kHz first-order lag instead of ideal: the law still holds the speed."""
    m = run(RunConfig("slider-crank-vsc-speed", write=False, record=False, plant={"current_loop": True})).metrics
    assert m["speed_error_pct"] < 1.0 and m["max_speed_error_pct"] < 1.0  # measured 0.033 %, 0.57 %
