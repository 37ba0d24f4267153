"""Rayleigh damping (eq. 4.35): coefficients, modal ratios, damped eigenvalues, free decay.

Tolerances: coefficient round trip 1e-12; damped eigenvalues of the
state-space A reproduce ζ_i within 1e-8 (exact in theory); the simulated
free-vibration decay rate matches ζω within 2 %.
"""

import numpy as np
import pytest

from systems.boom import params
import fem


@pytest.fixture(scope="module")
def model():
    return fem.assemble(fem.BeamFE.from_boom(params.BoomParams(), params.ClosedChainGeometry()), 8)


@pytest.fixture(scope="module")
def modes(model):
    return fem.modal_analysis(model)


def test_coefficients_round_trip():
    w1, w2, z1, z2 = 7.4, 117.0, 0.01, 0.03
    a, b = fem.rayleigh_coefficients(w1, w2, z1, z2)
    np.testing.assert_allclose(fem.modal_damping_ratios([w1, w2], a, b), [z1, z2], rtol=1e-12)
    # equal ratios: α = 2ζ ω1ω2/(ω1+ω2), β = 2ζ/(ω1+ω2)
    a, b = fem.rayleigh_coefficients(w1, w2, 0.02, 0.02)
    assert a == pytest.approx(2 * 0.02 * w1 * w2 / (w1 + w2), rel=1e-13)
    assert b == pytest.approx(2 * 0.02 / (w1 + w2), rel=1e-13)


@pytest.mark.parametrize("pair", [(0, 1), (0, 2), (1, 3)])
def test_modal_ratios_at_chosen_modes(model, modes, pair):
    i, j = pair
    w = modes.omega_rad_s
    ab = fem.rayleigh_coefficients(w[i], w[j], 0.015, 0.04)
    zeta = fem.modal_analysis(model, rayleigh=ab).damping_ratios
    assert zeta[i] == pytest.approx(0.015, rel=1e-10)
    assert zeta[j] == pytest.approx(0.04, rel=1e-10)
    # C is diagonal in the mass-normalized modes with entries 2 ζ ω
    c = fem.rayleigh_damping(model, *ab)
    phi = modes.shapes
    np.testing.assert_allclose(phi.T @ c @ phi, np.diag(2 * zeta * w), atol=1e-8 * (2 * zeta * w).max())


def test_damped_eigenvalues_of_state_space(model, modes):
    w = modes.omega_rad_s
    ab = fem.rayleigh_coefficients(w[0], w[1], 0.01, 0.02)
    zeta = fem.modal_damping_ratios(w, *ab)
    a, _ = fem.state_space(model, rayleigh=ab)
    lam = np.linalg.eigvals(a)
    under = zeta < 1.0  # the highest modes are overdamped by βK
    lam = lam[np.imag(lam) > 0]
    lam = lam[np.argsort(np.abs(lam))]
    np.testing.assert_allclose(np.abs(lam), w[under], rtol=1e-8)
    np.testing.assert_allclose(-lam.real / np.abs(lam), zeta[under], rtol=1e-7)


def test_full_damping_matrix_leaves_rotation_undamped(model):
    c = fem.rayleigh_damping(model, 0.3, 1e-3, full=True)
    assert not np.any(c[0]) and not np.any(c[:, 0])
    np.testing.assert_array_equal(c[1:, 1:], fem.rayleigh_damping(model, 0.3, 1e-3))


@pytest.mark.parametrize("mode", [0, 1, 2])
def test_free_decay_matches_modal_rate(model, modes, mode):
    w = modes.omega_rad_s
    ab = fem.rayleigh_coefficients(w[0], w[1], 0.02, 0.03)
    zeta = fem.modal_damping_ratios(w, *ab)[mode]
    period = 2 * np.pi / w[mode]
    res = fem.simulate_clamped(
        model,
        t_end_s=12 * period,
        dt_s=period / 200,
        q0=0.01 * modes.shapes[:, mode],
        rayleigh=ab,
        gravity_m_s2=0.0,
    )
    y = res.tip_deflection_m
    peaks = np.where((y[1:-1] > y[:-2]) & (y[1:-1] >= y[2:]) & (y[1:-1] > 0))[0] + 1
    assert len(peaks) >= 5
    slope = np.polyfit(res.t_s[peaks], np.log(y[peaks]), 1)[0]
    assert -slope == pytest.approx(zeta * w[mode], rel=0.02)
    # modal coordinate follows e^{-ζωt}(cos ω_d t + ζω/ω_d sin ω_d t) closely
    eta = res.q @ model.m_qq @ modes.shapes[:, mode] / 0.01
    wd = w[mode] * np.sqrt(1 - zeta**2)
    t = res.t_s
    exact = np.exp(-zeta * w[mode] * t) * (np.cos(wd * t) + zeta * w[mode] / wd * np.sin(wd * t))
    assert np.abs(eta - exact).max() < 0.02
