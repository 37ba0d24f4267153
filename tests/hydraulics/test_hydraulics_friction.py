"""Friction model (eq. 5.119-5.131, Table 6.3): regressor, sliding curve, sticking."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from hydraulics import HydraulicActuator, HydraulicsParams, ValveParams
from hydraulics.friction import (
    advance_friction_state,
    advance_presliding_deflection,
    bristle_shape,
    friction_force,
    friction_regressor,
    friction_theta,
    monotonic_phi,
    plant_friction_force,
    presliding_friction,
    sliding_friction,
    switching_function,
)
from hydraulics.params import FrictionParams

FP = FrictionParams()
Z_SS = FP.z_ss_m
K_PRE = FP.k_fp_n / Z_SS  # presliding stiffness of the plant, 8 MN/m


def test_table_6_3_defaults():
    assert (FP.k_cp_n, FP.k_cn_n, FP.k_fp_n, FP.k_fn_n) == (600.0, 600.0, 800.0, 800.0)
    assert (FP.k_vp_n_s_per_m, FP.k_vn_n_s_per_m, FP.phi) == (-1800.0, -1800.0, -1.0)
    assert (FP.z_ss_m, FP.delta_per_n, FP.delta1_s_per_m, FP.k0_n) == (1e-4, 1.0, 500.0, 0.0)
    assert friction_theta(FP) == (600.0, 600.0, 0.0, -1800.0, -1800.0, 800.0, 800.0)


def test_elementary_functions():
    assert bristle_shape(2e-4, Z_SS) == 1.0 and bristle_shape(-1e-5, Z_SS) == 0.0
    assert bristle_shape(5e-5, Z_SS) == 0.5
    assert monotonic_phi(3.0, 1.0) == 0.75 and monotonic_phi(-3.0, 1.0) == -0.75
    assert switching_function(0.0, 500.0) == 1.0
    assert switching_function(2e-3, 500.0) == 0.5
    assert presliding_friction(3.0, FP) == pytest.approx(800.0 * 0.75)
    assert presliding_friction(-3.0, FP) == pytest.approx(-800.0 * 0.75)


@pytest.mark.parametrize("params", [
    FP,
    FrictionParams(k_cp_n=500.0, k_cn_n=700.0, k_vp_n_s_per_m=-1500.0, k_vn_n_s_per_m=-2100.0,
                   k_fp_n=900.0, k_fn_n=650.0, k0_n=35.0, delta_per_n=0.01),
])
def test_regressor_times_theta_equals_friction_model(params):
    rng = np.random.default_rng(5131)
    theta = np.array(friction_theta(params))
    for _ in range(500):
        z = float(rng.uniform(-2.0, 2.0)) * params.z_ss_m
        xdot = float(rng.choice([0.0, 1.0, -1.0])) * float(rng.uniform(0, 0.3))
        xf = abs(float(rng.normal(0.0, 3e-3)))
        f_d = float(rng.choice([0.0, 1.0, -1.0])) * float(rng.uniform(0, 5000.0))
        y = np.array(friction_regressor(z, xdot, xf, f_d, params))
        assert y.shape == (7,)
        assert float(y @ theta) == pytest.approx(friction_force(z, xdot, xf, f_d, params),
                                                 rel=1e-12, abs=1e-9)


@pytest.mark.parametrize("xdot", [0.05, 0.1, 0.3, 0.5, -0.05, -0.1, -0.3, -0.5])
def test_sliding_force_velocity_curve_matches_eq_5_121(xdot):
    """Constant speed for 2 s: z -> ±z_ss, x̃ -> |ẋ|, 𝓛 ≈ 0: f_f = ±600 + 1800 ẋ (eq. 5.121)."""
    par = HydraulicsParams(valve=ValveParams(spool_dynamics=False))
    act = HydraulicActuator(par, p_a_pa=50e5, p_b_pa=50e5)
    x, dt = 0.15, 1e-3
    for _ in range(2000):
        act.step(0.0, x, xdot, dt)  # the pressures are irrelevant here (x is prescribed)
    f_cf = sliding_friction(math.copysign(Z_SS, xdot), xdot, FP)
    assert f_cf == pytest.approx(math.copysign(600.0, xdot) + 1800.0 * xdot, rel=1e-12)
    # Written out from Table 6.3: after 2 s, z = ±z_ss (eq. 5.122), x̃ = |ẋ| (1 − e^(−10·2)) (eq.
    # 5.127 from x̃(0) = 0), 𝓛 = 1 / (1 + (500 x̃)³) (eq. 5.126); the plant's presliding term is
    # its elastic-plastic contact, saturated at ±800 N while sliding; f_f = (1 − 𝓛) f_cf + 𝓛 f_sf (5.125).
    x_tilde = abs(xdot) * (1.0 - math.exp(-20.0))
    lam = 1.0 / (1.0 + (500.0 * x_tilde) ** 3)
    expected = (1 - lam) * (math.copysign(600.0, xdot) + 1800.0 * xdot) + lam * math.copysign(800.0, xdot)
    assert act.force_friction_n == pytest.approx(expected, rel=1e-9)
    assert abs(act.force_friction_n - f_cf) < 0.2  # 𝓛 < 7e-5 at |ẋ| ≥ 0.05 m/s
    assert act.force_output_n == pytest.approx(act.force_pressure_n - act.force_friction_n)


def test_actuator_friction_equals_plant_friction_function():
    par = HydraulicsParams()
    act = HydraulicActuator(par, p_a_pa=80e5, p_b_pa=40e5)
    rng = np.random.default_rng(7)
    x = 0.1
    for _ in range(300):
        xdot = float(rng.normal(0.0, 0.01))
        act.step(float(rng.uniform(-1, 1)), x, xdot, 1e-3)
        x += xdot * 1e-3
        ref = plant_friction_force(act.bristle_z_m, act.presliding_deflection_m, xdot,
                                   act.xdot_filtered_m_s, par.friction)
        assert act.force_friction_n == pytest.approx(ref, rel=1e-12, abs=1e-9)


@pytest.mark.parametrize("xdot", [0.02, -0.05, 0.0])
def test_friction_states_are_integrated_exactly(xdot):
    z0, xf0, dt = 0.3 * Z_SS, 2e-3, 2e-3

    def f(t, y):  # eq. 5.122 and 5.127 with Table 6.3's z_ss = 1e-4 m and the printed rate 10 1/s
        return [xdot - abs(xdot) * y[0] / 1e-4, 10.0 * (abs(xdot) - y[1])]

    sol = solve_ivp(f, (0, dt), [z0, xf0], method="Radau", rtol=1e-12, atol=1e-16)
    z1, xf1 = advance_friction_state(z0, xf0, xdot, dt, FP)
    # measured: 2e-16 / 2e-15 relative; the tolerance is the reference's own rtol
    assert z1 == pytest.approx(sol.y[0, -1], rel=1e-12, abs=1e-18)
    assert xf1 == pytest.approx(sol.y[1, -1], rel=1e-12, abs=1e-18)


@pytest.mark.parametrize("y0_um, xdot, dt, expected_um", [
    (50.0, 0.02, 2e-3, 90.0),     # 50 + 0.02 m/s · 2 ms = 50 + 40 µm, inside ±z_ss = ±100 µm
    (50.0, 0.02, 5e-3, 100.0),    # 50 + 100 µm: slips at +z_ss
    (50.0, -0.05, 2e-3, -50.0),   # 50 − 100 µm
    (50.0, -0.05, 4e-3, -100.0),  # 50 − 200 µm: slips at −z_ss
    (-100.0, 0.01, 3e-3, -70.0),  # leaves the −z_ss stop: −100 + 30 µm
    (50.0, 0.0, 2e-3, 50.0),      # at rest it holds its deflection
])
def test_presliding_deflection_is_the_elastic_plastic_contact(y0_um, xdot, dt, expected_um):
    """dy/dt = ẋ while |y| < z_ss, slip at ±z_ss: values by hand (z_ss = 100 µm, Table 6.3)."""
    y1 = advance_presliding_deflection(y0_um * 1e-6, xdot, dt, FP)
    assert y1 == pytest.approx(expected_um * 1e-6, rel=1e-12, abs=1e-18)


def _friction_mass(force_n, mass_kg, t_end, dt=1e-4, damping=0.0):
    """1-DOF mass under a constant force, friction only (semi-implicit Euler)."""
    x = v = z = xf = y = 0.0
    out = np.empty(int(round(t_end / dt)))
    for k in range(out.size):
        f = plant_friction_force(z, y, v, xf, FP)
        v += (force_n - f - damping * v) / mass_kg * dt
        z, xf = advance_friction_state(z, xf, v, dt, FP)
        y = advance_presliding_deflection(y, v, dt, FP)
        x += v * dt
        out[k] = x
    return out


@pytest.mark.parametrize("force_n", [100.0, 300.0, -300.0])
def test_stick_below_break_away_without_creep(force_n):
    """A net force below 800 N: the piston stays at the presliding level and does not creep."""
    dt = 1e-4
    x = _friction_mass(force_n, 500.0, 6.0, dt)
    static = force_n / K_PRE  # 37.5 µm for 300 N
    # Undamped test mass: it oscillates about the presliding spring, never slips.  The
    # first overshoot is at most twice the deflection of the softest spring in the blend
    # (the Coulomb bristle term, k_c / z_ss = 6 MN/m, while 𝓛 < 1).
    assert np.max(np.abs(x)) <= min(2.0 * abs(force_n) * Z_SS / FP.k_cp_n, Z_SS)
    means = [x[int(a / dt):int((a + 1) / dt)].mean() for a in (1.0, 3.0, 5.0)]
    for m in means:
        assert m == pytest.approx(static, rel=0.1)
    # No creep: the mean does not move away from the static deflection.
    assert abs(means[2] - static) <= abs(means[0] - static) + 1e-3 * Z_SS
    # With a little damping (valve/structure) it settles exactly on the spring.
    xd = _friction_mass(force_n, 500.0, 2.0, dt, damping=2e4)
    assert xd[-1] == pytest.approx(static, rel=1e-6)
    assert np.ptp(xd[-5000:]) < 1e-9


def test_slides_above_break_away():
    x = _friction_mass(1000.0, 500.0, 1.0)
    assert x[-1] > 100 * Z_SS


@pytest.mark.parametrize("bad", [dict(z_ss_m=0.0), dict(delta1_s_per_m=-1.0),
                                 dict(k_cp_n=-1.0), dict(phi=float("nan")),
                                 dict(speed_filter_rate_per_s=0.0)])
def test_friction_params_validation(bad):
    name = next(iter(bad))
    with pytest.raises(ValueError, match=name):
        FrictionParams(**bad)
