"""systems.boom.controllers.vdc.controller / systems.boom.controllers.p / systems.boom.controllers.vdc.gains: the assembled controllers."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest

from hydraulics.params import HydraulicsParams
from systems.boom.params import BoomParams, ClosedChainBodies, ClosedChainGeometry
from systems.boom.controllers.p import PGains
from systems.boom.controllers.vdc import bench_controller
from systems.boom.controllers.vdc.controller import RECORD_KEYS, RigidTipObserver, VDCController
from systems.boom.controllers.vdc.gains import (
    GAIN_SETS,
    VDCGains,
    VDCOptions,
    get_conditioning,
    get_gains,
    get_options,
)
from scenarios.protocols import Controller
from systems.boom.measurements import Measurements
from systems.boom.controllers.p import PController, evaluate_kp_candidates, select_kp
from vdc.trajectory import CubicPath, Sine, Trajectory

BOOM = BoomParams()
GEOM = ClosedChainGeometry()
BODIES = ClosedChainBodies()
HP = HydraulicsParams()
ENC = math.radians(0.009)
G = 9.81


def _meas(t, th, *, gyro=(0.0, 0.0, 0.0), p_a=60e5, p_b=20e5, p_s=200e5):
    return Measurements(t, th, tuple(gyro), ((0.0, 9.81),) * 3, p_a, p_b, p_s, 0.0)


class TableObserver:
    """Fake observer: the controller's own static deflection (+ an optional oscillation and noise)."""

    def __init__(self, table, *, amp=0.0, noise=0.0, seed=0):
        self.table, self.amp, self.noise = table, amp, noise
        self.rng = np.random.default_rng(seed)

    def _est(self, meas):
        y, p = self.table.lookup(meas.theta_rad)[:2]
        w = 2.0 * math.pi * 1.2
        osc = self.amp * math.sin(w * meas.t_s)
        n = self.noise * self.rng.standard_normal(2)
        return (y + osc + n[0], p + 0.35 * osc + 0.2 * n[1], self.amp * w * math.cos(w * meas.t_s), 0.0)

    def reset(self, meas):
        return self._est(meas)

    def update(self, meas):
        return self._est(meas)


@dataclass(frozen=True)
class _Estimate:
    tip_deflection_m: float
    tip_slope_rad: float
    tip_deflection_rate_m_s: float
    tip_slope_rate_rad_s: float
    theta_rad: float
    theta_rate_rad_s: float


class AttributeObserver:
    """Fake observer returning an ObserverEstimate-like object with θ̂."""

    def __init__(self, theta_hat):
        self.theta_hat = theta_hat

    def reset(self, meas):
        return self.update(meas)

    def update(self, meas):
        return _Estimate(-0.15, -0.05, 0.0, 0.0, self.theta_hat, 0.0)


def _controller(traj, observer=None, **kw):
    return VDCController(BOOM, GEOM, BODIES, HP, kw.pop("gains", "thesis"), traj, observer, **kw)


# ---------------------------------------------------------------------------
# gains
# ---------------------------------------------------------------------------
def test_thesis_gains_are_table_6_4():
    g = get_gains("thesis")
    assert (g.k_fp, g.k_x, g.lambda_x) == (5e-8, 0.025, 6.0)
    assert g.k_b1 == g.k_b11 == g.k_b21 == g.k_b22 == (0.0, 0.0, 0.0)
    assert (g.k_fv, g.k_mv, g.k_fi, g.k_mi) == (19.3, 5.0, 0.6, 5.0)
    assert (g.k_fb, g.k_mb, g.lambda_f, g.lambda_m) == (204.0, 2022.0, 180.0, 180.0)
    assert (g.n_sections, g.sample_time_s, g.k_v) == (5, 0.002, 0.0)
    assert get_gains("tuned") != g and set(GAIN_SETS) >= {"thesis", "tuned"}  # see test_vdc_tuning.py
    assert get_gains(g) is g and g.with_(k_x=0.1).k_x == 0.1
    with pytest.raises(ValueError):
        get_gains("nope")
    with pytest.raises(ValueError):
        VDCGains(k_x=-1.0)
    with pytest.raises(ValueError):
        VDCGains(n_sections=0)
    c = get_conditioning("thesis")
    assert c.gma_alpha == 0.04 and all(getattr(c, f"gma_{n}") for n in ("p_s", "p_a", "p_b", "f_p", "f_pr",
                                                                          "xdot_r", "xdot"))
    assert (c.tip_rates, c.desired_tip_rates, c.tip_accel, c.section_rates) == (
        "derivative", "derivative", "backward", "backward")
    assert get_options("literal").tip_load_feedforward is False


# ---------------------------------------------------------------------------
# VDC controller
# ---------------------------------------------------------------------------
def test_protocol_and_construction():
    traj = Trajectory(CubicPath.from_degrees(30.0, 40.0, 0.5, 2.0))
    c = _controller(traj)
    assert isinstance(c, Controller) and c.sample_time_s == 0.002
    assert isinstance(c.observer, RigidTipObserver)
    with pytest.warns(UserWarning):
        _controller(traj, sample_time_s=0.001)
    with pytest.raises(ValueError):
        _controller(traj, sample_time_s=0.0)
    with pytest.raises(ValueError):
        _controller(traj, gains="bogus")


def _potential_energy(theta: float) -> float:
    """Gravity potential of the moving rigid links, from systems.boom.params.geometry only."""
    bx, bz = GEOM.base_pin_xz()
    rx, rz = GEOM.rod_pin_xz(theta)
    phi_b11 = math.atan2(rz, rx)
    phi_cyl = math.atan2(rz - bz, rx - bx)
    total = 0.0
    for body, (ox, oz), phi in ((BODIES.boom_link, (0.0, 0.0), phi_b11), (BODIES.cylinder, (bx, bz), phi_cyl),
                                (BODIES.piston, (rx, rz), phi_cyl)):
        total += body.mass_kg * G * (oz + math.sin(phi) * body.com_x_m + math.cos(phi) * body.com_y_m)
    return total


def _virtual_work_hold(c, th, n_sections, beam_gravity):
    """Independent static f_cr: rigid bodies + tip load (+ beam) by virtual work."""
    h = 1e-6
    dpe = (_potential_energy(th + h) - _potential_energy(th - h)) / (2.0 * h)
    dx = (GEOM.cylinder_length(th + h) - GEOM.cylinder_length(th - h)) / (2.0 * h)
    ps = c.flex.table.lookup(th)[1]
    l, l0 = BOOM.flexible_length_m(GEOM), BOOM.clamp_offset_m(GEOM)
    w = BOOM.tip.mass_kg * G * math.cos(th + ps)  # transverse weight of the load at the tip
    torque = w * (l0 + l)
    if beam_gravity:
        q = BOOM.mass_per_length_kg_m * G * math.cos(th)
        # root shear q l exactly; root moment q l² (N-1)/(2N) (explicit Euler of 5.16-5.19)
        torque += q * l * l0 + q * l * l * (n_sections - 1) / (2 * n_sections)
    return (dpe + torque) / dx


@pytest.mark.parametrize("cond", ["thesis", "regularised"])
@pytest.mark.parametrize("beam_gravity", [False, True])
def test_static_hold_matches_virtual_work(cond, beam_gravity):
    th = math.radians(35.0)
    traj = Trajectory(CubicPath(th, th, 0.0, 1.0))
    c = _controller(traj, conditioning=cond, options=VDCOptions(beam_gravity=beam_gravity))
    c.observer = TableObserver(c.flex.table)
    c.reset(_meas(0.0, th))
    for k in range(60):
        c.step(k * 0.002, _meas(k * 0.002, th))
    r = c.record
    assert r["x_ref"] == pytest.approx(r["x"], abs=1e-15) and r["xdot_ref"] == 0.0
    assert r["tip_ref"] == pytest.approx(r["tip_est"], abs=1e-12)
    assert r["f_cr"] == pytest.approx(_virtual_work_hold(c, th, 5, beam_gravity), rel=1e-6)
    assert 3000.0 < r["f_cr"] < 8000.0  # about 5 kN of holding force at 35°


def _run_synthetic(c, n, seed, *, lag_s=0.15, quantise=True):
    """Drive the controller with a plausible but open-loop plant (the reference, delayed)."""
    rng = np.random.default_rng(seed)
    traj = c.trajectory
    th0 = traj.evaluate(0.0)[0]
    c.reset(_meas(0.0, th0))
    us = np.empty(n)
    bad = []
    for k in range(n):
        t = k * 0.002
        th, thd, _ = traj.evaluate(t - lag_s)
        th += 2e-3 * math.sin(2 * math.pi * 1.2 * t) * min(1.0, t)
        if quantise:
            th = ENC * round(th / ENC)
        gyro = tuple(thd + 3e-3 * rng.standard_normal() for _ in range(3))
        p_a, p_b = 60e5 + 3e5 * math.sin(t) + 2.5e4 * rng.standard_normal(), 20e5 + 2.5e4 * rng.standard_normal()
        if k % 2500 == 1000:  # transducer glitches: out-of-range readings
            p_a, p_b = 260e5, -1e5
        (u,) = c.step(t, _meas(t, th, gyro=gyro, p_a=p_a, p_b=p_b, p_s=200e5 + 2.5e4 * rng.standard_normal()))
        us[k] = u
        if not all(math.isfinite(v) for v in c.record.values()):
            bad.append(k)
    return us, bad


@pytest.mark.parametrize("cond", ["thesis", "regularised"])
def test_10000_steps_finite_and_saturated(cond):
    traj = Trajectory(CubicPath.from_degrees(22.68, 50.0, 1.0, 11.0), Sine(math.radians(2.0), 1.0, 12.0))
    c = _controller(traj, conditioning=cond)
    c.observer = TableObserver(c.flex.table, amp=0.01, noise=5e-4)
    us, bad = _run_synthetic(c, 10_000, 11)
    assert np.all(np.isfinite(us)) and not bad
    assert us.min() >= -10.0 and us.max() <= 10.0
    assert set(c.record) == set(RECORD_KEYS)
    assert all(isinstance(v, float) for v in c.record.values())
    # VPF identities hold on the logged values (5.170, 5.194)
    r = c.record
    assert r["vpf_t1"] + r["vpf_t2"] - r["vpf_tcc"] == pytest.approx(0.0, abs=1e-9 * (1 + abs(r["vpf_tcc"])))
    assert r["vpf_b1"] + r["vpf_b2"] - r["vpf_bcc"] == pytest.approx(0.0, abs=1e-9)
    assert r["alpha1"] + r["alpha2"] == pytest.approx(1.0, abs=1e-12)


def test_extreme_measurements_stay_bounded():
    traj = Trajectory(CubicPath.from_degrees(22.68, 50.0, 0.1, 1.0))
    c = _controller(traj)
    c.reset(_meas(0.0, 0.4))
    for k, th in enumerate([0.4, 3.0, -2.0, float("nan"), 0.4, 0.41, 1.5, 0.2] * 20):
        (u,) = c.step(k * 0.002, _meas(k * 0.002, th, p_a=-5e5, p_b=300e5, p_s=0.0))
        assert math.isfinite(u) and -10.0 <= u <= 10.0


def test_observer_estimate_object_and_tip_angle_source():
    th = math.radians(40.0)
    traj = Trajectory(CubicPath(th, th, 0.0, 1.0))
    for source, expect_theta in (("encoder", th), ("observer", th + 0.01)):
        cond = get_conditioning("regularised").__class__(**{**get_conditioning("regularised").__dict__,
                                                      "tip_angle_source": source})
        c = _controller(traj, AttributeObserver(th + 0.01), conditioning=cond)
        c.reset(_meas(0.0, th))
        c.step(0.0, _meas(0.0, th))
        r = c.record
        assert r["y_t"] == -0.15 and r["phi_t"] == -0.05
        assert r["tip_est"] == pytest.approx(BOOM.total_length_m * expect_theta - 0.15, abs=1e-12)
        assert r["tip_slope_est"] == pytest.approx(expect_theta - 0.05, abs=1e-12)


def test_with_boom_observer_smoke():
    from systems.boom.controllers.vdc.observer import BoomObserver

    traj = Trajectory(CubicPath.from_degrees(22.68, 30.0, 0.2, 1.0))
    c = _controller(traj, BoomObserver.from_params(BOOM, GEOM), conditioning="regularised")
    us, bad = _run_synthetic(c, 600, 3)
    assert np.all(np.isfinite(us)) and not bad and np.all(np.abs(us) <= 10.0)


def test_bench_reports_the_time_it_measured():
    import time

    t0 = time.perf_counter()
    out = bench_controller.run(steps=200, warmup=10)
    elapsed = time.perf_counter() - t0
    assert out["steps"] == 200 and out["warmup"] == 10
    # The timed steps are part of the call, in µs (not ns or ms): measured 43 % of it.
    assert 0.05 * elapsed < out["step_us_mean"] * 200e-6 <= elapsed
    assert out["step_us_median"] <= out["step_us_p99"] <= out["step_us_max"]
    # The synthetic run moves the valve (measured -10 .. +4.95 V) inside its range, reproducibly,
    # and the controller fills every record key.
    lo, hi = out["u_range_v"]
    assert -10.0 <= lo < hi <= 10.0 and hi - lo > 1.0
    assert bench_controller.run(steps=200, warmup=10)["u_range_v"] == [lo, hi]
    assert out["record_keys"] == len(RECORD_KEYS)


# ---------------------------------------------------------------------------
# P controller
# ---------------------------------------------------------------------------
def test_p_controller_law_and_saturation():
    traj = Trajectory(CubicPath.from_degrees(30.0, 40.0, 0.0, 1.0))
    p = PController(GEOM, 50.0, traj)
    assert isinstance(p, Controller)
    th = math.radians(33.0)
    p.reset(_meas(0.0, th))
    t = 0.5
    (u,) = p.step(t, _meas(t, th))
    x = GEOM.cylinder_length(th) - GEOM.x0
    x_d = GEOM.cylinder_length(traj.evaluate(t)[0]) - GEOM.x0
    assert u == pytest.approx(50.0 * (x_d - x), rel=1e-12)
    assert u > 0.0  # below the reference: extend (x grows with θ)
    assert p.record["x"] == pytest.approx(x, abs=1e-14) and p.record["saturated"] == 0.0
    p_big = PController(GEOM, PGains(kp_v_per_m=1e5), traj)
    assert p_big.step(t, _meas(t, th)) == (10.0,) and p_big.record["saturated"] == 1.0
    assert p_big.step(t, _meas(t, math.radians(50.0))) == (-10.0,)
    with pytest.raises(ValueError):
        PController(GEOM, -1.0, traj)


def test_p_controller_passive_observer():
    th = math.radians(33.0)
    traj = Trajectory(CubicPath(th, th, 0.0, 1.0))
    p = PController(GEOM, 50.0, traj, AttributeObserver(th), boom_length_m=BOOM.total_length_m)
    p.reset(_meas(0.0, th))
    (u,) = p.step(0.1, _meas(0.1, th))
    assert u == 0.0
    assert p.record["tip_est"] == pytest.approx(BOOM.total_length_m * th - 0.15, abs=1e-12)


def test_select_kp():
    def cost(kp):  # a made-up closed-loop score: unstable above 400 V/m, best at 150
        if kp > 400.0:
            return math.inf
        if kp == 300.0:
            raise FloatingPointError("diverged")
        return (kp - 150.0) ** 2

    cands = [25.0, 50.0, 100.0, 200.0, 300.0, 800.0]
    costs = evaluate_kp_candidates(cost, cands)
    assert costs[800.0] == math.inf and costs[300.0] == math.inf
    assert select_kp(cost, cands) == 100.0  # 100 and 200 tie at 2500: the smaller gain
    with pytest.raises(ValueError):
        select_kp(cost, [500.0, 900.0])
    with pytest.raises(ValueError):
        select_kp(cost, [])
    assert select_kp(lambda kp: float("nan") if kp < 60 else kp, [50.0, 70.0, 90.0]) == 70.0
