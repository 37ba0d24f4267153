"""systems.boom.studies.feasibility: the actuator's limits and the feasibility of sine references.

Each check compares the model with something computed another way: the
MuJoCo + hydraulics plant (open-loop valve steps, static holding force), the
orifice equations solved numerically, the FE beam integrated in time, the
closed-form inertia of the beam, the analytic cantilever frequency, the
chain's kinetic energy from :mod:`systems.boom.controllers.vdc.kinematics`, and a stiff ODE solver
for the chamber pressure level.  Tolerances are a few times the error
measured when the test was written (noted at each assertion).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.integrate
import scipy.optimize

import fem
from hydraulics.params import HydraulicsParams
from hydraulics.valve import orifice_flows
from systems.boom.params import BoomParams, ClosedChainBodies, ClosedChainGeometry
from fem.constants import GRAVITY_M_S2
from systems.boom.controllers.vdc.actuator import ValveModel, valve_inverse
from systems.boom.studies.feasibility import ActuatorLimits, AmplitudeLimit, SineFeasibility, actuator_limits
from systems.boom.controllers.vdc.kinematics import ClosedChainKinematics

HP = HydraulicsParams()
GEO = ClosedChainGeometry()
BOOM = BoomParams()
BODIES = ClosedChainBodies()
SF = SineFeasibility.from_params(HP, GEO, BOOM, BODIES)
LIM = SF.limits()
THETA0 = math.radians(50.0)
P_S = HP.supply.supply_pressure_pa
P_R = HP.supply.return_pressure_pa


# -- (a) flow-limited piston speed against the MuJoCo + hydraulics plant ------------


@pytest.fixture(scope="module")
def full_opening_run():
    from scenarios.runner import RunConfig, run

    return run(RunConfig("valve-step", options={"u_v": 10.0}, write=False, record=False))


@pytest.fixture(scope="module")
def half_volt_run():
    from scenarios.runner import RunConfig, run

    return run(RunConfig("valve-step", options={"u_v": 0.5}, write=False, record=False))


def _pressure_force(series) -> np.ndarray:
    return LIM.piston_area_a_m2 * series["p_a"] - LIM.piston_area_b_m2 * series["p_b"]


@pytest.mark.parametrize("direction", ["extend", "retract"])
def test_full_opening_speed_matches_the_plant(full_opening_run, direction):
    """±10 V from mid-stroke: the piston accelerates the boom at full opening until the
    end stop; over the last 0.15 s before the stop (0.4-0.7 m/s, quasi-steady flow) the
    plant's speed equals the model's full-opening speed at the plant's pressure force."""
    s = full_opening_run.series
    t, x, xd = s["t"], s["x"], s["xdot"]
    f_p = _pressure_force(s)
    if direction == "extend":
        t_open, reached, speed = 0.5, x >= 0.29, LIM.extend_speed_m_s
    else:
        t_open, reached, speed = 3.5, x <= 0.01, LIM.retract_speed_m_s
    t_stop = t[(t >= t_open) & reached][0]
    window = (t >= t_stop - 0.15) & (t < t_stop)
    model = speed(f_p[window])
    measured = np.abs(xd[window])
    assert measured.min() > 0.3  # a fast, flow-limited stroke
    rel = (measured - model) / model
    # measured: extend mean +1.4 %, max 1.5 %; retract mean +0.6 %, max 0.8 % (the
    # plant's chambers decompress as the force falls: that compressibility flow,
    # which the steady law excludes, is the difference)
    assert abs(float(np.mean(rel))) < 0.04
    assert float(np.max(np.abs(rel))) < 0.05


def test_half_volt_steady_speeds_match_the_plant(half_volt_run):
    """±0.5 V: steady extension and retraction speeds against the model's speed law
    at the measured pressure force (the speed is linear in the opening).

    The boom rides on the oil column and keeps oscillating in its first mode
    (~1.15 Hz, 0.87 s) at the start of each phase; the chambers' compressibility
    flow modulates the speed by ±4 % over that period.  Over the last 0.9 s of
    each phase (one period) it averages out; the scenario's own metric (the last
    0.5 s) keeps part of it.
    """
    s, m = half_volt_run.series, half_volt_run.metrics
    t, xd = s["t"], s["xdot"]
    f_p = _pressure_force(s)
    for end, speed, metric in ((2.0, LIM.extend_speed_m_s, m["extend_speed_m_s"]),
                               (5.0, LIM.retract_speed_m_s, -m["retract_speed_m_s"])):
        period = (t >= end - 0.9) & (t <= end)
        model = float(np.mean(speed(f_p[period], 0.5)))
        # measured: +0.08 % (extend), +0.08 % (retract)
        assert float(np.mean(np.abs(xd[period]))) == pytest.approx(model, rel=5e-3)
        window = (t >= end - 0.5) & (t <= end)
        # measured: +2.1 % and +0.8 % (part of a mode period)
        assert metric == pytest.approx(float(np.mean(speed(f_p[window], 0.5))), rel=0.05)
    # and 10 V is 20 times faster at the same force
    assert LIM.extend_speed_m_s(5000.0) == pytest.approx(20.0 * LIM.extend_speed_m_s(5000.0, 0.5), rel=1e-12)


# -- (b) stall forces and speeds by hand / from the orifice equations ---------------


def test_stall_forces_by_hand():
    a_a = math.pi / 4.0 * 0.035**2
    a_b = math.pi / 4.0 * (0.035**2 - 0.025**2)
    assert LIM.stall_force_extend_n == pytest.approx(200e5 * a_a - 3e5 * a_b, rel=1e-12)
    assert LIM.stall_force_retract_n == pytest.approx(200e5 * a_b - 3e5 * a_a, rel=1e-12)
    assert LIM.stall_force_extend_n == pytest.approx(19.1e3, abs=50.0)
    assert LIM.stall_force_retract_n == pytest.approx(9.14e3, abs=50.0)
    assert LIM.extend_speed_m_s(LIM.stall_force_extend_n) == 0.0
    assert LIM.retract_speed_m_s(-LIM.stall_force_retract_n) == 0.0
    # the valve's nominal size: 23.6 L/min per edge at 10 V and 35 bar
    assert LIM.rated_edge_flow_m3_per_s * 60e3 == pytest.approx(23.57, abs=0.01)


@pytest.mark.parametrize("force_n", [-4000.0, 0.0, 5000.0, 12000.0])
def test_speeds_solve_the_orifice_equations(force_n):
    """The steady speed from hydraulics.valve.orifice_flows, solved numerically."""
    a_a, a_b = LIM.piston_area_a_m2, LIM.piston_area_b_m2

    def residual(v: float, u: float) -> float:
        # p_a from the A-edge flow, p_b from the force; the B-edge flow must match
        def pa_from_flow(pa: float) -> float:
            pb = (a_a * pa - force_n) / a_b
            q_a, _ = orifice_flows(u, pa, pb, P_S, P_R, HP.valve)
            return q_a - a_a * v
        pa = scipy.optimize.brentq(pa_from_flow, -2000e5, 2000e5, xtol=1e-6)
        pb = (a_a * pa - force_n) / a_b
        _, q_b = orifice_flows(u, pa, pb, P_S, P_R, HP.valve)
        return q_b + a_b * v

    v_ext = scipy.optimize.brentq(residual, 1e-6, 2.0, args=(10.0,), xtol=1e-14)
    v_ret = -scipy.optimize.brentq(residual, -2.0, -1e-6, args=(-10.0,), xtol=1e-14)
    assert LIM.extend_speed_m_s(force_n) == pytest.approx(v_ext, rel=1e-9)
    assert LIM.retract_speed_m_s(force_n) == pytest.approx(v_ret, rel=1e-9)


def test_lever_arm_range_against_the_geometry():
    """∂x/∂θ by central differences of ClosedChainGeometry.cylinder_length (eq. 5.34)."""
    theta = np.linspace(LIM.theta_min_rad, LIM.theta_max_rad, 2001)
    h = 1e-6
    arm = np.array([(GEO.cylinder_length(t + h) - GEO.cylinder_length(t - h)) / (2 * h) for t in theta])
    assert LIM.lever_arm_min_m_per_rad == pytest.approx(arm.min(), rel=1e-6)
    assert LIM.lever_arm_max_m_per_rad == pytest.approx(arm.max(), rel=1e-6)
    assert LIM.theta_min_rad == pytest.approx(math.radians(22.68), abs=1e-9)
    assert LIM.theta_max_rad == pytest.approx(GEO.theta_at_stroke(0.3), abs=1e-9)
    assert isinstance(actuator_limits(HP, ClosedChainKinematics(GEO, HP.cylinder)), ActuatorLimits)


# -- (c) quasi-static force against the MuJoCo model's holding force ----------------


@pytest.fixture(scope="module")
def plant():
    from systems.boom.model import build_plant

    return build_plant()


@pytest.mark.parametrize("x_m", [0.0, 0.1, 0.2441, 0.3])
def test_very_slow_sine_needs_the_static_holding_force(plant, x_m):
    from systems.boom.model import static_state

    _, force = static_state(plant, x_m)
    theta = GEO.theta_at_stroke(x_m)
    amp = min(1e-6, theta - LIM.theta_min_rad if x_m > 0.0 else 0.0)
    cyc = SF.cycle(theta, amp, 1e-3)
    # sample 0: θ = θ0, θ̈ = 0, θ̇ ≈ 0; measured errors -0.12 % .. +0.06 %
    assert cyc.cylinder_force_n[0] == pytest.approx(force, rel=3e-3)


# -- (d) the beam's root moment under base rotation ----------------------------------


def test_rigid_limit_is_the_inertia_about_the_pivot():
    l0 = GEO.rod_pin_boom()[0]
    r = BOOM.total_length_m
    rho = BOOM.mass_per_length_kg_m
    by_hand = rho * (r**3 - l0**3) / 3.0 + BOOM.tip.mass_kg * r**2 + BOOM.tip.rotary_inertia_kg_m2
    assert SF.beam_root_inertia_kg_m2(0.0) == pytest.approx(by_hand, rel=1e-9)
    assert SF.beam_root_inertia_kg_m2(1e-4).real == pytest.approx(by_hand, rel=1e-6)


def test_root_moment_resonates_at_the_cantilever_frequency():
    """|J(ω)| peaks at the first clamped-free frequency of the beam with its tip body."""
    sf = SineFeasibility.from_params(HP, GEO, BOOM, BODIES, mode1_damping_ratio=0.01)
    beam = fem.BeamFE.from_boom(BOOM, GEO)
    w1 = fem.analytic.clamped_free_frequencies_rad_s(
        beam.length_m, beam.bending_stiffness_n_m2, beam.mass_per_length_kg_m,
        tip_mass_kg=beam.tip_mass_kg, tip_inertia_kg_m2=beam.tip_inertia_kg_m2, n_modes=1)[0]
    f1 = w1 / (2.0 * math.pi)
    peak = scipy.optimize.minimize_scalar(lambda f: -abs(sf.beam_root_inertia_kg_m2(f)),
                                          bounds=(0.9 * f1, 1.1 * f1), method="bounded",
                                          options={"xatol": 1e-7})
    # measured: -1.0e-4 (the peak of the damped response)
    assert peak.x == pytest.approx(f1, rel=3e-4)
    assert f1 == pytest.approx(1.18, abs=0.01)
    # far above the mode the tip stays behind: the undamped root inertia is a few
    # kg m², two orders below the rigid 1378 kg m²
    assert abs(sf.beam_root_inertia_kg_m2(10.0)) < 0.01 * sf.beam_rigid_inertia_kg_m2


@pytest.mark.parametrize("frequency_hz, amplitude_deg", [(0.8, 2.0), (2.0, 2.0), (10.0, 1.0)])
def test_root_moment_matches_the_fe_beam_integrated_in_time(frequency_hz, amplitude_deg):
    """fem.simulate_clamped (Newmark, prescribed base rotation, Rayleigh damping,
    nonlinear gravity) run to its periodic state; the moment at the pivot
    M_θθ θ̈ + M_θq q̈ + G_θ(θ, q) against the model's beam torque."""
    boom = BoomParams(damping_ratios=(0.2, 0.2))  # damped, so 6 s reach the periodic state
    sf = SineFeasibility.from_params(HP, GEO, boom, BODIES, mode1_damping_ratio=0.2)
    model = fem.assemble(fem.BeamFE.from_boom(boom, GEO), 40)
    w12 = fem.modal_analysis(model, n_modes=2).omega_rad_s
    rayleigh = fem.rayleigh_coefficients(w12[0], w12[1], 0.2, 0.2)
    amp, w = math.radians(amplitude_deg), 2.0 * math.pi * frequency_hz
    n = sf.samples_per_cycle

    def motion(t):
        return THETA0 + amp * math.sin(w * t), amp * w * math.cos(w * t), -amp * w * w * math.sin(w * t)

    period = 1.0 / frequency_hz
    periods = math.ceil(6.0 / period)
    resp = fem.simulate_clamped(model, t_end_s=periods * period, dt_s=period / n,
                                q0=fem.static_deflection(model, THETA0).q, theta_rad=motion, rayleigh=rayleigh)
    last = slice(len(resp.t_s) - 1 - n, len(resp.t_s) - 1)  # the last whole period, t = k T / n
    th = resp.theta_rad[last]
    thdd = -amp * w * w * np.sin(w * resp.t_s[last])
    r, s1, g = np.array(model.unit_load_kg), model.first_moment_kg_m, GRAVITY_M_S2
    tau = (model.m_thetatheta * thdd + resp.qdd[last] @ np.array(model.m_qtheta)
           + g * np.cos(th) * s1 - g * np.sin(th) * (resp.q[last] @ r))
    cyc = sf.cycle(THETA0, amp, frequency_hz)
    swing = 0.5 * float(np.ptp(tau))
    # measured: 0.04 %, 0.14 %, 0.04 % of the swing (Newmark's dispersion, the gravity
    # coupling's second order)
    assert float(np.max(np.abs(cyc.beam_torque_n_m - tau))) < 5e-3 * swing


def test_active_damping_costs_no_root_stress_and_material_damping_does():
    """Above the mode, ζ1 as material damping adds a root moment 2 ζ1 ω1 ω Γ1² θ that
    the active (joint-realised) damping does not; with ζ1 structural both agree."""
    f = 10.0
    act = SineFeasibility.from_params(HP, GEO, BOOM, BODIES, mode1_damping_ratio=0.2)
    mat = SineFeasibility.from_params(HP, GEO, BOOM, BODIES, mode1_damping_ratio=0.2, active_mode1_damping=False)
    j_act, j_mat = act.beam_root_inertia_kg_m2(f), mat.beam_root_inertia_kg_m2(f)
    assert abs(j_act) < 10.0 < 30.0 < abs(j_mat)
    z_s = BOOM.damping_ratios[0]
    same = [SineFeasibility.from_params(HP, GEO, BOOM, BODIES, mode1_damping_ratio=z_s, active_mode1_damping=a)
            for a in (True, False)]
    assert same[0].beam_root_inertia_kg_m2(3.0) == pytest.approx(same[1].beam_root_inertia_kg_m2(3.0), rel=1e-12)
    req = act.required_command(THETA0, math.radians(1.0), 1.0)
    assert req.active_damping_deviation_rad > 0.0
    assert mat.required_command(THETA0, math.radians(1.0), 1.0).active_damping_deviation_rad == 0.0


# -- the rigid chain, the valve inverse and the pressure level -------------------------


def test_chain_matches_the_kinematics_and_its_kinetic_energy():
    """x, ∂x/∂θ, ∂q1/∂θ from ClosedChainKinematics; J_c from the frame velocities of
    eq. 5.40-5.46 and the Table 6.1 bodies (T = ½ J_c θ̇²)."""
    kin = ClosedChainKinematics(GEO, HP.cylinder)
    chain = SF._chain
    for theta in np.linspace(kin.theta_min, kin.theta_max, 7):
        st = kin.state(float(theta))
        x, k, _, _, dphi = chain.lever(np.array([theta]))
        assert x[0] == pytest.approx(st.x, abs=1e-12)
        assert k[0] == pytest.approx(st.dx_dq, rel=1e-10)
        assert dphi[0] == pytest.approx(st.dq1_dq, rel=1e-10)
        v = kin.frame_velocities(st, 1.0)
        energy2 = 0.0
        for body, (vx, vy, om) in ((BODIES.boom_link, v.b11), (BODIES.cylinder, v.b21), (BODIES.piston, v.b22)):
            cx, cy = vx - om * body.com_y_m, vy + om * body.com_x_m
            energy2 += body.mass_kg * (cx * cx + cy * cy) + body.izz_kg_m2 * om * om
        j, _ = chain.inertia_gravity(np.array([theta]))
        assert j[0] == pytest.approx(energy2, rel=1e-10)


def test_vectorised_valve_inverse_is_vdc_actuator_valve_inverse():
    vm = ValveModel.from_params(HP)
    for f, amp in ((1.0, 2.0), (3.0, 3.0), (10.0, 1.3)):
        cyc = SF.cycle(THETA0, math.radians(amp), f)
        for k in range(0, len(cyc.t_s), 7):
            xa, xb = vm.effective_lengths(float(cyc.x_m[k]))
            u_fd = cyc.piston_force_rate_n_s[k] / vm.beta + (vm.area_a / xa + vm.area_b / xb) * cyc.xdot_m_s[k]
            u = valve_inverse(vm, u_fd, float(cyc.p_a_pa[k]), float(cyc.p_b_pa[k]), P_S, float(cyc.x_m[k]))
            assert cyc.command_v[k] == pytest.approx(u, rel=1e-9, abs=1e-12)
        assert np.allclose(cyc.piston_force_n, vm.area_a * cyc.p_a_pa - vm.area_b * cyc.p_b_pa, rtol=1e-9, atol=1e-6)


@pytest.mark.parametrize("frequency_hz, amplitude_deg", [(1.0, 1.0), (10.0, 0.5)])
def test_friction_along_the_cycle_is_the_plant_friction(frequency_hz, amplitude_deg):
    """The closed-form friction against hydraulics.friction's exact state updates
    (bristle z, filtered speed x̃, presliding y) stepped along three periods."""
    from hydraulics.friction import advance_friction_state, advance_presliding_deflection, plant_friction_force

    fr = HP.friction
    fine = SineFeasibility.from_params(HP, GEO, BOOM, BODIES, samples_per_cycle=4096)
    cyc = SF.cycle(THETA0, math.radians(amplitude_deg), frequency_hz)
    ref = fine.cycle(THETA0, math.radians(amplitude_deg), frequency_hz)
    n, dt = len(ref.t_s), 1.0 / (len(ref.t_s) * frequency_hz)
    z, xf, y = 0.0, float(np.mean(np.abs(ref.xdot_m_s))), 0.0
    step = len(ref.t_s) // len(cyc.t_s)
    out = np.empty(len(cyc.t_s))
    for period in range(3):
        for k in range(n):
            if period == 2 and k % step == 0:
                out[k // step] = plant_friction_force(z, y, float(ref.xdot_m_s[k]), xf, fr)
            # the mean speed over the step (the state updates hold ẋ constant)
            v = float(ref.x_m[(k + 1) % n] - ref.x_m[k]) / dt
            z, xf = advance_friction_state(z, xf, v, dt, fr)
            y = advance_presliding_deflection(y, v, dt, fr)
    # measured: max 0.33 N at 1 Hz (the filtered speed's ripple: the model takes x̃ as
    # the mean |ẋ|), 6e-5 N at 10 Hz, of a ±0.7-1.1 kN friction
    assert float(np.max(np.abs(cyc.friction_force_n - out))) < 1.5


@pytest.mark.parametrize("frequency_hz, amplitude_deg", [(1.0, 2.0), (3.0, 3.0), (10.0, 1.3)])
def test_pressure_level_matches_a_stiff_ode_solver(frequency_hz, amplitude_deg):
    """The chamber level ṗ_a = (Q_a - A_a ẋ)/C_a with hydraulics.valve.orifice_flows and
    systems.boom.controllers.vdc.actuator.valve_inverse, integrated by LSODA for 4 periods."""
    vm = ValveModel.from_params(HP)
    amp, w = math.radians(amplitude_deg), 2.0 * math.pi * frequency_hz
    period = 1.0 / frequency_hz
    fine = SineFeasibility.from_params(HP, GEO, BOOM, BODIES, samples_per_cycle=1024)
    ref = fine.cycle(THETA0, amp, frequency_hz)  # the inputs f_p, ḟ_p, x, ẋ (not the level)

    def inputs(t):
        ph = (t % period) / period * len(ref.t_s)
        i = int(ph) % len(ref.t_s)
        j, a = (i + 1) % len(ref.t_s), ph - int(ph)
        return tuple((1 - a) * arr[i] + a * arr[j] for arr in
                     (ref.piston_force_n, ref.piston_force_rate_n_s, ref.x_m, ref.xdot_m_s))

    def rhs(t, y):
        pa = y[0]
        fp, fdot, x, xd = inputs(t)
        pb = (vm.area_a * pa - fp) / vm.area_b
        xa, xb = vm.effective_lengths(x)
        u = valve_inverse(vm, fdot / vm.beta + (vm.area_a / xa + vm.area_b / xb) * xd, pa, pb, P_S, x)
        q_a, _ = orifice_flows(u, pa, pb, P_S, P_R, HP.valve)
        return [(q_a - vm.area_a * xd) * vm.beta / (vm.area_a * xa)]

    sol = scipy.integrate.solve_ivp(rhs, (0.0, 4.0 * period), [float(ref.p_a_pa[0])], method="LSODA",
                                    max_step=period / 1024, rtol=1e-9, atol=1.0, dense_output=True)
    cyc = SF.cycle(THETA0, amp, frequency_hz)
    p_a = sol.sol(3.0 * period + cyc.t_s)[0]
    # measured: 0.04, 0.19, 0.02 bar
    assert float(np.max(np.abs(cyc.p_a_pa - p_a))) < 0.6e5
    u = []
    for k, t in enumerate(cyc.t_s):
        fp, fdot, x, xd = cyc.piston_force_n[k], cyc.piston_force_rate_n_s[k], cyc.x_m[k], cyc.xdot_m_s[k]
        pb = (vm.area_a * p_a[k] - fp) / vm.area_b
        xa, xb = vm.effective_lengths(float(x))
        u.append(valve_inverse(vm, fdot / vm.beta + (vm.area_a / xa + vm.area_b / xb) * xd, float(p_a[k]), pb, P_S,
                               float(x)))
    peak_ref = float(np.max(np.abs(u)))
    # measured: -0.13 %, +0.46 %, -0.002 %
    assert float(np.max(np.abs(cyc.command_v))) == pytest.approx(peak_ref, rel=0.015)


# -- (e) monotonicity, bisection consistency, the API --------------------------------


@pytest.mark.parametrize("frequency_hz", [1.0, 3.0, 10.0])
def test_requirements_grow_with_amplitude_and_the_search_is_consistent(frequency_hz):
    limit = SF.max_amplitude(THETA0, frequency_hz)
    amp = limit.amplitude_rad
    assert isinstance(limit, AmplitudeLimit) and 0.0 < amp < SF._stroke_room(THETA0)
    assert SF.max_amplitude_rad(THETA0, frequency_hz) == amp  # deterministic, same value
    assert SF.required_command(THETA0, amp, frequency_hz).feasible
    assert not SF.required_command(THETA0, amp + 1e-5, frequency_hz).feasible
    assert limit.requirement.amplitude_rad == amp
    grid = np.linspace(0.05, 0.95, 10) * amp
    reqs = [SF.required_command(THETA0, a, frequency_hz) for a in grid]
    for key in ("command_utilisation", "max_speed_m_s", "max_piston_force_n"):
        values = [getattr(r, key) for r in reqs]
        assert all(b > a for a, b in zip(values, values[1:])), key
    forces = [r.min_piston_force_n for r in reqs]
    assert all(b < a for a, b in zip(forces, forces[1:]))
    assert all(r.feasible for r in reqs)
    assert not SF.is_feasible(THETA0, 1.05 * amp, frequency_hz)


def test_margin_shrinks_the_amplitude():
    tight = SineFeasibility.from_params(HP, GEO, BOOM, BODIES, margin=0.8)
    for f in (3.0, 10.0):
        a_full, a_tight = SF.max_amplitude_rad(THETA0, f), tight.max_amplitude_rad(THETA0, f)
        assert a_tight < a_full
        assert tight.required_command(THETA0, a_tight, f).max_abs_command_v <= 8.0 + 1e-9


def test_stroke_and_static_limits():
    room = LIM.theta_max_rad - THETA0
    lim = SF.max_amplitude(THETA0, 0.5)  # slow: the stroke binds
    assert lim.amplitude_rad == room and lim.limiting == "stroke"
    assert SF.required_command(THETA0, 1.001 * room, 0.5).limiting == "stroke"
    assert SF.max_amplitude_rad(math.radians(20.0), 1.0) == 0.0  # below the rest angle
    # a supply too weak to hold the boom: nothing is feasible
    weak = HydraulicsParams(supply=type(HP.supply)(supply_pressure_pa=40e5, relief_pressure_pa=50e5))
    assert SineFeasibility.from_params(weak, GEO, BOOM, BODIES).max_amplitude_rad(THETA0, 1.0) == 0.0


def test_measurement_sines_and_timing():
    """The thesis' 2° sines: 1 and 3 Hz are within this actuator's reach, 10 Hz is not."""
    import time

    assert SF.is_feasible(THETA0, math.radians(2.0), 1.0)
    assert SF.is_feasible(THETA0, math.radians(2.0), 3.0)
    req = SF.required_command(THETA0, math.radians(2.0), 10.0)
    assert not req.feasible and req.limiting == "command"
    start = time.perf_counter()
    SF.max_amplitude_rad(THETA0, 10.0)
    # 10-35 ms measured on a busy 2-core machine; the governor's budget is ~50 ms
    assert time.perf_counter() - start < 0.5


@pytest.mark.parametrize("kwargs", [
    {"mode1_damping_ratio": -0.1}, {"mode1_damping_ratio": 1.0}, {"margin": 0.0}, {"margin": 1.5},
    {"samples_per_cycle": 10}, {"samples_per_cycle": 130}, {"compressibility": 1}, {"gravity_m_s2": float("nan")},
])
def test_bad_options_are_refused(kwargs):
    with pytest.raises(ValueError):
        SineFeasibility.from_params(HP, GEO, BOOM, BODIES, **kwargs)


@pytest.mark.parametrize("args", [(float("nan"), 0.01, 1.0), (THETA0, -0.01, 1.0), (THETA0, 0.01, 0.0),
                                  (THETA0, 0.01, float("inf")), (THETA0, 3.0, 1.0)])
def test_bad_sines_are_refused(args):
    with pytest.raises(ValueError):
        SF.required_command(*args)


def test_results_are_frozen():
    cyc = SF.cycle(THETA0, 0.01, 2.0)
    with pytest.raises(ValueError):
        cyc.command_v[0] = 1.0
    req = SF.required_command(THETA0, 0.01, 2.0)
    with pytest.raises(AttributeError):
        req.feasible = False  # type: ignore[misc]
