"""vdc.spatial: the 6-D reference against first principles and eq. 3.13."""

from __future__ import annotations

import math

import numpy as np
import pytest

from systems.boom.params.rigid import ClosedChainBodies
from vdc.rigid import RigidBodyParams
from vdc import spatial as sp

RNG_SEED = 20160601


@pytest.fixture()
def rng() -> np.random.Generator:
    return np.random.default_rng(RNG_SEED)


def _random_body(rng: np.random.Generator) -> tuple[float, np.ndarray, np.ndarray]:
    """Random mass, in-plane CoM offset, CoM inertia with z principal (planar body)."""
    m = float(rng.uniform(0.1, 100.0))
    r = np.array([rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), 0.0])
    a = rng.normal(size=(2, 2))
    i_xy = a @ a.T + 0.01 * np.eye(2)
    inertia = np.zeros((3, 3))
    inertia[:2, :2] = i_xy
    inertia[2, 2] = float(rng.uniform(0.01, 10.0))
    return m, r, inertia


def _planar6(rng: np.random.Generator, scale: float = 1.0) -> np.ndarray:
    return sp.embed_planar(rng.normal(scale=scale, size=3))


def test_rot_z_and_skew(rng):
    for _ in range(20):
        ang = rng.uniform(-4, 4)
        r = sp.rot_z(ang)
        np.testing.assert_allclose(r @ r.T, np.eye(3), atol=1e-15)
        assert np.linalg.det(r) == pytest.approx(1.0, abs=1e-14)
        a, b = rng.normal(size=3), rng.normal(size=3)
        np.testing.assert_allclose(sp.skew(a) @ b, np.cross(a, b), atol=1e-14)
    np.testing.assert_allclose(sp.rot_z(math.pi / 2) @ [1, 0, 0], [0, 1, 0], atol=1e-15)


def test_u_matrix_transforms_are_rigid_body_kinematics_and_statics(rng):
    for _ in range(50):
        ang, r = rng.uniform(-4, 4), rng.normal(size=3)
        rot = sp.rot_z(ang)
        u = sp.u_matrix(rot, r)
        v_a = rng.normal(size=6)
        v_b = sp.transform_velocity(u, v_a)  # eq. 3.3
        # velocity of the point at B of the body moving with V_A, expressed in B
        np.testing.assert_allclose(v_b[:3], rot.T @ (v_a[:3] + np.cross(v_a[3:], r)), atol=1e-12)
        np.testing.assert_allclose(v_b[3:], rot.T @ v_a[3:], atol=1e-12)
        f_b = rng.normal(size=6)
        f_a = sp.transform_force(u, f_b)  # eq. 3.4
        np.testing.assert_allclose(f_a[:3], rot @ f_b[:3], atol=1e-12)
        np.testing.assert_allclose(f_a[3:], rot @ f_b[3:] + np.cross(r, rot @ f_b[:3]), atol=1e-12)
        np.testing.assert_array_equal(sp.u_matrix_z(ang, r), u)


def test_u_matrix_composition(rng):
    a1, a2 = rng.uniform(-3, 3, size=2)
    r1, r2 = rng.normal(size=3), rng.normal(size=3)
    u12 = sp.u_matrix_z(a1, r1) @ sp.u_matrix_z(a2, r2)
    u13 = sp.u_matrix(sp.rot_z(a1) @ sp.rot_z(a2), r1 + sp.rot_z(a1) @ r2)
    np.testing.assert_allclose(u12, u13, atol=1e-13)


def test_vpf_duality_eq_3_19(rng):
    """p_A = p_B for vectors related by eq. 3.3-3.4 and 3.17-3.18."""
    for _ in range(100):
        u = sp.u_matrix_z(rng.uniform(-4, 4), rng.normal(size=3))
        v_a, v_ra = rng.normal(size=6), rng.normal(size=6)
        f_b, f_rb = rng.normal(size=6) * 100, rng.normal(size=6) * 100
        p_a = sp.virtual_power_flow(v_ra, v_a, sp.transform_force(u, f_rb), sp.transform_force(u, f_b))
        p_b = sp.virtual_power_flow(
            sp.transform_velocity(u, v_ra), sp.transform_velocity(u, v_a), f_rb, f_b
        )
        assert p_a == pytest.approx(p_b, rel=1e-12, abs=1e-10)


def test_vpf_is_inner_product():
    v_r, v = np.arange(6.0), np.ones(6)
    f_r, f = np.arange(6.0) * 2, np.zeros(6)
    assert sp.virtual_power_flow(v_r, v, f_r, f) == pytest.approx(float((v_r - v) @ (f_r - f)))


def test_eq_3_8_matches_newton_euler_in_3d(rng):
    """M_A, C_A, G_A (eq. 3.9-3.12) reproduce the Newton-Euler equations about
    the frame origin for general 3-D motion and a full inertia tensor."""
    for _ in range(50):
        m = rng.uniform(0.1, 50)
        r = rng.normal(size=3)
        a = rng.normal(size=(3, 3))
        i_o = a @ a.T + 0.1 * np.eye(3)
        a_r_i = sp.rot_z(rng.uniform(-3, 3))
        i_a = sp.inertia_in_frame(i_o, a_r_i)
        v, dv = rng.normal(size=6), rng.normal(size=6)
        vl, w, dvl, dw = v[:3], v[3:], dv[:3], dv[3:]
        ga = sp.gravity_in_frame(a_r_i)
        # inertial acceleration of the CoM expressed in {A}; g points up (support force)
        acc_c = dvl + np.cross(dw, r) + np.cross(w, vl) + np.cross(w, np.cross(w, r))
        f = m * (acc_c + ga)
        mom = i_a @ dw + np.cross(w, i_a @ w) + np.cross(r, f)
        m_a, c_a, g_a = sp.rigid_body_matrices(m, r, i_a, w, a_r_i)
        np.testing.assert_allclose(sp.net_force(m_a, c_a, g_a, dv, v), np.r_[f, mom], rtol=1e-12, atol=1e-10)


def test_gravity_sign_supports_weight():
    """G_A of eq. 3.12 with g = [0, 9.81, 0] is the upward support force."""
    g = sp.gravity_vector(2.0, [0.5, 0.0, 0.0], np.eye(3))
    np.testing.assert_allclose(g, [0, 2 * 9.81, 0, 0, 0, 2 * 9.81 * 0.5])


def test_regressor_reproduces_eq_3_13(rng):
    """Y_A Θ_A (eq. 5.91-5.103) equals eq. 3.13 from the full M_A, C_A, G_A for
    random planar states, random frame orientations and random bodies (1e-10 rel)."""
    worst = 0.0
    for _ in range(300):
        m, r, i_a = _random_body(rng)
        a_r_i = sp.rot_z(rng.uniform(-math.pi, math.pi)).T
        dv_r, v, v_r = _planar6(rng, 3.0), _planar6(rng, 3.0), _planar6(rng, 3.0)
        full = sp.regressor_feedforward(m, r, i_a, a_r_i, dv_r, v, v_r)
        theta = sp.theta_2dof(m, r[0], r[1], i_a[2, 2])
        y = sp.regressor_2dof(dv_r, v, v_r, sp.gravity_in_frame(a_r_i))
        assert y.shape == (6, 6)
        got = y @ theta
        scale = np.max(np.abs(full))
        np.testing.assert_allclose(got, full, rtol=1e-10, atol=1e-10 * scale)
        np.testing.assert_array_equal(got[2:5], 0.0)
        worst = max(worst, float(np.max(np.abs(got - full)) / scale))
    assert worst < 1e-12


def test_printed_eq_5_95_sign_would_fail(rng):
    """Documents the correction: the printed '- V(6) V_r(1)' in eq. 5.95 does
    not reproduce eq. 3.13, the '+' used by regressor_2dof does."""
    m, r, i_a = _random_body(rng)
    a_r_i = np.eye(3)
    dv_r, v_r = np.zeros(6), sp.embed_planar([1.0, 0.0, 0.0])
    v = sp.embed_planar([0.0, 0.0, 2.0])
    full = sp.regressor_feedforward(m, r, i_a, a_r_i, dv_r, v, v_r)
    # f_y = m (ω v_rx + g_y) + ... : with ω = 2, v_rx = 1 the Coriolis term is +2 m
    assert full[1] == pytest.approx(m * (2.0 + 9.81))
    y = sp.regressor_2dof(dv_r, v, v_r, sp.gravity_in_frame(a_r_i))
    assert y[1, 0] == pytest.approx(2.0 + 9.81)


def test_theta6_is_inertia_about_the_com(rng):
    """Θ_A(6) = I_zz about the CoM; the frame-origin value double counts m|r|²."""
    m, r, i_a = _random_body(rng)
    dv_r = sp.embed_planar([0.0, 0.0, 1.0])
    zero = np.zeros(6)
    full = sp.regressor_feedforward(m, r, i_a, np.eye(3), dv_r, zero, zero, g=(0, 0, 0))
    y = sp.regressor_2dof(dv_r, zero, zero, np.zeros(3))
    i_origin = i_a[2, 2] + m * (r[0] ** 2 + r[1] ** 2)
    assert full[5] == pytest.approx(i_origin, rel=1e-12)
    assert (y @ sp.theta_2dof(m, r[0], r[1], i_a[2, 2]))[5] == pytest.approx(i_origin, rel=1e-12)
    wrong = (y @ sp.theta_2dof(m, r[0], r[1], i_origin))[5]
    assert abs(wrong - i_origin) > 1e-3 * i_origin


def test_theta_from_table_6_1():
    bodies = ClosedChainBodies()
    th = sp.theta_2dof_from_params(bodies.boom_link)
    np.testing.assert_allclose(th, [5.01, 5.01 * 0.17, 5.01 * 0.03, 5.01 * 0.17**2, 5.01 * 0.03**2, 0.21])
    with pytest.raises(ValueError, match="mass_kg"):
        sp.theta_2dof(0.0, 0.0, 0.0, 1.0)
    with pytest.raises(ValueError, match="izz"):
        sp.theta_2dof(1.0, 0.0, 0.0, -1.0)
    assert isinstance(bodies.piston, RigidBodyParams)


def test_embed_project_and_shape_errors():
    p = np.array([1.0, 2.0, 3.0])
    v = sp.embed_planar(p)
    np.testing.assert_array_equal(v, [1, 2, 0, 0, 0, 3])
    np.testing.assert_array_equal(sp.project_planar(v), p)
    with pytest.raises(ValueError, match=r"r must have shape \(3,\)"):
        sp.skew([1.0, 2.0])
    with pytest.raises(ValueError, match="v_a"):
        sp.transform_velocity(np.eye(6), np.zeros(5))
    with pytest.raises(ValueError, match="rotation"):
        sp.u_matrix(np.eye(2), np.zeros(3))
    with pytest.raises(ValueError):
        sp.X_F[0] = 2.0  # read-only constants
