"""The drives of the KUKA plant: current limit, torque per amp, the spring and the regularised friction law."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
from scipy.optimize import brentq

from systems.kuka.params import spring_torque_nm
from systems.kuka.plant import KukaPlant, hold_torques
from systems.kuka.scenarios import working_pose


def _held_currents(plant, q):
    tau = hold_torques(plant, q)
    return tau / np.array([d.torque_per_amp_nm_a for d in plant.params.drives])


def test_current_is_clipped_to_the_limit_and_reported():
    plant = KukaPlant()
    plant.reset(working_pose())
    plant.start()
    plant.step((10.0, -10.0, 0.0, 0.0, 0.0, 0.0))
    truth = dict(zip(plant.truth_names, plant.truth()))
    assert truth["i1_applied"] == pytest.approx(5.1) and truth["i2_applied"] == pytest.approx(-5.1)


def test_torque_per_amp_gives_the_acceleration_of_the_mass_matrix():
    """From rest, held against gravity, +1 A on motor 1: q̈ = M⁻¹ (N₁ K_t₁ e₁) (friction is 0 at rest)."""
    q = np.array(working_pose())
    plant = KukaPlant()
    i = _held_currents(plant, q)
    plant.reset(q)
    plant.start()
    i[0] += 1.0
    plant.step(i)
    M = np.zeros((6, 6))
    plant.set_state(np.concatenate((q, np.zeros(6))))
    mujoco.mj_fullM(plant.model, plant.data, M)
    d = plant.params.drives[0]
    expected = np.linalg.solve(M, np.eye(6)[0] * abs(d.gear_ratio) * d.torque_constant_nm_a)
    plant.reset(q)
    plant.start()
    plant.step(i)
    # the implicit viscous term changes the one-step acceleration by dt·b/M ≈ 1e-3 of it
    assert plant.data.qacc == pytest.approx(expected, rel=2e-3, abs=1e-6)


def test_spring_acts_on_joint_two_only():
    plant = KukaPlant(friction=False)
    q = np.array(working_pose())
    tau = plant.joint_torques(np.zeros(6), q, np.zeros(6))
    assert tau[1] == pytest.approx(spring_torque_nm(plant.params, q[1]))
    assert np.all(tau[[0, 2, 3, 4, 5]] == 0.0)


def test_friction_steady_speed_solves_the_regularised_law():
    """Axis 1 (no gravity) under a constant net torque τ = 0.5 k_c: the speed settles where
    k_c tanh(v / v_s) + k_v v = τ (root by brentq, an independent solve of the steady state)."""
    q = np.array(working_pose())
    plant = KukaPlant()
    i = _held_currents(plant, q)
    d = plant.params.drives[0]
    i[0] += 0.5 * d.coulomb_nm / d.torque_per_amp_nm_a  # the held currents already cancel the offset
    plant.reset(q)
    plant.start()
    for _ in range(4000):  # 2 s
        plant.step(i)
    v = plant.data.qvel[0]
    tau = 0.5 * d.coulomb_nm
    root = brentq(lambda x: d.coulomb_nm * math.tanh(x / d.friction_velocity_rad_s) + d.viscous_nm_s_rad * x - tau,
                  0.0, 1.0)
    assert v == pytest.approx(root, rel=1e-8)  # measured 4.8e-10 (the other joints stay within 1e-7 rad/s)
    assert root < 0.01  # below v_s: the regularised law's creep, not a slide
