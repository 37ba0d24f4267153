"""KukaTask's references and the VDC settings' checks (systems/kuka/task.py, controllers/vdc/settings.py)."""

from __future__ import annotations

import math

import pytest

from systems.kuka.controllers.vdc import GAIN_SETS, VDCSettings, build
from systems.kuka.task import KukaTask, Move, PlateFrame

Q0 = (0.0, 0.6, 1.2, 0.0, -0.25, 0.0)


def test_force_profile_steps_and_ramps():
    t = KukaTask(Q0, f_z_points=((0.0, 20.0), (20.0, 20.0), (20.0, 30.0), (26.0, 30.0), (32.0, 15.0)))
    assert t.force_ref(19.999) == (20.0, 0.0, 0.0)
    assert t.force_ref(20.0)[0] == 30.0  # a step: the later breakpoint holds from its instant
    assert t.force_ref(29.0)[0] == pytest.approx(22.5)
    assert t.force_ref(100.0)[0] == 15.0


def test_motion_reference_integrates_the_moves():
    t = KukaTask(Q0, start_xy_m=(0.1, -0.2), moves=(Move(20.0, 27.0, v_y_m_s=0.03),))
    assert t.motion_ref(10.0) == (0.1, -0.2, 0.0, 0.0, 0.0, 0.0)
    x, y, yaw, vx, vy, wz = t.motion_ref(21.0)
    assert (x, vy) == (0.1, 0.03) and y == pytest.approx(-0.17)
    assert t.motion_ref(30.0)[1] == pytest.approx(-0.2 + 0.21) and t.motion_ref(30.0)[4] == 0.0


def test_bad_input_is_one_line():
    with pytest.raises(ValueError, match="start_q_rad must have 6 entries"):
        KukaTask((0.0,) * 5)
    with pytest.raises(ValueError, match="moves overlap"):
        KukaTask(Q0, moves=(Move(0.0, 2.0), Move(1.0, 3.0)))
    with pytest.raises(ValueError, match="t_start_s < t_end_s"):
        Move(2.0, 2.0)
    with pytest.raises(ValueError, match="breakpoint times must not decrease"):
        KukaTask(Q0, f_z_points=((1.0, 5.0), (0.5, 5.0)))
    with pytest.raises(ValueError, match="not a proper rotation"):
        PlateFrame(rotation=((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, -1.0)))
    with pytest.raises(ValueError, match="a_f must be > 0"):
        VDCSettings(a_f=(0.0, 0.005, 0.005))
    with pytest.raises(ValueError, match="joint_gain must be 6 finite numbers"):
        VDCSettings(joint_gain=(1.0, math.nan, 1.0, 1.0, 1.0, 1.0))
    with pytest.raises(ValueError, match="settings must be a VDCSettings"):
        build(None, KukaTask(Q0), {"a_f": 1})


def test_gain_sets_carry_the_papers_values():
    assert GAIN_SETS["fig2"].a_f[0] == 0.0005 and GAIN_SETS["fig2"].c_f_per_s[0] == 8.0
    s = GAIN_SETS["fig3"]
    assert s.lambda_per_s == (3.0, 3.0, 15.0) and s.a_f == (0.00025, 0.005, 0.005) and s.c_f_per_s == (8.0, 10.0, 10.0)


def test_coulomb_sign_follows_the_desired_motion_while_it_moves_and_the_required_rate_at_rest():
    """``coulomb_desired_velocity_rad_s``: s_d + (1 − |s_d|) s_r (settings docstring), s_d = tanh(q̇_d / v_d)."""
    import numpy as np

    from systems.kuka.params import KukaParams

    ctrl = build(KukaParams(), KukaTask(Q0), GAIN_SETS["fig3"])
    v_s = np.array(GAIN_SETS["fig3"].coulomb_velocity_rad_s)
    qd_r = np.array([0.01, -0.02, 0.0, 0.05, -0.001, 0.2])
    ctrl.wiring._qd_d = np.zeros(6)  # at rest: the required rate's sign alone
    assert np.allclose(ctrl.wiring._coulomb(np.zeros(6), qd_r), np.tanh(qd_r / v_s), rtol=0, atol=1e-15)
    ctrl.wiring._qd_d = np.array([1.0, -1.0, 1.0, -1.0, 1.0, -1.0])  # 100 v_d: the desired direction
    assert np.allclose(ctrl.wiring._coulomb(np.zeros(6), qd_r), np.sign(ctrl.wiring._qd_d), rtol=0, atol=1e-12)
    ctrl.wiring._qd_d = np.full(6, 0.01)  # one v_d: tanh(1) + (1 − tanh(1)) s_r, between s_r and 1
    got = ctrl.wiring._coulomb(np.zeros(6), qd_r)
    assert np.all(got <= 1.0) and np.all(got >= np.tanh(1.0) - (1 - np.tanh(1.0)))
    assert np.allclose(got, math.tanh(1.0) + (1 - math.tanh(1.0)) * np.tanh(qd_r / v_s))
    with pytest.raises(ValueError, match="coulomb_desired_velocity_rad_s must be a finite number >= 0"):
        VDCSettings(coulomb_desired_velocity_rad_s=-0.01)
