"""The DC-motor law of seed 004 eq. 7 against hand calculations (Table 4 motors)."""

import math

import pytest

from motors import DCMotor
from systems.cart_arm.params import DCMotorParams, arm_motor, cart_motor


def test_arm_motor_matches_eq_7_by_hand():
    # Table 4 arm motor: K_t = 9.3e-3, K_b = 9.2e-3, R_a = 1.1, N_g = 210, C_v = 2e-6 (test value).
    p = DCMotorParams(9.3e-3, 9.2e-3, 1.1, 2.3e-6, gear_ratio=210.0, viscous_drag_n_m_s_rad=2e-6)
    m = DCMotor(p)
    e, w = 6.0, 0.8
    i = (6.0 - 9.2e-3 * 210.0 * 0.8) / 1.1  # = 4.0491 A
    tau = 210.0 * 9.3e-3 * i - 2e-6 * 210.0**2 * 0.8
    assert m.step(e, w) == pytest.approx(tau, rel=1e-12)
    assert m.current_a == pytest.approx(i, rel=1e-12)
    # eq. 7 in its published form: (N_g K_t/R_a) e - (K_t K_b/R_a + C_v) N_g² ω
    eq7 = (210 * 9.3e-3 / 1.1) * e - (9.3e-3 * 9.2e-3 / 1.1 + 2e-6) * 210**2 * w
    assert m.torque_n_m == pytest.approx(eq7, rel=1e-12)
    assert m.damping == pytest.approx((9.3e-3 * 9.2e-3 / 1.1 + 2e-6) * 210**2, rel=1e-12)
    assert m.reflected_inertia == pytest.approx(2.3e-6 * 210**2, rel=1e-12)
    s = m.sample
    assert (s.voltage_v, s.current_a, s.torque_n_m, s.saturated) == (e, m.current_a, m.torque_n_m, False)


def test_pulley_gives_force_tau_over_r_and_speed_v_over_r():
    p = cart_motor()
    r = 0.25
    m = DCMotor.pulley(p, r)
    v_cart = 0.3  # m/s
    f = m.step(5.0, v_cart)
    w = v_cart / r
    tau = p.gear_ratio * p.torque_constant_n_m_a * (5.0 - p.back_emf_v_s_rad * p.gear_ratio * w) / p.resistance_ohm
    tau -= p.viscous_drag_n_m_s_rad * p.gear_ratio**2 * w
    assert m.shaft_speed_rad_s == pytest.approx(w)
    assert m.torque_n_m == pytest.approx(tau, rel=1e-12)
    assert f == pytest.approx(tau / r, rel=1e-12)
    assert m.reflected_inertia == pytest.approx(p.rotor_inertia_kg_m2 * p.gear_ratio**2 / r**2, rel=1e-12)


def test_voltage_saturates_and_is_reported():
    m = DCMotor(arm_motor())
    lim = m.voltage_limit_v
    m.step(3 * lim, 0.0)
    assert m.voltage_v == lim and m.saturated
    m.step(-3 * lim, 0.0)
    assert m.voltage_v == -lim and m.saturated
    m.step(0.5 * lim, 0.0)
    assert not m.saturated


def test_stall_and_no_load_speed():
    p = arm_motor()
    m = DCMotor(p)
    e = 10.0
    assert m.shaft_torque(e, 0.0) == pytest.approx(p.gear_ratio * p.torque_constant_n_m_a * e / p.resistance_ohm)
    # No-load speed: τ(ω0) = 0 -> ω0 = N_g K_t e / (R_a · damping)
    w0 = p.gear_ratio * p.torque_constant_n_m_a * e / p.resistance_ohm / m.damping
    assert abs(m.shaft_torque(e, w0)) < 1e-12


@pytest.mark.parametrize(
    "field, value",
    [("torque_constant_n_m_a", 0.0), ("resistance_ohm", -1.0), ("gear_ratio", math.nan), ("viscous_drag_n_m_s_rad", -1e-6)],
)
def test_bad_constants_are_named(field, value):
    from dataclasses import replace

    with pytest.raises(ValueError, match=field):
        DCMotor(replace(arm_motor(), **{field: value}))
    with pytest.raises(ValueError, match="radius_m"):
        DCMotor.pulley(cart_motor(), 0.0)
