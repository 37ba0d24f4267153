"""numba kernel of :meth:`systems.boom.controllers.vdc.flexible_link.FlexibleLinkController.step` and ``desired_tip``.

``flex_step(p, s, ...)`` is the Python ``step`` (eq. 5.13-5.28, 5.160-5.161)
with ``StaticDeflectionTable.lookup``, ``BeamRecursion.solve``, the
derivative filters, the root low-passes and ``shape_loads`` inlined; the
operations are those of the Python code in the same order, so the floats
are the same.  ``p``/``s`` come from :func:`systems.boom.controllers.vdc.compiled.flexible_link.pack_flex`
(layouts documented there).  The index constants are repeated here on
purpose (numba freezes globals at compile time and its cache only watches
this file); ``tests/systems/boom/vdc/test_compiled_flexible_link.py`` checks that they
equal the pack module's.
"""

from __future__ import annotations

import math

import numba

from systems.boom.controllers.vdc.compiled._filters import deriv_update, lowpass_update

# --- p (see systems.boom.controllers.vdc.compiled.flexible_link) -----------------------------------
P_DT = 0
P_L = 1
P_L0 = 2
P_LEN = 3
P_EI = 4
P_RHO = 5
P_M_TIP = 6
P_I_TIP = 7
P_M_TIP0 = 8
P_K_FV = 9
P_K_FI = 10
P_K_MV = 11
P_K_MI = 12
P_K_FB = 13
P_K_MB = 14
P_LAMBDA_F = 15
P_LAMBDA_M = 16
P_G = 17
P_DERIV_DESIRED = 18
P_DERIV_TIP = 19
P_FF = 20
P_GRAV = 21
P_ACC_MODE = 22
P_HAS_LP = 23
P_HAS_DM = 24
P_INV = 25
P_LPF = 26
P_LPM = 31
P_REC_N = 36
P_REC_DX = 37
P_REC_INV_DT = 38
P_REC_EI = 39
P_REC_RHO = 40
P_REC_DERIV = 41
P_REC_INV = 42
P_OFF_TAB = 43
P_OFF_DM = 44
P_HDR = 45

ACC_ANALYTIC = 0
ACC_DERIVATIVE = 1
ACC_BACKWARD = 2

TAB_THETA0 = 0
TAB_STEP = 1
TAB_INV_STEP = 2
TAB_N = 3
TAB_M = 4
TAB_HDR = 5

# --- s --------------------------------------------------------------------
DERIV = 7
S_INT_V = 0
S_INT_W = 1
S_Y_L = 2
S_DY_L = 3
S_VR_PREV = 4
S_WR_PREV = 5
S_PRIMED = 6
S_D_PD = 7
S_D_SD = 14
S_D_P = 21
S_D_S = 28
S_D_VR = 35
S_D_WR = 42
S_LP_F = 49
S_LP_M = 54
S_REC_PRIMED = 59
S_REC_DY0_PREV = 60
S_REC = 61

N_OUT = 30


@numba.njit(cache=True)
def _lookup(p, o, theta):
    """``StaticDeflectionTable.lookup(theta)`` of the table block at ``p[o:]``."""
    theta0 = p[o + TAB_THETA0]
    step = p[o + TAB_STEP]
    inv_step = p[o + TAB_INV_STEP]
    n = int(p[o + TAB_N])
    m = int(p[o + TAB_M])
    oy = o + TAB_HDR
    op = oy + m
    ody = op + m
    odp = ody + m
    s = (theta - theta0) * inv_step
    if s < 0.0:
        return p[oy], p[op], 0.0, 0.0
    if s != s:
        raise ValueError("cannot convert float NaN to integer")
    if s == math.inf:
        raise OverflowError("cannot convert float infinity to integer")
    if s >= n - 1.0:  # int(s) >= n - 1 (n - 1 an integer, s >= 0)
        return p[oy + m - 1], p[op + m - 1], 0.0, 0.0
    i = int(s)
    f = s - i
    dy = p[ody + i]
    dp = p[odp + i]
    h = f * step
    return p[oy + i] + h * dy, p[op + i] + h * dp, dy, dp


@numba.njit(cache=True)
def _static(p, theta_d):
    """``FlexibleLinkController._static``."""
    ys, ps, dys, dps = _lookup(p, int(p[P_OFF_TAB]), theta_d)
    if p[P_HAS_DM] != 0.0:
        dm = p[P_M_TIP] - p[P_M_TIP0]
        a, b, c, d = _lookup(p, int(p[P_OFF_DM]), theta_d)
        return ys + dm * a, ps + dm * b, dys + dm * c, dps + dm * d
    return ys, ps, dys, dps


@numba.njit(cache=True)
def flex_desired_tip(p, s, theta_d):
    """``FlexibleLinkController.desired_tip(theta_d)`` -> ``(y_d(l), y'_d(l))`` (``s`` unused)."""
    ys, ps, _, _ = _static(p, theta_d)
    return p[P_L] * theta_d + ys, theta_d + ps


@numba.njit(cache=True)
def _solve(p, s, y_l, dy_l, d2y_l, d3y_l, ydot_l, yddot_l, load_accel):
    """``BeamRecursion.solve`` (k_v = 0) -> ``(f_br, m_br, ydot0, dydot0)``."""
    n = int(p[P_REC_N])
    dx = p[P_REC_DX]
    inv_dt = p[P_REC_INV_DT]
    ei = p[P_REC_EI]
    inv_ei = 1.0 / ei
    rho = p[P_REC_RHO]
    rinv = p[P_REC_INV]
    deriv = p[P_REC_DERIV] != 0.0
    primed = s[S_REC_PRIMED] != 0.0
    n1 = n + 1
    o_yp = S_REC
    o_vp = o_yp + n1
    o_fy = o_vp + n1
    o_fv = o_fy + DERIV * n1
    o_fdy0 = o_fv + DERIV * n1
    o_y = o_fdy0 + DERIV
    o_dy = o_y + n1
    o_d2y = o_dy + n1
    o_d3y = o_d2y + n1
    o_yd = o_d3y + n1
    o_ydd = o_yd + n1
    s[o_y + n] = y_l
    s[o_dy + n] = dy_l
    s[o_d2y + n] = d2y_l
    s[o_d3y + n] = d3y_l
    s[o_yd + n] = ydot_l
    s[o_ydd + n] = yddot_l
    a = y_l
    b = dy_l
    c = d2y_l
    d = d3y_l
    v = ydot_l
    acc = yddot_l
    for j in range(n, 0, -1):
        y4 = -rho * (acc + load_accel) * inv_ei  # 5.15, k_v = 0
        a, b, c, d = a - dx * b, b - dx * c, c - dx * d, d - dx * y4  # 5.19, 5.18, 5.17, 5.16
        i = j - 1
        if deriv:  # eq. 6.2 in place of 5.20-5.21
            v = deriv_update(s, o_fy + DERIV * i, rinv, a)
            acc = deriv_update(s, o_fv + DERIV * i, rinv, v)
        elif primed:
            v_new = (a - s[o_yp + i]) * inv_dt  # 5.20
            acc = (v_new - s[o_vp + i]) * inv_dt  # 5.21
            v = v_new
        else:
            v = 0.0
            acc = 0.0
        s[o_yp + i] = a
        s[o_vp + i] = v
        s[o_y + i] = a
        s[o_dy + i] = b
        s[o_d2y + i] = c
        s[o_d3y + i] = d
        s[o_yd + i] = v
        s[o_ydd + i] = acc
    if deriv:
        dy0dot = deriv_update(s, o_fdy0, rinv, b)
    else:
        dy0dot = (b - s[S_REC_DY0_PREV]) * inv_dt if primed else 0.0
    s[S_REC_DY0_PREV] = b
    s[S_REC_PRIMED] = 1.0
    return ei * d, -ei * c, v, dy0dot


@numba.njit(cache=True)
def flex_step(p, s, theta_d, theta_dot_d, theta, theta_dot, y_t, phi_t, y_t_dot, phi_t_dot, theta_ddot_d,
              theta_tip, theta_dot_tip, has_tip_dyn, yd, ydd, yddd, fd, fdd, fddd, out):
    """``FlexibleLinkController.step``: advances ``s`` in place, writes the 30 outputs to ``out[0:30]``.

    ``theta_tip``, ``theta_dot_tip``: pass ``theta``, ``theta_dot`` where the Python call had None;
    ``yd .. fddd`` (the six ``tip_dyn`` values) are read only if ``has_tip_dyn``.
    """
    dt = p[P_DT]
    L = p[P_L]
    G = p[P_G]
    lambda_f = p[P_LAMBDA_F]
    lambda_m = p[P_LAMBDA_M]
    ys, ps, dys, dps = _static(p, theta_d)
    p_d = L * theta_d + ys  # y_d(l)
    s_d = theta_d + ps  # y'_d(l)
    if has_tip_dyn:
        p_d += yd
        s_d += fd
    else:
        ydd = 0.0
        yddd = 0.0
        fdd = 0.0
        fddd = 0.0
    th_tip = theta_tip
    thd_tip = theta_dot_tip
    pt = L * th_tip + y_t  # y(l), eq. 5.22
    st = th_tip + phi_t  # y'(l)
    if p[P_DERIV_DESIRED] != 0.0:
        inv = p[P_INV]
        pd_dot = deriv_update(s, S_D_PD, inv, p_d)
        sd_dot = deriv_update(s, S_D_SD, inv, s_d)
    else:
        pd_dot = (L + dys) * theta_dot_d + ydd
        sd_dot = (1.0 + dps) * theta_dot_d + fdd
    if p[P_DERIV_TIP] != 0.0:
        inv = p[P_INV]
        p_dot = deriv_update(s, S_D_P, inv, pt)
        s_dot = deriv_update(s, S_D_S, inv, st)
    else:
        p_dot = L * thd_tip + y_t_dot
        s_dot = thd_tip + phi_t_dot
    v_r = pd_dot + lambda_f * (p_d - pt)  # 5.23
    w_r = sd_dot + lambda_m * (s_d - st)  # 5.24
    mode = int(p[P_ACC_MODE])
    primed = s[S_PRIMED] != 0.0
    if mode == ACC_ANALYTIC:
        a_r = (L + dys) * theta_ddot_d + yddd + lambda_f * (pd_dot - p_dot)
        al_r = (1.0 + dps) * theta_ddot_d + fddd + lambda_m * (sd_dot - s_dot)
    elif mode == ACC_DERIVATIVE:
        inv = p[P_INV]
        a_r = deriv_update(s, S_D_VR, inv, v_r)
        al_r = deriv_update(s, S_D_WR, inv, w_r)
    elif primed:
        a_r = (v_r - s[S_VR_PREV]) / dt  # 5.13 applied to ẏ_r(l)
        al_r = (w_r - s[S_WR_PREV]) / dt
    else:
        a_r = 0.0
        al_r = 0.0
    s[S_VR_PREV] = v_r
    s[S_WR_PREV] = w_r
    if not primed:
        s[S_Y_L] = pt
        s[S_DY_L] = st
        s[S_PRIMED] = 1.0
    e_v = v_r - p_dot
    e_w = w_r - s_dot
    s[S_INT_V] += e_v * dt
    s[S_INT_W] += e_w * dt
    if p[P_FF] != 0.0:
        f_ff = p[P_M_TIP] * (a_r + G * math.cos(st))
        m_ff = p[P_I_TIP] * al_r
    else:
        f_ff = 0.0
        m_ff = 0.0
    f_tr = p[P_K_FV] * e_v + p[P_K_FI] * s[S_INT_V] + f_ff  # 5.25 (+ 5.162)
    m_tr = p[P_K_MV] * e_w + p[P_K_MI] * s[S_INT_W] + m_ff  # 5.26 (+ 5.163)
    s[S_Y_L] += v_r * dt
    s[S_DY_L] += w_r * dt
    ei = p[P_EI]
    load_accel = G * math.cos(theta) if p[P_GRAV] != 0.0 else 0.0
    f_br, m_br, ydot0, dydot0 = _solve(p, s, s[S_Y_L], s[S_DY_L], -m_tr / ei, f_tr / ei, v_r, a_r, load_accel)
    root_rate = p[P_L0] * theta_dot  # ẏ(0) = l0 θ̇
    e0 = ydot0 - root_rate
    e0w = dydot0 - theta_dot  # ẏ'(0) = θ̇
    f_b = f_br + p[P_K_FB] * e0  # 5.27
    m_b = m_br + p[P_K_MB] * e0w  # 5.28
    if p[P_HAS_LP] != 0.0:
        f_b = lowpass_update(s, S_LP_F, p[P_LPF], p[P_LPF + 1], p[P_LPF + 2], p[P_LPF + 3], p[P_LPF + 4], f_b)
        m_b = lowpass_update(s, S_LP_M, p[P_LPM], p[P_LPM + 1], p[P_LPM + 2], p[P_LPM + 3], p[P_LPM + 4], m_b)
    # shape_loads(y_t, phi_t, length, ei)
    ll = p[P_LEN]
    sa = (3.0 * y_t - phi_t * ll) / (ll * ll)
    sb = (phi_t * ll - 2.0 * y_t) / (ll * ll * ll)
    fbe = 6.0 * ei * sb
    mbe = -2.0 * ei * sa
    fte = fbe
    mte = -ei * (2.0 * sa + 6.0 * sb * ll)
    p_b = e0 * (f_br - fbe) + e0w * (m_br - mbe)  # 5.160
    p_t = e_v * (f_tr - fte) + e_w * (m_tr - mte)  # 5.161
    out[0] = p_d
    out[1] = pt
    out[2] = s_d
    out[3] = st
    out[4] = pd_dot
    out[5] = p_dot
    out[6] = sd_dot
    out[7] = s_dot
    out[8] = v_r
    out[9] = w_r
    out[10] = a_r
    out[11] = al_r
    out[12] = f_tr
    out[13] = m_tr
    out[14] = f_ff
    out[15] = m_ff
    out[16] = f_br
    out[17] = m_br
    out[18] = ydot0
    out[19] = dydot0
    out[20] = root_rate
    out[21] = theta_dot
    out[22] = f_b
    out[23] = m_b
    out[24] = fbe
    out[25] = mbe
    out[26] = fte
    out[27] = mte
    out[28] = p_b
    out[29] = p_t
