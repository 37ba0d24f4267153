"""systems.boom.controllers.vdc.observer: design checks and estimation against the FE time simulation.

Truth: :func:`fem.simulate_clamped` on a 12-element mesh (IMUs at nodes 4, 8,
12) with the prescribed cubic base rotation 22.68° → 50° in 3 s, released from
the static deflection.  The observer is the default design with
``axial_gravity=False`` because the FE reference is linear (no P-δ).  Sensors
are synthesised from the FE states at the IMU nodes; "noisy" adds the encoder
quantisation (0.009°), gyro biases (0.5, -0.3, 0.8) °/s and white gyro noise
of 0.24 °/s per 2 ms sample (0.015 °/s/√Hz).
"""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

import fem
from systems.boom import params
from systems.boom.measurements import Measurements
from systems.boom.controllers.vdc.observer import (
    ENCODER_RESOLUTION_RAD,
    BoomObserver,
    ObserverConfig,
    ObserverEstimate,
    design_observer,
    geometric_stiffness,
)
from vdc.trajectory import CubicPath

BOOM = params.BoomParams()
GEO = params.ClosedChainGeometry()
T = 0.002
EVERY = 4  # FE step 0.5 ms, sensors every 2 ms
GYRO_BIAS_DEG_S = (0.5, -0.3, 0.8)
GYRO_SIGMA = math.radians(0.015) / math.sqrt(2.0 * T)
ACC_SIGMA = 0.0015 / math.sqrt(2.0 * T)
IMU_OFFSET = 0.03
FE_CFG = ObserverConfig(axial_gravity=False)


# -- truth ---------------------------------------------------------------------------
@pytest.fixture(scope="module")
def truth():
    beam = fem.BeamFE.from_boom(BOOM, GEO)
    model = fem.assemble(beam, 12)
    lin = fem.modal_analysis(model, n_modes=2)
    rayleigh = fem.rayleigh_coefficients(lin.omega_rad_s[0], lin.omega_rad_s[1], *BOOM.damping_ratios)
    path = CubicPath.from_degrees(22.68, 50.0, 0.5, 3.5)
    q0 = fem.static_deflection(model, path.q0_rad).q
    resp = fem.simulate_clamped(
        model, t_end_s=6.0, dt_s=T / EVERY, q0=q0, theta_rad=path.evaluate, rayleigh=rayleigh
    )
    return model, resp


def synthesise(model, resp, *, noise: bool, seed: int = 0):
    """Encoder, gyro and accelerometer samples at 2 ms from the FE states."""
    nodes = (4, 8, 12)
    i_s = [model.dof_index(k, "slope") for k in nodes]
    i_v = [model.dof_index(k, "deflection") for k in nodes]
    sl = slice(None, None, EVERY)
    t = resp.t_s[sl]
    th = resp.theta_rad[sl].copy()
    thd = resp.theta_rate_rad_s[sl, None]
    thdd = resp.theta_accel_rad_s2[sl, None]
    q, qd, qdd = resp.q[sl], resp.qd[sl], resp.qdd[sl]
    gyro = thd + qd[:, i_s]
    x = model.node_radius_m[list(nodes)]
    phi, phid, phidd = q[:, i_s], qd[:, i_s], qdd[:, i_s]
    v, vd, vdd = q[:, i_v], qd[:, i_v], qdd[:, i_v]
    g = 9.81
    psi = th[:, None] + phi
    acc_t = x * thdd + vdd
    along = g * np.sin(psi) + acc_t * np.sin(phi) - x * thd**2 - 2 * vd * thd - v * thdd - IMU_OFFSET * (thdd + phidd)
    trans = g * np.cos(psi) + acc_t * np.cos(phi) + x * thd**2 * np.sin(phi) - IMU_OFFSET * (thd + phid) ** 2 - v * thd**2
    acc = np.stack([along, trans], axis=-1)
    if noise:
        rng = np.random.default_rng(seed)
        th = ENCODER_RESOLUTION_RAD * np.round(th / ENCODER_RESOLUTION_RAD)
        gyro = gyro + np.radians(GYRO_BIAS_DEG_S) + rng.normal(0.0, GYRO_SIGMA, gyro.shape)
        acc = acc + rng.normal(0.0, ACC_SIGMA, acc.shape)
    return t, th, gyro, acc


def run(obs: BoomObserver, t, th, gyro, acc, *, at_rest: bool = True) -> list[ObserverEstimate]:
    out = []
    for i in range(len(t)):
        m = Measurements(float(t[i]), float(th[i]), tuple(gyro[i]), tuple(map(tuple, acc[i])), 0.0, 0.0, 0.0)
        out.append(obs.reset(m, at_rest=at_rest) if i == 0 else obs.update(m))
    return out


def tip_errors(resp, est, t_from: float = 1.0):
    t = resp.t_s[::EVERY]
    sel = t >= t_from
    ey = np.array([e.tip_deflection_m for e in est]) - resp.tip_deflection_m[::EVERY]
    es = np.array([e.tip_slope_rad for e in est]) - resp.tip_slope_rad[::EVERY]
    return (
        float(np.sqrt(np.mean(ey[sel] ** 2))),
        float(np.abs(ey[sel]).max()),
        float(np.sqrt(np.mean(es[sel] ** 2))),
        float(np.abs(es[sel]).max()),
    )


def fe_observer(**changes) -> BoomObserver:
    cfg = ObserverConfig(**{"axial_gravity": False, "imu_offset_m": IMU_OFFSET, **changes})
    return BoomObserver.from_params(BOOM, GEO, config=cfg)


# -- configuration -------------------------------------------------------------------
def test_config_validation():
    with pytest.raises(ValueError, match="not a node"):
        ObserverConfig(n_elements=4)
    with pytest.raises(ValueError, match="jerk"):
        ObserverConfig(base_model="accel", use_accelerometers=True)
    with pytest.raises(ValueError, match="base_model"):
        ObserverConfig(base_model="nope")
    with pytest.raises(ValueError, match="discretisation"):
        ObserverConfig(discretisation="tustin")
    with pytest.raises(ValueError, match="gyro_noise"):
        ObserverConfig(gyro_noise_density_rad_s_rthz=0.0)
    with pytest.raises(ValueError, match="n_modes"):
        ObserverConfig(n_modes=13)
    assert ObserverConfig().imu_nodes == (2, 4, 6)
    assert ObserverConfig(n_elements=12).imu_nodes == (4, 8, 12)


# -- design ----------------------------------------------------------------------------
def test_design_states_and_stability():
    obs = BoomObserver.from_params(BOOM, GEO)
    d = obs.design
    assert d.state_names == (
        "theta", "theta_rate", "theta_accel", "eta_1", "eta_2", "eta_3",
        "eta_rate_1", "eta_rate_2", "eta_rate_3", "gyro_bias_1", "gyro_bias_2", "gyro_bias_3",
    )
    assert d.measurement_names == ("theta_enc", "gyro_1", "gyro_2", "gyro_3")
    assert d.sample_time_s == T
    assert np.all(d.continuous_poles.real < 0.0)
    z = np.abs(d.discrete_poles)
    assert z.max() < 0.999  # measured 0.997
    # Φ is the exact exponential of the continuous observer matrix.
    assert np.allclose(np.sort_complex(np.log(d.discrete_poles.astype(complex)) / T),
                       np.sort_complex(d.continuous_poles), rtol=1e-6, atol=1e-6)
    # Every state is observable: PBH rank test rank [A − λI; C] = n at every
    # eigenvalue of A (0 is a 6-fold eigenvalue: θ chain and biases).
    a, c = d.a, d.c
    for lam in np.linalg.eigvals(a):
        pbh = np.vstack([a - lam * np.eye(d.n_states), c])
        sv = np.linalg.svd(pbh, compute_uv=False)
        assert sv.min() > 1e-9 * max(1.0, abs(lam))
    assert d.boom_length_m == BOOM.total_length_m


def test_modes_match_fem_without_axial_gravity():
    d = fe_observer().design
    model = fem.assemble(fem.BeamFE.from_boom(BOOM, GEO), 6)
    ref = fem.modal_analysis(model, n_modes=3)
    assert np.allclose(d.frequencies_hz, ref.frequencies_hz, rtol=1e-9)
    assert np.allclose(d.damping_ratios[:2], BOOM.damping_ratios, rtol=1e-9)


def test_geometric_stiffness_gives_euler_buckling():
    # Light beam with a heavy tip mass: compressive tip load P_cr = π² EI / (4 l²).
    beam = fem.BeamFE(length_m=4.0, bending_stiffness_n_m2=1e5, mass_per_length_kg_m=1e-6, tip_mass_kg=1.0)
    model = fem.assemble(beam, 8)
    kg = geometric_stiffness(model)
    assert np.allclose(kg, kg.T)
    a_cr = np.linalg.eigvals(np.linalg.solve(kg, np.array(model.k_qq))).real.min()
    assert a_cr * beam.tip_mass_kg == pytest.approx(math.pi**2 * 1e5 / (4 * 16.0), rel=1e-4)


def test_static_deflection_with_axial_gravity():
    """reset(at_rest) puts the model at the exact P-δ static solution to < 0.05 mm."""
    model = fem.assemble(fem.BeamFE.from_boom(BOOM, GEO), 6)
    kg = geometric_stiffness(model)
    obs = BoomObserver.from_params(BOOM, GEO)
    for deg in (22.68, 40.0, 55.0):
        th = math.radians(deg)
        q = np.linalg.solve(np.array(model.k_qq) - 9.81 * math.sin(th) * kg, -9.81 * math.cos(th) * np.array(model.unit_load_kg))
        est = obs.reset(Measurements(0.0, th, (0.0,) * 3, ((0.0, 0.0),) * 3, 0.0, 0.0, 0.0))
        assert est.tip_deflection_m == pytest.approx(q[model.tip_deflection_index], abs=5e-5)
        assert est.tip_slope_rad == pytest.approx(q[model.tip_slope_index], abs=2e-5)
    # without P-δ it is the linear fem.static_deflection (to the modal truncation)
    obs = fe_observer()
    est = obs.reset(Measurements(0.0, 0.4, (0.0,) * 3, ((0.0, 0.0),) * 3, 0.0, 0.0, 0.0))
    assert est.tip_deflection_m == pytest.approx(fem.static_deflection(model, 0.4).tip_deflection_m, abs=2e-6)


def test_reset_at_rest_is_an_equilibrium():
    obs = BoomObserver.from_params(BOOM, GEO)
    th = math.radians(22.68)
    bias = (0.004, -0.002, 0.006)
    meas = Measurements(0.0, th, bias, ((0.0, 0.0),) * 3, 0.0, 0.0, 0.0)
    first = obs.reset(meas)
    assert first.gyro_bias_rad_s == pytest.approx(bias)
    assert first.theta_rad == th and first.theta_rate_rad_s == 0.0
    for k in range(500):
        est = obs.update(Measurements((k + 1) * T, th, bias, ((0.0, 0.0),) * 3, 0.0, 0.0, 0.0))
    assert est.tip_deflection_m == pytest.approx(first.tip_deflection_m, abs=1e-9)
    assert est.gyro_bias_rad_s == pytest.approx(bias, abs=1e-9)
    assert est.tip_force_n == 0.0
    assert obs.tip_arc_m(est) == pytest.approx(BOOM.total_length_m * est.theta_rad + est.tip_deflection_m)
    assert obs.estimate is est
    with pytest.raises(ValueError, match="gyro"):
        obs.update(Measurements(1.0, th, (0.0, 0.0), ((0.0, 0.0),) * 3, 0.0, 0.0, 0.0))


def test_explicit_state_and_update_before_reset():
    obs = BoomObserver.from_params(BOOM, GEO)
    meas = Measurements(0.0, 0.5, (0.0,) * 3, ((0.0, 0.0),) * 3, 0.0, 0.0, 0.0)
    est = obs.update(meas)  # resets
    assert est.theta_rad == 0.5
    x = obs.state
    x[0] = 0.7
    assert obs.reset(meas, state=x).theta_rad == 0.7
    with pytest.raises(ValueError, match="shape"):
        obs.reset(meas, state=np.zeros(3))


def test_from_params_uses_the_given_tip_load():
    heavy = params.BoomParams(tip=params.TipLoad(mass_kg=90.0))
    f_nominal = BoomObserver.from_params(BOOM, GEO).design.frequencies_hz[0]
    f_heavy = BoomObserver.from_params(heavy, GEO).design.frequencies_hz[0]
    assert f_heavy < 0.87 * f_nominal
    short = design_observer(fem.BeamFE.from_boom(BOOM, GEO), sample_time_s=0.001)
    assert short.sample_time_s == 0.001 and np.abs(short.discrete_poles).max() < 1.0


# -- estimation against the FE truth ------------------------------------------------------
def test_fe_noiseless_tracking(truth):
    model, resp = truth
    est = run(fe_observer(), *synthesise(model, resp, noise=False))
    rms, mx, srms, smx = tip_errors(resp, est, t_from=0.0)
    # measured: 0.005 / 0.04 mm, 0.01 / 0.02 mrad (tip deflection range −216..−83 mm)
    assert rms < 0.05e-3 and mx < 0.2e-3
    assert srms < 0.05e-3 and smx < 0.1e-3
    # rates and the gyro predictions
    ed = np.array([e.tip_deflection_rate_m_s for e in est]) - resp.qd[::EVERY, model.tip_deflection_index]
    assert np.sqrt(np.mean(ed**2)) < 2e-3  # measured 0.3 mm/s
    ethd = np.array([e.theta_rate_rad_s for e in est]) - resp.theta_rate_rad_s[::EVERY]
    # the cubic's acceleration steps (±0.32 rad/s² at start and end) take the
    # jerk model a few samples: measured max 1.3 mrad/s, RMS 0.1 mrad/s
    assert np.abs(ethd).max() < 3e-3 and np.sqrt(np.mean(ethd**2)) < 3e-4


def test_fe_noisy_tracking(truth):
    model, resp = truth
    t, th, gyro, acc = synthesise(model, resp, noise=True, seed=0)
    est = run(fe_observer(), t, th, gyro, acc)
    rms, mx, srms, smx = tip_errors(resp, est)
    # measured (seed 0): 0.32 / 1.31 mm, 0.12 / 0.44 mrad
    assert rms < 0.6e-3 and mx < 2.5e-3
    assert srms < 0.25e-3 and smx < 1.0e-3
    # biases converge; the bias-free gyro predictions explain the gyros to the noise level
    bias = np.array(est[-1].gyro_bias_rad_s)
    assert np.abs(bias - np.radians(GYRO_BIAS_DEG_S)).max() < math.radians(0.03)
    pred = np.array([e.gyro_rad_s for e in est]) + np.array([e.gyro_bias_rad_s for e in est])
    resid = (gyro - pred)[t >= 1.0]
    assert np.sqrt(np.mean(resid**2)) < 1.05 * GYRO_SIGMA


def test_fe_converges_from_a_wrong_initial_state(truth):
    """Undeformed beam and zero biases at t = 0 (172 mm and 0.3-0.8 °/s off)."""
    model, resp = truth
    t, th, gyro, acc = synthesise(model, resp, noise=True, seed=1)
    est = run(fe_observer(), t, th, gyro, acc, at_rest=False)
    ey = np.abs(np.array([e.tip_deflection_m for e in est]) - resp.tip_deflection_m[::EVERY])
    assert ey[0] > 0.15
    # measured: 7 mm at 2 s; 0.75 / 2.6 mm RMS / max for t >= 3 s
    assert ey[int(2.0 / T)] < 15e-3
    rms, mx, _, _ = tip_errors(resp, est, t_from=3.0)
    assert rms < 1.5e-3 and mx < 4e-3


def test_foh_beats_zoh(truth):
    model, resp = truth
    data = synthesise(model, resp, noise=False)
    foh = tip_errors(resp, run(fe_observer(), *data))[0]
    zoh = tip_errors(resp, run(fe_observer(discretisation="zoh"), *data))[0]
    assert foh < 0.2 * zoh  # measured 0.005 vs 0.14 mm


def test_fe_noisy_with_accelerometers(truth):
    model, resp = truth
    est = run(fe_observer(use_accelerometers=True), *synthesise(model, resp, noise=True, seed=0))
    rms, mx, _, _ = tip_errors(resp, est)
    assert rms < 0.4e-3 and mx < 1.5e-3  # measured 0.17 / 0.6 mm
    est = run(fe_observer(**vars_with_tip()), *synthesise(model, resp, noise=True, seed=0))
    rms, mx, _, _ = tip_errors(resp, est)
    assert rms < 0.6e-3 and mx < 2.0e-3  # measured 0.29 / 0.8 mm
    assert abs(est[-1].tip_force_n) < 20.0


def vars_with_tip() -> dict:
    cfg = ObserverConfig.with_tip_load_estimation()
    return {k: getattr(cfg, k) for k in ("use_accelerometers", "tip_force_state", "tip_force_walk_n_rts",
                                         "accel_noise_density_m_s2_rthz")}


def test_bench_reports_the_time_it_measured():
    import time

    from systems.boom.controllers.vdc import bench_observer

    t0 = time.perf_counter()
    out = bench_observer.run(repeat=2, number=200)
    elapsed = time.perf_counter() - t0
    us = out["us_per_step"]
    assert set(us) == {"default", "accelerometers", "with_tip_load_estimation"}
    # In µs and part of the call (measured 48 %; the designs take the rest).
    timed = sum(us.values()) * 1e-6 * 200 * 2 + sum(out["design_ms"].values()) * 1e-3
    assert 0.05 * elapsed < timed <= elapsed
    # The tip-load estimation adds one state (the tip force) to the observer it times.
    assert out["n_states"]["with_tip_load_estimation"] == out["n_states"]["default"] + 1


def test_observer_does_not_import_mujoco():
    code = "import sys, systems.boom.controllers.vdc.observer, systems.boom.controllers.vdc.bench_observer; assert 'mujoco' not in sys.modules"
    subprocess.run([sys.executable, "-c", code], check=True)
