"""Seed-004 eq. 17-25: localisation of the nonlinear inertia and exactness of the FL."""

from __future__ import annotations

import functools

import numpy as np
import pytest

from systems.cart_arm.controllers.model import build_model
from systems.cart_arm.controllers.feedback_linearization import build_feedback_linearization
from systems.cart_arm.params import CartArmParams

RNG = np.random.default_rng(17)


@pytest.fixture(scope="module", params=[False, True], ids=["one_arm", "articulated"])
def fl(request):
    return build_feedback_linearization(build_model(CartArmParams(articulated=request.param)))


def _random_state(model):
    xi = RNG.normal(size=model.n) * 0.8
    xi[model.n_rigid:] *= 0.05
    return xi, RNG.normal(size=model.n)


def test_nonlinearity_localised(fl):
    """M̃11 constant; M̃01 constant (one arm) / only its cart row varies (articulated, cos θ1 · L vᵀ)."""
    m, nr = fl.model, fl.model.n_rigid
    mt0 = fl.transformed_mass(np.zeros(m.n))
    for _ in range(5):
        xi, _ = _random_state(m)
        d = fl.transformed_mass(xi) - mt0
        np.testing.assert_allclose(d[nr:, nr:], 0.0, atol=1e-12)
        if not m.articulated:
            np.testing.assert_allclose(d[:nr, nr:], 0.0, atol=1e-12)
            assert fl.residual_terms == ()
        else:
            np.testing.assert_allclose(d[1:nr, nr:], 0.0, atol=1e-12)
            a1 = m.arms[0]
            v = a1.h_kg - 0.5 * a1.mass_kg * a1.tip
            np.testing.assert_allclose(d[0, m.flex_slice(0)], (np.cos(xi[1]) - 1.0) * a1.length_m * v, atol=1e-12)
            np.testing.assert_allclose(d[0, m.flex_slice(1)], 0.0, atol=1e-12)
            assert fl.residual_terms == (0,)


def test_fl_gives_eq22_exactly_and_eq25_with_its_remainder(fl):
    """Plant accelerations (model.accelerations) under E_a = eq. 23(U) vs the linear eq. 22 / 25."""
    m, nr = fl.model, fl.model.n_rigid
    mm, cc, kk, bb = fl.second_order_matrices()
    for _ in range(6):
        xi, xd = _random_state(m)
        u = RNG.normal(size=m.n_inputs) * 5.0
        e_a = fl.voltage(xi, xd, u)
        eta_dd = fl.l_inv @ m.accelerations(xi, xd, e_a)
        eta, eta_d = fl.l_inv @ xi, fl.l_inv @ xd
        lin = mm @ eta_dd + cc @ eta_d + kk @ eta - bb @ u
        scale = np.max(np.abs(mm @ eta_dd))
        np.testing.assert_allclose(lin[:nr], 0.0, atol=1e-10 * scale)  # eq. 22 exactly
        np.testing.assert_allclose(lin[nr:], fl.eq25_remainder(xi, xd, u), atol=1e-10 * scale)  # eq. 25
        if not m.articulated:
            np.testing.assert_allclose(fl.voltage_eq24(xi, xd, u), e_a, rtol=1e-10, atol=1e-12)


def test_fl_is_identity_at_rest_and_remainder_small_near_rest(fl):
    m = fl.model
    u = np.arange(1.0, m.n_inputs + 1.0)
    z = np.zeros(m.n)
    np.testing.assert_allclose(fl.voltage(z, z, u), u, rtol=1e-12)
    xi, xd = _random_state(m)
    eps = 1e-3
    mm, cc, kk, bb = fl.second_order_matrices()
    linear_size = np.max(np.abs((bb @ (eps * u))[m.n_rigid:])) + np.max(np.abs(kk @ (fl.l_inv @ (eps * xi))))
    assert np.max(np.abs(fl.eq25_remainder(eps * xi, eps * xd, eps * u))) < 1e-3 * linear_size


def test_linear_model_is_jacobian_linearization(fl):
    a, b = fl.model.linearization()
    ss = fl.linear_state_space()
    np.testing.assert_allclose(ss.a, a, atol=1e-9 * np.max(np.abs(a)))
    np.testing.assert_allclose(ss.b, b, atol=1e-9 * np.max(np.abs(b)))
    sse = fl.linear_state_space(coordinates="eta")
    np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(sse.a)), np.sort_complex(np.linalg.eigvals(a)),
                               atol=1e-8)
    assert ss.c.shape == (fl.model.n + fl.model.n_rigid, 2 * fl.model.n)


def test_bad_input(fl):
    with pytest.raises(ValueError, match="u must"):
        fl.voltage(np.zeros(fl.model.n), np.zeros(fl.model.n), np.zeros(7))
    with pytest.raises(ValueError, match="coordinates"):
        fl.linear_state_space(coordinates="q")


@functools.cache
def _articulated_design():
    import warnings
    from dataclasses import replace

    from systems.cart_arm.controllers.design import design_fl
    from systems.cart_arm.params import CartArmParams

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return design_fl(replace(CartArmParams(), articulated=True), check_robustness=False)


def _model_closed_loop_eigs(theta2_rad, law):
    d = _articulated_design()
    m, fl, g = d.model, d.fl, d.gain
    n, nr = m.n, m.n_rigid
    ref = np.zeros(n)
    ref[2] = theta2_rad
    volt = getattr(fl, law)

    def f(x):
        xd = x[n:].copy()
        xd[nr:] = 0.0  # modal rates not measured
        u = -g @ np.concatenate([x[:n] - ref, xd])
        return np.concatenate([x[n:], m.accelerations(x[:n], x[n:], volt(x[:n], xd, u))])

    x0 = np.concatenate([ref, np.zeros(n)])
    a = np.column_stack([(f(x0 + 1e-6 * e) - f(x0 - 1e-6 * e)) / 2e-6 for e in np.eye(2 * n)])
    return np.linalg.eigvals(a)


def test_collocated_fl_equals_eq23_at_origin_and_is_stable_off_origin():
    import math

    e0_paper = _model_closed_loop_eigs(0.0, "voltage")
    e0_coll = _model_closed_loop_eigs(0.0, "voltage_collocated")
    np.testing.assert_allclose(np.sort_complex(e0_coll), np.sort_complex(e0_paper), rtol=1e-5, atol=1e-6)
    th = math.radians(-30.0)
    # eq. 23: unstable (measured +0.447 ± 5.83j 1/s; +5.1 ± 30.7j with the gain designed for the elbow tachometer)
    assert np.max(_model_closed_loop_eigs(th, "voltage").real) > 0.2
    assert np.max(_model_closed_loop_eigs(th, "voltage_collocated").real) < 0.0  # model: all stable
