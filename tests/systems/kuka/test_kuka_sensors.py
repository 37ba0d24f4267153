"""The KUKA 361's sensors: the wrist F/T sign at rest, the encoders' counts, the velocity estimate, the noise."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from systems.kuka.params import KukaParams
from systems.kuka.plant import KukaPlant, hold_torques
from systems.kuka.scenarios import working_pose
from systems.kuka.sensors import KukaSensors

G = 9.81


def _held(q):
    """A frictionless plant held at ``q`` by the drive currents of its gravity-minus-spring torques, 0.1 s on."""
    plant = KukaPlant(friction=False)
    tau = hold_torques(plant, q)
    plant.reset(q)
    plant.start()
    currents = tau / np.array([d.torque_per_amp_nm_a for d in plant.params.drives])
    assert np.all(np.abs(currents) < 5.1)  # the pose is holdable within the current limits
    for _ in range(200):
        plant.step(currents)
    return plant


@pytest.mark.parametrize("q", [working_pose(), (0.3, 0.4, 1.1, 0.7, -0.9, 0.5)])
def test_wrist_sensor_reads_the_end_effectors_weight_at_rest(q):
    """Force = −(EE weight vector) in the EE frame, R_EEᵀ (0, 0, +m g); moment = c × that (ideal: measured exact).

    The weight comes from the parameters (m_ee, c_ee, g), not from the sensor: MuJoCo's ``force`` sensor
    reports the wrench the arm exerts on the end-effector (the arm holds it up).
    """
    plant = _held(q)
    assert np.max(np.abs(plant.data.qvel)) < 1e-12  # measured 1e-34: held exactly
    ee = plant.params.end_effector
    _, R = plant.end_effector_pose()
    support = R.T @ np.array((0.0, 0.0, ee.mass_kg * G))
    ideal = KukaSensors(plant, np.random.default_rng(0), ideal=True).sample(0.0, plant.data)
    assert ideal.wrench_c[:3] == pytest.approx(support, abs=1e-9)
    assert ideal.wrench_c[3:] == pytest.approx(np.cross(ee.com_m, support), abs=1e-9)
    sensors = KukaSensors(plant, np.random.default_rng(1))
    mean = np.mean([sensors.sample(0.0, plant.data).wrench_c for _ in range(200)], axis=0)
    s = plant.params.sensors
    assert mean[:3] == pytest.approx(support, abs=s.force_resolution_n)
    assert mean[3:] == pytest.approx(np.cross(ee.com_m, support), abs=s.torque_resolution_n_m)


def test_readings_are_quantised_noisy_and_saturate_at_the_sensor_range():
    plant = _held(working_pose())
    s = plant.params.sensors
    sensors = KukaSensors(plant, np.random.default_rng(2))
    w = np.array([sensors.sample(0.0, plant.data).wrench_c for _ in range(400)])
    steps = w / np.array((s.force_resolution_n,) * 3 + (s.torque_resolution_n_m,) * 3)
    assert np.max(np.abs(steps - np.round(steps))) < 1e-6
    assert np.all(np.std(w, axis=0) > 0.0)
    plant.data.sensordata[:3] = (1000.0, -1000.0, 20.0)
    far = sensors.sample(0.0, plant.data).wrench_c
    assert far[0] == pytest.approx(s.force_range_n) and far[1] == pytest.approx(-s.force_range_n)


def _fake(q, qd, model_plant):
    return SimpleNamespace(qpos=np.asarray(q, dtype=float), qvel=np.asarray(qd, dtype=float),
                           sensordata=np.zeros(model_plant.model.nsensordata))


def test_encoders_round_to_whole_counts_of_4096_per_motor_revolution():
    plant = KukaPlant()
    sensors = KukaSensors(plant, np.random.default_rng(0))
    rng = np.random.default_rng(5)
    quanta = np.array([2 * math.pi / (4096 * abs(d.gear_ratio)) for d in plant.params.drives])
    for _ in range(50):
        q = rng.uniform(-2, 2, 6)
        meas = sensors.sample(0.0, _fake(q, np.zeros(6), plant))
        counts = meas.q_rad / quanta
        assert np.max(np.abs(counts - np.round(counts))) < 1e-6
        assert np.all(np.abs(meas.q_rad - q) <= quanta / 2 + 1e-15)


def test_velocity_estimate_follows_a_ramp_with_the_filters_lag():
    """At a constant rate w the filtered difference settles on w (to a count per period) after ~5 time constants."""
    plant = KukaPlant()
    p = plant.params
    sensors = KukaSensors(plant, np.random.default_rng(0))
    w = np.array((0.2, -0.1, 0.3, 0.5, -0.4, 0.6))
    T = p.control_period_s
    quanta = np.array([d.quantum_rad for d in p.drives])
    for k in range(200):
        meas = sensors.sample(k * T, _fake(0.1 + w * k * T, w, plant))
    assert np.all(np.abs(meas.qd_rad_s - w) < 2 * quanta / T)
    first = KukaSensors(plant, np.random.default_rng(0)).sample(0.0, _fake(w, w, plant))
    assert np.all(first.qd_rad_s == 0.0)
