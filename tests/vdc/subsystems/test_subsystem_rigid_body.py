"""The spatial rigid body (vdc.subsystems.rigid_body) against independent results.

* MuJoCo's inverse dynamics of a free body with a general inertia (off-diagonal
  terms, centre of mass off the frame origin): with ``V_r = V``, ``dV_r = dV``
  and exact θ, ``Y θ`` is the net force/moment the body needs (seed 001 eq. 5-6).
* The skew-symmetric matrices of vdc.spatial (thesis eq. 3.9-3.12) for
  ``V_r ≠ V`` (where the inverse dynamics does not apply).
* The planar regressor (vdc.planar, thesis eq. 5.91-5.102) on planar inputs.
* The virtual power flow identity at the cutting points on random inputs.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from vdc import planar, spatial
from vdc.rigid import RigidBodyParams
from vdc.subsystems import rigid_body as rb

G_M_S2 = 9.81


def _random_body(rng):
    mass = rng.uniform(0.5, 5.0)
    com = rng.uniform(-0.4, 0.4, size=3)
    # principal moments that satisfy the triangle inequality, random axes
    p = np.sort(rng.uniform(0.2, 1.0, size=3))
    p[2] = min(p[2], 0.9 * (p[0] + p[1]))
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    ten = q @ np.diag(p) @ q.T
    ine = (ten[0, 0], ten[1, 1], ten[2, 2], ten[0, 1], ten[0, 2], ten[1, 2])
    return rb.SpatialBodyParams(float(mass), tuple(com), tuple(float(x) for x in ine))


def _free_body_model(body):
    xml = f"""<mujoco><option gravity="0 0 {-G_M_S2!r}"/><worldbody>
      <body name="b"><freejoint/>
        <inertial pos="{' '.join(repr(c) for c in body.com_m)}" mass="{body.mass_kg!r}"
                  fullinertia="{' '.join(repr(c) for c in body.inertia_com_kg_m2)}"/>
      </body></worldbody></mujoco>"""
    return mujoco.MjModel.from_xml_string(xml)


def test_required_net_force_equals_mujoco_inverse_dynamics_of_a_free_body():
    rng = np.random.default_rng(2202)
    worst = 0.0
    for _ in range(20):
        body = _random_body(rng)
        m = _free_body_model(body)
        d = mujoco.MjData(m)
        quat = rng.normal(size=4)
        d.qpos[:] = np.concatenate([rng.normal(size=3), quat / np.linalg.norm(quat)])
        d.qvel[:] = rng.normal(size=6) * 2.0
        d.qacc[:] = rng.normal(size=6) * 3.0
        mujoco.mj_inverse(m, d)
        rot = np.empty(9)
        mujoco.mju_quat2Mat(rot, d.qpos[3:7])
        rot = rot.reshape(3, 3)  # ^I R_A
        # MuJoCo's free joint: qvel = [world-frame velocity of the body origin; body-frame ω],
        # qacc their time derivatives; qfrc = [world-frame force; body-frame moment about the origin].
        omega = d.qvel[3:6]
        v_lin = rot.T @ d.qvel[0:3]
        v = np.concatenate([v_lin, omega])
        # d/dt of the body-frame components: R^T a − ω × (R^T v)
        dv = np.concatenate([rot.T @ d.qacc[0:3] - np.cross(omega, v_lin), d.qacc[3:6]])
        g_a = rot.T @ np.array([0.0, 0.0, G_M_S2])  # opposite of gravity, in {A}
        f_vdc = rb.required_net_force(dv, v, v, g_a, rb.theta_vector(body), 500.0 * np.eye(6))
        f_mj = np.concatenate([rot.T @ d.qfrc_inverse[0:3], d.qfrc_inverse[3:6]])
        err = np.abs(f_vdc - f_mj).max() / np.abs(f_mj).max()
        worst = max(worst, err)
    # measured: 4.5e-15 (20 random bodies and states)
    assert worst < 3e-14, worst


def test_regressor_equals_the_skew_symmetric_model_of_vdc_spatial_for_required_velocities():
    rng = np.random.default_rng(7)
    worst = 0.0
    for _ in range(50):
        body = _random_body(rng)
        ten = rb.inertia_tensor(body.inertia_com_kg_m2)
        dv_r, v, v_r = rng.normal(size=(3, 6))
        g_a = rng.normal(size=3) * G_M_S2
        # vdc.spatial's G uses ^A R_I g; pass g_a as an inertial vector with ^A R_I = I
        ref = spatial.regressor_feedforward(body.mass_kg, body.com_m, ten, np.eye(3), dv_r, v, v_r, g=g_a)
        got = rb.model_force(dv_r, v, v_r, g_a, rb.theta_vector(body))
        worst = max(worst, np.abs(got - ref).max() / np.abs(ref).max())
    # measured: 3.0e-16
    assert worst < 2e-15, worst


def test_k_term_of_the_required_net_force():
    rng = np.random.default_rng(8)
    body = _random_body(rng)
    dv_r, v, v_r = rng.normal(size=(3, 6))
    g_a = rng.normal(size=3)
    k = np.diag(rng.uniform(10.0, 100.0, size=6))
    th = rb.theta_vector(body)
    diff = rb.required_net_force(dv_r, v, v_r, g_a, th, k) - rb.model_force(dv_r, v, v_r, g_a, th)
    np.testing.assert_allclose(diff, np.diag(k) * (v_r - v), rtol=1e-13, atol=1e-12)


def test_theta_has_thirteen_entries_without_the_printed_repeat():
    body = rb.SpatialBodyParams(2.0, (0.1, 0.2, 0.3), (0.5, 0.6, 0.7, 0.01, -0.02, 0.03))
    th = rb.theta_vector(body)
    m, (x, y, z) = 2.0, (0.1, 0.2, 0.3)
    expected = [m, m * x, m * y, m * z, m * x * x, m * y * y, m * z * z,
                m * x * y - 0.01, m * x * z + 0.02, m * y * z - 0.03, 0.5, 0.6, 0.7]
    assert th.shape == (13,)
    np.testing.assert_allclose(th, expected, rtol=0, atol=1e-15)


def test_planar_regressor_is_rows_1_2_6_of_the_spatial_one():
    rng = np.random.default_rng(11)
    for _ in range(30):
        a = rng.normal(size=3)
        vr3 = rng.normal(size=3)
        omega = rng.normal()
        g2 = rng.normal(size=2)
        dv_r, v_r = spatial.embed_planar(a), spatial.embed_planar(vr3)
        v = spatial.embed_planar([rng.normal(), rng.normal(), omega])
        y = rb.regressor(dv_r, v, v_r, np.array([g2[0], g2[1], 0.0]))
        rows = y[list(rb.PLANAR_ROWS)]
        expected = np.array(planar.regressor(tuple(a), omega, tuple(vr3), tuple(g2)))
        np.testing.assert_allclose(rows[:, list(rb.PLANAR_COLUMNS)], expected, rtol=0, atol=1e-14)
        others = [j for j in range(rb.N_THETA) if j not in rb.PLANAR_COLUMNS]
        np.testing.assert_array_equal(rows[:, others], 0.0)
        # and θ reduces to the planar θ of vdc.planar.theta_vector
        params = RigidBodyParams(2.5, 0.3, -0.1, 0.8)
        spatial_body = rb.SpatialBodyParams(2.5, (0.3, -0.1, 0.05), (0.6, 0.7, 0.8, 0.0, 0.0, 0.0))
        np.testing.assert_allclose(rb.planar_theta(rb.theta_vector(spatial_body)), planar.theta_vector(params),
                                   rtol=1e-15)


def test_vpf_sum_over_the_cuts_equals_the_bodys_power_error():
    rng = np.random.default_rng(404)
    worst = 0.0
    for _ in range(200):
        k = int(rng.integers(1, 5))
        u = np.empty((k, 6, 6))
        for i in range(k):
            q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
            u[i] = spatial.u_matrix(q * np.sign(np.linalg.det(q)), rng.normal(size=3))
        signs = rng.choice([-1.0, 1.0], size=k)
        f_cuts, f_r_cuts = rng.normal(size=(2, k, 6)) * 50.0
        v, v_r = rng.normal(size=(2, 6))
        f_star = rb.net_force_at_cuts(u, f_cuts, signs)
        f_star_r = rb.net_force_at_cuts(u, f_r_cuts, signs)
        lhs = float((v_r - v) @ (f_star_r - f_star))
        rhs = float(signs @ rb.cut_power_flows(u, v_r, v, f_r_cuts, f_cuts))
        worst = max(worst, abs(lhs - rhs) / max(1.0, abs(lhs)))
    # measured: 3.8e-14 (relative to max(1, |lhs|))
    assert worst < 2e-13, worst


@pytest.mark.parametrize(
    ("kwargs", "word"),
    [
        ({"mass_kg": 0.0}, "mass_kg"),
        ({"com_m": (0.0, 0.0)}, "com_m"),
        ({"inertia_com_kg_m2": (1.0, 1.0, 3.0, 0.0, 0.0, 0.0)}, "triangle"),
        ({"inertia_com_kg_m2": (1.0, 1.0, 1.0, 2.0, 0.0, 0.0)}, "not a physical inertia"),
    ],
)
def test_params_refuse_unphysical_values(kwargs, word):
    base = {"mass_kg": 1.0, "com_m": (0.0, 0.0, 0.0), "inertia_com_kg_m2": (1.0, 1.0, 1.0, 0.0, 0.0, 0.0)}
    with pytest.raises(ValueError, match=word):
        rb.SpatialBodyParams(**{**base, **kwargs})
