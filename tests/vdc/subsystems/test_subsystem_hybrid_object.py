"""vdc.subsystems.hybrid_object (seed 002 eq. 24-27) against closed-form filter responses."""

from __future__ import annotations

import math

import numpy as np
import pytest

from vdc.subsystems import contact as ct
from vdc.subsystems.hybrid_object import HybridGains, HybridObject

T = np.eye(6)[:, [0, 1, 5]]
YF = np.eye(6)[:, [2, 3, 4]]
DT = 0.01


def _gains(**kw):
    base = dict(c_m_per_s=(10.0, 10.0, 10.0), c_f_per_s=(8.0, 10.0, 10.0), a_m=(0.001, 0.001, 0.01),
                a_f=(0.0005, 0.005, 0.005), dead_zone=(1.0, 1.0, 0.1))
    base.update(kw)
    return HybridGains(**base)


def test_free_space_constraint_velocity_is_a_f_times_the_filtered_desired_wrench():
    """No contact: the sensor reads the object's model force, so χ_fr − A_f η_f = A_f φ_d (1 − e^{−C_f t})."""
    g = _gains()
    h = HybridObject(g, DT)
    model = np.array([0.5, -0.8, 15.7, 0.1, -0.2, 0.05])  # the weight support, {O}; motion part inside Z
    phi_d = np.array([-20.0, 0.5, -0.3])
    # start the filters at the steady state of the model force (as after a long free hold)
    h.reset(eta=np.concatenate([T.T @ model, YF.T @ model]), chi_fr=np.array(g.a_f) * (YF.T @ model))
    worst = 0.0
    for k in range(1, 301):
        chi_star, _ = h.motion(T, YF.T, model, np.zeros(3))
        x_r = h.close(T, YF.T, chi_star, model + YF @ phi_d)
        want = np.array(g.a_f) * phi_d * (1.0 - np.exp(-np.array(g.c_f_per_s) * k * DT))
        worst = max(worst, np.abs(YF.T @ x_r - want).max() / np.abs(want).max())
        assert np.allclose(T.T @ x_r, 0.0)
    # measured: 4e-16 (exact discretisation of the held input)
    assert worst < 1e-12, worst


def test_dead_zone_removes_small_motion_forces_and_passes_the_excess():
    g = _gains()
    h = HybridObject(g, DT)
    for f_x in (0.8, 3.0):  # below / above Z = 1 N
        h.reset()
        for _ in range(400):  # 4 s, e^{-40}: settled
            chi_star, _ = h.motion(T, YF.T, np.array([f_x, 0, 0, 0, 0, 0.0]), np.array([0.01, 0.0, 0.0]))
        want = 0.01 - (0.0 if f_x < 1.0 else 0.001 * (f_x - 1.0))
        assert chi_star[0] == pytest.approx(want, abs=1e-12)


def test_rate_of_chi_star_is_its_backward_difference():
    h = HybridObject(_gains(), DT)
    _, r0 = h.motion(T, YF.T, np.zeros(6), np.array([0.0, 0.0, 0.0]))
    _, r1 = h.motion(T, YF.T, np.zeros(6), np.array([0.02, 0.0, 0.0]))
    assert np.array_equal(r0, np.zeros(3)) and r1[0] == pytest.approx(2.0)


def test_bad_gains_are_one_line_errors():
    with pytest.raises(ValueError, match="a_f must be 3 finite numbers > 0"):
        _gains(a_f=(0.0, 0.1, 0.1))
    with pytest.raises(ValueError, match="6−γ and γ entries"):
        _gains(c_m_per_s=(1.0, 1.0))
    with pytest.raises(ValueError, match="dt_s"):
        HybridObject(_gains(), math.nan)
