"""The open chain (vdc.subsystems.open_chain) against MuJoCo's inverse dynamics of the same chain.

A 6-joint chain with random geometry (joint axes in random directions), general
link inertias, rotor inertias (MuJoCo ``armature``) and viscous friction
(``damping``).  MuJoCo's ``qfrc_inverse = M qacc + bias − qfrc_passive`` with
the passive damping force ``−b q̇``, so it contains ``+ b q̇`` and ``+ armature q̈``:
the joint torque of seed 002 eq. 15-18 with ``k_c = d = 0``.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from vdc.spatial import u_matrix
from vdc.subsystems import open_chain as oc
from vdc.subsystems import rigid_body as rb

G_M_S2 = 9.81
N = 6


def _rotation(rng):
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    mat = np.empty(9)
    mujoco.mju_quat2Mat(mat, q)
    return q, mat.reshape(3, 3)


def _random_chain(rng, n=N):
    quats, rots, offsets, bodies, joints = [], [], [], [], []
    for _ in range(n):
        q, r = _rotation(rng)
        quats.append(q)
        rots.append(r)
        offsets.append(rng.uniform(-0.5, 0.5, size=3))
        p = np.sort(rng.uniform(0.02, 0.2, size=3))
        p[2] = min(p[2], 0.9 * (p[0] + p[1]))
        _, ax = _rotation(rng)
        ten = ax @ np.diag(p) @ ax.T
        bodies.append(rb.SpatialBodyParams(float(rng.uniform(1.0, 10.0)), tuple(rng.uniform(-0.3, 0.3, size=3)),
                                           (ten[0, 0], ten[1, 1], ten[2, 2], ten[0, 1], ten[0, 2], ten[1, 2])))
        joints.append(oc.ElectricJointParams(float(rng.uniform(0.01, 0.5)), 0.0, float(rng.uniform(0.1, 5.0))))
    return quats, rots, offsets, bodies, joints


def _f(x):
    return " ".join(repr(float(c)) for c in x)


def _inertial(b):
    return f'<inertial pos="{_f(b.com_m)}" mass="{b.mass_kg!r}" fullinertia="{_f(b.inertia_com_kg_m2)}"/>'


def _mjcf(quats, offsets, bodies, joints, end_effector=None):
    """The chain as nested MJCF bodies; ``end_effector = (quat, pos, body)`` welds one more body to the last link."""
    xml = ""
    for q, r, b, j in zip(quats, offsets, bodies, joints):
        xml += (f'<body pos="{_f(r)}" quat="{_f(q)}"><joint type="hinge" axis="0 0 1" '
                f'armature="{j.rotor_inertia_kg_m2!r}" damping="{j.viscous_n_m_s_rad!r}"/>{_inertial(b)}')
    if end_effector is not None:
        q, r, b = end_effector
        xml += f'<body name="ee" pos="{_f(r)}" quat="{_f(q)}">{_inertial(b)}</body>'
    xml += "</body>" * len(bodies)
    return mujoco.MjModel.from_xml_string(
        f'<mujoco><option gravity="0 0 {-G_M_S2!r}"/><worldbody>{xml}</worldbody></mujoco>')


def _setup(seed):
    rng = np.random.default_rng(seed)
    quats, rots, offsets, bodies, joints = _random_chain(rng)
    m = _mjcf(quats, offsets, bodies, joints)
    geo = oc.OpenChainGeometry(tuple(map(tuple, offsets)), tuple(r.tolist() for r in rots))
    d = mujoco.MjData(m)
    d.qpos[:] = rng.uniform(-np.pi, np.pi, size=N)
    d.qvel[:] = rng.normal(size=N) * 1.5
    d.qacc[:] = rng.normal(size=N) * 3.0
    thetas = np.array([rb.theta_vector(b) for b in bodies])
    jthetas = np.array([oc.joint_theta(j) for j in joints])
    return rng, m, d, geo, thetas, jthetas


def _tip_frame(rng):
    _, r_t = _rotation(rng)
    p_t = rng.uniform(-0.2, 0.2, size=3)
    return r_t, p_t


@pytest.mark.parametrize("seed", [1, 2, 3, 4, 5])
def test_backward_pass_with_exact_parameters_equals_mj_inverse(seed):
    rng, m, d, geo, thetas, jthetas = _setup(seed)
    # a wrench the environment exerts on the last link at a tip frame {C} fixed to it
    r_t, p_t = _tip_frame(rng)
    f_env, n_env = rng.normal(size=3) * 20.0, rng.normal(size=3) * 5.0
    mujoco.mj_inverse(m, d)
    last = m.nbody - 1
    rot_n = d.xmat[last].reshape(3, 3)
    point = d.xpos[last] + rot_n @ p_t
    qfrc_env = np.zeros(m.nv)
    mujoco.mj_applyFT(m, d, f_env, n_env, point, last, qfrc_env)
    tau_mj = d.qfrc_inverse - qfrc_env
    # VDC: the chain exerts the opposite wrench on the environment at {C}; ^{B_n}U_C carries it to {B_n}
    rot_c = rot_n @ r_t
    f_tip_c = -np.concatenate([rot_c.T @ f_env, rot_c.T @ n_env])
    f_tip = u_matrix(r_t, p_t) @ f_tip_c
    qd = d.qvel.copy()
    u = geo.transforms(d.qpos)
    tau, *_ = oc.chain_required_torques(u, qd, qd, d.qacc.copy(), np.array([0.0, 0.0, G_M_S2]), thetas,
                                        np.tile(300.0 * np.eye(6), (N, 1, 1)), jthetas, np.full(N, 50.0), f_tip)
    err = np.abs(tau - tau_mj).max() / np.abs(tau_mj).max()
    # measured: ≤ 1.7e-15 over the seeds
    assert err < 1e-14, (err, tau, tau_mj)


def test_forward_pass_and_tip_jacobian_match_mujoco_kinematics():
    rng, m, d, geo, *_ = _setup(11)
    mujoco.mj_forward(m, d)
    u = geo.transforms(d.qpos)
    z = np.zeros(6)
    v, _ = oc.forward_velocities(u, d.qvel.copy(), np.zeros(N), d.qvel.copy(), z, z)
    worst = 0.0
    for k in range(N):
        body = k + 1
        jacp, jacr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
        mujoco.mj_jacBody(m, d, jacp, jacr, body)
        rot = d.xmat[body].reshape(3, 3)
        v_mj = np.concatenate([rot.T @ jacp @ d.qvel, rot.T @ jacr @ d.qvel])
        worst = max(worst, np.abs(v[k] - v_mj).max() / np.abs(v_mj).max())
    r_t, p_t = _tip_frame(rng)
    jac = oc.tip_jacobian(u, u_matrix(r_t, p_t))
    last = m.nbody - 1
    rot_n = d.xmat[last].reshape(3, 3)
    jacp, jacr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
    mujoco.mj_jac(m, d, jacp, jacr, d.xpos[last] + rot_n @ p_t, last)
    rot_c = rot_n @ r_t
    jac_mj = np.vstack([rot_c.T @ jacp, rot_c.T @ jacr])
    worst = max(worst, np.abs(jac - jac_mj).max() / np.abs(jac_mj).max())
    # measured: 9.5e-16
    assert worst < 5e-15, worst


def test_required_acceleration_is_the_time_derivative_of_the_required_velocity():
    """dV_r of the forward pass against a central difference of V_r(q(t), q̇_r(t)) along a smooth path."""
    rng, m, d, geo, *_ = _setup(21)
    q0, q1, r0, r1, r2 = rng.normal(size=(5, N))

    def state(t):
        q, qd = q0 + q1 * t + 0.5 * np.sin(t) * r2, q1 + 0.5 * np.cos(t) * r2
        qd_r, qdd_r = r0 + r1 * t ** 2, 2.0 * r1 * t
        return q, qd, qd_r, qdd_r

    z = np.zeros(6)
    t, h = 0.3, 1e-3
    q, qd, qd_r, qdd_r = state(t)
    _, dv_r = oc.forward_velocities(geo.transforms(q), qd_r, qdd_r, qd, z, z)
    vs = []
    for tt in (t - 2 * h, t - h, t + h, t + 2 * h):
        qq, qqd, qqd_r, _ = state(tt)
        vs.append(oc.forward_velocities(geo.transforms(qq), qqd_r, np.zeros(N), qqd, z, z)[0])
    fd = (vs[0] - 8.0 * vs[1] + 8.0 * vs[2] - vs[3]) / (12.0 * h)  # 4th-order central difference
    err = np.abs(dv_r - fd).max() / np.abs(dv_r).max()
    # measured: 7.1e-12 (O(h⁴) truncation + round-off / h)
    assert err < 5e-11, err


def test_velocity_feedback_terms_with_required_velocity_different_from_the_actual():
    """τ(V_r ≠ V) − τ(K = 0, k_J = 0) = k_J (q̇_r − q̇) + Σ_{j≥k} z_kᵀ ^{B_k}U_{B_j} K_j (V_rj − V_j).

    The right-hand side uses MuJoCo's Jacobians and body poses (no recursion).
    """
    rng, m, d, geo, thetas, jthetas = _setup(31)
    mujoco.mj_forward(m, d)
    qd, qd_r, qdd_r = d.qvel.copy(), rng.normal(size=N), rng.normal(size=N)
    gains = np.array([np.diag(rng.uniform(50.0, 500.0, size=6)) for _ in range(N)])
    kj = rng.uniform(5.0, 50.0, size=N)
    u = geo.transforms(d.qpos)
    g0, tip = np.array([0.0, 0.0, G_M_S2]), np.zeros(6)
    tau, *_ = oc.chain_required_torques(u, qd, qd_r, qdd_r, g0, thetas, gains, jthetas, kj, tip)
    tau0, *_ = oc.chain_required_torques(u, qd, qd_r, qdd_r, g0, thetas, 0.0 * gains, jthetas, 0.0 * kj, tip)
    rots = [d.xmat[b].reshape(3, 3) for b in range(1, N + 1)]
    pos = [d.xpos[b] for b in range(1, N + 1)]
    kterm = []
    for j in range(N):
        jacp, jacr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
        mujoco.mj_jacBody(m, d, jacp, jacr, j + 1)
        dq = qd_r - qd
        kterm.append(gains[j] @ np.concatenate([rots[j].T @ jacp @ dq, rots[j].T @ jacr @ dq]))
    expected = kj * (qd_r - qd)
    for k in range(N):
        for j in range(k, N):
            u_kj = u_matrix(rots[k].T @ rots[j], rots[k].T @ (pos[j] - pos[k]))
            expected[k] += (u_kj @ kterm[j])[5]
    err = np.abs((tau - tau0) - expected).max() / np.abs(expected).max()
    # measured: 1.4e-15
    assert err < 1e-14, err


def test_joint_law_with_coulomb_friction_and_bias():
    th = oc.joint_theta(oc.ElectricJointParams(0.2, 3.0, 1.5, -0.7))
    # τ = I* q̈_r + k_c sign(q̇) + k_v q̇ + d + k_J (q̇_r − q̇) + zᵀF_r, by hand
    tau = oc.joint_torques(np.array([2.0, 2.0]), np.array([th, th]), np.array([4.0, 4.0]), np.array([1.0, -1.0]),
                           np.array([0.5, -0.5]), np.array([10.0, 10.0]))
    np.testing.assert_allclose(tau, [0.8 + 3.0 + 0.75 - 0.7 + 5.0 + 2.0, 0.8 - 3.0 - 0.75 - 0.7 - 5.0 + 2.0],
                               rtol=1e-15)
    np.testing.assert_allclose(oc.joint_adaptation_drive(4.0, 0.5, 1.0), [2.0, 0.5, 0.25, 0.5], rtol=1e-15)
    assert oc.joint_regressor(1.0, 0.0)[1] == 0.0


@pytest.mark.parametrize(
    ("kwargs", "word"),
    [({"rotor_inertia_kg_m2": -1.0}, "rotor_inertia_kg_m2"), ({"coulomb_n_m": float("nan")}, "coulomb_n_m"),
     ({"viscous_n_m_s_rad": -0.1}, "viscous_n_m_s_rad")],
)
def test_joint_params_refuse_bad_values(kwargs, word):
    base = {"rotor_inertia_kg_m2": 0.1, "coulomb_n_m": 1.0, "viscous_n_m_s_rad": 0.5}
    with pytest.raises(ValueError, match=word):
        oc.ElectricJointParams(**{**base, **kwargs})


def test_geometry_refuses_a_reflection():
    with pytest.raises(ValueError, match=r"rotations\[0\]"):
        oc.OpenChainGeometry(((0.0, 0.0, 0.0),), (((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, -1.0)),))


def test_chain_virtual_power_balance():
    """Σ_k (V_rk − V_k)ᵀ(F*_rk − F*_k) = Σ_k (q̇_rk − q̇_k) zᵀ(F_rk − F_k) − p_tip (telescoped VPFs at the joints).

    Actual forces from the backward pass of the actual motion (exact θ, K = 0),
    required ones from the required motion with gains; random tip forces.
    """
    rng, m, d, geo, thetas, jthetas = _setup(41)
    q, qd, qdd = d.qpos.copy(), d.qvel.copy(), d.qacc.copy()
    qd_r, qdd_r = rng.normal(size=(2, N))
    u = geo.transforms(q)
    g0, z6 = np.array([0.0, 0.0, G_M_S2]), np.zeros(6)
    gains = np.array([np.diag(rng.uniform(50.0, 500.0, size=6)) for _ in range(N)])
    f_tip, f_tip_r = rng.normal(size=(2, 6)) * 10.0
    _, f_r, v, v_r, _ = oc.chain_required_torques(u, qd, qd_r, qdd_r, g0, thetas, gains, jthetas, np.ones(N), f_tip_r)
    v_act, dv = oc.forward_velocities(u, qd, qdd, qd, z6, z6)
    grav = oc.link_gravity(u, g0)
    f_star = np.array([rb.model_force(dv[k], v_act[k], v_act[k], grav[k], thetas[k]) for k in range(N)])
    f_act = oc.backward_forces(u, f_star, f_tip)
    f_star_r = f_r - np.vstack([(u[1:] @ f_r[1:, :, None])[:, :, 0], f_tip_r[None]])
    lhs = float(np.sum((v_r - v) * (f_star_r - f_star)))
    r_t, p_t = _tip_frame(rng)
    u_tip = u_matrix(r_t, p_t)
    # the tip frame's VPF with the tip forces given in {C}: carry them from {B_n} back to {C}
    e_tip = u_tip.T @ (v_r[-1] - v[-1])
    df_tip = np.linalg.solve(u_tip, f_tip_r - f_tip)
    rhs = float((qd_r - qd) @ (f_r[:, 5] - f_act[:, 5])) - float(e_tip @ df_tip)
    err = abs(lhs - rhs) / max(abs(lhs), 1.0)
    # measured: 1.1e-16 (relative to max(|lhs|, 1 W))
    assert err < 1e-14, (lhs, rhs)


class _GraphSample:
    """vdc.graph.Sample from world poses (MuJoCo's xpos/xmat), joint rates and net forces."""

    def __init__(self, poses, rates, net):
        self.poses, self.rates, self._net = poses, rates, net

    def transform(self, a, b):
        (ra, pa), (rb_, pb) = self.poses[a], self.poses[b]
        return u_matrix(ra.T @ rb_, ra.T @ (pb - pa))

    def net(self, name):
        return self._net[name]

    def weight(self, cut):
        return 1.0

    def joint_rate(self, name):
        return self.rates[name]


def test_chain_and_end_effector_through_the_graph_equal_mj_inverse():
    """Seed 002's decomposition: six RevoluteLink nodes and the end effector (a RigidObject) cut at a wrist
    frame {C}, a contact wrench at {E}; the graph's backward pass gives the joint torques of mj_inverse."""
    from vdc.graph import SPATIAL, Cut, Graph
    from vdc.subsystems.rigid_object import RigidObject

    rng = np.random.default_rng(51)
    quats, rots, offsets, bodies, joints = _random_chain(rng)
    q_o, r_o = _rotation(rng)
    p_o = rng.uniform(-0.2, 0.2, size=3)
    ee = rb.SpatialBodyParams(1.5, (0.02, -0.03, 0.05), (0.02, 0.03, 0.025, 0.002, -0.001, 0.003))
    m = _mjcf(quats, offsets, bodies, joints, end_effector=(q_o, p_o, ee))
    d = mujoco.MjData(m)
    d.qpos[:] = rng.uniform(-np.pi, np.pi, size=N)
    d.qvel[:] = rng.normal(size=N) * 1.5
    d.qacc[:] = rng.normal(size=N) * 3.0
    qd, qdd = d.qvel.copy(), d.qacc.copy()
    mujoco.mj_inverse(m, d)
    # the environment's wrench on the end effector at {E}, a frame fixed in {O}
    r_c, p_c = _tip_frame(rng)  # wrist cut {C} in {L6}
    r_e, p_e = _tip_frame(rng)  # contact {E} in {O}
    ee_id = m.nbody - 1
    rot_o, pos_o = d.xmat[ee_id].reshape(3, 3), d.xpos[ee_id].copy()
    rot_e, pos_e = rot_o @ r_e, pos_o + rot_o @ p_e
    f_env, n_env = rng.normal(size=3) * 20.0, rng.normal(size=3) * 5.0
    qfrc_env = np.zeros(m.nv)
    mujoco.mj_applyFT(m, d, f_env, n_env, pos_e, ee_id, qfrc_env)
    tau_mj = d.qfrc_inverse - qfrc_env

    poses = {}
    for k in range(1, N + 1):
        poses[f"L{k}"] = poses[f"J{k}"] = (d.xmat[k].reshape(3, 3).copy(), d.xpos[k].copy())
    rot_6, pos_6 = poses[f"L{N}"]
    poses["C"] = (rot_6 @ r_c, pos_6 + rot_6 @ p_c)
    poses["O"], poses["E"] = (rot_o, pos_o), (rot_e, pos_e)
    names = [f"link{k}" for k in range(1, N + 1)]
    graph = Graph([oc.RevoluteLink(n, f"L{k + 1}") for k, n in enumerate(names)] + [RigidObject("ee", "O")],
                  [Cut("J1", None, "link1")] + [Cut(f"J{k + 1}", names[k - 1], names[k]) for k in range(1, N)]
                  + [Cut("C", names[-1], "ee"), Cut("E", "ee", None)], SPATIAL)
    rates = dict(zip(names, qd))
    v = graph.forward(_GraphSample(poses, rates, {}))
    # net forces: accelerations from the chain's forward pass (the graph carries velocities only)
    geo = oc.OpenChainGeometry(tuple(map(tuple, offsets)), tuple(r.tolist() for r in rots))
    u = geo.transforms(d.qpos)
    z6 = np.zeros(6)
    v_ch, dv_ch = oc.forward_velocities(u, qd, qdd, qd, z6, z6)
    g_up = np.array([0.0, 0.0, G_M_S2])
    net = {}
    for k, n in enumerate(names):
        np.testing.assert_allclose(v[f"L{k + 1}"], v_ch[k], rtol=0, atol=1e-13)
        net[n] = rb.model_force(dv_ch[k], v_ch[k], v_ch[k], poses[f"L{k + 1}"][0].T @ g_up, rb.theta_vector(bodies[k]))
    u_6o = _GraphSample(poses, rates, {}).transform(f"L{N}", "O")
    v_o, dv_o = u_6o.T @ v_ch[-1], u_6o.T @ dv_ch[-1]
    net["ee"] = rb.model_force(dv_o, v_o, v_o, rot_o.T @ g_up, rb.theta_vector(ee))
    f_e = -np.concatenate([rot_e.T @ f_env, rot_e.T @ n_env])  # what the end effector exerts, in {E}
    passed = graph.backward(_GraphSample(poses, rates, net), {"E": f_e})
    f_r_z = np.array([passed.extras[n]["joint"] for n in names])
    jth = np.array([oc.joint_theta(j) for j in joints])
    tau = oc.joint_torques(f_r_z, jth, qdd, qd, qd, np.full(N, 10.0))
    err = np.abs(tau - tau_mj).max() / np.abs(tau_mj).max()
    # measured: 5.3e-15
    assert err < 3e-14, (err, tau, tau_mj)

    # the VPF at every cut balances per subsystem, for a required pass with other rates and net forces
    rates_r = dict(zip(names, rng.normal(size=N)))
    v_r = graph.forward(_GraphSample(poses, rates_r, {}))
    net_r = {k: x + rng.normal(size=6) * 10.0 for k, x in net.items()}
    passed_r = graph.backward(_GraphSample(poses, rates_r, net_r), {"E": f_e + rng.normal(size=6)})
    balance = graph.power_balance(v_r, v, passed_r, passed)
    worst = max(abs(x) for x in balance.values())
    # measured: 4.3e-14 W (the largest cut VPF is 77 W)
    assert worst < 4e-13, balance


def test_the_chain_sample_compiles_from_the_same_source():
    """vdc.jit compiles chain_required_torques as it is (the single-source rule): the compiled sample gives
    the interpreted one's torques, forces and velocities (measured: bit for bit on this machine; numba's
    and numpy's matrix products may use different BLAS builds, hence the 1e-13 bound)."""
    pytest.importorskip("numba")
    from vdc import jit

    rng = np.random.default_rng(11)
    n = 6
    u = np.array([u_matrix(np.linalg.qr(rng.normal(size=(3, 3)))[0], rng.normal(size=3)) for _ in range(n)])
    args = (u, rng.normal(size=n), rng.normal(size=n), rng.normal(size=n), np.array([0.0, 0.0, G_M_S2]),
            rng.uniform(0.1, 1.0, (n, 13)), np.array([np.eye(6) * 100.0] * n), rng.uniform(0.1, 1.0, (n, 4)),
            np.full(n, 50.0), rng.normal(size=6))
    compiled = jit.compiled(oc.chain_required_torques)(*args)
    for a, b in zip(oc.chain_required_torques(*args), compiled):
        assert np.max(np.abs(a - b)) <= 1e-13 * (1.0 + np.max(np.abs(a)))
