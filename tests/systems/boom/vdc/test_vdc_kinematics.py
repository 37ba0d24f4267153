"""systems.boom.controllers.vdc.kinematics: closed-chain geometry, joint rates, frame velocities."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hydraulics.params import CylinderParams
from systems.boom.params.geometry import ClosedChainGeometry
from vdc import planar as pl
from vdc import spatial as sp
from systems.boom.controllers.vdc.kinematics import ChainFrames, ClosedChainKinematics

IDX = [0, 1, 5]
GEOM = ClosedChainGeometry()
KIN = ClosedChainKinematics(GEOM)
FRAMES = ChainFrames._fields


@pytest.fixture()
def rng() -> np.random.Generator:
    return np.random.default_rng(5034)


def _thetas(rng, n=50):
    return rng.uniform(KIN.theta_min, KIN.theta_max, size=n)


def _rot(phi, v):
    c, s = math.cos(phi), math.sin(phi)
    return (c * v[0] - s * v[1], s * v[0] + c * v[1])


def test_stroke_matches_params_geometry():
    for th in np.linspace(KIN.theta_min - 0.1, KIN.theta_max + 0.1, 201):
        st = KIN.state(float(th))
        assert st.x == pytest.approx(GEOM.cylinder_length(float(th)) - GEOM.x0, abs=1e-14)
        assert st.q == pytest.approx(GEOM.phi_q_rad + th, abs=1e-15)  # eq. 5.32
        assert st.q1 + st.q2 == pytest.approx(st.q, abs=1e-13)
        assert -math.pi < st.q1 < 0.0 and -math.pi < st.q2 < 0.0
    rest = KIN.state(math.radians(22.68))
    assert rest.x == pytest.approx(0.0, abs=1e-12)
    assert math.degrees(KIN.theta_min) == pytest.approx(22.68, abs=1e-10)
    assert KIN.state(KIN.theta_max).x == pytest.approx(0.3, abs=1e-12)
    assert math.degrees(GEOM.phi_q_rad) == pytest.approx(-147.98)


def test_printed_law_of_cosines_forms(rng):
    l1, l2, x0 = KIN.l1, KIN.l2, KIN.x0
    for th in _thetas(rng):
        st = KIN.state(float(th))
        c = st.x + x0
        assert c == pytest.approx(math.sqrt(l1**2 + l2**2 + 2 * l1 * l2 * math.cos(st.q)), abs=1e-14)
        assert st.q1 == pytest.approx(-math.acos((l2**2 - c**2 - l1**2) / (-2 * c * l1)), abs=1e-13)  # 5.35
        assert st.q2 == pytest.approx(-math.acos((l1**2 - c**2 - l2**2) / (-2 * c * l2)), abs=1e-13)  # 5.36


def test_inverse_kinematics(rng):
    for x in np.linspace(0.0, 0.3, 31):
        th, thd = KIN.theta_from_stroke(float(x), 0.05)
        assert th == pytest.approx(GEOM.theta_at_stroke(float(x)), abs=1e-13)
        st = KIN.state(th)
        assert st.x == pytest.approx(x, abs=1e-13)
        assert KIN.joint_rates(st, thd)[0] == pytest.approx(0.05, rel=1e-12)
        assert KIN.state_from_stroke(float(x)).theta == pytest.approx(th, abs=1e-15)
    with pytest.raises(ValueError, match="not reachable"):
        KIN.theta_from_stroke(2.0, 0.0)


def test_joint_rates_against_central_differences(rng):
    h = 1e-6
    for th in _thetas(rng):
        st = KIN.state(float(th))
        sp_, sm = KIN.state(th + h), KIN.state(th - h)
        thd = rng.normal()
        xd, q1d, q2d = KIN.joint_rates(st, thd)  # eq. 5.37-5.39
        assert xd == pytest.approx((sp_.x - sm.x) / (2 * h) * thd, rel=1e-8, abs=1e-12)
        assert q1d == pytest.approx((sp_.q1 - sm.q1) / (2 * h) * thd, rel=1e-8, abs=1e-12)
        assert q2d == pytest.approx((sp_.q2 - sm.q2) / (2 * h) * thd, rel=1e-8, abs=1e-12)
        assert q1d + q2d == pytest.approx(thd, rel=1e-12)
        # second derivatives (used by frame_accelerations)
        assert st.d2x_dq2 == pytest.approx((sp_.dx_dq - sm.dx_dq) / (2 * h), rel=1e-6, abs=1e-9)
        assert st.d2q1_dq2 == pytest.approx((sp_.dq1_dq - sm.dq1_dq) / (2 * h), rel=1e-6, abs=1e-9)
        assert st.d2q2_dq2 == pytest.approx((sp_.dq2_dq - sm.dq2_dq) / (2 * h), rel=1e-6, abs=1e-9)
        # closed forms from the rod-pin velocity, equal to 5.37-5.39 by the law of sines
        assert st.dx_dq == pytest.approx(-KIN.l2 * st.sin_q2, rel=1e-12)
        assert st.dq1_dq == pytest.approx(KIN.l2 * st.cos_q2 / st.c, rel=1e-12)
        assert st.dq2_dq == pytest.approx(KIN.l1 * st.cos_q1 / st.c, rel=1e-12)
        # the required rates of 5.81-5.83 use the same factors
        assert KIN.required_joint_rates(st, 0.7) == KIN.joint_rates(st, 0.7)


def test_no_singularity_over_the_stroke():
    """Denominators of eq. 5.37-5.39 stay far from zero for x in [0, 0.3]."""
    margins = np.array([KIN.singularity_margins(KIN.state_from_stroke(float(x))) for x in np.linspace(0, 0.3, 3001)])
    mins = margins.min(axis=0)
    dx = min(abs(KIN.state_from_stroke(float(x)).dx_dq) for x in np.linspace(0, 0.3, 301))
    print(f"\nmin |sin q| = {mins[0]:.4f}, min |sin q1| = {mins[1]:.4f}, min |sin q2| = {mins[2]:.4f}, "
          f"min |dx/dq| = {dx:.4f} m/rad")  # fmt: skip
    assert np.all(mins > 0.5)
    assert dx > 0.3


def test_frame_origins_and_angles(rng):
    u, w = GEOM.rod_pin_boom()
    a2 = math.radians(GEOM.a2_deg)
    for th in _thetas(rng, 20):
        st = KIN.state(float(th))
        o = KIN.frame_origins(st)
        rod = GEOM.rod_pin_xz(float(th))
        for name in ("t1", "t2", "tcc", "b22"):
            np.testing.assert_allclose(getattr(o, name), rod, atol=1e-13)
        np.testing.assert_allclose(o.b21, GEOM.base_pin_xz(), atol=1e-14)
        np.testing.assert_allclose(o.b3, (u * math.cos(th), u * math.sin(th)), atol=1e-13)  # L2 cos a2 on the axis
        assert math.hypot(o.b3[0] - rod[0], o.b3[1] - rod[1]) == pytest.approx(-w, rel=1e-12)  # L2 sin a2
        ang = KIN.frame_angles(st)
        assert ang.b3 == pytest.approx(th, abs=1e-13)
        assert ang.b11 == pytest.approx(th - a2, abs=1e-13)
        assert ang.t2 == pytest.approx(ang.t1, abs=1e-13)  # {T1} and {T2} coincide
        assert ang.b1 == pytest.approx(math.pi / 2 + math.radians(GEOM.a1_deg), abs=1e-14)
        # the cylinder x axis points from the base pin to the rod-eye pin
        d = (rod[0] - o.b21[0], rod[1] - o.b21[1])
        assert math.atan2(d[1], d[0]) == pytest.approx(ang.b21, abs=1e-13)


def test_loop_closure_of_transforms(rng):
    """^Bcc U_Tcc along open chain 1 equals it along open chain 2."""
    for th in _thetas(rng, 20):
        tr = KIN.transforms(KIN.state(float(th)))
        np.testing.assert_allclose(pl.compose(tr.b1_b11, tr.b11_t1), pl.compose(tr.b2_b21, tr.b21_t2), atol=1e-13)
        np.testing.assert_allclose(pl.compose(tr.b2_b21, tr.b21_b22), tr.b2_b22, atol=1e-14)
        np.testing.assert_allclose(pl.compose(tr.b21_b22, tr.b22_t2), tr.b21_t2, atol=1e-14)


def test_spatial_transforms_match_planar(rng):
    for th in _thetas(rng, 10):
        st = KIN.state(float(th))
        tr, us = KIN.transforms(st), KIN.spatial_transforms(st)
        for name in tr._fields:
            np.testing.assert_allclose(
                np.array(pl.as_matrix(getattr(tr, name))), getattr(us, name)[np.ix_(IDX, IDX)], atol=1e-13
            )
    np.testing.assert_allclose(KIN.tcc_u_b3_spatial(), us.tcc_b3, atol=0)


def test_closure_T1_equals_T2_and_planar_equals_spatial(rng):
    for th, thd in zip(_thetas(rng, 100), rng.normal(scale=0.5, size=100)):
        st = KIN.state(float(th))
        vs = KIN.spatial_frame_velocities(st, float(thd))  # literal eq. 5.40-5.46
        np.testing.assert_allclose(vs.t1, vs.t2, rtol=1e-12, atol=1e-13)  # closure
        vp = KIN.frame_velocities(st, float(thd))
        for name in FRAMES:
            v6 = getattr(vs, name)
            np.testing.assert_allclose(getattr(vp, name), v6[IDX], rtol=1e-12, atol=1e-13)
            assert np.all(np.abs(v6[2:5]) <= 1e-15)
        assert KIN.required_frame_velocities(st, float(thd)) == vp


def test_frame_velocities_against_pose_differences(rng):
    """Each frame's velocity (in its own axes) rotated to the inertial frame is
    the time derivative of its origin; ω is the rate of its angle."""
    h = 1e-6
    for th, thd in zip(_thetas(rng, 30), rng.normal(scale=0.5, size=30)):
        st = KIN.state(float(th))
        vel, ang = KIN.frame_velocities(st, float(thd)), KIN.frame_angles(st)
        sp_, sm = KIN.state(th + h), KIN.state(th - h)
        op, om = KIN.frame_origins(sp_), KIN.frame_origins(sm)
        ap, am = KIN.frame_angles(sp_), KIN.frame_angles(sm)
        for name in FRAMES:
            v = getattr(vel, name)
            fd = [(getattr(op, name)[i] - getattr(om, name)[i]) / (2 * h) * thd for i in range(2)]
            np.testing.assert_allclose(_rot(getattr(ang, name), v), fd, atol=1e-8)
            assert v[2] == pytest.approx((getattr(ap, name) - getattr(am, name)) / (2 * h) * thd, abs=1e-8)


def test_b3_origin_velocity_is_rotation_about_pivot(rng):
    for th, thd in zip(_thetas(rng, 20), rng.normal(size=20)):
        st = KIN.state(float(th))
        p = KIN.frame_origins(st).b3
        v = _rot(KIN.frame_angles(st).b3, KIN.frame_velocities(st, float(thd)).b3)
        np.testing.assert_allclose(v, (-thd * p[1], thd * p[0]), atol=1e-13)  # θ̇ ẑ × p


def test_tcc_to_b3_transform():
    t = KIN.tcc_b3
    a2 = math.radians(GEOM.a2_deg)
    assert math.atan2(t.sin, t.cos) == pytest.approx(a2, abs=1e-14)  # +a2 from {Tcc}
    assert math.hypot(t.rx, t.ry) == pytest.approx(KIN.l2 * math.sin(a2), rel=1e-12)
    # from the pivot ({Tcc} origin at (L2, 0) in its own axes) to B3: L2 cos a2 along the beam
    pb = (KIN.l2 + t.rx, t.ry)
    assert math.hypot(*pb) == pytest.approx(KIN.l2 * math.cos(a2), rel=1e-12)
    assert math.atan2(pb[1], pb[0]) == pytest.approx(a2, abs=1e-13)
    # force duality through it (eq. 5.30): a pure shear at B3 gives the lever moment at Tcc
    f_b3 = (0.0, 100.0, 5.0)
    f_tcc = pl.transform_force(t, f_b3)
    ref = KIN.tcc_u_b3_spatial() @ sp.embed_planar(f_b3)
    np.testing.assert_allclose(f_tcc, ref[IDX], atol=1e-12)


def test_frame_accelerations_against_differences(rng):
    """d/dt(^A V_r) for θ(t) and θ̇_r(t) arbitrary smooth functions."""
    h = 1e-5

    def theta(t):
        return 0.7 + 0.2 * math.sin(1.3 * t)

    def theta_dot(t):
        return 0.26 * math.cos(1.3 * t)

    def wr(t):
        return 0.3 * math.cos(0.7 * t) + 0.1

    def wr_dot(t):
        return -0.21 * math.sin(0.7 * t)

    for t in rng.uniform(0, 10, size=20):
        acc = KIN.frame_accelerations(KIN.state(theta(t)), theta_dot(t), wr(t), wr_dot(t))
        vp = KIN.frame_velocities(KIN.state(theta(t + h)), wr(t + h))
        vm = KIN.frame_velocities(KIN.state(theta(t - h)), wr(t - h))
        for name in FRAMES:
            fd = [(a - b) / (2 * h) for a, b in zip(getattr(vp, name), getattr(vm, name))]
            np.testing.assert_allclose(getattr(acc, name), fd, atol=1e-8)


def test_errors():
    with pytest.raises(ValueError, match="theta="):
        KIN.state(-GEOM.phi_q_rad + 0.1)  # q > 0: chain folded the other way
    with pytest.raises(ValueError, match="do not close"):
        ClosedChainKinematics(ClosedChainGeometry(a1_deg=20.0))
    with pytest.raises(ValueError, match="straighten"):
        ClosedChainKinematics(GEOM, CylinderParams(stroke_m=1.0))
    # theta_max follows the cylinder's stroke, not a copy in the geometry.
    short = ClosedChainKinematics(GEOM, CylinderParams(stroke_m=0.2))
    assert short.stroke == 0.2 and short.state(short.theta_max).x == pytest.approx(0.2, abs=1e-12)
    assert KIN.in_stroke(KIN.state(0.5)) and not KIN.in_stroke(KIN.state(1.2))
    assert KIN.in_stroke(KIN.state(KIN.theta_min - 1e-9), tol_m=1e-6)


def test_kinematics_is_immutable():
    with pytest.raises(AttributeError):
        KIN.l1 = 1.0  # type: ignore[misc]
    assert ClosedChainKinematics() == KIN
