"""State-space form for the observer (thesis Appendix B, eq. 1-6) and output matrices.

Tolerances: eigenvalues vs modal analysis 1e-8; static gains vs
static_deflection 1e-9; initial accelerations vs the simulator 1e-10.
"""

import math

import numpy as np
import pytest

from systems.boom import params
import fem


@pytest.fixture(scope="module")
def model():
    return fem.assemble(fem.BeamFE.from_boom(params.BoomParams(), params.ClosedChainGeometry()), 6)


def test_shapes_and_structure(model):
    n = model.n_flexible
    a, b = fem.state_space(model)
    assert a.shape == (2 * n, 2 * n) and b.shape == (2 * n, 3)
    np.testing.assert_array_equal(a[:n, :n], 0.0)
    np.testing.assert_array_equal(a[:n, n:], np.eye(n))
    np.testing.assert_array_equal(b[:n], 0.0)
    _, b2 = fem.state_space(model, gravity_input=False)
    np.testing.assert_allclose(b2, b[:, :2])
    assert fem.INPUT_NAMES == ("base_accel_rad_s2", "tip_force_n", "transverse_gravity_m_s2")


def test_undamped_eigenvalues_are_natural_frequencies(model):
    a, _ = fem.state_space(model)
    lam = np.linalg.eigvals(a)
    w = np.sort(np.abs(lam.imag[lam.imag > 0]))
    np.testing.assert_allclose(w, fem.modal_analysis(model).omega_rad_s, rtol=1e-8)
    assert np.abs(lam.real).max() < 1e-6 * w.max()


def test_static_gains(model):
    n = model.n_flexible
    a, b = fem.state_space(model, rayleigh=(0.2, 1e-4))
    gains = -np.linalg.solve(a, b)  # steady state per unit input
    assert np.abs(gains[n:]).max() < 1e-9 * np.abs(gains[:n]).max()
    theta, g = 0.35, 9.81
    static = fem.static_deflection(model, theta, gravity_m_s2=g)
    np.testing.assert_allclose(gains[:n, 2] * g * math.cos(theta), static.q, rtol=1e-9)
    tip = fem.static_deflection(model, 0.0, gravity_m_s2=0.0, tip_force_n=1.0)
    np.testing.assert_allclose(gains[:n, 1], tip.q, rtol=1e-9)
    np.testing.assert_allclose(gains[:n, 0], np.linalg.solve(model.k_qq, -model.m_qtheta), rtol=1e-9)


def test_input_matrix_matches_simulator(model):
    n = model.n_flexible
    _, b = fem.state_space(model)
    theta, thdd, f, g = 0.2, 3.0, 40.0, 9.81
    u = np.array([thdd, f, g * math.cos(theta)])
    res = fem.simulate_clamped(
        model, t_end_s=1e-3, dt_s=1e-3, theta_rad=lambda t: (theta, 0.0, thdd), tip_force_n=f, gravity_m_s2=g
    )
    np.testing.assert_allclose(b[n:] @ u, res.qdd[0], rtol=1e-10, atol=1e-10 * np.abs(res.qdd[0]).max())


def test_output_matrix_picks_states(model):
    n, N = model.n_flexible, model.n_elements
    c = fem.output_matrix(
        model,
        [("slope_rate", 2), ("slope_rate", "tip"), ("deflection", "tip"), ("slope", "tip"), ("deflection_rate", 1)],
    )
    assert c.shape == (5, 2 * n)
    x = np.arange(2 * n, dtype=float)
    np.testing.assert_array_equal(
        c @ x,
        [n + model.dof_index(2, "slope"), n + model.tip_slope_index, model.tip_deflection_index, model.tip_slope_index, n + 0],
    )
    assert model.dof_index(N, "slope") == model.tip_slope_index


def test_output_matrix_gyro_reading_from_simulation(model):
    res = fem.simulate_clamped(model, t_end_s=0.2, dt_s=1e-3, theta_rad=lambda t: (t, 1.0, 0.0))
    c = fem.output_matrix(model, [("slope_rate", "tip")])
    x = np.column_stack([res.q, res.qd])
    np.testing.assert_array_equal((x @ c.T)[:, 0], res.qd[:, model.tip_slope_index])


@pytest.mark.parametrize(
    "outputs, match",
    [
        ([("slope_rate", 0)], "node"),
        ([("slope_rate", 7)], "node"),
        ([("acceleration", 1)], "kind"),
        ([("slope", "root")], "node"),
        (["slope"], r"outputs\[0\]"),
    ],
)
def test_output_matrix_bad_inputs(model, outputs, match):
    with pytest.raises(ValueError, match=match):
        fem.output_matrix(model, outputs)
