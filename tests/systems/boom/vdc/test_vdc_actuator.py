"""systems.boom.controllers.vdc.actuator: valve inverse (5.142-5.148), u_fd (5.149), friction compensation (5.129-5.131)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hydraulics.friction import friction_force
from hydraulics.params import HydraulicsParams
from hydraulics.valve import orifice_flows
from systems.boom.controllers.vdc.actuator import ActuatorController, ValveModel, valve_forward, valve_gains, valve_inverse
from systems.boom.controllers.vdc.gains import SignalConditioning, VDCGains, VDCOptions

HP = HydraulicsParams()
VM = ValveModel.from_params(HP)
P_S = HP.supply.supply_pressure_pa
P_R = HP.supply.return_pressure_pa
NO_FILTERS = SignalConditioning(gma_p_s=False, gma_p_a=False, gma_p_b=False, gma_f_p=False, gma_f_pr=False,
                                gma_xdot_r=False, gma_xdot=False)


@pytest.fixture()
def rng() -> np.random.Generator:
    return np.random.default_rng(5148)


def test_valve_inverse_inverts_5_142_both_signs(rng):
    for _ in range(3000):
        u = float(rng.uniform(-10.0, 10.0))
        p_a, p_b = (float(v) for v in rng.uniform(-20e5, 240e5, 2))  # includes out-of-range readings
        p_s = float(rng.uniform(150e5, 210e5))
        x = float(rng.uniform(-0.02, 0.32))  # includes beyond the stroke ends
        u_f = valve_forward(VM, u, p_a, p_b, p_s, x)
        assert math.copysign(1.0, u_f) == math.copysign(1.0, u) or u == 0.0
        assert valve_inverse(VM, u_f, p_a, p_b, p_s, x) == pytest.approx(u, rel=1e-12, abs=1e-15)


def test_valve_gains_match_printed_form_inside_range(rng):
    """Inside [p_r, p_s] and the stroke, D± are eq. 5.145-5.146 with the effective lengths."""
    for _ in range(200):
        p_a, p_b = (float(v) for v in rng.uniform(P_R, P_S, 2))
        x = float(rng.uniform(0.0, 0.3))
        xa = (HP.cylinder.dead_volume_a_m3 + VM.area_a * x) / VM.area_a
        xb = (HP.cylinder.dead_volume_b_m3 + VM.area_b * (VM.stroke - x)) / VM.area_b
        c = HP.valve
        d_pos = c.c_p1 * math.sqrt(P_S - p_a) / xa + c.c_n2 * math.sqrt(p_b - P_R) / xb
        d_neg = c.c_n1 * math.sqrt(p_a - P_R) / xa + c.c_p2 * math.sqrt(P_S - p_b) / xb
        got = valve_gains(VM, p_a, p_b, P_S, x)
        assert got[0] == pytest.approx(max(d_pos, VM.d_min), rel=1e-12)
        assert got[1] == pytest.approx(max(d_neg, VM.d_min), rel=1e-12)


def test_univalence_guard():
    # p_a = p_s and p_b = p_r: D+ = 0 as printed; the guard keeps it at d_min > 0.
    d_pos, d_neg = valve_gains(VM, P_S, P_R, P_S, 0.0)
    assert d_pos == VM.d_min > 0.0 and d_neg > VM.d_min
    d_pos, d_neg = valve_gains(VM, P_R, P_S, P_S, 0.3)
    assert d_neg == VM.d_min and d_pos > VM.d_min
    # supply collapsed below return: still finite and positive
    assert all(d >= VM.d_min for d in valve_gains(VM, 1e5, 1e5, 0.0, 0.1))
    xa, xb = VM.effective_lengths(0.0)
    assert xa > 0.0 and xb > VM.stroke
    xa, xb = VM.effective_lengths(10.0)
    assert xb == pytest.approx(VM.len_b0) and xa == pytest.approx(VM.len_a0 + VM.stroke)


def test_fp_rate_equation_with_effective_lengths(rng):
    """β[u_f - (A_a/x_a + A_b/x_b) ẋ] = A_a ṗ_a - A_b ṗ_b for the true chamber volumes (5.138-5.141)."""
    beta = HP.fluid.bulk_modulus_pa
    for _ in range(200):
        u = float(rng.uniform(-10.0, 10.0))
        p_a, p_b = (float(v) for v in rng.uniform(P_R, P_S, 2))
        x = float(rng.uniform(0.0, 0.3))
        xdot = float(rng.normal(0.0, 0.05))
        q_a, q_b = orifice_flows(u, p_a, p_b, P_S, P_R, HP.valve)
        v_a = HP.cylinder.dead_volume_a_m3 + VM.area_a * x
        v_b = HP.cylinder.dead_volume_b_m3 + VM.area_b * (VM.stroke - x)
        dpa = beta / v_a * (q_a - VM.area_a * xdot)  # 5.138 with the true volume
        dpb = beta / v_b * (q_b + VM.area_b * xdot)  # 5.139
        xa, xb = VM.effective_lengths(x)
        u_f = valve_forward(VM, u, p_a, p_b, P_S, x)
        if min(valve_gains(VM, p_a, p_b, P_S, x)) <= VM.d_min:
            continue
        lhs = beta * (u_f - (VM.area_a / xa + VM.area_b / xb) * xdot)  # 5.141
        assert lhs == pytest.approx(VM.area_a * dpa - VM.area_b * dpb, rel=1e-9)


def test_u_fd_composition_and_saturation():
    gains = VDCGains()
    act = ActuatorController(HP, gains, conditioning=NO_FILTERS, options=VDCOptions(friction_compensation=False))
    x, p_a, p_b = 0.12, 70e5, 25e5
    f_p = VM.area_a * p_a - VM.area_b * p_b
    out = None
    for f_cr in (4000.0, 4000.0, 4000.0, 4000.0, 4000.0, 4000.0, 4500.0):
        out = act.step(f_cr, 0.02, 0.01, x, p_a, p_b, P_S)
    xa, xb = VM.effective_lengths(x)
    assert out.f_pr == 4500.0 and out.f_f == 0.0
    assert out.f_pr_dot == pytest.approx(5.0 * 500.0 / (35.0 * 0.002))  # eq. 6.2 of a 500 N step
    expected = (out.f_pr_dot / VM.beta + (VM.area_a / xa + VM.area_b / xb) * 0.01
                + gains.k_fp * (4500.0 - f_p) + gains.k_x * (0.02 - 0.01))  # 5.149
    assert out.u_fd == pytest.approx(expected, rel=1e-12)
    assert out.u_raw == pytest.approx(valve_inverse(VM, expected, p_a, p_b, P_S, x), rel=1e-12)
    assert out.u == out.u_raw and out.saturated == 0.0
    big = act.step(1e6, 1.0, 0.0, x, p_a, p_b, P_S)
    assert big.u == 10.0 and big.saturated == 1.0
    small = act.step(-1e6, -1.0, 0.0, x, p_a, p_b, P_S)
    assert small.u == -10.0 and small.saturated == 1.0


def test_friction_compensation_reuses_hydraulics(rng):
    act = ActuatorController(HP, VDCGains(), conditioning=NO_FILTERS)
    for _ in range(300):
        xdot = float(rng.normal(0.0, 0.02))
        out = act.step(float(rng.normal(3000.0, 2000.0)), 0.0, xdot, 0.1, 60e5, 20e5, P_S)
        f_d = out.f_pr - out.f_f
        expect = friction_force(out.z, xdot, out.xdot_tilde, f_d, HP.friction)
        assert out.f_f == pytest.approx(expect, rel=1e-12, abs=1e-9)
    # at standstill the presliding term pushes ±k_f in the direction of F_d = f_cr (5.123-5.124)
    act = ActuatorController(HP, VDCGains(), conditioning=NO_FILTERS)
    out = act.step(5000.0, 0.0, 0.0, 0.1, 60e5, 20e5, P_S)
    assert out.f_f == pytest.approx(HP.friction.k_fp_n * 5000.0 / (1.0 + 5000.0), rel=1e-12)


def test_filters_are_switchable():
    on = ActuatorController(HP, VDCGains())
    off = ActuatorController(HP, VDCGains(), conditioning=NO_FILTERS)
    for k in range(50):
        p_a = 60e5 if k < 25 else 80e5
        a = on.step(3000.0, 0.0, 0.0, 0.1, p_a, 20e5, P_S)
        b = off.step(3000.0, 0.0, 0.0, 0.1, p_a, 20e5, P_S)
    assert b.p_a == 80e5 and 60e5 < a.p_a < 80e5
    alpha = 0.04
    assert a.p_a == pytest.approx(80e5 - 20e5 * (1 - alpha) ** 25, rel=1e-12)  # eq. 6.3
