"""The numba kernels of :mod:`hydraulics.compiled` (module-level, ``cache=True``).

Imported only by :mod:`hydraulics.compiled` when an actuator asks for the
compiled core: importing this module imports numba.  Each function is a
line-by-line copy of its pure-Python original in
:func:`hydraulics.actuator._build_core` (same operations in the same
order, so the same floats), which stays the reference.
"""

from __future__ import annotations

from math import exp, expm1, log1p, sqrt

import numba

from hydraulics.chamber import _G_CLOSED, _NEWTON_MAX_ITER, _NEWTON_RTOL

__all__ = ["chamber", "hydraulic_step"]


@numba.njit(cache=True)
def chamber(p0, p_port, g, q, r, h):
    # Line by line hydraulics.actuator._build_core.chamber.
    if g <= _G_CLOSED:
        return p0 + r * q * h
    e0 = p_port - p0
    s0 = sqrt(e0) if e0 >= 0.0 else -sqrt(-e0)
    a0 = s0 if s0 >= 0.0 else -s0
    aq = q if q >= 0.0 else -q
    if g * (a0 + sqrt(r * aq * h)) <= 1e-9 * aq:
        return p0 + r * (q + g * s0) * h
    kh = 0.5 * r * g * h
    s_star = -q / g
    if (s_star if s_star >= 0.0 else -s_star) <= 1e-12 * (a0 + kh):
        if a0 <= kh:
            return p_port
        s1 = s0 - kh if s0 > 0.0 else s0 + kh
        return p_port - s1 * (s1 if s1 >= 0.0 else -s1)
    if s_star > 0.0:
        big_s0, s_bal, sign = s0, s_star, 1.0
    else:
        big_s0, s_bal, sign = -s0, -s_star, -1.0
    tau = kh / s_bal
    if big_s0 >= 0.0:
        alpha = big_s0 / s_bal
        base = big_s0
    else:
        gamma = -big_s0 / s_bal
        tau_c = gamma - log1p(gamma)
        if tau >= tau_c:
            alpha = 0.0
            base = 0.0
            tau -= tau_c
        else:
            y_c = log1p(gamma)
            y = tau / gamma
            y2 = y_c - sqrt(2.0 * (tau_c - tau))
            if y2 > y:
                y = y2
            g1 = 1.0 + gamma
            for _ in range(_NEWTON_MAX_ITER):
                em = -expm1(-y)
                slope = g1 * (1.0 - em) - 1.0
                if slope <= 0.0:
                    y = y_c
                    break
                dy = (g1 * em - y - tau) / slope
                y -= dy
                if y > y_c:
                    y = y_c
                    break
                if (dy if dy >= 0.0 else -dy) <= _NEWTON_RTOL * y:
                    break
            s1 = sign * (big_s0 + (s_bal - big_s0) * -expm1(-y))
            return p_port - s1 * (s1 if s1 >= 0.0 else -s1)
    if tau <= 0.0:
        y = 0.0
    else:
        if alpha >= 1.0:
            y = tau / alpha
            y2 = tau + 1.0 - alpha
            if y2 > y:
                y = y2
        else:
            y = 2.0 * tau / (alpha + sqrt(alpha * alpha + 2.0 * (1.0 - alpha) * tau))
            if y > 1.0:
                y = tau + 1.0 - alpha
                if alpha > 0.0 and tau / alpha < y:
                    y = tau / alpha
        for _ in range(_NEWTON_MAX_ITER):
            em = -expm1(-y)
            dy = (alpha * em + (y - em) - tau) / (alpha * (1.0 - em) + em)
            y -= dy
            if (dy if dy >= 0.0 else -dy) <= _NEWTON_RTOL * y:
                break
    s1 = sign * (base + (s_bal - base) * -expm1(-y))
    return p_port - s1 * (s1 if s1 >= 0.0 else -s1)

@numba.njit(cache=True)
def hydraulic_step(prm, table, p_a, p_b, xv, vv, z, xf, y, u, x, xdot, dt):
    # Line by line the core of hydraulics.actuator._build_core without the entrained-air
    # passes; n = -1 in the result: the pump limit could bind, redo the step in Python.
    area_a, area_b, stroke = prm[0], prm[1], prm[2]
    v_a0, v_b0, beta = prm[3], prm[4], prm[5]
    p_s, p_r, p_relief, p_floor = prm[6], prm[7], prm[8], prm[9]
    q_max2, p_span = prm[10], prm[11]
    cp1, cn1, cp2, cn2, u_max = prm[12], prm[13], prm[14], prm[15], prm[16]
    spool = prm[17] != 0.0
    c_lv, c_lp, leak, p_sum = prm[18], prm[19], prm[20] != 0.0, prm[21]
    z_ss, inv_zss = prm[22], prm[23]
    k_cp, k_cn, k_fp, k_fn, k0 = prm[24], prm[25], prm[26], prm[27], prm[28]
    kv_pos, kv_neg, delta1 = prm[29], prm[30], prm[31]
    inv_thr = prm[32]
    n_max, n_min = int(prm[33]), int(prm[34])
    if u > u_max:
        u = u_max
    elif u < -u_max:
        u = -u_max
    xc0 = 0.0 if x < 0.0 else (stroke if x > stroke else x)
    x1 = x + xdot * dt
    xc1 = 0.0 if x1 < 0.0 else (stroke if x1 > stroke else x1)
    vel = (xc1 - xc0) / dt
    c = table[1]
    n = n_min
    if spool:
        dxv = c[0] * xv + c[1] * vv + c[2] * u - xv
        if dxv < 0.0:
            dxv = -dxv
        m = 1 + int(dxv * inv_thr)
        if m > n:
            n = m if m < n_max else n_max
    if n > 1:
        h = dt / n
        c = table[n]
    else:
        h = dt
    a11, a12, b1, a21, a22, b2, m1, m2, m3 = c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7], c[8]
    vol_oa = vol_ob = vol_la = vol_lb = vol_ca = vol_cb = 0.0
    q_disp_a = -area_a * vel
    q_disp_b = area_b * vel
    p_s_eff = p_s
    for i in range(n):
        if spool:
            xm = m1 * xv + m2 * vv + m3 * u
            xv, vv = a11 * xv + a12 * vv + b1 * u, a21 * xv + a22 * vv + b2 * u
            if xm > u_max:
                xm = u_max
            elif xm < -u_max:
                xm = -u_max
        else:
            xm = u
            xv = u
        xmid = xc0 + vel * (i + 0.5) * h
        q_a = q_disp_a
        q_b = q_disp_b
        if leak:
            la = c_lv * (p_sum - 2.0 * p_a) - c_lp * (p_a - p_b)
            lb = c_lv * (p_sum - 2.0 * p_b) + c_lp * (p_a - p_b)
            q_a += la
            q_b += lb
            vol_la += la * h
            vol_lb += lb * h
        v_a = v_a0 + area_a * xmid
        v_b = v_b0 - area_b * xmid
        r_a = beta / v_a
        r_b = beta / v_b
        if xm > 0.0:
            g_a = cp1 * xm
            g_b = cn2 * xm
            pb1 = chamber(p_b, p_r, g_b, q_b, r_b, h)
            if g_a * g_a * p_span > q_max2:
                return (p_a, p_b, xv, vv, z, xf, y, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1)
            pa1 = chamber(p_a, p_s, g_a, q_a, r_a, h)
        elif xm < 0.0:
            g_a = -cn1 * xm
            g_b = -cp2 * xm
            pa1 = chamber(p_a, p_r, g_a, q_a, r_a, h)
            if g_b * g_b * p_span > q_max2:
                return (p_a, p_b, xv, vv, z, xf, y, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1)
            pb1 = chamber(p_b, p_s, g_b, q_b, r_b, h)
        else:
            pa1 = p_a + r_a * q_a * h
            pb1 = p_b + r_b * q_b * h
        vol_oa += (pa1 - p_a) / r_a - q_a * h
        vol_ob += (pb1 - p_b) / r_b - q_b * h
        if pa1 > p_relief:
            vol_ca -= (pa1 - p_relief) / r_a
            pa1 = p_relief
        elif pa1 < p_floor:
            vol_ca += (p_floor - pa1) / r_a
            pa1 = p_floor
        if pb1 > p_relief:
            vol_cb -= (pb1 - p_relief) / r_b
            pb1 = p_relief
        elif pb1 < p_floor:
            vol_cb += (p_floor - pb1) / r_b
            pb1 = p_floor
        p_a = pa1
        p_b = pb1
        p_s_eff = p_s
    if spool and -1e-12 < xv - u < 1e-12 and -1e-9 < vv < 1e-9:
        xv, vv = u, 0.0
    dx = xdot * dt
    if dx > 0.0:
        z = z_ss + (z - z_ss) * exp(-dx * inv_zss)
    elif dx < 0.0:
        z = -z_ss + (z + z_ss) * exp(dx * inv_zss)
    axd = xdot if xdot >= 0.0 else -xdot
    xf = axd + (xf - axd) * c[9]
    if -1e-15 < xf - axd < 1e-15:
        xf = axd
    y += dx
    if y > z_ss:
        y = z_ss
    elif y < -z_ss:
        y = -z_ss
    f_p = area_a * p_a - area_b * p_b
    t = delta1 * xf
    lam = 1.0 / (1.0 + t * t * t)
    if z > 0.0:
        f_coul = k_cp if z >= z_ss else k_cp * z * inv_zss
    elif z < 0.0:
        f_coul = -k_cn if -z >= z_ss else k_cn * z * inv_zss
    else:
        f_coul = 0.0
    f_pre = (k_fp if y > 0.0 else k_fn) * y * inv_zss
    if xdot > 0.0:
        f_visc = kv_pos * xdot
    elif xdot < 0.0:
        f_visc = kv_neg * xdot
    else:
        f_visc = 0.0
    f_f = (1.0 - lam) * (f_coul + k0 + f_visc) + lam * f_pre
    return (p_a, p_b, xv, vv, z, xf, y, f_p - f_f, f_p, f_f, vol_oa, vol_ob, vol_la,
            vol_lb, vol_ca, vol_cb, p_s_eff, n)
