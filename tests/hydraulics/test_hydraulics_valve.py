"""Orifice flows (eq. 5.135-5.137), saturation, leakage and the spool discretisation."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.linalg import expm

from hydraulics.params import ValveParams
from hydraulics.valve import (
    orifice_flows,
    pressure_drop_function,
    saturate_command,
    selective,
    spool_transition,
    valve_leakage_flows,
)

P_S, P_R = 200e5, 3e5
C = 2.1e-8  # Table 6.2
VALVE = ValveParams()


def test_pressure_drop_function_and_selective():
    assert pressure_drop_function(4.0) == 2.0
    assert pressure_drop_function(-9.0) == -3.0
    assert pressure_drop_function(0.0) == 0.0
    assert selective(1e-300) == 1.0 and selective(0.0) == 0.0 and selective(-1.0) == 0.0


@pytest.mark.parametrize("u", [10.0, 6.5, 0.3, -0.3, -6.5, -10.0])
@pytest.mark.parametrize(
    "p_a, p_b",
    [
        (50e5, 120e5),   # p_r < p_a, p_b < p_s: normal
        (210e5, 1e5),    # p_a > p_s (backflow into P), p_b < p_r (suction from T)
        (1e5, 215e5),    # p_a < p_r, p_b > p_s
        (-0.5e5, 150e5),  # below atmospheric
    ],
)
def test_orifice_flows_sign_and_magnitude(u, p_a, p_b):
    q_a, q_b = orifice_flows(u, p_a, p_b, P_S, P_R, VALVE)
    if u > 0:  # P->A, B->T
        dpa, dpb = P_S - p_a, p_b - P_R
        exp_a = C * u * math.copysign(math.sqrt(abs(dpa)), dpa)
        exp_b = -C * u * math.copysign(math.sqrt(abs(dpb)), dpb)
        # Flow into A iff p_a < p_s; out of B iff p_b > p_r.
        assert (q_a > 0) == (p_a < P_S)
        assert (q_b < 0) == (p_b > P_R)
    else:  # P->B, A->T
        dpa, dpb = p_a - P_R, P_S - p_b
        exp_a = C * u * math.copysign(math.sqrt(abs(dpa)), dpa)
        exp_b = -C * u * math.copysign(math.sqrt(abs(dpb)), dpb)
        assert (q_a < 0) == (p_a > P_R)
        assert (q_b > 0) == (p_b < P_S)
    assert q_a == pytest.approx(exp_a, rel=1e-14)
    assert q_b == pytest.approx(exp_b, rel=1e-14)


def test_orifice_magnitude_against_valve_rating():
    # 10 V, 35 bar per edge: 2.1e-7 * sqrt(3.5e6) = 3.93e-4 m³/s = 23.6 L/min.
    q_a, _ = orifice_flows(10.0, P_S - 35e5, P_R, P_S, P_R, VALVE)
    assert q_a * 60e3 == pytest.approx(23.57, abs=0.01)


def test_zero_flow_at_zero_command():
    for p_a, p_b in [(0.0, 0.0), (50e5, 150e5), (220e5, -0.9e5)]:
        assert orifice_flows(0.0, p_a, p_b, P_S, P_R, VALVE) == (0.0, 0.0)


def test_continuity_at_zero_command_and_zero_pressure_drop():
    p_a, p_b = 80e5, 60e5
    for eps in (1e-6, 1e-9, 1e-12):
        for u in (eps, -eps):
            q_a, q_b = orifice_flows(u, p_a, p_b, P_S, P_R, VALVE)
            bound = C * eps * math.sqrt(P_S)
            assert abs(q_a) <= bound and abs(q_b) <= bound
    # Across Δp = 0 on every open edge: |Q| <= c |u| sqrt(ε) on both sides.
    for eps in (1.0, 1e-4, 1e-8):
        for sgn in (1.0, -1.0):
            ps_eps, pr_eps = P_S + sgn * eps, P_R + sgn * eps
            qa, _ = orifice_flows(10.0, ps_eps, p_b, P_S, P_R, VALVE)
            _, qb = orifice_flows(10.0, p_a, pr_eps, P_S, P_R, VALVE)
            qa2, _ = orifice_flows(-10.0, pr_eps, p_b, P_S, P_R, VALVE)
            _, qb2 = orifice_flows(-10.0, p_a, ps_eps, P_S, P_R, VALVE)
            # the representable Δp (P_S + 1e-8 is not exact in binary)
            ds, dr = abs(ps_eps - P_S), abs(pr_eps - P_R)
            for q, d in ((qa, ds), (qb, dr), (qa2, dr), (qb2, ds)):
                assert abs(q) == pytest.approx(C * 10.0 * math.sqrt(d), rel=1e-12)
                assert abs(q) <= C * 10.0 * math.sqrt(2 * eps)
    assert orifice_flows(10.0, P_S, P_R, P_S, P_R, VALVE) == (0.0, -0.0)


def test_command_saturation():
    assert orifice_flows(15.0, 50e5, 50e5, P_S, P_R, VALVE) == orifice_flows(10.0, 50e5, 50e5,
                                                                           P_S, P_R, VALVE)
    assert saturate_command(-99.0) == -10.0
    assert saturate_command(3.0) == 3.0
    with pytest.raises(ValueError, match="NaN"):
        saturate_command(float("nan"))


def test_valve_leakage_flows():
    v = ValveParams(valve_leakage_m3_per_s_pa=1e-13)
    qa, qb = valve_leakage_flows(50e5, 150e5, P_S, P_R, v)
    # By hand: laminar leakage in from P, out to T: 1e-13 · ((200 − 50) − (50 − 3)) bar = 1e-13 · 103e5,
    # and 1e-13 · ((200 − 150) − (150 − 3)) bar = −1e-13 · 97e5 (m³/s).
    assert qa == pytest.approx(1.03e-6, rel=1e-12)
    assert qb == pytest.approx(-0.97e-6, rel=1e-12)
    assert valve_leakage_flows(50e5, 150e5, P_S, P_R) == (0.0, 0.0)


@pytest.mark.parametrize("h", [1e-4, 1e-3, 2e-3, 0.05])
def test_spool_transition_is_exact(h):
    w, zeta = 2 * math.pi * 100.0, 0.7
    a11, a12, b1, a21, a22, b2, m1, m2, m3 = spool_transition(w, zeta, h)
    a = np.array([[0.0, 1.0], [-w * w, -2 * zeta * w]])
    e = expm(a * h)
    assert np.allclose([[a11, a12], [a21, a22]], e, rtol=1e-12, atol=1e-12 * w)
    x0, v0, u = 1.5, -200.0, 7.0

    def f(t, y):
        return [y[1], w * w * (u - y[0]) - 2 * zeta * w * y[1], y[0]]

    sol = solve_ivp(f, (0, h), [x0, v0, 0.0], method="DOP853", rtol=1e-12, atol=1e-12)
    xe, ve, integral = sol.y[:, -1]
    assert a11 * x0 + a12 * v0 + b1 * u == pytest.approx(xe, rel=1e-9, abs=1e-10)
    assert a21 * x0 + a22 * v0 + b2 * u == pytest.approx(ve, rel=1e-9, abs=1e-7)
    assert m1 * x0 + m2 * v0 + m3 * u == pytest.approx(integral / h, rel=1e-9, abs=1e-10)


def test_spool_transition_settles_to_command():
    a11, a12, b1, *_ = spool_transition(2 * math.pi * 100.0, 0.7, 1.0)
    assert b1 == pytest.approx(1.0, abs=1e-12) and abs(a11) < 1e-12


@pytest.mark.parametrize("args", [(0.0, 0.7, 1e-3), (600.0, -1.0, 1e-3), (600.0, 0.7, 0.0),
                                  (600.0, 0.7, float("nan"))])
def test_spool_transition_rejects_bad_input(args):
    with pytest.raises(ValueError):
        spool_transition(*args)
