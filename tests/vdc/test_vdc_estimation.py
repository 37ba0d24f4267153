"""vdc.estimation: the boom-independent estimator building blocks."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg

from vdc.estimation import (
    check_positive,
    continuous_kalman_gain,
    design_linear_observer,
    discretise_observer,
    measurement_noise_intensity,
    modal_truncation,
    process_noise_intensity,
    white_noise_sigma,
    zoh_transition,
)

# A damped oscillator measured in position: small, well conditioned.
A = np.array([[0.0, 1.0], [-4.0, -0.4]])
B = np.array([[0.0], [1.0]])
C = np.array([[1.0, 0.0]])
D = np.zeros((1, 1))
Q = np.diag([0.0, 0.5])
R = np.array([[1e-2]])
T = 0.01


def test_kalman_gain_matches_the_unscaled_riccati_equation():
    p = scipy.linalg.solve_continuous_are(A.T, C.T, Q, R)
    expected = p @ C.T @ np.linalg.inv(R)
    assert np.allclose(continuous_kalman_gain(A, C, Q, R), expected, rtol=1e-10)
    # State scaling only conditions the problem; the gain is the same.
    assert np.allclose(continuous_kalman_gain(A, C, Q, R, np.array([1e-3, 10.0])), expected, rtol=1e-8)
    assert np.all(np.linalg.eigvals(A - expected @ C).real < 0.0)


def test_discretisation_zoh_and_foh():
    gain = continuous_kalman_gain(A, C, Q, R)
    phi, g_prev, g_now = discretise_observer(A, B, C, D, gain, T, "zoh")
    assert np.allclose(phi, scipy.linalg.expm((A - gain @ C) * T))
    assert not g_now.any()
    phi_f, g_prev_f, g_now_f = discretise_observer(A, B, C, D, gain, T, "foh")
    assert np.allclose(phi_f, phi)
    # A constant input is held the same way by both holds.
    assert np.allclose(g_prev_f + g_now_f, g_prev)
    design = design_linear_observer(A, B, C, D, Q, R, T, hold="foh")
    assert np.array_equal(design.gain, gain) and np.array_equal(design.gamma_now, g_now_f)
    with pytest.raises(ValueError):
        discretise_observer(A, B, C, D, gain, T, "tustin")


def test_zoh_transition():
    a_d, b_d = zoh_transition(A, B, T)
    assert np.allclose(a_d, scipy.linalg.expm(A * T))
    assert np.allclose(b_d, np.linalg.solve(A, (a_d - np.eye(2)) @ B))


def test_modal_truncation():
    k = np.array([[2.0, -1.0], [-1.0, 1.0]])
    m = np.diag([1.0, 2.0])
    lam, omega, shapes = modal_truncation(k, m, 1, sign_dof=1)
    assert omega.shape == (1,) and omega[0] == pytest.approx(math.sqrt(lam[0]))
    assert shapes[1, 0] > 0.0
    assert np.allclose(shapes.T @ m @ shapes, np.eye(1))
    assert np.allclose(k @ shapes, m @ shapes * lam[0])
    with pytest.raises(ValueError):
        modal_truncation(-k, m, 1)


def test_noise_helpers():
    assert white_noise_sigma(0.1, 0.002) == 0.1 / math.sqrt(0.004)
    assert np.array_equal(measurement_noise_intensity([1.0, 2.0], 0.5), np.diag([0.5, 2.0]))
    q = process_noise_intensity([np.array([1.0, 0.0]), np.array([1.0, 1.0])], [2.0, 1.0])
    assert np.array_equal(q, q.T) and np.allclose(q, [[5.0, 1.0], [1.0, 1.0]])
    assert check_positive("x", 0.0, allow_zero=True) == 0.0
    for bad in (0.0, -1.0, math.inf, math.nan):
        with pytest.raises(ValueError):
            check_positive("x", bad)
