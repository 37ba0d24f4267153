"""numba copy of :meth:`systems.boom.controllers.vdc.actuator.ActuatorController.step` (thesis Sec. 5.6).

``actuator_step(p, s, f_cr, xdot_r, xdot, x, p_a, p_b, p_s, out)``: ``p``
and ``s`` from :func:`systems.boom.controllers.vdc.compiled.actuator.pack_actuator` (layouts there);
``s`` is advanced in place and the fields of
:class:`systems.boom.controllers.vdc.actuator.ActuatorOutput` (:data:`systems.boom.controllers.vdc.compiled.actuator.ACT_OUT`)
are written to ``out[0:17]``.  The saturated command u is also returned.

The arithmetic is that of the Python method (and of
:func:`hydraulics.friction.advance_friction_state`,
:func:`~hydraulics.friction.friction_regressor`,
:func:`systems.boom.controllers.vdc.actuator.valve_inverse`) operation by operation, no fastmath,
so the floats are the same.  The fixed (non-adaptive) controller only: no
regressors are formed.
"""

from __future__ import annotations

import math

import numba

from systems.boom.controllers.vdc.compiled._filters import deriv_update, gma_update
from systems.boom.controllers.vdc.compiled.actuator import (
    G_FP, G_FPR, G_PA, G_PB, G_PS, G_XD, G_XDR, O_F_C_MEAS, O_F_F, O_F_P, O_F_PR, O_F_PR_DOT, O_P_A,
    O_P_ACT, O_P_B, O_P_S, O_SATURATED, O_U, O_U_FD, O_U_RAW, O_XDOT, O_XDOT_R, O_XDOT_TILDE, O_Z,
    P_AREA_A, P_AREA_B, P_C_N1, P_C_N2, P_C_P1, P_C_P2, P_D_INV, P_D_MIN, P_DELTA, P_DELTA1, P_DT,
    P_FLOW_AREA_A, P_FLOW_AREA_B, P_FRIC, P_GMA, P_INV_BETA, P_KFP, P_KX, P_LEN_A0, P_LEN_B0, P_P_R,
    P_PHI, P_SPEED_RATE, P_STROKE, P_THETA_F, P_U_MAX, P_Z_SS, S_DERIV, S_GMA, S_XT, S_Z,
)

__all__ = ["actuator_step"]


@numba.njit(cache=True)
def _gma(p, s, g, x):
    """Filter g of the actuator's GMA set if it is switched on, else x unchanged."""
    j = P_GMA + 3 * g
    if p[j] != 0.0:
        return gma_update(s, S_GMA + 2 * g, p[j + 1], p[j + 2], x)
    return x


@numba.njit(cache=True)
def actuator_step(p, s, f_cr, xdot_r, xdot, x, p_a, p_b, p_s, out):
    """One sample of eq. 5.129-5.153 and 5.148 (see the module docstring); returns u."""
    area_a = p[P_AREA_A]
    area_b = p[P_AREA_B]
    # -- signal conditioning (Table 2) --
    f_p_raw = area_a * p_a - area_b * p_b  # 5.140 (raw pressures)
    f_p = _gma(p, s, G_FP, f_p_raw)
    pa = _gma(p, s, G_PA, p_a)
    pb = _gma(p, s, G_PB, p_b)
    ps = _gma(p, s, G_PS, p_s)
    xd = _gma(p, s, G_XD, xdot)
    xdr = _gma(p, s, G_XDR, xdot_r)
    # -- friction state (advance_friction_state) --
    z_ss = p[P_Z_SS]
    dt = p[P_DT]
    z_m = s[S_Z]
    dx = xd * dt
    if dx > 0.0:
        z1 = z_ss + (z_m - z_ss) * math.exp(-dx / z_ss)
    elif dx < 0.0:
        z1 = -z_ss + (z_m + z_ss) * math.exp(dx / z_ss)
    else:
        z1 = z_m
    a = abs(xd)
    f1 = a + (s[S_XT] - a) * math.exp(-p[P_SPEED_RATE] * dt)
    s[S_Z] = z1
    s[S_XT] = f1
    # -- friction compensation f_f = Y_f θ_f (friction_regressor with F_d = f_cr) --
    if p[P_FRIC] != 0.0:
        z = z1
        aa = p[P_DELTA1] * f1
        lam = 1.0 / (1.0 + aa * aa * aa)
        one = 1.0 - lam
        if z > 0.0:
            pos = 1.0 if z >= z_ss else (0.0 if z <= 0.0 else z / z_ss)
        else:
            pos = 0.0
        if z < 0.0:
            mz = -z
            neg = 1.0 if mz >= z_ss else (0.0 if mz <= 0.0 else mz / z_ss)
        else:
            neg = 0.0
        visc = p[P_PHI] * xd
        ph = f_cr / (1.0 + p[P_DELTA] * abs(f_cr))
        y0 = one * pos
        y1 = -one * neg
        y2 = one
        y3 = one * visc if xd > 0.0 else 0.0
        y4 = one * visc if xd < 0.0 else 0.0
        y5 = lam * ph if f_cr > 0.0 else 0.0
        y6 = lam * ph if f_cr < 0.0 else 0.0
        t = P_THETA_F
        f_f = (y0 * p[t] + y1 * p[t + 1] + y2 * p[t + 2] + y3 * p[t + 3] + y4 * p[t + 4] + y5 * p[t + 5]
               + y6 * p[t + 6])
    else:
        f_f = 0.0
    f_pr_raw = f_cr + f_f  # 5.151
    f_pr = _gma(p, s, G_FPR, f_pr_raw)
    f_pr_dot = deriv_update(s, S_DERIV, p[P_D_INV], f_pr)  # eq. 6.2
    # -- 5.149 with the effective chamber lengths --
    stroke = p[P_STROKE]
    xs = 0.0 if x < 0.0 else (stroke if x > stroke else x)
    xa = p[P_LEN_A0] + xs
    xb = p[P_LEN_B0] + stroke - xs
    u_fd = (
        f_pr_dot * p[P_INV_BETA] + (p[P_FLOW_AREA_A] / xa + p[P_FLOW_AREA_B] / xb) * xd
        + p[P_KFP] * (f_pr - f_p)
        + p[P_KX] * (xdr - xd)
    )
    # -- valve inverse (valve_gains, valve_inverse: 5.145-5.148) --
    p_r = p[P_P_R]
    psv = ps
    if psv < p_r:
        psv = p_r
    pac = p_r if pa < p_r else (psv if pa > psv else pa)
    pbc = p_r if pb < p_r else (psv if pb > psv else pb)
    d_pos = p[P_C_P1] * math.sqrt(psv - pac) / xa + p[P_C_N2] * math.sqrt(pbc - p_r) / xb  # 5.145
    d_neg = p[P_C_N1] * math.sqrt(pac - p_r) / xa + p[P_C_P2] * math.sqrt(psv - pbc) / xb  # 5.146
    d_min = p[P_D_MIN]
    if not d_pos > d_min:
        d_pos = d_min
    if not d_neg > d_min:
        d_neg = d_min
    u_raw = u_fd / d_pos if u_fd > 0.0 else u_fd / d_neg  # 5.148
    lim = p[P_U_MAX]
    if u_raw > lim:
        u = lim
        sat = 1.0
    elif u_raw < -lim:
        u = -lim
        sat = 1.0
    elif u_raw == u_raw:
        u = u_raw
        sat = 0.0
    else:  # NaN guard: never command a NaN
        u = 0.0
        sat = 1.0
    f_c_meas = f_p - f_f
    out[O_F_F] = f_f
    out[O_F_PR] = f_pr
    out[O_F_PR_DOT] = f_pr_dot
    out[O_F_P] = f_p
    out[O_F_C_MEAS] = f_c_meas
    out[O_XDOT] = xd
    out[O_XDOT_R] = xdr
    out[O_P_A] = pa
    out[O_P_B] = pb
    out[O_P_S] = ps
    out[O_U_FD] = u_fd
    out[O_U_RAW] = u_raw
    out[O_U] = u
    out[O_SATURATED] = sat
    out[O_Z] = z1
    out[O_XDOT_TILDE] = f1
    out[O_P_ACT] = (xdr - xd) * (f_cr - f_c_meas)
    return u
