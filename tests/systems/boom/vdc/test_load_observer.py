"""The accelerometer tip-load estimate (systems.boom.controllers.vdc.observer.load) against beam theory and synthetic data."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from systems.boom.params import BoomParams, ClosedChainGeometry
from fem.constants import GRAVITY_M_S2
from systems.boom.controllers.vdc.observer.load import LoadEstimatorConfig, StaticShapeTable, TipLoadEstimator

BOOM, GEOM = BoomParams(), ClosedChainGeometry()


@pytest.fixture(scope="module")
def table():
    return StaticShapeTable(BOOM, GEOM, (1 / 3, 2 / 3, 1.0), theta_min_rad=math.radians(-5.0),
                            theta_max_rad=math.radians(95.0))


def test_slope_per_kg_is_the_cantilever_tip_load_at_zero_angle(table):
    """At θ = 0 (no axial load) ∂φ(x)/∂m = g x (2l − x) / (2 EI): Euler-Bernoulli, tip force m g."""
    length = BOOM.flexible_length_m(GEOM)
    ei = BOOM.bending_stiffness_n_m2
    _, dphi = table.imu_slopes(0.0, 60.0)
    for frac, d in zip((1 / 3, 2 / 3, 1.0), dphi):
        x = frac * length
        assert -d == pytest.approx(GRAVITY_M_S2 * x * (2 * length - x) / (2 * ei), rel=2e-3)
    y60, _ = table.tip(0.0, 60.0)
    y90, _ = table.tip(0.0, 90.0)
    assert y60 - y90 == pytest.approx(30.0 * GRAVITY_M_S2 * length ** 3 / (3 * ei), rel=2e-3)


def _feed(est, table, theta, mass, bias, rng, seconds):
    n = int(seconds / 0.002)
    phi, _ = table.imu_slopes(theta, mass)
    for _ in range(n):
        a = GRAVITY_M_S2 * np.sin(theta + phi) + bias + rng.normal(0.0, 0.047, 3)
        est.update(theta, 0.0, (0.0, 0.0, 0.0), a)


def test_mass_and_biases_from_two_poses(table):
    rng = np.random.default_rng(4)
    bias = np.array([0.09, -0.05, 0.12])  # ~10 mg per axis
    # the early report of a far-off load is tested in test_adaptive_load_limits.py; here the two-pose fit alone
    est = TipLoadEstimator(table, 60.0, config=LoadEstimatorConfig(early_sigmas=0.0))
    _feed(est, table, math.radians(22.68), 105.0, bias, rng, 1.0)
    assert est.mass_kg == 60.0  # one pose: mass and biases are not separable, the nominal is kept
    # the move between the poses (1 s at constant rate: gated out as not quasi-static)
    th0, th1 = math.radians(22.68), math.radians(50.0)
    for i in range(500):
        th = th0 + (th1 - th0) * i / 500
        phi, _ = table.imu_slopes(th, 105.0)
        est.update(th, (th1 - th0) / 1.0, (0.0, 0.0, 0.0), GRAVITY_M_S2 * np.sin(th + phi) + bias)
    _feed(est, table, th1, 105.0, bias, rng, 8.0)
    assert est.fit_mass_kg == pytest.approx(105.0, abs=1.0)
    assert est.bias_m_s2 == pytest.approx(bias, abs=0.004)
    assert est.mass_kg == pytest.approx(105.0, abs=1.0)  # smoothed report has converged


def test_moving_blocks_are_ignored(table):
    est = TipLoadEstimator(table, 60.0)
    for _ in range(5000):
        est.update(0.5, 0.2, (0.0, 0.0, 0.0), np.array([4.0, 4.0, 4.0]))
    assert est.n_blocks_used == 0 and est.mass_kg == 60.0
