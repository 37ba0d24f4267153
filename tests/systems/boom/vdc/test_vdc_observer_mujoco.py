"""systems.boom.controllers.vdc.observer against the MuJoCo plant (systems.boom.model.build_plant).

The plant is driven by a piston-force profile that is open loop as far as the
observer is concerned: a stiff position servo on the true piston stroke
(``F = F_ff + k_p (x_r − x) + k_d (ẋ_r − ẋ)``, standing in for the hydraulic
cylinder) follows a cubic stroke reference.  A fixed force schedule cannot be
used because the holding force falls with the stroke (5.37 kN at x = 0.02 m,
4.43 kN at 0.15 m): at constant force the boom runs away in ~0.5 s.

* "violent": x 3 → 150 mm in 1 s, θ 22.7° → ~43° peak, the tip rings with
  ±250 mm (tip deflection −386..+103 mm);
* "gentle": x 3 → 120 mm in 2.5 s, θ 22.7° → 35.6°, ±40 mm ringing.

Sensors are read every 2 ms (4 physics steps of 0.5 ms): ``boom_angle``, the
in-plane gyro rate ``−imu_k_gyro[1]`` (the hinges turn about −y) and the
accelerometer ``(imu_k_accel[0], imu_k_accel[2])`` (along, transverse).
Truth: y_t = (tip − clamp) · e_n(θ) with θ the ``boom_pivot`` angle (the clamp
lies on the boom axis through the pivot), φ_t = angle of the tip body − θ.
"""

from __future__ import annotations

import dataclasses
import math

import mujoco
import numpy as np
import pytest

import systems.boom.model as mm
from systems.boom import params
from systems.boom.measurements import Measurements
from systems.boom.controllers.vdc.observer import ENCODER_RESOLUTION_RAD, BoomObserver, ObserverConfig
from vdc.trajectory import CubicPath

BOOM = params.BoomParams()
GEO = params.ClosedChainGeometry()
HEAVY = dataclasses.replace(BOOM, tip=params.TipLoad(mass_kg=90.0))
T = 0.002
KP, KD = 2e5, 4e3  # N/m, N s/m (k_d < 2 m_piston / Δt for the explicit force)


def simulate(plant, *, x1: float, t1: float, t_end: float = 6.0) -> dict[str, np.ndarray]:
    model, data = plant.model, plant.make_data()
    nsub = int(round(T / model.opt.timestep))
    path = CubicPath(0.003, x1, 0.5, t1)
    piston, pivot = data.joint("piston_stroke"), data.joint("boom_pivot")
    rows = []
    for _ in range(int(round(t_end / T)) + 1):
        th = float(pivot.qpos[0])
        e_n = np.array([-math.sin(th), 0.0, math.cos(th)])
        rel = data.site("tip").xpos - data.site("clamp").xpos
        r_tip = data.body("tip_load").xmat.reshape(3, 3)
        row = [data.time, data.sensor("boom_angle").data[0], data.sensor("boom_rate").data[0]]
        row += [-data.sensor(f"imu_{k}_gyro").data[1] for k in (1, 2, 3)]
        for k in (1, 2, 3):
            a = data.sensor(f"imu_{k}_accel").data
            row += [a[0], a[2]]
        for k in (1, 2, 3):
            r = data.site(f"imu_{k}").xmat.reshape(3, 3)
            row.append(math.atan2(r[2, 0], r[0, 0]))
        row += [float(rel @ e_n), math.atan2(r_tip[2, 0], r_tip[0, 0]) - th, float(piston.qpos[0])]
        rows.append(row)
        for _ in range(nsub):
            xr, vr, _ = path.evaluate(data.time)
            data.ctrl[0] = 5400.0 - 1e4 * xr + KP * (xr - piston.qpos[0]) + KD * (vr - piston.qvel[0])
            mujoco.mj_step(model, data)
    a = np.array(rows)
    return dict(
        t=a[:, 0], theta=a[:, 1], rate=a[:, 2], gyro=a[:, 3:6], accel=a[:, 6:12].reshape(-1, 3, 2),
        imu_angle=a[:, 12:15], yt=a[:, 15], phit=a[:, 16], x=a[:, 17],
    )


@pytest.fixture(scope="module")
def plant():
    return mm.build_plant()


@pytest.fixture(scope="module")
def violent(plant):
    return simulate(plant, x1=0.15, t1=1.5)


@pytest.fixture(scope="module")
def gentle(plant):
    return simulate(plant, x1=0.12, t1=3.0)


@pytest.fixture(scope="module")
def gentle_heavy():
    return simulate(mm.build_plant(mm.PlantConfig(boom=HEAVY)), x1=0.12, t1=3.0)


def sensors(s, *, noise: bool, seed: int = 0):
    th, gyro, acc = s["theta"].copy(), s["gyro"].copy(), s["accel"].copy()
    if noise:
        rng = np.random.default_rng(seed)
        th = ENCODER_RESOLUTION_RAD * np.round(th / ENCODER_RESOLUTION_RAD)
        gyro += np.radians([0.5, -0.3, 0.8]) + rng.normal(0.0, math.radians(0.015) / math.sqrt(2 * T), gyro.shape)
        acc += rng.normal(0.0, 0.0015 / math.sqrt(2 * T), acc.shape)
    return th, gyro, acc


def errors(obs: BoomObserver, s, *, noise: bool, seed: int = 0, t_from: float = 1.0):
    th, gyro, acc = sensors(s, noise=noise, seed=seed)
    y, phi = [], []
    for i in range(len(s["t"])):
        m = Measurements(float(s["t"][i]), float(th[i]), tuple(gyro[i]), tuple(map(tuple, acc[i])), 0.0, 0.0, 0.0)
        e = obs.reset(m) if i == 0 else obs.update(m)
        y.append(e.tip_deflection_m)
        phi.append(e.tip_slope_rad)
    sel = s["t"] >= t_from
    ey = (np.array(y) - s["yt"])[sel]
    es = (np.array(phi) - s["phit"])[sel]
    return (float(np.sqrt(np.mean(ey**2))), float(np.abs(ey).max()),
            float(np.sqrt(np.mean(es**2))), float(np.abs(es).max()))


def test_profiles_stay_in_range(violent, gentle):
    for s, lift in ((violent, 15.0), (gentle, 10.0)):
        assert 0.0 <= s["x"].min() and s["x"].max() < 0.3
        assert np.degrees(s["theta"].max() - s["theta"][0]) > lift
    assert np.ptp(violent["yt"]) > 0.4 and np.ptp(gentle["yt"]) > 0.06


def test_sensor_conventions(violent):
    """−gyro_y is the in-plane rate of the IMU site; the boom-angle sensor is θ."""
    s = violent
    d_angle = np.gradient(np.unwrap(s["imu_angle"], axis=0), T, axis=0)
    sel = slice(50, -50)
    err = d_angle[sel] - s["gyro"][sel]
    assert np.sqrt(np.mean(err**2)) < 0.05 * np.sqrt(np.mean(s["gyro"][sel] ** 2))
    assert np.corrcoef(s["gyro"][:, 0], s["rate"])[0, 1] > 0.9
    assert s["theta"][0] == pytest.approx(GEO.rest_angle_rad, abs=1e-3)


def test_rest_geometry_matches_the_observer_model(plant):
    """At rest the plant's y_t (tip relative to the clamp line) equals the
    observer's static P-δ deflection: measured −175.26 vs −175.59 mm."""
    data = plant.make_data()
    th = float(data.joint("boom_pivot").qpos[0])
    rel = data.site("tip").xpos - data.site("clamp").xpos
    y_true = float(rel @ np.array([-math.sin(th), 0.0, math.cos(th)]))
    obs = BoomObserver.from_params(BOOM, GEO)
    est = obs.reset(Measurements(0.0, th, (0.0,) * 3, ((0.0, 0.0),) * 3, 0.0, 0.0, 0.0))
    assert est.tip_deflection_m == pytest.approx(y_true, abs=0.6e-3)
    # the linear model (no P-δ) is 3.4 mm short
    lin = BoomObserver.from_params(BOOM, GEO, config=ObserverConfig(axial_gravity=False))
    lin_est = lin.reset(Measurements(0.0, th, (0.0,) * 3, ((0.0, 0.0),) * 3, 0.0, 0.0, 0.0))
    assert lin_est.tip_deflection_m - y_true > 2.5e-3


def test_violent_ringing(violent):
    obs = BoomObserver.from_params(BOOM, GEO)
    rms, mx, srms, smx = errors(obs, violent, noise=False)
    # measured 1.06 / 2.64 mm, 0.27 / 0.6 mrad; the rest grows with the square of
    # the (±250 mm) vibration: large-deflection kinematics the linear beam lacks
    assert rms < 1.6e-3 and mx < 4.0e-3 and srms < 0.5e-3
    rms, mx, srms, smx = errors(obs, violent, noise=True)
    assert rms < 1.8e-3 and mx < 5.0e-3 and srms < 0.6e-3  # measured 1.11 / 3.3 mm, 0.3 mrad


def test_gentle_lift(gentle):
    obs = BoomObserver.from_params(BOOM, GEO)
    rms, mx, srms, smx = errors(obs, gentle, noise=False)
    assert rms < 0.5e-3 and mx < 1.0e-3 and srms < 0.15e-3  # measured 0.26 / 0.54 mm, 0.06 mrad
    rms, mx, srms, smx = errors(obs, gentle, noise=True)
    assert rms < 0.9e-3 and mx < 2.5e-3 and srms < 0.3e-3  # measured 0.48 / 1.46 mm, 0.15 mrad


def test_tip_load_mismatch(gentle_heavy):
    """Plant tip load 90 kg (+50 %; static deflection −300 mm).  Given the right
    load the observer stays at the mm level; with the nominal 60 kg it inherits
    the ~75 mm static error of its gravity model; accelerometers + the
    tip-force state recover most of it."""
    right = errors(BoomObserver.from_params(HEAVY, GEO), gentle_heavy, noise=True)
    assert right[0] < 2.0e-3 and right[1] < 5.0e-3  # measured 1.13 / 3.27 mm
    wrong = errors(BoomObserver.from_params(BOOM, GEO), gentle_heavy, noise=True)
    assert wrong[0] > 50e-3  # measured 74 mm
    cfg = ObserverConfig.with_tip_load_estimation()
    adapted = errors(BoomObserver.from_params(BOOM, GEO, config=cfg), gentle_heavy, noise=True)
    assert adapted[0] < 15e-3  # measured 8.3 / 21 mm
