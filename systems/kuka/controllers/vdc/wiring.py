"""The KUKA 361's VDC (seed 002) as a :class:`vdc.assembly.GraphVDC` wiring, two rates (400/100 Hz).

:class:`vdc.assembly.GraphVDC` runs :class:`KukaWiring` at the 400 Hz control period; every fourth
sample (:class:`vdc.multirate.Multirate`) is also a dynamics sample (seed 002 Sec. 4: "dynamics
compensation, parameter adjustment, kinematics, and filtered force feedback" at 100 Hz).

Per dynamics sample:

1. **measure**: ``U_k(q)``, the pose of {O}, ``J`` (``^O X = J q̇``, text after eq. 16), the believed
   plate's ``T, Y_f`` (Sec. 4; ``Y_f# = Y_fᵀ``, Ω = T, eq. 6), ``χ = Tᵀ ^O X``, ``^O F`` from the sensor;
2. **require**: ``χ_r = χ_d + Λ E`` (Sec. 4, prefiltered reference), eq. 24-27
   (:class:`vdc.subsystems.hybrid_object.HybridObject`) → ``χ*_r``, ``^O X*_r = T χ*_r`` (eq. 11), the
   object's ``Y_O θ̂_O + Y_m θ̂_m + Y_f φ_fr`` (eq. 9-10, ``Y_m = T``) which drives χ_fr, ``^O X_r`` (eq. 26),
   ``q̇_r = J⁻¹ ^O X_r``, ``q̈_r`` (backward difference), the link velocities of both passes (eq. 15);
3. **bodies** (:class:`ChainLinkLaw` ×6, :class:`ObjectLaw`): ``F*_r = Y θ̂ + K (V_r − V)`` (eq. 8-10);
4. **backward pass** (the library, :func:`.graph.build_graph`), eq. 17;
5. **actuate**: the feed-forward moments ``zᵀ F`` of ``Y θ̂`` held for the 400 Hz samples, then the
   joint law eq. 18 (friction eq. 16, 19, d̂);
6. **adapt**: the 102 + 16 estimates in one :class:`vdc.vector_adaptation.BlockAdapter` step (eq. 13-14,
   21; Remark 4.2);
7. **VPF**: the library's actual pass and :meth:`vdc.graph.Graph.vpfs` / ``power_balance``.

Per 400 Hz sample only the fresh ``q̇`` enters: ``K (V_r − V)`` with the held transforms, added to the
held feed-forward by :func:`vdc.multirate.split_torques` (the pass is linear), and eq. 18.  The reading of
the paper's equations and the deviations are listed in :mod:`systems.kuka.controllers.vdc`.

No MuJoCo import.
"""

from __future__ import annotations

import math

import numpy as np

from systems.kuka.controllers.vdc.graph import KukaSample, build_graph
from systems.kuka.controllers.vdc.kinematics import KukaKinematics
from vdc import multirate as mr
from vdc.assembly import GraphVDC
from vdc.spatial import u_matrix
from vdc.subsystems import contact as ct
from vdc.subsystems import open_chain as oc
from vdc.subsystems import rigid_body as rb
from vdc.subsystems.hybrid_object import HybridGains, HybridObject
from vdc.vector_adaptation import BlockAdapter, ParameterBlock, inertial_bounds, joint_bounds

__all__ = ["ChainLinkLaw", "KukaWiring", "ObjectLaw", "build_graph_vdc", "inverse_dynamics"]

_THETA_NAMES = ("m", "m_rx", "m_ry", "m_rz", "m_rx2", "m_ry2", "m_rz2", "m_rxry-Ixy", "m_rxrz-Ixz",
                "m_ryrz-Iyz", "Ixx", "Iyy", "Izz")
_JOINT_NAMES = ("I_star", "k_c", "k_v", "d")
_Z6 = np.zeros(6)


def inverse_dynamics(kin: KukaKinematics, joint_thetas, q, qd, qdd, f_env_o=None, link_thetas=None,
                     object_theta=None):
    """Joint torques of the arm with its end-effector by the VDC graph, exact model (adaptation off).

    With ``q̇_r = q̇``, ``q̈_r = q̈`` every required net force is the body's rigid dynamics ``Y θ``
    (eq. 10), and the backward pass (eq. 17) plus the joint law eq. 15-16 is the inverse dynamics.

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
    v, dv = oc.forward_velocities(u, qd, qdd, qd, _Z6, _Z6)
    g = oc.link_gravity(u, kin.gravity_base())
    nets = np.array([rb.model_force(dv[k], v[k], v[k], g[k], lt[k]) for k in range(6)])
    u6o = kin.u_b6_o
    v_o, dv_o = u6o.T @ v[5], u6o.T @ dv[5]
    net_o = rb.model_force(dv_o, v_o, v_o, u6o[:3, :3].T @ g[5], ot)
    f = build_graph().backward(KukaSample(u, kin.u_b6_c, kin.u_c_o, nets, net_o, qd),
                               {"contact": _Z6 if f_env_o is None else np.asarray(f_env_o, dtype=float)})
    moments = np.array([f.extras[f"link{k}"]["joint"] for k in range(1, 7)])
    jt = np.asarray(joint_thetas, dtype=float)
    return moments + np.array([oc.joint_regressor(qdd[k], qd[k]) @ jt[k] for k in range(6)])


class _State:
    """A dynamics sample's numbers (the :class:`vdc.assembly.Wiring` state: ``v``, ``v_r`` frame/cut →
    velocity from the graph's forward pass, ``contact_r``, ``contact_a``), held for the 400 Hz samples after
    it, which overwrite only the measured ``q``, ``q̇``, ``^O X`` and link velocities."""


class ChainLinkLaw:
    """Link k of the open chain: ``^{B_k}F*_r = Y_k θ̂_k + K_k (V_rk − V_k)`` (seed 002 eq. 8-10 for a link).

    The :class:`vdc.assembly.BodyLaw` of the multirate chain: ``Y_k`` (:func:`vdc.subsystems.rigid_body.regressor`)
    takes ``d/dt V_rk`` from the forward pass of ``q̈_r`` (eq. 15), not a difference of ``V_rk`` as
    :class:`vdc.subsystems.rigid_body.SpatialBodyLaw` does, and ``Y_k θ̂_k`` is held between dynamics
    samples while ``K_k (V_rk − V_k)`` takes every fresh ``V_k``.  θ̂_k is block ``name`` of the wiring's
    :class:`vdc.vector_adaptation.BlockAdapter`; the drive ``Y_kᵀ (V_rk − V_k)`` (eq. 13).
    """

    def __init__(self, index: int, adapter: BlockAdapter, gain) -> None:
        self.index, self.name, self.frame = index, f"link{index + 1}", f"B{index + 1}"
        self.adapter, self.gain = adapter, gain
        self.feedforward = _Z6

    def reset(self) -> None:
        self.feedforward = _Z6

    def sample(self, state, *, actual: bool):
        k, th = self.index, self.adapter.block(self.name)
        v, v_r = state.v_links[k], state.v_r_links[k]
        drive = net_a = None
        if state.slow:
            y = rb.regressor(state.dv_r_links[k], v, v_r, state.g_links[k])
            self.feedforward = y @ th
            drive = rb.adaptation_drive(y, v_r, v)
            if actual:  # the model on the measured motion, accelerations unknown (zero)
                net_a = rb.regressor(_Z6, v, v, state.g_links[k]) @ th
        return self.feedforward + self.gain @ (v_r - v), drive, net_a

    def update(self, drive) -> None:
        if drive is not None:
            self.adapter.set_drive(self.name, drive)


class ObjectLaw:
    """The end-effector in {O}: ``^O F*_r = Y_O θ̂_O + Y_m θ̂_m + Y_f φ_fr + K_O (X_r − X)`` (eq. 8-10).

    The model part is formed in :meth:`KukaWiring.require` (χ_fr is driven by it before ``X_r`` exists,
    text after Remark 3.2); the drives ``Y_Oᵀ T (χ*_r − χ)`` and ``Tᵀ T (χ*_r − χ)`` (eq. 13-14,
    ``Y_m = T``).
    """

    name, frame = "ee", "O"

    def __init__(self, adapter: BlockAdapter, gain) -> None:
        self.adapter, self.gain = adapter, gain

    def reset(self) -> None:
        pass

    def sample(self, state, *, actual: bool):
        drive = None
        if state.slow:
            drive = (ct.object_adaptation_drive(state.y_o, state.t_m, state.chi_star, state.chi),
                     state.chi_star - state.chi)
        return state.f_star_r + self.gain @ (state.x_r - state.x), drive, state.net_o_a if actual else None

    def update(self, drive) -> None:
        if drive is not None:
            self.adapter.set_drive("ee", drive[0])
            self.adapter.set_drive("env", drive[1])


class KukaWiring:
    """Seed 002's controller for the KUKA 361 as hooks of :class:`vdc.assembly.GraphVDC` (module docstring).

    Parameters
    ----------
    params : systems.kuka.params.KukaParams
    task : systems.kuka.task.KukaTask
    settings : systems.kuka.controllers.vdc.settings.VDCSettings
    exact_model : bool
        True: the priors θ̂(0) are the plant's parameters; False: masses, first and second moments ×1.2,
        friction ×0.8, offsets zero (a model error inside the bounds).
    adapt : bool
        False: the estimates stay at their priors.
    spring_torque : callable or None
        ``q2 → N m``, the axis-2 spring's known torque on joint 2.
    """

    def __init__(self, params, task, settings, *, exact_model=True, adapt=True, spring_torque=None) -> None:
        self.params, self.task, self.settings = params, task, settings
        s = settings
        self.rates = mr.Multirate(float(params.control_period_s), float(params.dynamics_period_s))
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
        self.bodies = tuple(ChainLinkLaw(k, self.adapter, self._k_links) for k in range(6)) + (
            ObjectLaw(self.adapter, self._k_o),)
        self.compute_vpf = True
        self._rec: dict[str, float] = {}
        self._held = None
        self._k = 0

    # ------------------------------------------------------------------ parameters (Remark 4.2)
    def _priors(self, exact):
        links, obj = self.kin.link_thetas.copy(), self.kin.object_theta.copy()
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

    def adapters(self) -> dict:
        """The one :class:`~vdc.vector_adaptation.BlockAdapter` of all 118 estimates (the bodies share it)."""
        return {"all": self.adapter}

    # ------------------------------------------------------------------ hooks
    def reset(self, meas) -> None:
        self.adapter.reset()
        self.hybrid.reset()
        self._k = 0
        self._qd_r_prev = self._x_star_prev = self._ref = self._held = None
        r_wo, _ = self.kin.pose_o(np.asarray(meas.q_rad, dtype=float))
        r_po = self._r_wp.T @ r_wo
        self._yaw0 = math.atan2(r_po[1, 0], r_po[0, 0])

    def measure(self, t_s, meas):
        """Step 1; between dynamics samples the held state with the fresh ``q̇`` (and its ``V_k``, ``^O X``)."""
        qd = np.asarray(meas.qd_rad_s, dtype=float)
        slow = self.rates.is_slow(self._k)
        self._k += 1
        self.compute_vpf = slow
        st = _State() if slow else self._held
        st.slow, st.q, st.qd = slow, np.asarray(meas.q_rad, dtype=float), qd
        if slow:
            kin = self.kin
            st.u = u = kin.transforms(st.q)
            st.r_wo, st.p_wo = kin.pose_o(st.q)
            st.jac = oc.tip_jacobian(u, kin.u_b6_o)
            st.r_op = st.r_wo.T @ self._r_wp
            st.t_m, y_f = ct.plane_contact(u_matrix(st.r_op, np.zeros(3)))
            st.y_f, st.y_fp = y_f, y_f.T  # Y_f# = Y_fᵀ (Sec. 4); Y_f is orthonormal here
            st.f_o = self._u_o_c @ np.asarray(meas.wrench_c, dtype=float)
        st.x = st.jac @ qd
        st.v_links, _ = oc.forward_velocities(st.u, qd, np.zeros(6), qd, _Z6, _Z6)
        return st

    def require(self, t_s, st) -> None:
        """Step 2 (dynamics samples only; the 400 Hz samples keep the held required motion)."""
        if not st.slow:
            return
        s, kin, hy, dt = self.settings, self.kin, self.hybrid, self.dt_slow
        st.chi = st.t_m.T @ st.x  # Ω = T (Sec. 4)
        xd, yd, yawd, vxd, vyd, wzd = self.task.motion_ref(t_s)
        st.ref = (xd, yd, yawd)
        pos_d, vel_d = self._prefilter(np.array([xd, yd, yawd]), np.array([vxd, vyd, wzd]))
        st.p_p = self._r_wp.T @ (st.p_wo - self._o_wp)
        r_po = st.r_op.T
        st.yaw = math.atan2(r_po[1, 0], r_po[0, 0]) - self._yaw0
        err = np.array([pos_d[0] - st.p_p[0], pos_d[1] - st.p_p[1], math.remainder(pos_d[2] - st.yaw, 2.0 * math.pi)])
        chi_r = vel_d + self._lambda * err
        self._qd_d = np.linalg.solve(st.jac, st.t_m @ vel_d)  # coulomb_desired_velocity_rad_s
        st.chi_star, _ = hy.motion(st.t_m, st.y_fp, st.f_o, chi_r)
        x_star = st.t_m @ st.chi_star
        dx_star = np.zeros(6) if self._x_star_prev is None else (x_star - self._x_star_prev) / dt
        self._x_star_prev = x_star
        st.g_o = st.r_wo.T @ kin.gravity_base()
        st.y_o = rb.regressor(dx_star, st.x, x_star, st.g_o)
        st.th_o, th_m = self.adapter.block("ee"), self.adapter.block("env")
        st.refs = self.task.force_ref(t_s)
        fz_ref, mx_ref, my_ref = st.refs
        phi_d = np.array([-fz_ref, mx_ref, my_ref])  # φ_f: the object's wrench on the plate, plate axes
        f_model = st.y_o @ st.th_o + st.t_m @ th_m
        st.x_r = hy.close(st.t_m, st.y_fp, st.chi_star, f_model + st.y_f @ phi_d)
        st.f_star_r = f_model + st.y_f @ (s.contact_feedforward * phi_d)  # eq. 9
        st.qd_r = np.linalg.solve(st.jac, st.x_r)
        st.qdd_r = np.zeros(6) if self._qd_r_prev is None else (st.qd_r - self._qd_r_prev) / dt
        self._qd_r_prev = st.qd_r
        st.v_r_links, st.dv_r_links = oc.forward_velocities(st.u, st.qd_r, st.qdd_r, st.qd, _Z6, _Z6)
        st.g_links = oc.link_gravity(st.u, kin.gravity_base())
        # the actual pass: the object's model at the measured state, and the environment's share of the
        # measured wrist wrench, so that ^C F is the measurement
        st.net_o_a = rb.regressor(_Z6, st.x, st.x, st.g_o) @ st.th_o
        st.contact_r, st.contact_a = {"contact": _Z6}, {"contact": st.f_o - st.net_o_a}
        st.v_r = self.graph.forward(self.sample(st, None, st.qd_r))
        st.v = self.graph.forward(self.sample(st, None, st.qd))
        self._held = st

    def sample(self, st, net, rates=None):
        """The graph's :class:`.graph.KukaSample` (the backward pass reads no joint rate)."""
        links = [_Z6] * 6 if net is None else [net[f"link{k}"] for k in range(1, 7)]
        return KukaSample(st.u, self.kin.u_b6_c, self.kin.u_c_o, links, _Z6 if net is None else net["ee"],
                          st.qd if rates is None else rates)

    def actuate(self, st, forces):
        """Step 5: eq. 18 with the held feed-forward moments and the fresh feedback (motor currents, A)."""
        kin = self.kin
        u6o = kin.u_b6_o
        if st.slow:
            nets_ff = np.array([b.feedforward for b in self.bodies[:6]])
            st.tau_ff = oc.backward_forces(st.u, nets_ff, u6o @ st.f_star_r)[:, 5].copy()
            st.thetas_j = np.array([self.adapter.block(f"joint{k + 1}") for k in range(6)])
        st.nets_fb = (self._k_links @ (st.v_r_links - st.v_links).T).T
        tau = mr.split_torques(st.u, st.tau_ff, st.nets_fb, u6o @ (self._k_o @ (st.x_r - st.x)))
        th = st.thetas_j
        sg = self._coulomb(st.qd, st.qd_r)
        tau += th[:, 0] * st.qdd_r + th[:, 1] * sg + th[:, 2] * st.qd + th[:, 3] + self._k_j * (st.qd_r - st.qd)
        if self._spring is not None:
            tau[1] -= self._spring(float(st.q[1]))
        st.tau_max = float(np.abs(tau).max())
        amps = np.clip(tau / self._torque_per_amp, -self._i_max, self._i_max)
        return tuple(float(a) for a in amps)

    def adapt(self, st) -> None:
        """Step 6: the joints' drives ``Y_kᴶ (q̇_kr − q̇_k)`` (eq. 21), then one step of all 118 estimates."""
        if not st.slow:
            return
        sg = self._coulomb(st.qd, st.qd_r)
        for k in range(6):
            self.adapter.set_drive(f"joint{k + 1}", np.array([st.qdd_r[k], sg[k], st.qd[k], 1.0])
                                   * (st.qd_r[k] - st.qd[k]))
        self.adapter.update()

    def record(self, st, forces):
        rec = self._rec
        if st.slow:
            hy, ad = self.hybrid, self.adapter
            fz_ref, mx_ref, my_ref = st.refs
            # what the controller sees: the contact wrench (sensor minus the object's model), plate axes
            model_c = st.y_fp @ st.net_o_a
            phi = st.y_fp @ st.f_o - model_c
            v_c, v_c_r = st.y_fp @ st.x, st.y_fp @ st.x_r
            r_po = st.r_op.T
            rec.update(
                f_z_ref=fz_ref, m_x_ref=mx_ref, m_y_ref=my_ref, f_z=float(-phi[0]), m_x=float(phi[1]),
                m_y=float(phi[2]), f_z_filt=float(model_c[0] - hy.eta_f[0]), x=float(st.p_p[0]),
                y=float(st.p_p[1]), z=float(st.p_p[2]), x_ref=st.ref[0], y_ref=st.ref[1], yaw=st.yaw,
                yaw_ref=st.ref[2], tilt_x=math.atan2(r_po[2, 1], r_po[2, 2]),
                tilt_y=-math.asin(max(-1.0, min(1.0, r_po[2, 0]))), v_z=float(v_c[0]), v_z_r=float(v_c_r[0]),
                w_x=float(v_c[1]), w_x_r=float(v_c_r[1]), w_y=float(v_c[2]), w_y_r=float(v_c_r[2]),
                params_outside_bounds=float(ad.outside_bounds()), params_at_bounds=float(ad.at_bounds()))
        rec["tau_max_n_m"] = st.tau_max
        return rec

    def vpfs(self, st, required, actual):
        """VPF at the cut C and the graph's identity (seed 001 Theorem 1), the 400 Hz split's error."""
        g = self.graph
        bal = g.power_balance(st.v_r, st.v, required, actual)
        vp = g.vpfs(st.v_r, st.v, required, actual)
        tau_graph = np.array([required.extras[f"link{k}"]["joint"] for k in range(1, 7)])
        tau_split = mr.split_torques(st.u, st.tau_ff, st.nets_fb, self.kin.u_b6_o @ (self._k_o @ (st.x_r - st.x)))
        return dict(split_error_n_m=float(np.abs(tau_graph - tau_split).max()), vpf_c=float(vp["C"]),
                    vpf_sum=float(vp["j1"] - vp["contact"]), vpf_residual=float(max(abs(b) for b in bal.values())),
                    vpf_scale=float(max(1e-300, max(abs(p) for p in vp.values()))),
                    vpf_identity=float(sum(bal.values())))

    # ------------------------------------------------------------------ helpers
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
        v_s = self._v_s
        x = qd_r if s.coulomb_on_required else qd
        sign = np.where(v_s > 0.0, np.tanh(x / np.where(v_s > 0.0, v_s, 1.0)), np.sign(x))
        if s.coulomb_desired_velocity_rad_s > 0.0:
            s_d = np.tanh(self._qd_d / s.coulomb_desired_velocity_rad_s)
            sign = s_d + (1.0 - np.abs(s_d)) * sign
        return sign


def build_graph_vdc(params, task, settings, *, exact_model=True, adapt=True, spring_torque=None) -> GraphVDC:
    """:class:`vdc.assembly.GraphVDC` running :class:`KukaWiring` at the 400 Hz control period."""
    wiring = KukaWiring(params, task, settings, exact_model=exact_model, adapt=adapt, spring_torque=spring_torque)
    ctrl = GraphVDC(wiring, sample_time_s=float(params.control_period_s))
    ctrl.settings = settings  # what systems.kuka.metrics reads off the controller (A_f: the incline's force deficit)
    return ctrl
