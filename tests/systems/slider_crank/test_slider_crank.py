"""The flexible slider-crank (seed 003): parameters, the rod in the MuJoCo mechanism, the open-loop runs."""

from __future__ import annotations

import math

import numpy as np
import pytest

from scenarios.runner import RunConfig, run
from systems.slider_crank.params import SliderCrankParams

P = SliderCrankParams()


def test_parameters_and_their_reconstructions():
    rod = P.rod
    assert rod.mass_kg == pytest.approx(P.mechanism.piston_mass_kg, rel=1e-4)  # ρ = 7834 kg/m³ gives S4 = 1
    assert rod.omega_t_rad_s == pytest.approx(3466.0, abs=0.5)
    assert rod.area_m2 * rod.diameter_m**2 / 16 == pytest.approx(rod.second_moment_m4, rel=1e-4)  # I = π d⁴/64
    z = [P.damping.modal_damping_ratio(rod, n * n * rod.omega_t_rad_s) for n in (1, 2, 3)]
    np.testing.assert_allclose(z, [0.1 + 0.00493, 0.025 + 0.00493, 0.1 / 9 + 0.00493], atol=1e-5)
    with pytest.raises(ValueError, match="crank_ratio"):
        type(P.mechanism)(crank_ratio=1.2)


@pytest.fixture(scope="module")
def eig():
    from scenarios.linearize import eigen_of_case

    return eigen_of_case("slider-crank-rod", closed_loop=False)


def test_eig_lists_the_rod_modes_within_half_a_percent_of_the_fe_reference(eig):
    """MuJoCo's own linearisation (finite differences of its steps) against the Timoshenko FE beam."""
    from fem import timoshenko

    fe = timoshenko.pinned_modes(timoshenko.assemble_pinned(P.rod.beam(), 40), 3).frequencies_hz
    modes = eig.modes[:3]
    f = np.array([m.f_hz for m in modes])
    # measured +0.27 %, +0.11 %, +0.01 % (f_hz: the undamped |λ|/2π)
    np.testing.assert_allclose(f, fe, rtol=5e-3)
    zeta = [P.damping.modal_damping_ratio(P.rod, 2 * math.pi * x) for x in fe]
    np.testing.assert_allclose([m.zeta for m in modes], zeta, rtol=0.02)  # measured ≤ 0.6 %


@pytest.fixture(scope="module")
def constant():
    return run(RunConfig("slider-crank-constant-speed", write=False, record=False))


def test_constant_speed_deflection_against_the_quasi_static_estimate(constant):
    m, s = constant.metrics, constant.series
    # steady |v_mid|/l: measured 8.19e-3 against the rigid mechanism's inertia load 8.07e-3 (+1.5 %:
    # the dynamic amplification of the forcing harmonics)
    assert m["quasi_static_v_mid_over_l"] == pytest.approx(8.07e-3, rel=0.01)
    assert m["peak_v_mid_over_l"] == pytest.approx(m["quasi_static_v_mid_over_l"], rel=0.05)
    assert 200 < m["g1_over_f1"] < 1000  # paper: "about 500"; measured 446
    assert m["peak_g2_over_g1"] < 0.1 and m["peak_g3_over_g1"] < 0.02  # higher modes small (3.2 %, 0.4 %)
    # g1 against the midspan deflection: v(1/2)/l ≈ √2 g1 for a first-mode shape
    assert m["peak_g1"] * math.sqrt(2) == pytest.approx(m["peak_v_mid_over_l"], rel=0.03)
    assert np.max(s["loop_gap"]) < 1e-6  # every sample (measured 0.29 µm)
    w = 0.2 * P.omega_t_rad_s
    assert np.max(np.abs(s["theta_dot"] - w)) < 0.01 * w  # the prescribed drive holds the speed


def test_recovered_axial_force_and_h_against_the_rigid_mechanism(constant):
    """The tension at B and h recovered from MuJoCo's internal forces against the rigid mechanism's
    d'Alembert balance (piston, rod inertia, no moment at the pins; `reference.quasi_static_axial`)."""
    m = constant.metrics
    # measured 1080.6 / -592.9 N against 1079.8 / -593.3 N, h 2.402e-4 against 2.410e-4
    assert m["max_tension_b_n"] == pytest.approx(m["quasi_static_max_tension_b_n"], rel=0.01)
    assert m["min_tension_b_n"] == pytest.approx(m["quasi_static_min_tension_b_n"], rel=0.01)
    assert m["peak_h"] == pytest.approx(m["quasi_static_peak_h"], rel=0.02)


def test_constant_speed_start_transient_decays_at_the_derived_rate(constant):
    m = constant.metrics
    sigma = P.damping.modal_damping_ratio(P.rod, 2 * math.pi * 550.5) * 2 * math.pi * 550.5  # ζ1 ω1 = 364 1/s
    # measured 346 1/s: the rotating mechanism's axial load and moving supports shift the transient slightly
    assert m["transient_decay_1_s"] == pytest.approx(sigma, rel=0.1)


@pytest.fixture(scope="module")
def trapezoids():
    return {case: run(RunConfig("slider-crank-trapezoid", write=False, record=False, options={"case": case}))
            for case in (1, 2)}


def test_trapezoid_angle_and_ramp_amplitudes(trapezoids):
    m1, m2 = trapezoids[1].metrics, trapezoids[2].metrics
    assert m1["theta_at_tau150_rad"] == pytest.approx(22.0, abs=0.01)  # the paper's "about 22 rad"
    assert m2["theta_at_tau150_rad"] == pytest.approx(20.0, abs=0.01)
    # case 1's faster ramps: larger amplitudes over the same windows and a larger residual vibration
    assert m1["peak_g1_tau_0_40"] > 1.1 * m2["peak_g1_tau_0_40"]  # measured 1.26×
    assert m1["peak_g1_tau_110_150"] > 1.4 * m2["peak_g1_tau_110_150"]  # measured 1.86×
    assert m1["peak_g1_residual"] > 3 * m2["peak_g1_residual"]  # measured 8.1×
    for m in (m1, m2):
        assert m["max_loop_gap_um"] < 1.0


def test_free_decay_after_the_stop_matches_the_derived_damping(trapezoids):
    """After τ3 the crank stands: the rod rings down at ζ1 (from ε2, ε3) and its first frequency."""
    from fem import timoshenko

    f1 = timoshenko.pinned_modes(timoshenko.assemble_pinned(P.rod.beam(), 40), 1).frequencies_hz[0]
    zeta = P.damping.modal_damping_ratio(P.rod, 2 * math.pi * f1)
    for r in trapezoids.values():
        m = r.metrics
        assert m["decay_zeta1"] == pytest.approx(zeta, rel=0.02)  # measured 0.1054 vs 0.1054
        assert m["decay_freq_hz"] == pytest.approx(f1 * math.sqrt(1 - zeta**2), rel=5e-3)  # 545.7 vs 547.4 Hz


def test_runs_are_deterministic():
    a = run(RunConfig("slider-crank-trapezoid", write=False, record=False, duration_s=0.004))
    b = run(RunConfig("slider-crank-trapezoid", write=False, record=False, duration_s=0.004))
    for key in ("theta", "v_mid", "g1", "f1", "torque"):
        np.testing.assert_array_equal(a.series[key], b.series[key])


def test_bad_options_are_named():
    with pytest.raises(ValueError, match="case"):
        run(RunConfig("slider-crank-trapezoid", write=False, record=False, options={"case": 3}))
    with pytest.raises(ValueError, match="segments"):
        run(RunConfig("slider-crank-constant-speed", write=False, record=False, plant={"segments": 7}))
