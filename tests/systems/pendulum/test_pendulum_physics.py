"""The pendulum against hand-derived physics: free period, linearised poles, sine tracking.

The analytic model is written out here from the parameters alone (not from
the system's code): J θ̈ + b θ̇ + k θ = B v with J = rod about the pivot +
N² J_rotor, b = N² (K_t K_b / R + C_v), k = m g L/2, B = N K_t / R.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
import scipy.linalg

from scenarios.linearize import continuous_eigen, eigen_of_case, transition_jacobian
from scenarios.runner import RunConfig, run
from systems.pendulum.controllers import PDController, settings
from systems.pendulum.model import build_model
from systems.pendulum.params import CONTROL_PERIOD_S, PendulumParams
from systems.pendulum.plant import PendulumPlant
from systems.pendulum.sensors import PendulumSensors

P = PendulumParams()
M, L, R = P.rod.mass_kg, P.rod.length_m, P.rod.radius_m
N, KT, KB, RA = P.motor.gear_ratio, P.motor.torque_constant_n_m_a, P.motor.back_emf_v_s_rad, P.motor.resistance_ohm
J = M * L**2 / 3 + M * R**2 / 4 + N**2 * P.motor.rotor_inertia_kg_m2
B_DAMP = N**2 * (KT * KB / RA + P.motor.viscous_drag_n_m_s_rad)
K = M * 9.81 * L / 2
B_V = N * KT / RA


def _gains():
    c = PDController(P, settings("pd"), lambda t: (0.0, 0.0))
    return c.kp, c.kd


def test_small_angle_free_period_matches_2pi_sqrt_i_over_mgl():
    """Motor unpowered and open (no current): 1° swing; measured error 1.9e-5 = the amplitude's θ0²/16."""
    model = build_model(P)
    data = mujoco.MjData(model)
    data.qpos[0] = math.radians(1.0)
    crossings, prev = [], data.qpos[0]
    while data.time < 5.0:
        mujoco.mj_step(model, data)
        q = data.qpos[0]
        if prev > 0 >= q:  # downward zero crossing, interpolated within the step
            crossings.append(data.time - model.opt.timestep * q / (q - prev))
        prev = q
    period = float(np.mean(np.diff(crossings)))
    assert len(crossings) >= 4
    assert period == pytest.approx(2 * math.pi * math.sqrt(J / K), rel=1e-4)


def _analytic_poles(closed_loop: bool) -> np.ndarray:
    kp, kd = _gains() if closed_loop else (0.0, 0.0)
    return np.sort_complex(np.roots([J, B_DAMP + B_V * kd, K + B_V * kp]))


@pytest.mark.parametrize("closed_loop", [False, True])
def test_eig_case_matches_the_characteristic_polynomial(closed_loop):
    """``python -m scenarios eig pendulum``: measured 0.75 % (open) and 1.0 % (closed) at the 0.5 ms step."""
    found = np.sort_complex(eigen_of_case("pendulum", closed_loop=closed_loop).eigenvalues)
    expected = _analytic_poles(closed_loop)
    assert np.max(np.abs(found - expected) / np.abs(expected)) < 0.025


def test_the_linearisation_converges_to_the_sampled_analytic_loop_as_the_step_shrinks():
    """Against the exact ZOH discretisation of the analytic loop (the 2 ms sample-and-hold alone moves
    the poles by 1.3 %), the error is first order in the physics step (the motor law is explicit):
    measured 1.03 % at 0.5 ms, 0.20 % at 0.1 ms, 0.010 % at 5 µs."""
    kp, kd = _gains()
    a = np.array([[0.0, 1.0], [-K / J, -B_DAMP / J]])
    b = np.array([[0.0], [B_V / J]])
    exp = scipy.linalg.expm(np.block([[a, b], [np.zeros((1, 3))]]) * CONTROL_PERIOD_S)
    phi = exp[:2, :2] - exp[:2, 2:] @ np.array([[kp, kd]])
    expected = np.sort_complex(np.log(np.linalg.eigvals(phi).astype(complex)) / CONTROL_PERIOD_S)
    plant = PendulumPlant(P, timestep_s=5e-6)
    plant.start()
    controller = PDController(P, settings("pd"), lambda t: (0.0, 0.0))
    sensors = PendulumSensors(plant, np.random.default_rng(0), ideal=True)
    jac = transition_jacobian(plant, CONTROL_PERIOD_S, 400, sensors=sensors, controller=controller)
    found = np.sort_complex(continuous_eigen(jac, CONTROL_PERIOD_S).eigenvalues)
    assert np.max(np.abs(found - expected) / np.abs(expected)) < 5e-4


def test_sine_tracking_error_matches_the_closed_loop_frequency_response():
    """PD + gravity feed-forward leaves e/r = (J s² + b s) / (J s² + (b + B K_d) s + k + B K_p) at s = jω."""
    r = run(RunConfig("pendulum-swing", write=False, record=False))
    kp, kd = _gains()
    s = 2j * math.pi * 0.5
    ratio = abs((J * s**2 + B_DAMP * s) / (J * s**2 + (B_DAMP + B_V * kd) * s + K + B_V * kp))
    assert r.metrics["max_error_deg"] == pytest.approx(20.0 * ratio, rel=0.01)  # measured 0.22 %
    assert r.metrics["rms_error_deg"] == pytest.approx(20.0 * ratio / math.sqrt(2), rel=0.01)
