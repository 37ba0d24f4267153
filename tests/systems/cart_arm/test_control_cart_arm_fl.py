"""The seed-004 cart-arm controllers on the paper's nonlinear model (no MuJoCo)."""

from __future__ import annotations

import numpy as np
import pytest

from systems.cart_arm.controllers.fl import CartArmFLController, CartArmPDController, minimum_jerk
from systems.cart_arm.controllers.simulation import initial_state, measure, settling_time, simulate_continuous, simulate_sampled
from scenarios.protocols import Controller

RNG = np.random.default_rng(26)


@pytest.fixture(scope="module", params=["one_arm", "articulated"])
def design(request, design_one, design_art):
    return design_one if request.param == "one_arm" else design_art


def test_state_reconstruction_from_sensors(design):
    m = design.model
    c = CartArmFLController(design, sample_time_s=0.002)
    x = np.concatenate([RNG.normal(size=m.n) * 0.3, RNG.normal(size=m.n)])
    meas = measure(m, 0.0, x)
    xi, xd = c.state_from(meas, q_dot=x[m.n + m.n_rigid:])
    np.testing.assert_allclose(xi, x[:m.n], atol=1e-12)
    np.testing.assert_allclose(xd, x[m.n:], atol=1e-12)


def test_protocol_record_and_saturation(design):
    m = design.model
    c = CartArmFLController(design, sample_time_s=0.002)
    assert isinstance(c, Controller)
    meas = measure(m, 0.0, initial_state(m, 1.5, np.pi / 3, -np.pi / 3))
    c.reset(meas)
    v = c.step(0.0, meas)
    assert len(v) == m.n_inputs and all(isinstance(x, float) for x in v)
    assert np.all(np.abs(v) <= np.array(m.voltage_limits_v))
    rec = c.record
    for key in ("cart_x_ref", "theta1_ref", "q1_est_1", "q1_est_2", "u0_v", "u1_v", "saturated"):
        assert key in rec
    assert ("theta2_ref" in rec) == m.articulated  # no elbow reference for one arm
    assert rec["saturated"] == 1.0  # 1.5 m, 60° asks for more than 10 V
    with pytest.raises(ValueError, match="strain1"):
        c.step(0.0, meas._replace(strain1=(0.0,)))


def test_options_validated(design):
    with pytest.raises(ValueError, match="sample_time_s"):
        CartArmFLController(design, sample_time_s=0.0)
    with pytest.raises(ValueError, match="modal_rate"):
        CartArmFLController(design, sample_time_s=0.001, modal_rate="observer")
    with pytest.raises(ValueError, match="reference"):
        CartArmFLController(design, sample_time_s=0.001, reference=(0.0,))
    assert minimum_jerk(0.5, 1.0)[0] == pytest.approx(0.5)


def test_sampled_controller_small_manoeuvre(design):
    """Linear regime (5 cm, 3°): the sampled controller (sensors → ξ, filtered q̇, FL) follows the
    continuous full-state closed loop and decays."""
    m = design.model
    c = CartArmFLController(design, sample_time_s=0.002)
    x0 = initial_state(m, 0.05, np.deg2rad(3.0), np.deg2rad(-3.0))
    r = simulate_sampled(c, m, x0, 8.0, substeps=2)
    rc = simulate_continuous(design, x0, 8.0, saturate=False, dt_out_s=0.002)
    k = min(len(r.t_s), len(rc.t_s))
    nr = m.n_rigid  # rigid coordinates; the 0.5 %-damped high modes are sensitive to the 2 ms ZOH
    scale = np.max(np.abs(rc.xi[:k, :nr]), axis=0)
    assert np.max(np.abs(r.xi[:k, :nr] - rc.xi[:k, :nr]) / scale) < 0.1
    # decays (articulated: the 1.8 rad/s, 17 % mode decays at 0.31 1/s, so 8 s leave ~1/6)
    assert np.max(np.abs(r.xi[-1, :nr])) < (0.05 * 0.05 if not m.articulated else 0.25 * 0.05)


def test_pd_baseline_sampled(design):
    from systems.cart_arm.params import CartArmParams

    m = design.model
    p = CartArmPDController.from_params(CartArmParams(articulated=m.articulated), sample_time_s=0.002)
    assert isinstance(p, Controller)
    x0 = initial_state(m, 0.05, np.deg2rad(3.0), np.deg2rad(-3.0))
    r = simulate_sampled(p, m, x0, 10.0, substeps=2)
    assert np.max(np.abs(r.xi[-1, :m.n_rigid])) < 0.3 * 0.05
    assert np.all(np.isfinite(r.xi))


def test_one_arm_paper_manoeuvre_settles(design_one):
    """Fig. 4 manoeuvre (1.5 m, 60° → 0) on the nonlinear model, 10 V limits, full-state FL.

    Measured: settles (1 cm, 1°, 1 mm tip) at ≈ 11.6 s, not the paper's ≈ 4 s:
    saturation at 10 V and the lightly damped second mode (ζ = 0.5 % target).
    """
    x0 = initial_state(design_one.model, 1.5, np.pi / 3)
    r = simulate_continuous(design_one, x0, 14.0, dt_out_s=0.02)
    assert settling_time(r) < 13.0
