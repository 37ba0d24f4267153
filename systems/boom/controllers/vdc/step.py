"""One control sample of the boom VDC as plain functions over float vectors (thesis Ch. 5-6).

The steps of the boom's graph (:data:`systems.boom.controllers.vdc.wiring.WIRING`, run by
:mod:`vdc.kernel`) are :meth:`systems.boom.controllers.vdc.controller.VDCController.step`:
sections 1-7 of :mod:`systems.boom.controllers.vdc.controller`, calling the
per-sample functions of the subsystems (:func:`~systems.boom.controllers.vdc.flexible_link.flex_step`,
:func:`~vdc.subsystems.closed_chain.chain_required`,
:func:`~vdc.subsystems.valve_cylinder.actuator_step`,
:func:`~systems.boom.controllers.vdc.observer.runtime.observer_update`,
:func:`~systems.boom.controllers.vdc.adaptive.adaptation_sample`, ...).  It is
plain Python (the controller's interpreted path) and compiles with numba as it
is (:mod:`vdc.jit`, the compiled path).

The vectors (built by the controller at reset):

``P`` (constants, and the adapted parameters), the parts at ``off[O_*]``:
    the controller's own (``C_*``: θ clamp (rad), λ_x (1/s), k_ix (1/s),
    the integral limit (m/s), h (s), u_max (V), the switches, 1/(35 h)),
    the followed trajectory, the requested one
    (:func:`vdc.trajectory.pack_trajectory`), the reference generator and
    its trajectory, the flexible link, the closed chain, the actuator, the
    observer, the load estimate, the adaptation.
``S`` (state): the controller's (the eq. 6.2 filters of θ and θ̇, ∫(x_d - x)
    (m s), the last u (V)), then the reference generator's, the link's,
    the actuator's, the observer's, the load estimate's, the adaptation's.
``W`` (work): the values handed from :func:`step_head` to
    the kernel's tail (``W_*``) and the observer's output.
``rec``: the record, :data:`RECORD_KEYS` order (then the adaptation's).
``y`` (the sample's inputs, ``Y_*``): t (s), θ (rad), p_a, p_b, p_s (Pa)
    (written by the head from its arguments); an observer estimate and a
    trajectory sample computed outside (where the observer or the
    trajectory has no packed form); the IMUs' gyro rates (rad/s) and
    accelerometer readings (m/s², flattened), written by the head from
    its arguments ``g0..g2``, ``a0..a5`` where there are three IMUs
    (``C_IMU_ARGS``), else by the caller.

A sample is the boom's graph (:data:`systems.boom.controllers.vdc.wiring.WIRING`) run by
:mod:`vdc.kernel`: :func:`boom_measure` (:func:`step_head`: signal
conditioning, kinematics, trajectory, required piston rates, the observer's
update), :func:`boom_require`, the backward pass link → chain
(:func:`link_required`, :func:`chain_required_step`), :func:`boom_actuate`,
:func:`boom_adapt`, the actual pass (:func:`link_actual`,
:func:`chain_actual_step`), :func:`boom_vpf` and :func:`boom_record`.  The
head returns True where the load estimate has a full block to close (every
100 samples, Python:
:meth:`systems.boom.controllers.vdc.observer.load.LoadAwareObserver.after_block`);
the controller then runs the kernel's tail itself.
"""

from __future__ import annotations

from typing import Any, NamedTuple

from vdc.filters import derivative_update
from vdc.planar import transform_force
from vdc.subsystems.closed_chain import (ChainVPF, chain_actual, chain_frame_angles, chain_params, chain_required,
                                        chain_state, chain_transforms, chain_vpfs)
from vdc.subsystems.valve_cylinder import actuator_step
from vdc.trajectory import trajectory_evaluate
from systems.boom.controllers.vdc.adaptive import A_HDR, A_N, adaptation_sample
from systems.boom.controllers.vdc.flexible_link import flex_desired_tip, flex_step
from systems.boom.controllers.vdc.observer.load import E_MASS, E_OBSERVABLE, L_EST, load_accumulate, load_correction
from systems.boom.controllers.vdc.observer.runtime import P_NIMU, observer_update
from systems.boom.controllers.vdc.reference import reference_step, sine_adapt

__all__ = ["RECORD_KEYS", "BoomContext", "boom_actuate", "boom_adapt", "boom_contact", "boom_measure", "boom_no_vpf",
           "boom_record", "boom_require", "boom_vpf", "boom_vpf_on", "chain_actual_step", "chain_required_step",
           "link_actual", "link_required", "step_head"]

RECORD_KEYS: tuple[str, ...] = (
    # boom angle and piston
    "theta", "theta_ref", "theta_gov", "theta_cmd", "theta_dot_ref", "theta_ddot_ref", "theta_dot_est", "theta_ddot_est",
    "x", "xdot", "x_ref", "xdot_des", "xdot_ref", "xdot_ref_filt", "xdot_filt", "theta_dot_req",
    # forces and valve
    "f_cr", "f_pr", "f_ref", "f_pr_dot", "f_p", "f_f", "f_c_meas", "u_fd", "u_raw", "u", "saturated",
    "p_a_filt", "p_b_filt", "p_s_filt", "friction_z", "friction_xdot_tilde",
    # flexible link
    "tip_ref", "tip_target", "tip_est", "tip_slope_ref", "tip_slope_est", "tip_rate_ref", "tip_rate_est",
    "tip_slope_rate_ref", "tip_slope_rate_est", "tip_rate_req", "tip_slope_rate_req",
    "tip_accel_req", "tip_slope_accel_req", "y_t", "phi_t",
    "f_tr", "m_tr", "f_tff", "m_tff", "f_br", "m_br", "f_b", "m_b", "f_b_est", "m_b_est",
    "root_rate_req", "root_slope_rate_req",
    # closed chain
    "alpha1", "alpha2", "eta_x", "eta_y", "eta_z", "f_tcc_x", "f_tcc_y", "m_tcc",
    "f_c_model",
    # virtual power flows (eq. 3.16, 5.160-5.161, 5.182)
    "vpf_bcc", "vpf_b1", "vpf_b11", "vpf_t1", "vpf_b2", "vpf_b21", "vpf_b22", "vpf_t2", "vpf_tcc",
    "vpf_flex_b", "vpf_flex_t", "vpf_actuator",
)  # fmt: skip

# The controller's constants P[0:C_SLOTS].  C_TRAJ: the followed trajectory packed (0) or sampled outside
# (1); C_REQ: the requested θ is the governed one (0), packed (1) or sampled outside (2); C_OBSERVER: outside
# (0), BoomObserver (1), LoadAwareObserver (2) in the step.
(C_TH_LO, C_TH_HI, C_LAMBDA_X, C_K_IX, C_IX_LIMIT, C_DT, C_U_MAX, C_TIP_FROM_OBS, C_HAS_REF, C_TRAJ, C_REQ,
 C_VPF, C_OBSERVER, C_DINV, C_ADAPT, C_RECORD_M_OBS, C_IMU_ARGS) = range(17)
C_SLOTS = 17
# The controller's state S[0:CS_SLOTS]: the θ and θ̇ derivative filters, ∫(x_d - x), the last u.
CS_D_THETA, CS_D_THETA_DOT, CS_IX, CS_U_LAST = 0, 7, 14, 15
CS_SLOTS = 16
# Parts of P and S: off[k] is where part k starts, off[k + 1] where it ends.
(O_C, O_TRAJ, O_REQ, O_REF, O_REF_TP, O_FLEX, O_CHAIN, O_ACT, O_OBS, O_LOAD, O_ADAPT, O_P_END) = range(12)
(O_CS, O_REF_S, O_FLEX_S, O_ACT_S, O_OBS_S, O_LOAD_S, O_ADAPT_S, O_S_END) = range(12, 20)
P_PARTS = ("c", "traj", "req", "ref", "ref_tp", "flex", "chain", "act", "obs", "load", "adapt")
S_PARTS = ("cs", "ref", "flex", "act", "obs", "load", "adapt")
# The inputs y: t, θ, p_a, p_b, p_s; an outside observer's (y_t, φ_t, ẏ_t, φ̇_t, θ̂, θ̂̇), whether it gave
# θ̂ and θ̂̇; an outside trajectory's (θ_d, θ̇_d, θ̈_d) and requested θ; an outside observer's load estimate
# (has one, observable, its mass); then the gyro rates and the accelerometer readings.
Y_T, Y_THETA, Y_PA, Y_PB, Y_PS = range(5)
Y_EST = 5
Y_HAS_TH_OBS, Y_HAS_THD_OBS = 11, 12
Y_TRAJ = 13
Y_REQ = 16
Y_HAS_EST, Y_OBSERVABLE, Y_M_OBS = 17, 18, 19
Y_IMU = 20
# The work vector W: events for the controller (a load block to close, a re-tune of the reference), the
# head's values for the tail, then the observer's output.
W_BLOCK, W_RETUNE = 0, 1
(W_TH, W_THD, W_THDD, W_TH_D, W_THD_D, W_THDD_D, W_TH_GOV, W_TH_REQ, W_HAS_DYN) = range(2, 11)
W_DYN = 11  # 6: y, ẏ, ÿ, φ, φ̇, φ̈ of the reference generator's tip target
W_X_D, W_XDOT_D, W_XDOT_R, W_QD_R, W_QDD_R = range(17, 22)
W_EST = 22  # 6: y_t, φ_t, ẏ_t, φ̇_t, θ̂, θ̂̇
W_HAS_TH_OBS, W_HAS_THD_OBS = 28, 29
W_OBS = 30


def _clamp(th, lo, hi):
    """θ clamped into [lo, hi] (NaN to lo): keeps eq. 5.37-5.39 regular."""
    if th < lo:
        return lo
    if th > hi:
        return hi
    return th if th == th else lo


def _part(a, off, k):
    return a[off[k]:off[k + 1]]


def _imu(P, off, y):
    """The gyro rates and the flattened accelerometer readings in ``y``."""
    n = int(_part(P, off, O_OBS)[P_NIMU])
    return y[Y_IMU:Y_IMU + n], y[Y_IMU + n:Y_IMU + 3 * n]


def step_head(P, S, off, W, y, t_s, theta, p_a, p_b, p_s, g0, g1, g2, a0, a1, a2, a3, a4, a5):
    """Sections 1-3 and the observer's update (see the module docstring); True: a load block to close.

    ``t_s`` (s), ``theta`` (rad, the encoder), ``p_a``, ``p_b``, ``p_s`` (Pa): the sample; ``g0..g2``
    (rad/s), ``a0..a5`` (m/s², along and transverse per IMU): the three IMUs where ``C_IMU_ARGS``.
    """
    c = _part(P, off, O_C)
    cs = _part(S, off, O_CS)
    lo = c[C_TH_LO]
    hi = c[C_TH_HI]
    y[Y_T] = t_s
    y[Y_THETA] = theta
    y[Y_PA] = p_a
    y[Y_PB] = p_b
    y[Y_PS] = p_s
    if c[C_IMU_ARGS] != 0.0:
        y[Y_IMU] = g0
        y[Y_IMU + 1] = g1
        y[Y_IMU + 2] = g2
        y[Y_IMU + 3] = a0
        y[Y_IMU + 4] = a1
        y[Y_IMU + 5] = a2
        y[Y_IMU + 6] = a3
        y[Y_IMU + 7] = a4
        y[Y_IMU + 8] = a5
    # 1.-2. boom angle, rate, closed-chain configuration
    th = _clamp(theta, lo, hi)
    thd = derivative_update(cs, CS_D_THETA, c[C_DINV], th)  # eq. 6.2
    thdd = derivative_update(cs, CS_D_THETA_DOT, c[C_DINV], thd)  # θ̈ estimate (VPF record only)
    cp = chain_params(_part(P, off, O_CHAIN))
    st = chain_state(th, cp.phi_q, cp.l1, cp.l2, cp.x0, cp.lsq, cp.l1l2, cp.dsq)  # 5.32-5.36
    x = st.x
    kx = st.dx_dq
    xdot = kx * thd  # 5.37
    # 3. trajectory and required rates
    has_dyn = c[C_HAS_REF] != 0.0
    yd = ydd = yddd = fd = fdd = fddd = 0.0
    if has_dyn:
        sine_adapt(_part(P, off, O_REF), _part(S, off, O_REF_S), _part(P, off, O_REF_TP), t_s, th)
        th_d, thd_d, thdd_d, th_gov, yd, ydd, yddd, fd, fdd, fddd = reference_step(
            _part(P, off, O_REF), _part(S, off, O_REF_S), _part(P, off, O_REF_TP), t_s)
    elif c[C_TRAJ] == 0.0:
        th_d, thd_d, thdd_d = trajectory_evaluate(_part(P, off, O_TRAJ), t_s)
        th_gov = th_d
    else:
        th_d, thd_d, thdd_d = y[Y_TRAJ], y[Y_TRAJ + 1], y[Y_TRAJ + 2]
        th_gov = th_d
    if c[C_REQ] == 1.0:
        th_req = trajectory_evaluate(_part(P, off, O_REQ), t_s)[0]
    elif c[C_REQ] == 2.0:
        th_req = y[Y_REQ]
    else:
        th_req = th_gov
    std = chain_state(_clamp(th_d, lo, hi), cp.phi_q, cp.l1, cp.l2, cp.x0, cp.lsq, cp.l1l2, cp.dsq)
    x_d = std.x
    xdot_d = std.dx_dq * thd_d
    xddot_d = std.dx_dq * thdd_d + std.d2x_dq2 * thd_d * thd_d
    lam = c[C_LAMBDA_X]
    e_x = x_d - x
    xdot_r = xdot_d + lam * e_x  # 5.150
    xddot_r = xddot_d + lam * (xdot_d - xdot)
    k_ix = c[C_K_IX]
    if k_ix > 0.0:  # integral action (VDCGains.k_ix), with anti-windup
        u_last = cs[CS_U_LAST]
        if not (abs(u_last) >= c[C_U_MAX] * (1.0 - 1e-9) and u_last * e_x > 0.0):
            cs[CS_IX] += e_x * c[C_DT]
        lim = c[C_IX_LIMIT] / k_ix
        if cs[CS_IX] > lim:
            cs[CS_IX] = lim
        elif cs[CS_IX] < -lim:
            cs[CS_IX] = -lim
        xdot_r += k_ix * cs[CS_IX]
        if -lim < cs[CS_IX] < lim:
            xddot_r += k_ix * e_x
    qd_r = xdot_r / kx  # 5.81 inverted
    qdd_r = (xddot_r - st.d2x_dq2 * thd * qd_r) / kx
    W[W_TH] = th
    W[W_THD] = thd
    W[W_THDD] = thdd
    W[W_TH_D] = th_d
    W[W_THD_D] = thd_d
    W[W_THDD_D] = thdd_d
    W[W_TH_GOV] = th_gov
    W[W_TH_REQ] = th_req
    W[W_HAS_DYN] = 1.0 if has_dyn else 0.0
    W[W_DYN] = yd
    W[W_DYN + 1] = ydd
    W[W_DYN + 2] = yddd
    W[W_DYN + 3] = fd
    W[W_DYN + 4] = fdd
    W[W_DYN + 5] = fddd
    W[W_X_D] = x_d
    W[W_XDOT_D] = xdot_d
    W[W_XDOT_R] = xdot_r
    W[W_QD_R] = qd_r
    W[W_QDD_R] = qdd_r
    # 4a. the tip observer
    kind = c[C_OBSERVER]
    if kind == 0.0:
        for k in range(6):
            W[W_EST + k] = y[Y_EST + k]
        W[W_HAS_TH_OBS] = y[Y_HAS_TH_OBS]
        W[W_HAS_THD_OBS] = y[Y_HAS_THD_OBS]
        return False
    gyro, accel = _imu(P, off, y)
    out = W[W_OBS:]
    observer_update(_part(P, off, O_OBS), _part(S, off, O_OBS_S), y[Y_THETA], gyro, accel, out)
    for k in range(6):
        W[W_EST + k] = out[k]
    W[W_HAS_TH_OBS] = 1.0
    W[W_HAS_THD_OBS] = 1.0
    if kind == 2.0:
        return load_accumulate(_part(P, off, O_LOAD), _part(S, off, O_LOAD_S), y[Y_THETA], out, accel)
    return False


class BoomContext(NamedTuple):
    """What :func:`boom_require` hands to the later steps of a sample (rad, rad/s, rad/s², m, m/s, 1/s ...)."""

    th: float
    thd: float
    thdd: float
    th_d: float
    thd_d: float
    thdd_d: float
    th_req: float
    has_dyn: bool
    xdot_r: float
    qd_r: float
    qdd_r: float
    y_t: float
    phi_t: float
    y_t_dot: float
    phi_t_dot: float
    th_tip: float
    thd_tip: float
    kind: float
    cp: Any
    st: Any
    x: float
    xdot: float
    tr: Any
    ang: Any


def boom_measure(P, S, off, W, y, t_s, theta, p_a, p_b, p_s, g0, g1, g2, a0, a1, a2, a3, a4, a5):
    """Step 1 of :mod:`vdc.kernel`: :func:`step_head`; True (and ``W[W_BLOCK]`` = 1): a load block to close."""
    if step_head(P, S, off, W, y, t_s, theta, p_a, p_b, p_s, g0, g1, g2, a0, a1, a2, a3, a4, a5):
        W[W_BLOCK] = 1.0
        return True
    return False


def boom_require(P, S, off, W, y):
    """Step 2: the head's values, the observer's tip (load-corrected), the chain's configuration at θ."""
    c = _part(P, off, O_C)
    th = W[W_TH]
    thd = W[W_THD]
    y_t = W[W_EST]
    phi_t = W[W_EST + 1]
    th_obs = W[W_EST + 4]
    thd_obs = W[W_EST + 5]
    kind = c[C_OBSERVER]
    if kind == 2.0:  # the static deflection of the estimated tip load
        y_t, phi_t = load_correction(_part(P, off, O_LOAD), _part(S, off, O_LOAD_S), y_t, phi_t, th_obs)
    cp = chain_params(_part(P, off, O_CHAIN))
    st = chain_state(th, cp.phi_q, cp.l1, cp.l2, cp.x0, cp.lsq, cp.l1l2, cp.dsq)
    if c[C_TIP_FROM_OBS] != 0.0 and W[W_HAS_TH_OBS] != 0.0:
        th_tip = th_obs
        thd_tip = thd_obs if W[W_HAS_THD_OBS] != 0.0 else thd
    else:
        th_tip = th
        thd_tip = thd
    tr = chain_transforms(st, cp.l1, cp.b11_t1, cp.tcc_b3)
    ang = chain_frame_angles(st, cp.b1_angle, cp.b3_angle)
    return BoomContext(th, thd, W[W_THDD], W[W_TH_D], W[W_THD_D], W[W_THDD_D], W[W_TH_REQ], W[W_HAS_DYN] != 0.0,
                       W[W_XDOT_R], W[W_QD_R], W[W_QDD_R], y_t, phi_t, W[W_EST + 2], W[W_EST + 3], th_tip, thd_tip,
                       kind, cp, st, st.x, st.dx_dq * thd, tr, ang)


def boom_contact(P, S, off, W, y, ctx):
    """The force at the tip cut (zero: the tip load is the link's own, eq. 5.25-5.26 feed-forward)."""
    return ((0.0, 0.0, 0.0),)


def link_required(P, S, off, W, y, ctx, tips):
    """Section 4: the flexible link's law (:func:`flex_step`); ``^Tcc F_r = ^Tcc U_B3 (0, f_B, m_B)``
    (5.29, 5.31) at its base cut, and the link's values."""
    fl = flex_step(_part(P, off, O_FLEX), _part(S, off, O_FLEX_S), ctx.th_d, ctx.thd_d, ctx.th, ctx.thd, ctx.y_t,
                   ctx.phi_t, ctx.y_t_dot, ctx.phi_t_dot, ctx.thdd_d, ctx.th_tip, ctx.thd_tip, ctx.has_dyn, W[W_DYN],
                   W[W_DYN + 1], W[W_DYN + 2], W[W_DYN + 3], W[W_DYN + 4], W[W_DYN + 5])
    return transform_force(ctx.cp.tcc_b3, (0.0, fl.f_b, fl.m_b)), fl


def link_actual(P, S, off, W, y, ctx, fl, tips):
    """``^Tcc F = ^Tcc U_B3 (0, f̂_B, m̂_B)`` (5.30, the observer-based estimate) with Θ_A as adapted."""
    cp = chain_params(_part(P, off, O_CHAIN))
    return transform_force(cp.tcc_b3, (0.0, fl.f_b_est, fl.m_b_est)), fl


def chain_required_step(P, S, off, W, y, ctx, tips):
    """Section 5: the closed chain's required forces (:func:`chain_required`, 5.84-5.115) from ``^Tcc F_r``."""
    cf_r, _, v_r, v = chain_required(ctx.cp, ctx.st, ctx.thd, ctx.qd_r, ctx.qdd_r, tips[0], ctx.tr, ctx.ang)
    return cf_r.bcc, (cf_r, v_r, v, tips[0])


def chain_actual_step(P, S, off, W, y, ctx, own, tips):
    """The chain's model forces (:func:`chain_actual`, 5.49-5.62) at the measured motion, Θ_A as adapted."""
    cp = chain_params(_part(P, off, O_CHAIN))
    cf, _ = chain_actual(cp, ctx.st, ctx.thd, ctx.thdd, tips[0], ctx.tr, ctx.ang)
    return cf.bcc, cf


def boom_actuate(P, S, off, W, y, ctx, xr):
    """Section 6: the cylinder (:func:`actuator_step`) on ``f_cr`` (5.115); ``(u, (values, regressors))``."""
    f_cr = xr[0][0].f_c
    act, regs = actuator_step(_part(P, off, O_ACT), _part(S, off, O_ACT_S), f_cr, ctx.xdot_r, ctx.xdot, ctx.x,
                              y[Y_PA], y[Y_PB], y[Y_PS])
    _part(S, off, O_CS)[CS_U_LAST] = act.u
    if _part(P, off, O_C)[C_HAS_REF] != 0.0:  # the sine's feed-forward holds while the valve saturates
        _part(S, off, O_REF_S)[6] = act.saturated
    return act.u, (act, regs)


def boom_adapt(P, S, off, W, y, ctx, xr, act):
    """Section 6b: the parameter adaptation (option; the estimates take effect from the next sample); the
    observer's tip mass (kg) for the record."""
    c = _part(P, off, O_C)
    load_s = _part(S, off, O_LOAD_S)
    if ctx.kind == 2.0:
        has_est = True
        observable = load_s[L_EST + E_OBSERVABLE] != 0.0
        m_obs = load_s[L_EST + E_MASS]
    else:
        has_est = y[Y_HAS_EST] != 0.0
        observable = y[Y_OBSERVABLE] != 0.0
        m_obs = y[Y_M_OBS]
    if c[C_ADAPT] != 0.0:
        _, v_r, v, _ = xr[0]
        a, regs = act
        retune = adaptation_sample(_part(P, off, O_ADAPT), _part(S, off, O_ADAPT_S), ctx.st, ctx.thd, ctx.qd_r,
                                   ctx.qdd_r, ctx.ang, v_r, v, xr[1], a, regs, has_est, observable, m_obs,
                                   _part(P, off, O_CHAIN), _part(P, off, O_FLEX), _part(P, off, O_ACT), ctx.cp.l2,
                                   ctx.cp.b3_unit)
        W[W_RETUNE] = 1.0 if retune else 0.0
    return m_obs


def boom_vpf_on(P, S, off, W, y, ctx):
    """Section 7 runs (option ``compute_vpf``)."""
    return _part(P, off, O_C)[C_VPF] != 0.0


def boom_vpf(P, S, off, W, y, ctx, xr, xa, forces_r, forces_a):
    """Section 7: the VPFs at the chain's frames (eq. 3.16) and the model's f_c (N)."""
    cf_r, v_r, v, _ = xr[0]
    cf = xa[0]
    return chain_vpfs(v_r, v, cf_r, cf), cf.f_c


def boom_no_vpf(P, S, off, W, y, ctx, xr):
    """Section 7 off: zeros of the same types."""
    return ChainVPF(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0), 0.0


def boom_record(P, S, off, W, rec, y, ctx, xr, act_out, m_obs, vpf_out):
    """The record (:data:`RECORD_KEYS`, then the adaptation's per parameter)."""
    c = _part(P, off, O_C)
    flex_p = _part(P, off, O_FLEX)
    ad_p = _part(P, off, O_ADAPT)
    ad_s = _part(S, off, O_ADAPT_S)
    cf_r, _, _, f_tcc_r = xr[0]
    fl = xr[1]
    act = act_out[0]
    vp, f_c_model = vpf_out
    th, th_d, thd_d, thdd_d, thd, thdd = ctx.th, ctx.th_d, ctx.thd_d, ctx.thdd_d, ctx.thd, ctx.thdd
    th_req, x, xdot, xdot_r, qd_r, f_cr = ctx.th_req, ctx.x, ctx.xdot, ctx.xdot_r, ctx.qd_r, cf_r.f_c
    y_t, phi_t = ctx.y_t, ctx.phi_t
    if th_req == th_d and not ctx.has_dyn:
        tip_ref = fl.tip_ref
    else:
        tip_ref = flex_desired_tip(flex_p, th_req)[0]
    eta = cf_r.eta
    vals = (
        th, th_req, W[W_TH_GOV], th_d, thd_d, thdd_d, thd, thdd,
        x, xdot, W[W_X_D], W[W_XDOT_D], xdot_r, act.xdot_r, act.xdot, qd_r,
        f_cr, act.f_pr, act.f_pr, act.f_pr_dot, act.f_p, act.f_f, act.f_c_meas, act.u_fd, act.u_raw, act.u,
        act.saturated, act.p_a, act.p_b, act.p_s, act.z, act.xdot_tilde,
        tip_ref, fl.tip_ref, fl.tip_est, fl.slope_ref, fl.slope_est, fl.tip_rate_ref, fl.tip_rate_est,
        fl.slope_rate_ref, fl.slope_rate_est, fl.tip_rate_req, fl.slope_rate_req, fl.tip_accel_req,
        fl.slope_accel_req, y_t, phi_t,
        fl.f_tr, fl.m_tr, fl.f_tff, fl.m_tff, fl.f_br, fl.m_br, fl.f_b, fl.m_b, fl.f_b_est, fl.m_b_est,
        fl.root_rate_req, fl.root_slope_rate_req,
        cf_r.alpha1, cf_r.alpha2, eta[0], eta[1], eta[2], f_tcc_r[0], f_tcc_r[1], f_tcc_r[2], f_c_model,
        vp[0], vp[1], vp[2], vp[3], vp[4], vp[5], vp[6], vp[7], vp[8], fl.p_b, fl.p_t, act.p_act,
    )  # fmt: skip
    for i in range(len(vals)):
        rec[i] = vals[i]
    j = len(vals)
    if c[C_ADAPT] != 0.0:  # per parameter: estimate, drive, lower and upper bound
        n = int(ad_p[A_N])
        for i in range(n):
            rec[j] = ad_s[i]
            rec[j + 1] = ad_s[n + i]
            rec[j + 2] = ad_p[A_HDR + n + i]
            rec[j + 3] = ad_p[A_HDR + 2 * n + i]
            j += 4
    if c[C_RECORD_M_OBS] != 0.0:
        rec[j] = m_obs
