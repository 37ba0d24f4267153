"""The whole VDC control sample as one numba kernel: :meth:`systems.boom.controllers.vdc.controller.VDCController.step` line by line.

Imported only by :mod:`systems.boom.controllers.vdc.compiled.step` when a controller asks for the
compiled step (this module imports numba).  :func:`vdc_step` calls the
subsystem kernels in the order of the Python step (sections 1-7 of
:mod:`systems.boom.controllers.vdc.controller`) and writes the record, in :data:`RECORD_KEYS`
order, into ``rec``.  The vectors it reads are laid out by
:func:`systems.boom.controllers.vdc.compiled.step.pack_controller`.

Caching: numba's on-disk cache (``cache=True``) checks only the source of
the file that defines a function, not of the functions it calls in other
files.  :data:`SOURCES_DIGEST` is the digest of every kernel source this
one compiles in; a test recomputes it, so a change to a subsystem kernel
must come with a new digest here, which is what makes numba recompile
this kernel instead of loading a stale one.
"""

from __future__ import annotations

import numba
import numpy as np

from systems.boom.controllers.vdc.compiled._actuator import actuator_step
from systems.boom.controllers.vdc.compiled._closed_chain import chain_step, kin_state
from systems.boom.controllers.vdc.compiled._filters import deriv_update
from systems.boom.controllers.vdc.compiled._flexible_link import flex_desired_tip, flex_step
from systems.boom.controllers.vdc.compiled._observer import observer_update
from systems.boom.controllers.vdc.compiled._traj_kernel import reference_step, trajectory_evaluate
from systems.boom.controllers.vdc.compiled.actuator import ACT_OUT
from systems.boom.controllers.vdc.compiled.closed_chain import CHAIN_OUT

#: sha256 (first 16 hex digits) of the other kernel sources, see the module docstring
#: (``python -m systems.boom.controllers.vdc.compiled.step --digest`` prints the present one).
SOURCES_DIGEST = "c0e88c6ec8335d05"

# Controller constants (P[0:C_SLOTS]) and state (S[0:CS_SLOTS]); see systems.boom.controllers.vdc.compiled.step.
C_TH_LO, C_TH_HI, C_LAMBDA_X, C_K_IX, C_IX_LIMIT, C_DT, C_U_MAX, C_TIP_FROM_OBS, C_HAS_REF, C_HAS_REQ, \
    C_VPF, C_OBSERVER, C_DINV = range(13)
C_SLOTS = 13
CS_D_THETA, CS_D_THETA_DOT, CS_IX, CS_U_LAST = 0, 7, 14, 15
CS_SLOTS = 16

# Offsets (into off): parameter slices, then state slices, then scratch.
(O_TRAJ, O_REQ, O_REF_P, O_FLEX_P, O_CHAIN_P, O_ACT_P, O_OBS_P, O_P_END,
 O_REF_S, O_FLEX_S, O_ACT_S, O_OBS_S, O_S_END) = range(13)

_A = {name: i for i, name in enumerate(ACT_OUT)}
A_F_F, A_F_PR, A_F_PR_DOT, A_F_P, A_F_C_MEAS, A_XDOT, A_XDOT_R, A_P_A, A_P_B, A_P_S, A_U_FD, A_U_RAW, A_U, \
    A_SAT, A_Z, A_XDOT_TILDE, A_P_ACT = (_A[k] for k in (
        "f_f", "f_pr", "f_pr_dot", "f_p", "f_c_meas", "xdot", "xdot_r", "p_a", "p_b", "p_s", "u_fd", "u_raw",
        "u", "saturated", "z", "xdot_tilde", "p_act"))
_C = {name: i for i, name in enumerate(CHAIN_OUT)}
K_F_CR, K_ALPHA1, K_ALPHA2, K_ETA_X, K_ETA_Y, K_ETA_Z, K_F_TCC_X, K_F_TCC_Y, K_M_TCC, K_F_C_MODEL, K_VPF = (
    _C[k] for k in ("f_cr", "alpha1", "alpha2", "eta_x", "eta_y", "eta_z", "f_tcc_x", "f_tcc_y", "m_tcc",
                    "f_c_model", "vpf_bcc"))
N_ACT, N_CHAIN = len(ACT_OUT), len(CHAIN_OUT)


@numba.njit(cache=True)
def _clamp(th, lo, hi):
    if th < lo:
        return lo
    if th > hi:
        return hi
    return th if th == th else lo


@numba.njit(cache=True)
def vdc_step(P, S, off, W, rec, t_s, theta_meas, g0, g1, g2, a0, a1, a2, a3, a4, a5, p_a, p_b, p_s):
    """One control period of :meth:`systems.boom.controllers.vdc.controller.VDCController.step`; returns the valve voltage u (V).

    ``P``, ``S``: the parameter and state vectors of
    :func:`systems.boom.controllers.vdc.compiled.step.pack_controller` (``S`` is advanced in
    place); ``off``: their slice offsets; ``W``: scratch (the subsystem
    outputs); ``rec``: the record, :data:`systems.boom.controllers.vdc.controller.RECORD_KEYS`
    order.  The measurement: θ (rad), three gyro rates (rad/s), three
    accelerometer pairs (along, transverse; m/s²) and p_a, p_b, p_s (Pa).
    """
    c = P[0:C_SLOTS]
    cs = S[0:CS_SLOTS]
    tp = P[off[O_TRAJ]:off[O_REQ]]
    lo = c[C_TH_LO]
    hi = c[C_TH_HI]
    dinv = c[C_DINV]
    # 1.-2. boom angle, rate, closed-chain configuration
    th = _clamp(theta_meas, lo, hi)
    thd = deriv_update(cs, CS_D_THETA, dinv, th)  # eq. 6.2
    thdd = deriv_update(cs, CS_D_THETA_DOT, dinv, thd)
    chain_p = P[off[O_CHAIN_P]:off[O_ACT_P]]
    st = kin_state(chain_p, th)  # 5.32-5.36
    x = st[0]
    kx = st[1]
    d2x = st[2]
    xdot = kx * thd  # 5.37
    # 3. trajectory and required rates
    has_dyn = c[C_HAS_REF] != 0.0
    if has_dyn:
        th_d, thd_d, thdd_d, th_gov, yd, ydd, yddd, fd, fdd, fddd = reference_step(
            P[off[O_REF_P]:off[O_FLEX_P]], S[off[O_REF_S]:off[O_FLEX_S]], tp, t_s)
    else:
        th_d, thd_d, thdd_d = trajectory_evaluate(tp, t_s)
        th_gov = th_d
        yd = ydd = yddd = fd = fdd = fddd = 0.0
    if c[C_HAS_REQ] != 0.0:
        th_req = trajectory_evaluate(P[off[O_REQ]:off[O_REF_P]], t_s)[0]
    else:
        th_req = th_gov
    std = kin_state(chain_p, _clamp(th_d, lo, hi))
    x_d = std[0]
    xdot_d = std[1] * thd_d
    xddot_d = std[1] * thdd_d + std[2] * thd_d * thd_d
    lam = c[C_LAMBDA_X]
    e_x = x_d - x
    xdot_r = xdot_d + lam * e_x  # 5.150
    xddot_r = xddot_d + lam * (xdot_d - xdot)
    k_ix = c[C_K_IX]
    if k_ix > 0.0:  # integral action, with anti-windup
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
    qdd_r = (xddot_r - d2x * thd * qd_r) / kx
    # 4. flexible link (tip from the observer)
    if c[C_OBSERVER] != 0.0:
        ob = W[0:16]
        observer_update(P[off[O_OBS_P]:off[O_P_END]], S[off[O_OBS_S]:off[O_S_END]], theta_meas, g0, g1, g2,
                        a0, a1, a2, a3, a4, a5, ob)
        y_t = ob[0]
        phi_t = ob[1]
        y_t_dot = ob[2]
        phi_t_dot = ob[3]
        th_obs = ob[4]
        thd_obs = ob[5]
        has_obs_theta = True
    else:
        y_t = phi_t = y_t_dot = phi_t_dot = th_obs = thd_obs = 0.0
        has_obs_theta = False
    fl = W[16:46]
    flex_p = P[off[O_FLEX_P]:off[O_CHAIN_P]]
    flex_s = S[off[O_FLEX_S]:off[O_ACT_S]]
    if c[C_TIP_FROM_OBS] != 0.0 and has_obs_theta:
        flex_step(flex_p, flex_s, th_d, thd_d, th, thd, y_t, phi_t, y_t_dot, phi_t_dot, thdd_d, th_obs, thd_obs,
                  has_dyn, yd, ydd, yddd, fd, fdd, fddd, fl)
    else:
        flex_step(flex_p, flex_s, th_d, thd_d, th, thd, y_t, phi_t, y_t_dot, phi_t_dot, thdd_d, th, thd,
                  has_dyn, yd, ydd, yddd, fd, fdd, fddd, fl)
    # 5. closed chain (5.29-5.31, 5.104-5.115) and its virtual power flows (eq. 3.16)
    ch = W[46:46 + N_CHAIN]
    chain_step(chain_p, th, thd, thdd, qd_r, qdd_r, fl[22], fl[23], fl[24], fl[25], c[C_VPF] != 0.0, ch)
    f_cr = ch[K_F_CR]
    # 6. actuator
    act = W[46 + N_CHAIN:46 + N_CHAIN + N_ACT]
    actuator_step(P[off[O_ACT_P]:off[O_OBS_P]], S[off[O_ACT_S]:off[O_OBS_S]], f_cr, xdot_r, xdot, x,
                  p_a, p_b, p_s, act)
    u = act[A_U]
    cs[CS_U_LAST] = u
    # the record (RECORD_KEYS order)
    if th_req == th_d and not has_dyn:
        tip_ref = fl[0]
    else:
        tip_ref = flex_desired_tip(flex_p, flex_s, th_req)[0]
    v = K_VPF
    vals = (
        th, th_req, th_gov, th_d, thd_d, thdd_d, thd, thdd,
        x, xdot, x_d, xdot_d, xdot_r, act[A_XDOT_R], act[A_XDOT], qd_r,
        f_cr, act[A_F_PR], act[A_F_PR], act[A_F_PR_DOT], act[A_F_P], act[A_F_F], act[A_F_C_MEAS], act[A_U_FD],
        act[A_U_RAW], u, act[A_SAT], act[A_P_A], act[A_P_B], act[A_P_S], act[A_Z], act[A_XDOT_TILDE],
        tip_ref, fl[0], fl[1], fl[2], fl[3], fl[4], fl[5], fl[6], fl[7], fl[8], fl[9], fl[10], fl[11],
        y_t, phi_t,
        fl[12], fl[13], fl[14], fl[15], fl[16], fl[17], fl[22], fl[23], fl[24], fl[25], fl[18], fl[19],
        ch[K_ALPHA1], ch[K_ALPHA2], ch[K_ETA_X], ch[K_ETA_Y], ch[K_ETA_Z], ch[K_F_TCC_X], ch[K_F_TCC_Y],
        ch[K_M_TCC], ch[K_F_C_MODEL],
        ch[v], ch[v + 1], ch[v + 2], ch[v + 3], ch[v + 4], ch[v + 5], ch[v + 6], ch[v + 7], ch[v + 8],
        fl[28], fl[29], act[A_P_ACT],
    )
    for i in range(len(vals)):
        rec[i] = vals[i]
    return u


def scratch() -> np.ndarray:
    """The scratch vector ``W`` of :func:`vdc_step`."""
    return np.zeros(46 + N_CHAIN + N_ACT)
