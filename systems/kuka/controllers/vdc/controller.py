"""The KUKA 361's VDC (seed 002), a graph of library subsystems run at 400/100 Hz.

Per dynamics sample (100 Hz, seed 002 Sec. 4: "dynamics compensation,
parameter adjustment, kinematics, and filtered force feedback"):

1. kinematics from the encoders: ``U_k(q)`` (:class:`~systems.kuka.controllers.vdc.kinematics.KukaKinematics`),
   the pose of {O}, ``J`` with ``^O X = J q̇`` (text after eq. 16);
2. the constraint description in {O} from the *believed* plate (``KukaTask.plate_frame``):
   ``T, Y_f = plane_contact(^O U_P)``, ``Y_f# = Y_fᵀ`` (Sec. 4), Ω = T (eq. 6).  With {O} aligned
   to the plate these are the paper's constant matrices; the printed T lost its third row, the
   6×3 used is ``T = [e_1, e_2, e_6]`` (x, y, ω_z free), ``Y_f = [e_3, e_4, e_5]``;
3. ``χ_r = χ_d + Λ E`` (Sec. 4; E the position/yaw error from the kinematics, so Ė = χ_d − χ);
4. eq. 24-27 (:class:`vdc.subsystems.hybrid_object.HybridObject`): η, dead zone, ``χ*_r``;
   ``^O X*_r = T χ*_r`` (eq. 11) and its rate by a backward difference;
5. the object's ``^O F*_r = Y_O θ̂_O + Y_m θ̂_m + Y_f φ_fr`` (eq. 9-10; ``Y_m = T``, Sec. 4, so
   θ_m are the motion-space friction forces), which drives χ_fr; then ``^O X_r`` (eq. 26);
6. ``q̇_r = J⁻¹ ^O X_r`` (text after eq. 16), ``q̈_r`` by a backward difference;
7. links: ``^{B_k}F*_r = Y_k θ̂_k`` with the forward pass of ``q̇_r, q̈_r`` (eq. 8-10 for a link);
   the feed-forward backward pass (eq. 17) with ``^C F_r`` from the object;
8. adaptation of all 13·6 + 4·6 = 102 (Remark 4.2) plus θ_O (13, eq. 13) and θ_m (3, eq. 14)
   by the projection (:class:`vdc.vector_adaptation.BlockAdapter`): links ``Y_kᵀ (V_rk − V_k)``,
   joints ``Y_kᴶ (q̇_kr − q̇_k)`` (eq. 21), object ``Y_Oᵀ T (χ*_r − χ)`` (eq. 13-14).

Per feedback sample (400 Hz): the fresh ``q̇`` gives ``V_k`` and ``^O X`` with the held
transforms, the feedback net forces ``K_k (V_rk − V_k)``, ``K_O (X_r − X)`` go through the
backward pass (linear, so the held feed-forward and the fresh feedback add:
:func:`vdc.multirate.split_torques`), and the joint law eq. 18 with friction (eq. 16, 19)
and d̂ gives τ; minus the axis-2 spring's known torque, the currents are ``τ / (|N| K_t)``
clipped to the drive's limit.

The controller reads only the Measurement (encoders, the velocity estimate, the wrist
wrench); no MuJoCo import.
"""

from __future__ import annotations

import math

import numpy as np

from systems.kuka.controllers.vdc.graph import KukaSample, build_graph
from systems.kuka.controllers.vdc.kinematics import KukaKinematics
from vdc import multirate as mr
from vdc.spatial import u_matrix
from vdc.subsystems import contact as ct
from vdc.subsystems import open_chain as oc
from vdc.subsystems import rigid_body as rb
from vdc.subsystems.hybrid_object import HybridGains, HybridObject
from vdc.vector_adaptation import BlockAdapter, ParameterBlock, inertial_bounds, joint_bounds

__all__ = ["KukaVDC", "inverse_dynamics"]

_THETA_NAMES = ("m", "m_rx", "m_ry", "m_rz", "m_rx2", "m_ry2", "m_rz2", "m_rxry-Ixy", "m_rxrz-Ixz",
                "m_ryrz-Iyz", "Ixx", "Iyy", "Izz")
_JOINT_NAMES = ("I_star", "k_c", "k_v", "d")


def inverse_dynamics(kin: KukaKinematics, joint_thetas, q, qd, qdd, f_env_o=None, link_thetas=None,
                     object_theta=None):
    """Joint torques of the arm with its end-effector by the VDC graph, exact model (adaptation off).

    The required velocities equal the actual ones (``q̇_r = q̇``, ``q̈_r = q̈``), so every
    required net force is the body's rigid dynamics ``Y θ`` (eq. 10) and the backward pass
    (eq. 17) plus the joint law eq. 15-16 gives the inverse dynamics.

    Parameters
    ----------
    kin : KukaKinematics
    joint_thetas : ndarray, shape (6, 4)
        ``[I*, k_c, k_v, d]`` per joint (eq. 20).
    q, qd, qdd : ndarray, shape (6,)
    f_env_o : ndarray, shape (6,), optional
        The wrench the end-effector exerts on the environment, in {O} ([N; N m]).
    link_thetas, object_theta : optional
        Default: the exact ones of ``kin``.

    Returns
    -------
    ndarray, shape (6,)
        Joint torques (N m).
    """
    lt = kin.link_thetas if link_thetas is None else link_thetas
    ot = kin.object_theta if object_theta is None else object_theta
    u = kin.transforms(q)
    z6 = np.zeros(6)
    v, dv = oc.forward_velocities(u, qd, qdd, qd, z6, z6)
    g = oc.link_gravity(u, kin.gravity_base())
    nets = np.array([rb.model_force(dv[k], v[k], v[k], g[k], lt[k]) for k in range(6)])
    u6o = kin.u_b6_o
    v_o, dv_o = u6o.T @ v[5], u6o.T @ dv[5]
    g_o = u6o[:3, :3].T @ g[5]
    net_o = rb.model_force(dv_o, v_o, v_o, g_o, ot)
    graph = build_graph()
    f = graph.backward(KukaSample(u, kin.u_b6_c, kin.u_c_o, nets, net_o, qd),
                       {"contact": z6 if f_env_o is None else np.asarray(f_env_o, dtype=float)})
    moments = np.array([f.extras[f"link{k}"]["joint"] for k in range(1, 7)])
    jt = np.asarray(joint_thetas, dtype=float)
    return moments + np.array([oc.joint_regressor(qdd[k], qd[k]) @ jt[k] for k in range(6)])


def _sign(x, v_s):
    """``tanh(x / v_s)`` elementwise, ``sign(x)`` where ``v_s`` is 0."""
    return np.where(v_s > 0.0, np.tanh(x / np.where(v_s > 0.0, v_s, 1.0)), np.sign(x))


class KukaVDC:
    """Seed 002's controller for the KUKA 361 (module docstring); implements ``scenarios.protocols.Controller``.

    Parameters
    ----------
    params : systems.kuka.params.KukaParams
    task : systems.kuka.task.KukaTask
    settings : VDCSettings
    exact_model : bool
        True: the priors θ̂(0) are the plant's parameters; False: masses, first and second
        moments ×1.2 and friction ×0.8, offsets zero (a model error inside the bounds).
    adapt : bool
        False: the estimates stay at their priors.
    spring_torque : callable
        ``q2 → N m``, the axis-2 spring's torque on joint 2 (a known joint torque).
    """

    def __init__(self, params, task, settings, *, exact_model=True, adapt=True, spring_torque=None) -> None:
        self.params = params
        self.task = task
        self.settings = s = settings
        self.sample_time_s = float(params.control_period_s)
        self.rates = mr.Multirate(self.sample_time_s, float(params.dynamics_period_s))
        self.dt_slow = self.rates.slow_period_s
        self.kin = KukaKinematics.from_params(params, task.start_q_rad, task.plate_frame.rotation)
        self.graph = build_graph()
        self._r_wp = np.asarray(task.plate_frame.rotation, dtype=float)
        self._o_wp = np.asarray(task.plate_frame.origin_m, dtype=float)
        self._u_o_c = np.linalg.inv(self.kin.u_c_o)
        self._spring = spring_torque
        self._torque_per_amp = np.array([d.torque_per_amp_nm_a for d in params.drives])
        self._i_max = np.array([d.current_limit_a for d in params.drives])
        self._k_links = np.diag(s.link_gain)
        self._k_o = np.diag(s.object_gain)
        self._k_j = np.array(s.joint_gain)
        self._lambda = np.array(s.lambda_per_s)
        self._v_s = np.array(s.coulomb_velocity_rad_s)
        self.hybrid = HybridObject(HybridGains(s.c_m_per_s, s.c_f_per_s, s.a_m, s.a_f, s.dead_zone), self.dt_slow)
        self.adapter = BlockAdapter(self._blocks(exact_model), sample_time_s=self.dt_slow, enabled=adapt)
        self._record: dict[str, float] = {}
        self._k = 0

    # ------------------------------------------------------------------ parameters
    def _priors(self, exact):
        links = self.kin.link_thetas.copy()
        obj = self.kin.object_theta.copy()
        joints = np.array([[d.armature_kg_m2, d.coulomb_nm, d.viscous_nm_s_rad, d.offset_nm]
                           for d in self.params.drives])
        if not exact:
            links *= 1.2
            obj *= 1.2
            joints[:, 1:3] *= 0.8
            joints[:, 3] = 0.0
        return links, obj, joints

    def _blocks(self, exact):
        s = self.settings
        links, obj, joints = self._priors(exact)
        true_links, true_obj, true_joints = self._priors(True)
        blocks = []

        def inertial(name, prior, true):
            floor = np.concatenate([[0.05 * abs(true[0])], np.full(3, 0.02 * abs(true[0])), np.full(9, 0.01)])
            lo, hi = inertial_bounds(true, s.link_bound_relative, floor)
            lo, hi = np.minimum(lo, prior), np.maximum(hi, prior)
            blocks.append(ParameterBlock(name, _THETA_NAMES, tuple(prior), tuple(lo), tuple(hi),
                                         tuple(np.full(13, s.link_update if name != "ee" else s.object_update))))

        for k in range(6):
            inertial(f"link{k + 1}", links[k], true_links[k])
        for k in range(6):
            lo, hi = joint_bounds(true_joints[k], s.joint_bound_relative, s.bias_bound_n_m[k])
            lo, hi = np.minimum(lo, joints[k]), np.maximum(hi, joints[k])
            blocks.append(ParameterBlock(f"joint{k + 1}", _JOINT_NAMES, tuple(joints[k]), tuple(lo), tuple(hi),
                                         tuple(np.array(s.joint_update) * s.joint_gain[k])))
        inertial("ee", obj, true_obj)
        blocks.append(ParameterBlock("env", ("phi_m_x", "phi_m_y", "phi_m_yaw"), (0.0, 0.0, 0.0),
                                     (-5.0, -5.0, -0.5), (5.0, 5.0, 0.5), (s.object_update,) * 3))
        return blocks

    # ------------------------------------------------------------------ protocol
    def reset(self, meas) -> None:
        self.adapter.reset()
        self.hybrid.reset()
        self._k = 0
        self._qd_r_prev = None
        self._x_star_prev = None
        self._ref = None
        r_wo, _ = self.kin.pose_o(np.asarray(meas.q_rad, dtype=float))
        r_po = self._r_wp.T @ r_wo
        self._yaw0 = math.atan2(r_po[1, 0], r_po[0, 0])

    @property
    def record(self) -> dict[str, float]:
        return self._record

    def step(self, t_s: float, meas) -> tuple[float, ...]:
        q = np.asarray(meas.q_rad, dtype=float)
        qd = np.asarray(meas.qd_rad_s, dtype=float)
        if self.rates.is_slow(self._k):
            self._slow(t_s, q, qd, np.asarray(meas.wrench_c, dtype=float))
        self._k += 1
        tau = self._fast(qd)
        if self._spring is not None:
            tau[1] -= self._spring(float(q[1]))
        amps = np.clip(tau / self._torque_per_amp, -self._i_max, self._i_max)
        self._record["tau_max_n_m"] = float(np.abs(tau).max())
        return tuple(float(a) for a in amps)

    # ------------------------------------------------------------------ 100 Hz
    def _slow(self, t, q, qd, wrench_c):
        s = self.settings
        kin, hy, ad = self.kin, self.hybrid, self.adapter
        dt = self.dt_slow
        u = kin.transforms(q)
        r_wo, p_wo = kin.pose_o(q)
        u6o = kin.u_b6_o
        jac = oc.tip_jacobian(u, u6o)
        x = jac @ qd
        r_op = r_wo.T @ self._r_wp
        t_m, y_f = ct.plane_contact(u_matrix(r_op, np.zeros(3)))
        y_fp = y_f.T  # Y_f# = Y_fᵀ (Sec. 4); Y_f is orthonormal here
        chi = t_m.T @ x  # Ω = T (Sec. 4)
        f_o = self._u_o_c @ wrench_c
        # motion reference and errors in the believed plate frame
        xd, yd, yawd, vxd, vyd, wzd = self.task.motion_ref(t)
        pos_d, vel_d = self._prefilter(np.array([xd, yd, yawd]), np.array([vxd, vyd, wzd]))
        p_p = self._r_wp.T @ (p_wo - self._o_wp)
        r_po = r_op.T
        yaw = math.atan2(r_po[1, 0], r_po[0, 0]) - self._yaw0
        e_yaw = math.remainder(pos_d[2] - yaw, 2.0 * math.pi)
        err = np.array([pos_d[0] - p_p[0], pos_d[1] - p_p[1], e_yaw])
        chi_r = vel_d + self._lambda * err
        self._qd_d = np.linalg.solve(jac, t_m @ vel_d)  # the desired motion's joint rates (coulomb_desired_velocity_rad_s)
        chi_star, _ = hy.motion(t_m, y_fp, f_o, chi_r)
        x_star = t_m @ chi_star
        dx_star = np.zeros(6) if self._x_star_prev is None else (x_star - self._x_star_prev) / dt
        self._x_star_prev = x_star
        g_o = r_wo.T @ kin.gravity_base()
        y_o = rb.regressor(dx_star, x, x_star, g_o)
        th_o, th_m = ad.block("ee"), ad.block("env")
        fz_ref, mx_ref, my_ref = self.task.force_ref(t)
        phi_d = np.array([-fz_ref, mx_ref, my_ref])  # φ_f: the object's wrench on the plate, plate axes
        f_model = y_o @ th_o + t_m @ th_m
        x_r = hy.close(t_m, y_fp, chi_star, f_model + y_f @ phi_d)
        f_star_r = f_model + y_f @ (s.contact_feedforward * phi_d)  # eq. 9
        qd_r = np.linalg.solve(jac, x_r)
        qdd_r = np.zeros(6) if self._qd_r_prev is None else (qd_r - self._qd_r_prev) / dt
        self._qd_r_prev = qd_r
        z6 = np.zeros(6)
        v, _ = oc.forward_velocities(u, qd, np.zeros(6), qd, z6, z6)
        v_r, dv_r = oc.forward_velocities(u, qd_r, qdd_r, qd, z6, z6)
        g = oc.link_gravity(u, kin.gravity_base())
        ys = [rb.regressor(dv_r[k], v[k], v_r[k], g[k]) for k in range(6)]
        nets_ff = np.array([ys[k] @ ad.block(f"link{k + 1}") for k in range(6)])
        f_ff = oc.backward_forces(u, nets_ff, u6o @ f_star_r)
        # held for the 400 Hz part
        self._u, self._jac, self._u6o = u, jac, u6o
        self._v_r, self._qd_r, self._qdd_r, self._x_r = v_r, qd_r, qdd_r, x_r
        self._tau_ff = f_ff[:, 5].copy()
        self._thetas_j = np.array([ad.block(f"joint{k + 1}") for k in range(6)])
        # virtual power bookkeeping (graph passes) and the split's check, before adapting
        self._bookkeeping(u, q, qd, qd_r, v, v_r, nets_ff, f_star_r, x, x_r, f_o, th_o)
        # adaptation (eq. 13-14, 21 and eq. 13 for the links)
        for k in range(6):
            ad.set_drive(f"link{k + 1}", rb.adaptation_drive(ys[k], v_r[k], v[k]))
            yj = np.array([qdd_r[k], self._coulomb(qd, qd_r)[k], qd[k], 1.0])
            ad.set_drive(f"joint{k + 1}", yj * (qd_r[k] - qd[k]))
        ad.set_drive("ee", ct.object_adaptation_drive(y_o, t_m, chi_star, chi))
        ad.set_drive("env", chi_star - chi)  # Y_m = T: (T)ᵀ T (χ*_r − χ)
        ad.update()
        # what the controller sees: the contact wrench (sensor minus the object's model), plate axes
        model_c = y_fp @ (rb.regressor(z6, x, x, g_o) @ th_o)
        phi = y_fp @ f_o - model_c
        v_c, v_c_r = y_fp @ x, y_fp @ x_r
        self._record.update(
            f_z_ref=fz_ref, m_x_ref=mx_ref, m_y_ref=my_ref, f_z=float(-phi[0]), m_x=float(phi[1]), m_y=float(phi[2]),
            f_z_filt=float(model_c[0] - hy.eta_f[0]), x=float(p_p[0]), y=float(p_p[1]), z=float(p_p[2]),
            x_ref=xd, y_ref=yd, yaw=yaw, yaw_ref=yawd, tilt_x=math.atan2(r_po[2, 1], r_po[2, 2]),
            tilt_y=-math.asin(max(-1.0, min(1.0, r_po[2, 0]))), v_z=float(v_c[0]), v_z_r=float(v_c_r[0]),
            w_x=float(v_c[1]), w_x_r=float(v_c_r[1]), w_y=float(v_c[2]), w_y_r=float(v_c_r[2]),
            params_outside_bounds=float(ad.outside_bounds()), params_at_bounds=float(ad.at_bounds()))

    def _bookkeeping(self, u, q, qd, qd_r, v, v_r, nets_ff, f_star_r, x, x_r, f_o, th_o):
        """The graph's required and actual passes: VPF at every cut, each subsystem's power balance, and the
        400 Hz split's torques against the graph's one pass (record keys ``vpf_*``, ``split_error_n_m``)."""
        kin, g = self.kin, self.graph
        nets_fb = (self._k_links @ (v_r - v).T).T
        net_o_r = f_star_r + self._k_o @ (x_r - x)
        # required pass: the contact cut carries Y_f φ_fr (already inside f_star_r, so zero here)
        req = KukaSample(u, kin.u_b6_c, kin.u_c_o, nets_ff + nets_fb, net_o_r, qd_r)
        f_r = g.backward(req, {"contact": np.zeros(6)})
        tau_graph = np.array([f_r.extras[f"link{k}"]["joint"] for k in range(1, 7)])
        tau_split = mr.split_torques(u, self._tau_ff, nets_fb, self._u6o @ (self._k_o @ (x_r - x)))
        self._record["split_error_n_m"] = float(np.abs(tau_graph - tau_split).max())
        # actual pass: the object's model at the measured state (accelerations unknown: zero) and
        # the environment's share of the measured wrist wrench, so that ^C F is the measurement
        r_wo, _ = kin.pose_o(q)
        g_o = r_wo.T @ kin.gravity_base()
        net_o = rb.regressor(np.zeros(6), x, x, g_o) @ th_o
        gl = oc.link_gravity(u, kin.gravity_base())
        nets_a = np.array([rb.regressor(np.zeros(6), v[k], v[k], gl[k]) @ self.adapter.block(f"link{k + 1}")
                           for k in range(6)])
        act = KukaSample(u, kin.u_b6_c, kin.u_c_o, nets_a, net_o, qd)
        f_a = g.backward(act, {"contact": f_o - net_o})
        vr = g.forward(req)
        va = g.forward(act)
        bal = g.power_balance(vr, va, f_r, f_a)
        vp = g.vpfs(vr, va, f_r, f_a)
        terms = max(1e-300, max(abs(p) for p in vp.values()))
        # vpf_sum: Σ of the subsystems' net virtual powers = p(base cut j1) − p(contact) (internal cuts cancel)
        self._record.update(vpf_c=float(vp["C"]), vpf_sum=float(vp["j1"] - vp["contact"]),
                            vpf_residual=float(max(abs(b) for b in bal.values())), vpf_scale=float(terms),
                            vpf_identity=float(sum(bal.values())))

    def _prefilter(self, pos, vel):
        """The reference prefilter of :attr:`VDCSettings.reference_filter_s` (semi-implicit Euler, ω dt ≤ 0.05)."""
        tau = self.settings.reference_filter_s
        if tau <= 0.0:
            return pos, vel
        if self._ref is None:
            self._ref = (pos.copy(), vel.copy())
            return self._ref
        p, v = self._ref
        w, h = 1.0 / tau, self.dt_slow
        # critically damped second order driven by (pos, vel): semi-implicit Euler in n sub-steps
        n = max(1, int(math.ceil(h * w / 0.05)))
        dt = h / n
        for _ in range(n):
            v = v + dt * (w * w * (pos - p) + 2.0 * w * (vel - v))
            p = p + dt * v
        self._ref = (p, v)
        return p, v

    def _coulomb(self, qd, qd_r):
        """``sign(q̇)`` of eq. 19, as :attr:`VDCSettings.coulomb_on_required` chooses (the docstring there)."""
        s = self.settings
        sign = _sign(qd_r if s.coulomb_on_required else qd, self._v_s)
        if s.coulomb_desired_velocity_rad_s > 0.0:
            s_d = np.tanh(self._qd_d / s.coulomb_desired_velocity_rad_s)
            sign = s_d + (1.0 - np.abs(s_d)) * sign
        return sign

    # ------------------------------------------------------------------ 400 Hz
    def _fast(self, qd):
        s = self.settings
        u = self._u
        z6 = np.zeros(6)
        v, _ = oc.forward_velocities(u, qd, np.zeros(6), qd, z6, z6)
        x = self._jac @ qd
        nets_fb = (self._k_links @ (self._v_r - v).T).T
        tip_fb = self._u6o @ (self._k_o @ (self._x_r - x))
        tau = mr.split_torques(u, self._tau_ff, nets_fb, tip_fb)
        th = self._thetas_j
        sg = self._coulomb(qd, self._qd_r)
        tau += th[:, 0] * self._qdd_r + th[:, 1] * sg + th[:, 2] * qd + th[:, 3] + self._k_j * (self._qd_r - qd)
        return tau
