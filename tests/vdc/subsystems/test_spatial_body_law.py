"""vdc.subsystems.rigid_body.SpatialBodyLaw (the spatial BodyLaw of vdc.assembly) against MuJoCo's inverse
dynamics of a free body (a general inertia, CoM off the frame origin) moving with a constant body twist, alone
and run by GraphVDC on a one-body spatial graph; its adaptation drive against the power identity
``θ̂ᵀ s = (V_r − V)ᵀ Y θ̂`` and one projection step."""

from __future__ import annotations

from types import SimpleNamespace

import mujoco
import numpy as np
import pytest

from vdc import spatial
from vdc.adaptation import AdaptedParameter, ProjectionAdapter
from vdc.assembly import GraphVDC
from vdc.graph import Cut, Graph, spatial_algebra
from vdc.subsystems import rigid_body as rb
from vdc.subsystems.rigid_object import RigidObject

G = 9.81
DT = 0.002
BODY = rb.SpatialBodyParams(2.7, (0.12, -0.05, 0.2), (0.31, 0.22, 0.18, 0.02, -0.03, 0.015))


def _adapter(theta, *, enabled=False, rho=1.0):
    return ProjectionAdapter(tuple(AdaptedParameter(f"t{i}", "-", float(v), float(v) - 5.0, float(v) + 5.0, rho)
                                   for i, v in enumerate(theta)), sample_time_s=DT, enabled=enabled)


def _law(**kw):
    return rb.SpatialBodyLaw("body", "A", _adapter(rb.theta_vector(BODY), **kw), gain=400.0, accel_filter_s=0.01,
                             sample_time_s=DT)


def _mujoco_samples(n):
    """A free body at constant body twist V: per sample ``(^I R_A, V, [R^T f; τ] of mj_inverse)``."""
    xml = f"""<mujoco><option gravity="0 0 {-G!r}"/><worldbody><body name="b"><freejoint name="j"/>
      <inertial pos="{' '.join(map(repr, BODY.com_m))}" mass="{BODY.mass_kg!r}"
                fullinertia="{' '.join(map(repr, BODY.inertia_com_kg_m2))}"/></body></worldbody></mujoco>"""
    m = mujoco.MjModel.from_xml_string(xml)
    d = mujoco.MjData(m)
    v_lin, omega = np.array([0.4, -0.3, 0.25]), np.array([1.1, -0.7, 2.3])
    quat = np.array([0.9, 0.1, -0.3, 0.2])
    quat /= np.linalg.norm(quat)
    out = []
    for _ in range(n):
        rot = np.empty(9)
        mujoco.mju_quat2Mat(rot, quat)
        rot = rot.reshape(3, 3)
        d.joint("j").qpos[:] = np.concatenate([np.zeros(3), quat])
        d.joint("j").qvel[:] = np.concatenate([rot @ v_lin, omega])  # [world linear; body angular]
        d.joint("j").qacc[:] = np.concatenate([rot @ np.cross(omega, v_lin), np.zeros(3)])  # d/dt V = 0
        mujoco.mj_inverse(m, d)
        f = d.joint("j").qfrc_inverse if hasattr(d.joint("j"), "qfrc_inverse") else d.qfrc_inverse
        out.append((rot.copy(), np.concatenate([v_lin, omega]), np.concatenate([rot.T @ f[0:3], f[3:6]])))
        mujoco.mju_quatIntegrate(quat, omega, DT)
    return out


def test_law_equals_mujoco_inverse_dynamics_at_constant_body_twist():
    """V_r = V (no K term), exact θ: F*_r and F* are MuJoCo's force on every sample (the filtered derivative
    of a constant twist is zero, as is the true one).  Measured: 3.6e-16 relative."""
    law = _law()
    worst = 0.0
    for rot, v, f_mj in _mujoco_samples(60):
        net_r, _, net_a = law.net_forces(rot, v, v)
        worst = max(worst, np.abs(net_r - f_mj).max() / np.abs(f_mj).max(),
                    np.abs(net_a - f_mj).max() / np.abs(f_mj).max())
    assert worst < 2e-15, worst


def test_graphvdc_runs_the_spatial_law_on_a_one_body_graph():
    """GraphVDC with the spatial algebra: the base cut's required force (identity transforms, no contact) is
    MuJoCo's force on every sample, and the body's net-force power is recorded (zero at V_r = V)."""
    u_id = spatial.u_matrix(np.eye(3), np.zeros(3))
    algebra = spatial_algebra()
    graph = Graph((RigidObject("body", "A"),), (Cut("B", None, "body"), Cut("E", "body", None)), algebra=algebra)

    class Wiring:
        bodies = (_law(),)
        compute_vpf = True

        def __init__(self):
            self.graph = graph

        def reset(self, meas):
            pass

        def measure(self, t_s, meas):
            rot, v = meas
            return SimpleNamespace(rotations={"A": rot}, v={"A": v, "B": np.zeros(6), "E": v}, v_r=None)

        def require(self, t_s, s):
            s.v_r = dict(s.v)
            s.contact_r = s.contact_a = {"E": np.zeros(6)}

        def sample(self, s, net):
            return SimpleNamespace(transform=lambda a, b: u_id, net=lambda name: net[name], weight=lambda c: 1.0)

        def actuate(self, s, forces):
            return tuple(forces.forces["B"])

        def adapt(self, s):
            pass

        def record(self, s, forces):
            return {}

        def vpfs(self, s, required, actual):
            return {}

        def adapters(self):
            return {}

    ctrl = GraphVDC(Wiring(), sample_time_s=DT)
    samples = _mujoco_samples(40)
    ctrl.reset((samples[0][0], samples[0][1]))
    worst = 0.0
    for k, (rot, v, f_mj) in enumerate(samples):
        u = np.array(ctrl.step(k * DT, (rot, v)))
        worst = max(worst, np.abs(u - f_mj).max() / np.abs(f_mj).max())
        assert ctrl.record["vpf_net_body"] == 0.0
    assert worst < 2e-15, worst


def test_drive_power_identity_and_one_projection_step():
    rng = np.random.default_rng(5)
    law = _law(enabled=True, rho=0.3)
    th0 = np.array(law.adapter.values)
    rot, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    v, v_r = rng.normal(size=(2, 6))
    net_r, s, _ = law.net_forces(rot, v_r, v)
    y = rb.regressor(np.zeros(6), v, v_r, rot.T @ np.array([0.0, 0.0, G]))
    assert np.dot(th0, s) == pytest.approx(float((v_r - v) @ (y @ th0)), rel=1e-13)
    assert np.allclose(net_r - y @ th0, 400.0 * (v_r - v), rtol=1e-13, atol=1e-12)
    law.update(s)
    assert np.allclose(np.array(law.adapter.values) - th0, 0.3 * np.array(s) * DT, rtol=1e-12, atol=1e-15)


def test_bad_input():
    with pytest.raises(ValueError, match="13 parameters"):
        rb.SpatialBodyLaw("b", "A", _adapter(np.ones(6)), gain=1.0, accel_filter_s=0.0, sample_time_s=DT)
    with pytest.raises(ValueError, match="gain"):
        rb.SpatialBodyLaw("b", "A", _adapter(rb.theta_vector(BODY)), gain=np.ones(3), accel_filter_s=0.0,
                          sample_time_s=DT)
