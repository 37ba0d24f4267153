"""The per-step actuator update coupled to simple 1-DOF masses, limits, bookkeeping, API."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest
from scipy.optimize import brentq

from hydraulics import (
    STATE_FIELDS,
    HydraulicActuator,
    HydraulicsParams,
    SupplyParams,
    ValveParams,
    chamber_volumes_m3,
    make_step_function,
    orifice_flows,
)
from hydraulics.params import ATMOSPHERIC_PRESSURE_PA, CylinderParams

PAR = HydraulicsParams()
CYL = PAR.cylinder
A_A, A_B, STROKE = CYL.piston_area_a_m2, CYL.piston_area_b_m2, CYL.stroke_m
P_S, P_R = PAR.supply.supply_pressure_pa, PAR.supply.return_pressure_pa
RELIEF, FLOOR = PAR.supply.relief_pressure_pa, PAR.fluid.cavitation_pressure_pa
BETA = PAR.fluid.bulk_modulus_pa


def _mass_run(act, u_of_t, mass_kg, load_n, x0, t_end, dt, stops=True):
    """Cylinder + equivalent mass with a constant load (semi-implicit Euler, one-step lag)."""
    x, v = x0, 0.0
    f = act.force_output_n
    n = int(round(t_end / dt))
    rec = np.empty((n, 5))
    for k in range(n):
        f_next = act.step(u_of_t(k * dt), x, v, dt)
        v += (f - load_n) / mass_kg * dt
        x += v * dt
        if stops:  # hard end stops
            if x < 0.0:
                x, v = 0.0, max(v, 0.0)
            elif x > STROKE:
                x, v = STROKE, min(v, 0.0)
        f = f_next
        rec[k] = x, v, act.p_a_pa, act.p_b_pa, f
    return rec


def _hold_pressures(load_n, p_b=20e5):
    return (load_n + A_B * p_b) / A_A, p_b


def test_steady_extension_speed_matches_orifice_force_balance():
    load, u, mass = 3000.0, 1.0, 500.0
    fr = PAR.friction

    def friction(v):
        lam = 1.0 / (1.0 + (fr.delta1_s_per_m * v) ** 3)
        return (1 - lam) * (fr.k_cp_n + fr.k_vp_n_s_per_m * fr.phi * v) + lam * fr.k_fp_n

    def balance(v):  # Q_a = A_a ẋ, Q_b = -A_b ẋ, f_p = F_load + f_f
        p_a = P_S - (A_A * v / (PAR.valve.c_p1 * u)) ** 2
        p_b = P_R + (A_B * v / (PAR.valve.c_n2 * u)) ** 2
        return A_A * p_a - A_B * p_b - load - friction(v)

    v_ss = brentq(balance, 1e-4, 1.0, xtol=1e-14)
    p_a0, p_b0 = _hold_pressures(load)
    act = HydraulicActuator(PAR, p_a_pa=p_a0, p_b_pa=p_b0)
    rec = _mass_run(act, lambda t: u, mass, load, 0.02, 2.5, 1e-3, stops=False)
    tail = rec[-200:]
    assert 0.05 < v_ss < 0.2
    # measured: speed -5.5e-8, ripple 1.8e-6 of v_ss; pressures +6.6e-8 / -1.6e-7
    assert tail[:, 1].mean() == pytest.approx(v_ss, rel=2e-7)
    assert np.ptp(tail[:, 1]) < 1e-5 * v_ss  # settled
    assert tail[-1, 2] == pytest.approx(P_S - (A_A * v_ss / (PAR.valve.c_p1 * u)) ** 2, rel=5e-7)
    assert tail[-1, 3] == pytest.approx(P_R + (A_B * v_ss / (PAR.valve.c_n2 * u)) ** 2, rel=5e-7)


@pytest.mark.parametrize("dt", [0.5e-3, 1e-3, 2e-3])
@pytest.mark.parametrize("mass_kg", [2000.0, 20000.0])
@pytest.mark.parametrize("spool", [True, False])
def test_bang_bang_into_end_stops_stays_physical(dt, mass_kg, spool):
    par = HydraulicsParams(valve=ValveParams(spool_dynamics=spool))
    p_a0, p_b0 = _hold_pressures(5300.0, 60e5)
    act = HydraulicActuator(par, p_a_pa=p_a0, p_b_pa=p_b0)
    period = 2.0 if mass_kg < 1e4 else 1.0
    rec = _mass_run(act, lambda t: 10.0 if (t % period) < 0.5 * period else -10.0, mass_kg,
                    5300.0, 0.1, 4.0, dt)
    assert np.isfinite(rec).all()
    p = rec[:, 2:4]
    assert p.min() >= FLOOR and p.min() + ATMOSPHERIC_PRESSURE_PA > 0.0  # absolute > 0
    assert p.max() <= RELIEF
    if mass_kg < 1e4:  # driven into both end stops and held there
        assert rec[:, 0].min() == 0.0 and rec[:, 0].max() == STROKE
        assert p.max() == pytest.approx(P_S, rel=1e-9)  # blocked at a stop: p -> p_s
    else:  # the heavy mass overshoots the valve: cavitation on the suction side
        assert p.min() == FLOOR


def test_positions_outside_the_stroke_are_not_singular():
    act = HydraulicActuator(PAR, p_a_pa=50e5, p_b_pa=50e5)
    for k in range(4000):
        t = k * 1e-3
        x = 0.15 + 0.25 * math.sin(2 * math.pi * t)  # -0.1 .. 0.4 m
        xdot = 0.25 * 2 * math.pi * math.cos(2 * math.pi * t)
        f = act.step(10.0 * math.copysign(1.0, xdot), x, xdot, 1e-3)
        assert math.isfinite(f) and FLOOR <= act.p_a_pa <= RELIEF and FLOOR <= act.p_b_pa <= RELIEF
    v_a, v_b = chamber_volumes_m3(PAR, -1.0)
    assert v_a == CYL.dead_volume_a_m3 and v_b == CYL.dead_volume_b_m3 + A_B * STROKE


def _prescribed_sine(act, par, n, dt, u_amp=4.0):
    """Prescribed motion, piecewise linear (x_{k+1} = x_k + ẋ_k dt, as the step assumes), with
    ẋ_k = 0.2 sin(2t) m/s and a command in phase with it; returns (x_k, ẋ_k), u_k, p_k."""
    xs, us, ps = [], [], [(act.p_a_pa, act.p_b_pa)]
    x = 0.05
    for k in range(n):
        t = k * dt
        xdot = 0.2 * math.sin(2.0 * t)
        u = u_amp * math.sin(2.0 * t) * (1.0 + 0.2 * math.sin(17.0 * t))
        act.step(u, x, xdot, dt)
        xs.append((x, xdot))
        us.append(u)
        ps.append((act.p_a_pa, act.p_b_pa))
        x += xdot * dt
    return xs, us, np.array(ps)


@pytest.mark.parametrize("leak, u_amp", [(False, 4.0), (True, 4.0), (False, 1.0)])
def test_volume_conservation_bookkeeping(leak, u_amp):
    """∫Q dt (orifice + leakage + limits) = ΔV + Σ (V/β) Δp, per chamber, to round-off."""
    valve = ValveParams(spool_dynamics=False, valve_leakage_m3_per_s_pa=1e-13 if leak else 0.0)
    cyl = CylinderParams(piston_leakage_m3_per_s_pa=5e-14 if leak else 0.0)
    par = HydraulicsParams(valve=valve, cylinder=cyl)
    act = HydraulicActuator(par, p_a_pa=80e5, p_b_pa=60e5)
    dt, n = 1e-3, 3000
    xs, _, ps = _prescribed_sine(act, par, n, dt, u_amp)
    comp_a = comp_b = 0.0
    for k, (x, xdot) in enumerate(xs):
        v_a, v_b = chamber_volumes_m3(par, x + 0.5 * xdot * dt)  # one sub-step: V at midpoint
        comp_a += v_a * (ps[k + 1, 0] - ps[k, 0]) / BETA
        comp_b += v_b * (ps[k + 1, 1] - ps[k, 1]) / BETA
    x_end = xs[-1][0] + xs[-1][1] * dt
    dv_a = A_A * (x_end - xs[0][0])
    dv_b = -A_B * (x_end - xs[0][0])
    in_a = act.volume_orifice_a_m3 + act.volume_leakage_a_m3 + act.volume_limit_a_m3
    in_b = act.volume_orifice_b_m3 + act.volume_leakage_b_m3 + act.volume_limit_b_m3
    scale = A_A * 0.2  # the swept volume
    assert in_a == pytest.approx(dv_a + comp_a, abs=1e-12 * scale)
    assert in_b == pytest.approx(dv_b + comp_b, abs=1e-12 * scale)
    if leak:
        assert act.volume_leakage_a_m3 != 0.0 and act.volume_leakage_b_m3 != 0.0
    if u_amp < 2.0:  # too little valve for the motion: both chambers cavitate in turn
        assert act.volume_limit_a_m3 > 0.0 and act.volume_limit_b_m3 > 0.0


def test_volume_conservation_against_independent_orifice_quadrature():
    """Trapezoidal ∫Q_a dt of eq. 5.136 at the step pressures vs ΔV_a + ∫ V_a/β dp_a."""
    par = HydraulicsParams(valve=ValveParams(spool_dynamics=False))
    act = HydraulicActuator(par, p_a_pa=80e5, p_b_pa=60e5)
    dt, n = 2.5e-4, 8000
    xs, us, ps = _prescribed_sine(act, par, n, dt)
    q_int_a = q_int_b = q_abs = 0.0
    comp_a = comp_b = 0.0
    for k, (x, xdot) in enumerate(xs):
        qa0, qb0 = orifice_flows(us[k], ps[k, 0], ps[k, 1], P_S, P_R, par.valve)
        qa1, qb1 = orifice_flows(us[k], ps[k + 1, 0], ps[k + 1, 1], P_S, P_R, par.valve)
        q_int_a += 0.5 * (qa0 + qa1) * dt
        q_int_b += 0.5 * (qb0 + qb1) * dt
        q_abs += 0.5 * (abs(qa0) + abs(qa1)) * dt
        v_a, v_b = chamber_volumes_m3(par, x + 0.5 * xdot * dt)
        comp_a += v_a * (ps[k + 1, 0] - ps[k, 0]) / BETA
        comp_b += v_b * (ps[k + 1, 1] - ps[k, 1]) / BETA
    x_end = xs[-1][0] + xs[-1][1] * dt
    assert act.volume_limit_a_m3 == 0.0 and act.volume_limit_b_m3 == 0.0
    assert q_int_a == pytest.approx(A_A * (x_end - xs[0][0]) + comp_a, abs=1e-7 * q_abs)
    assert q_int_b == pytest.approx(-A_B * (x_end - xs[0][0]) + comp_b, abs=1e-7 * q_abs)
    assert act.volume_orifice_a_m3 == pytest.approx(q_int_a, abs=1e-7 * q_abs)


def test_pump_flow_limit_sags_the_supply_pressure():
    q_max = 1e-4  # 6 L/min instead of 260 L/min, so that the default valve hits it
    par = HydraulicsParams(supply=SupplyParams(pump_flow_limit_m3_per_s=q_max),
                           valve=ValveParams(spool_dynamics=False))
    act = HydraulicActuator(par, p_a_pa=100e5, p_b_pa=50e5)
    dt, sagged = 1e-3, 0
    for k in range(300):
        before = act.volume_orifice_a_m3
        act.step(10.0, 0.05 + 0.2 * k * dt, 0.2, dt)  # demand A_a ẋ = 1.9e-4 m³/s > q_max
        assert act.volume_orifice_a_m3 - before <= q_max * dt * (1 + 1e-9)
        if act.supply_pressure_effective_pa < P_S:
            sagged += 1
    assert sagged > 200
    assert act.p_a_pa == FLOOR  # the pump cannot follow: the piston side cavitates
    # Default parameters: the valve can never draw 260 L/min, p_s stays put.
    act = HydraulicActuator(PAR, p_a_pa=100e5, p_b_pa=50e5)
    act.step(10.0, 0.05, 0.5, 1e-3)
    assert act.supply_pressure_effective_pa == P_S


def test_no_creep_of_the_stuck_cylinder_with_the_valve_closed():
    load = 5300.0
    p_a0, p_b0 = _hold_pressures(load + 300.0, 60e5)  # 300 N net force, valve closed
    act = HydraulicActuator(PAR, p_a_pa=p_a0, p_b_pa=p_b0)
    dt = 1e-3
    rec = _mass_run(act, lambda t: 0.0, 2000.0, load, 0.1, 6.0, dt, stops=False)
    dx = rec[:, 0] - 0.1
    means = [dx[int(a / dt):int((a + 1) / dt)].mean() for a in (1.0, 3.0, 5.0)]
    k_oil = act.hydraulic_stiffness_n_per_m(0.1)
    static = 300.0 / (k_oil + PAR.friction.k_fp_n / PAR.friction.z_ss_m)
    assert 0.0 < max(means) <= 300.0 / k_oil
    assert abs(means[2] - means[0]) < 0.05 * static
    assert np.max(np.abs(dx)) < 2.5 * 300.0 / k_oil


def test_pure_function_matches_the_class():
    step = make_step_function(PAR)
    act = HydraulicActuator(PAR, p_a_pa=70e5, p_b_pa=40e5)
    state = act.state
    assert len(state) == len(STATE_FIELDS)
    rng = np.random.default_rng(3)
    x = 0.1
    for _ in range(500):
        u = float(rng.choice([-10.0, 10.0, 0.0, 2.5]))
        xdot = float(rng.normal(0.0, 0.1))
        f1 = act.step(u, x, xdot, 1e-3)
        state, f2 = step(state, u, x, xdot, 1e-3)
        assert f1 == f2 and state == act.state
        x = min(max(x + xdot * 1e-3, 0.0), STROKE)


def test_force_is_pressure_force_minus_friction():
    act = HydraulicActuator(PAR, p_a_pa=70e5, p_b_pa=40e5)
    f = act.step(3.0, 0.1, 0.05, 1e-3)
    assert act.force_pressure_n == pytest.approx(A_A * act.p_a_pa - A_B * act.p_b_pa, rel=1e-15)
    assert f == act.force_output_n == pytest.approx(act.force_pressure_n - act.force_friction_n)
    assert act.force_output_n > 0.0  # extends


@pytest.mark.parametrize("args", [
    (float("nan"), 0.1, 0.0, 1e-3), (1.0, float("inf"), 0.0, 1e-3), (1.0, 0.1, float("nan"), 1e-3),
    (1.0, 0.1, 0.0, 0.0), (1.0, 0.1, 0.0, -1e-3), (1.0, 0.1, 0.0, float("nan")),
])
def test_step_rejects_bad_input(args):
    act = HydraulicActuator(PAR)
    with pytest.raises(ValueError, match="step needs"):
        act.step(*args)


def test_constructor_and_reset_validation():
    with pytest.raises(ValueError, match="params"):
        HydraulicActuator(object())
    with pytest.raises(ValueError, match="p_a_pa"):
        HydraulicActuator(PAR, p_a_pa=300e5)
    with pytest.raises(ValueError, match="p_b_pa"):
        HydraulicActuator(PAR, p_b_pa=-2e5)
    with pytest.raises(ValueError, match="spool_substep_v"):
        HydraulicActuator(PAR, spool_substep_v=0.0)
    with pytest.raises(ValueError, match="min_substeps"):
        HydraulicActuator(PAR, min_substeps=20, max_substeps=16)
    act = HydraulicActuator(PAR)
    with pytest.raises(ValueError, match="presliding_deflection_m"):
        act.reset(presliding_deflection_m=1.0)
    with pytest.raises(ValueError, match="xdot_filtered_m_s"):
        act.reset(xdot_filtered_m_s=-1.0)
    assert act.p_a_pa == P_R and act.p_b_pa == P_R  # vented by default


def test_command_jumps_use_substeps_and_steady_commands_do_not():
    act = HydraulicActuator(PAR, p_a_pa=50e5, p_b_pa=50e5)
    act.step(10.0, 0.1, 0.0, 1e-3)
    assert act.substeps > 1
    for _ in range(100):
        act.step(10.0, 0.1, 0.0, 1e-3)
    assert act.substeps == 1


def test_package_does_not_import_mujoco():
    code = ("import sys, hydraulics, hydraulics.bench, hydraulics.reference; "
            "assert 'mujoco' not in sys.modules, 'mujoco imported'")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_long_hold_with_the_spool_decaying_to_zero_stays_finite():
    """u = 0 for minutes: the spool decays through tiny values (q/g must not overflow)."""
    act = HydraulicActuator(PAR, p_a_pa=70e5, p_b_pa=40e5)
    act.step(5.0, 0.1, 0.0, 1e-3)
    for _ in range(200000):  # 200 s at 1 ms
        act.step(0.0, 0.1, 1e-4, 1e-3)
        if act.spool_position_v == 0.0:
            break
    assert act.spool_position_v == 0.0 and act.spool_velocity_v_per_s == 0.0
    for xm in (1e-300, 5e-324, -1e-310):  # subnormal spool positions
        act.reset(p_a_pa=70e5, p_b_pa=40e5, spool_position_v=xm)
        f = act.step(xm, 0.1, 0.01, 1e-3)
        assert math.isfinite(f) and math.isfinite(act.p_a_pa) and math.isfinite(act.p_b_pa)


#: The oil-column stiffness β (A_a² / V_a + A_b² / V_b) by hand: A_a = 962.113 mm², A_b = 471.239 mm²,
#: dead volume 80.8822 cm³ per side, V_a = 80.8822 + 0.9621 x[mm] cm³, V_b = 80.8822 + 0.4712 (300 − x[mm]) cm³:
#: x = 0: V_a = 80.882, V_b = 222.254 cm³; x = 150 mm: 225.199, 151.568 cm³; x = 300 mm: 369.516, 80.882 cm³.
HAND_STIFFNESS_N_PER_M = {0.0: 1.493246e7, 0.15: 6.690644e6, 0.3: 6.300736e6}


@pytest.mark.parametrize("x", sorted(HAND_STIFFNESS_N_PER_M))
def test_hydraulic_stiffness(x):
    act = HydraulicActuator(PAR, p_a_pa=70e5, p_b_pa=40e5)
    assert act.hydraulic_stiffness_n_per_m(x) == pytest.approx(HAND_STIFFNESS_N_PER_M[x], rel=3e-6)
    # Second method: the force the simulated chambers push back with, valve closed, piston moved by
    # 0.1 µm in one step (V at the step midpoint: the secant differs from the tangent by ~1e-6).
    par = HydraulicsParams(valve=ValveParams(spool_dynamics=False))
    act = HydraulicActuator(par, p_a_pa=70e5, p_b_pa=40e5)
    dx = 1e-7 if x < 0.3 else -1e-7
    f0 = A_A * act.p_a_pa - A_B * act.p_b_pa
    act.step(0.0, x, dx / 1e-3, 1e-3)
    assert -(act.force_pressure_n - f0) / dx == pytest.approx(HAND_STIFFNESS_N_PER_M[x], rel=3e-6)
