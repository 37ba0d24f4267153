"""The KUKA VDC's graph against MuJoCo's inverse dynamics of P's model (seed 002 eq. 8-10, 15-17).

With exact parameters and adaptation off, q̇_r = q̇ and q̈_r = q̈ make every
required net force the body's rigid dynamics, so the graph's backward pass
plus the joint law is the inverse dynamics.  MuJoCo's ``qfrc_inverse`` of
``systems.kuka.model.mjcf`` (constraints disabled: no joint limits, no
contacts) contains ``M q̈ + c(q, q̇)`` with the armature (rotor × gear²) and
``+ b q̇`` from the joint damping (``qfrc_passive = −b q̇``): the joint law with
``θᴶ = [armature, 0, b, 0]``.  A wrench at the end-effector's {O} goes in by
``mj_applyFT`` (independent of the VDC's transforms).
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from systems.kuka.controllers.vdc.wiring import inverse_dynamics
from systems.kuka.controllers.vdc.kinematics import KukaKinematics
from systems.kuka.model import mjcf
from systems.kuka.params import KukaParams
from vdc.spatial import u_matrix

START_Q = (0.0, 0.6, 1.2, 0.0, -0.25, 0.0)


def _setup():
    params = KukaParams()
    m = mujoco.MjModel.from_xml_string(mjcf(params))
    m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
    kin = KukaKinematics.from_params(params, START_Q, np.eye(3))
    jt = np.array([[d.armature_kg_m2, 0.0, d.viscous_nm_s_rad, 0.0] for d in params.drives])
    return params, m, mujoco.MjData(m), kin, jt


def _joint_order(m):
    return [m.joint(f"j{k}").dofadr[0] for k in range(1, 7)], [m.joint(f"j{k}").qposadr[0] for k in range(1, 7)]


@pytest.mark.parametrize("seed", range(6))
def test_graph_inverse_dynamics_equals_mj_inverse(seed):
    params, m, d, kin, jt = _setup()
    dof, qadr = _joint_order(m)
    rng = np.random.default_rng(seed)
    q = np.array([rng.uniform(lo, hi) for lo, hi in params.joint_ranges_rad])
    qd, qdd = rng.normal(size=6) * 1.0, rng.normal(size=6) * 3.0
    d.qpos[qadr], d.qvel[dof], d.qacc[dof] = q, qd, qdd
    mujoco.mj_inverse(m, d)
    # a wrench the end-effector exerts on its environment, in {O}
    f_env_o = np.concatenate([rng.normal(size=3) * 30.0, rng.normal(size=3) * 3.0])
    ee = m.body("end_effector").id
    r_wo, p_wo = kin.pose_o(q)
    mujoco.mj_kinematics(m, d)
    qfrc = np.zeros(m.nv)
    mujoco.mj_applyFT(m, d, -r_wo @ f_env_o[:3], -r_wo @ f_env_o[3:], p_wo, ee, qfrc)
    tau_mj = (d.qfrc_inverse - qfrc)[dof]
    tau = inverse_dynamics(kin, jt, q, qd, qdd, f_env_o)
    err = np.abs(tau - tau_mj).max() / np.abs(tau_mj).max()
    # measured: <= 7.2e-16 over the seeds (issue 23 asks <= 1e-8)
    assert err < 1e-14, (err, tau, tau_mj)


def test_object_frame_matches_the_model_site():
    """{C} of the VDC's kinematics is MuJoCo's ``wrist_c`` site at random poses (position and axes)."""
    params, m, d, kin, _ = _setup()
    _, qadr = _joint_order(m)
    rng = np.random.default_rng(7)
    worst = 0.0
    for _ in range(5):
        q = np.array([rng.uniform(lo, hi) for lo, hi in params.joint_ranges_rad])
        d.qpos[qadr] = q
        mujoco.mj_kinematics(m, d)
        r_c, p_c = kin.pose_c(q)
        worst = max(worst, np.abs(r_c - d.site("wrist_c").xmat.reshape(3, 3)).max(),
                    np.abs(p_c - d.site("wrist_c").xpos).max())
    assert worst < 1e-12, worst  # measured below 1e-15


def _controller(exact):
    from systems.kuka.controllers.vdc import GAIN_SETS, build
    from systems.kuka.task import KukaTask

    return build(KukaParams(), KukaTask(START_Q), GAIN_SETS["fig3"], exact_model=exact)


def test_adapted_parameter_table():
    """Remark 4.2's 13 × 6 + 4 × 6 = 102 of the arm, plus θ_O (13, eq. 13) and θ_m (3, eq. 14); the plant's
    values inside every bound, the perturbed priors too."""
    c = _controller(exact=True).wiring  # the controller is vdc.assembly.GraphVDC running KukaWiring
    ad = c.adapter
    names = ad.names
    assert sum(n.startswith("link") for n in names) == 78 and sum(n.startswith("joint") for n in names) == 24
    assert len(names) == 102 + 13 + 3
    exact = ad.values
    assert np.all((ad.lower <= exact) & (exact <= ad.upper))
    # the exact priors are the plant's: the link θ of P's params, the joints' armature and friction
    assert np.allclose(ad.block("link2"), c.kin.link_thetas[1])
    d = KukaParams().drives[3]
    assert np.allclose(ad.block("joint4"), [d.armature_kg_m2, d.coulomb_nm, d.viscous_nm_s_rad, d.offset_nm])
    rough = _controller(exact=False).wiring.adapter
    assert np.all((rough.lower <= rough.values) & (rough.values <= rough.upper))
    assert np.all((rough.lower <= exact) & (exact <= rough.upper))  # the truth stays reachable
    assert not np.allclose(rough.values, exact)
