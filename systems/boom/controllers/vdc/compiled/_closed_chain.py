"""numba copy of the closed chain's path through :meth:`systems.boom.controllers.vdc.controller.VDCController.step`.

``kin.state`` (eq. 5.32-5.39), ``^Tcc F_r = ^Tcc U_B3 [0, f_B, m_B]``
(5.29-5.31), ``chain.required`` (5.84-5.115), and with ``compute_vpf``
``chain.actual`` (5.49-5.62) and :func:`systems.boom.controllers.vdc.closed_chain.chain_vpfs`
(eq. 3.16), from the constants packed by
:func:`systems.boom.controllers.vdc.compiled.closed_chain.pack_chain`.

Every expression is the one of :mod:`systems.boom.controllers.vdc.kinematics`,
:mod:`systems.boom.controllers.vdc.closed_chain` and :mod:`vdc.planar`, in the same order (no
fastmath, no reassociation), so the floats are the same as the Python
objects' (the tests check ``==``).  The frames that the Python code builds
from zeros (``{Bcc}``, ``{B1}``, ``{B2}``) are computed from the same zeros,
not simplified, so that signed zeros and NaN/inf propagate alike.

Stateless: the kernels read ``p`` and write only ``out``; nothing is
allocated per call.
"""

from __future__ import annotations

import math

import numba

from systems.boom.controllers.vdc.compiled.closed_chain import (
    P_B1_ANGLE,
    P_B3_UNIT,
    P_B11_T1,
    P_DSQ,
    P_G,
    P_K_ANY,
    P_K_B1,
    P_K_B11,
    P_K_B21,
    P_K_B22,
    P_L1,
    P_L1L2,
    P_L2,
    P_LSQ,
    P_PHI_Q,
    P_SIN_GAMMA_MIN,
    P_TCC_B3,
    P_THETA_B1,
    P_THETA_B11,
    P_THETA_B21,
    P_THETA_B22,
    P_X0,
)

_HALF_PI = 0.5 * math.pi
_PI = math.pi

# out[] indices, the order of systems.boom.controllers.vdc.compiled.closed_chain.CHAIN_OUT
O_F_CR = 0
O_ALPHA1 = 1
O_ALPHA2 = 2
O_ETA = 3  # 3, 4, 5
O_F_TCC = 6  # 6, 7, 8
O_F_C_MODEL = 9
O_VPF = 10  # 10 .. 18: bcc, b1, b11, t1, b2, b21, b22, t2, tcc
N_OUT = 19


@numba.njit(cache=True)
def chain_state(p, theta):
    """``ClosedChainKinematics.state(theta)`` as the 18-tuple of :class:`systems.boom.controllers.vdc.kinematics.ChainState`.

    ``(theta, q, x, c, q1, q2, cos_q, sin_q, cos_q1, sin_q1, cos_q2, sin_q2,
    dx_dq, dq1_dq, dq2_dq, d2x_dq2, d2q1_dq2, d2q2_dq2)``.  Raises
    ValueError if ``q = Φ_q + θ`` is not in (-π, 0).
    """
    q = p[P_PHI_Q] + theta
    if not -_PI < q < 0.0:
        raise ValueError("theta gives q outside (-pi, 0): singular closed chain")
    l1 = p[P_L1]
    l2 = p[P_L2]
    l1l2 = p[P_L1L2]
    dsq = p[P_DSQ]
    cq = math.cos(q)
    sq = math.sin(q)
    c2 = p[P_LSQ] + 2.0 * l1l2 * cq
    c = math.sqrt(c2)  # eq. 5.34: x + x0
    cq1 = (c2 + dsq) / (2.0 * c * l1)
    cq2 = (c2 - dsq) / (2.0 * c * l2)
    q1 = -math.acos(cq1)
    q2 = -math.acos(cq2)
    sq1 = math.sin(q1)
    sq2 = math.sin(q2)
    kx = -l1l2 * sq / c  # eq. 5.37
    k1 = -(c - l1 * cq1) / (c * l1 * sq1) * kx  # eq. 5.38
    k2 = -(c - l2 * cq2) / (c * l2 * sq2) * kx  # eq. 5.39
    d2q1 = kx * (k2 - k1) / c
    return (theta, q, c - p[P_X0], c, q1, q2, cq, sq, cq1, sq1, cq2, sq2,
            kx, k1, k2, -c * k1 * k2, d2q1, -d2q1)  # fmt: skip


@numba.njit(cache=True)
def kin_state(p, theta):
    """``(x, dx_dq, d2x_dq2)`` of ``ClosedChainKinematics.state(theta)`` (what the controller uses)."""
    st = chain_state(p, theta)
    return st[2], st[12], st[15]


@numba.njit(cache=True)
def _tf(c, s, rx, ry, fx, fy, mz):
    """:func:`vdc.planar.transform_force` with ``t = (c, s, rx, ry)``."""
    ax = c * fx - s * fy
    ay = s * fx + c * fy
    return ax, ay, mz + rx * ay - ry * ax


@numba.njit(cache=True)
def _rp(p, i, ax, ay, al, omega, vx, vy, wr, angle):
    """:func:`vdc.planar.regressor_product` with ``^A g = gravity_in_frame(angle)`` and Θ_A at ``p[i:i+6]``."""
    g = p[P_G]
    g0 = g * math.sin(angle)
    g1 = g * math.cos(angle)
    m = p[i]
    mrx = p[i + 1]
    mry = p[i + 2]
    mrx2 = p[i + 3]
    mry2 = p[i + 4]
    izz = p[i + 5]
    y11 = ax - omega * vy + g0
    y21 = ay + omega * vx + g1
    wwr = omega * wr
    return (
        y11 * m - wwr * mrx - al * mry,
        y21 * m + al * mrx - wwr * mry,
        y21 * mrx - y11 * mry + al * (mrx2 + mry2 + izz),
    )


@numba.njit(cache=True)
def _add_k(p, i, f0, f1, f2, vr0, vr1, vr2, v0, v1, v2):
    """:func:`systems.boom.controllers.vdc.closed_chain._add_k` with K_A at ``p[i:i+3]``."""
    return (f0 + p[i] * (vr0 - v0), f1 + p[i + 1] * (vr1 - v1), f2 + p[i + 2] * (vr2 - v2))


@numba.njit(cache=True)
def _load_distribution(p, fx, fy, q2):
    """:func:`systems.boom.controllers.vdc.closed_chain.load_distribution`."""
    if fx != 0.0:
        beta = math.atan(fy / fx)  # 5.66
    elif fy != 0.0:
        beta = _HALF_PI if fy > 0.0 else -_HALF_PI
    else:
        beta = 0.0
    aq2 = abs(q2)
    if beta >= 0.0:
        gamma = aq2  # 5.67
        sin_gamma = math.sin(gamma)  # 5.68
        if abs(sin_gamma) < p[P_SIN_GAMMA_MIN]:
            return 0.5, 0.5
        th = gamma - beta  # 5.69
        a1 = math.cos(beta) * math.sin(th) / sin_gamma  # 5.70
        a2 = math.cos(th) * math.sin(beta) / sin_gamma  # 5.71
    else:
        gamma = -aq2
        sin_gamma = math.sin(gamma)
        if abs(sin_gamma) < p[P_SIN_GAMMA_MIN]:
            return 0.5, 0.5
        th = -_PI - gamma - beta  # 5.72
        a1 = math.cos(beta) * math.sin(th) / sin_gamma  # 5.73
        a2 = math.cos(th) * math.sin(beta) / sin_gamma  # 5.74
    return a1, a2


@numba.njit(cache=True)
def _net_forces(p, st, a, ww, thd, wr, use_k):
    """``ClosedChainModel.net_forces`` for one of the controller's two calls.

    ``dv = frame_accelerations(st, thd, wr, a)`` (``ww = thd * wr``),
    ``v = frame_velocities(st, thd)`` and ``v_model = frame_velocities(st, wr)``:
    ``wr = θ̇_r, a = θ̈_r`` with ``use_k`` for ``required``, ``wr = θ̇, a = θ̈``
    without for ``actual``.  Returns the 12 floats of NetForces (b1, b11, b21, b22)
    and the velocities (v, v_model) of {B11}, {B21}, {B22} that the caller needs.
    """
    c = st[3]
    kx = st[12]
    k1 = st[13]
    d2x = st[15]
    d2q1 = st[16]
    b1_angle = p[P_B1_ANGLE]
    ang_b1 = b1_angle
    ang_b11 = b1_angle + st[1]
    ang_b21 = b1_angle + st[4]
    # frame_accelerations
    q1dd = k1 * a + d2q1 * ww
    dv22_0 = kx * a + d2x * ww
    dv22_1 = c * q1dd + kx * k1 * ww
    # frame_velocities (actual, theta_dot) and (model, wr)
    q1d = k1 * thd
    v22_0 = kx * thd
    v22_1 = c * q1d
    q1d_r = k1 * wr
    vr22_0 = kx * wr
    vr22_1 = c * q1d_r
    f1 = _rp(p, P_THETA_B1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, ang_b1)
    f11 = _rp(p, P_THETA_B11, 0.0, 0.0, a, thd, 0.0, 0.0, wr, ang_b11)
    f21 = _rp(p, P_THETA_B21, 0.0, 0.0, q1dd, q1d, 0.0, 0.0, q1d_r, ang_b21)
    f22 = _rp(p, P_THETA_B22, dv22_0, dv22_1, q1dd, q1d, vr22_0, vr22_1, q1d_r, ang_b21)
    if use_k and p[P_K_ANY] != 0.0:
        f1 = _add_k(p, P_K_B1, f1[0], f1[1], f1[2], 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        f11 = _add_k(p, P_K_B11, f11[0], f11[1], f11[2], 0.0, 0.0, wr, 0.0, 0.0, thd)
        f21 = _add_k(p, P_K_B21, f21[0], f21[1], f21[2], 0.0, 0.0, q1d_r, 0.0, 0.0, q1d)
        f22 = _add_k(p, P_K_B22, f22[0], f22[1], f22[2], vr22_0, vr22_1, q1d_r, v22_0, v22_1, q1d)
    return f1, f11, f21, f22


@numba.njit(cache=True)
def _distribute(p, st, fx, fy, mz, f1, f11, f21, f22):
    """:func:`systems.boom.controllers.vdc.closed_chain.distribute_forces` (with :func:`internal_force`) at ``transforms(st)``.

    Returns ``(t1, t2, b11, b1, b22, b21, b2, bcc, eta, a1, a2)`` (Vec3 tuples, then floats);
    ``^Tcc F`` is ``(fx, fy, mz)`` and ``f_c = b22[0]``.
    """
    c = st[3]
    cq, sq = st[6], st[7]
    cq1, sq1 = st[8], st[9]
    cq2, sq2 = st[10], st[11]
    l1 = p[P_L1]
    # ChainTransforms
    c1 = p[P_B11_T1]  # b11_t1
    s1 = p[P_B11_T1 + 1]
    rx1 = p[P_B11_T1 + 2]
    ry1 = p[P_B11_T1 + 3]
    # b1_b11 = (cq, sq, 0, 0); b2_b21 = (cq1, sq1, -l1, 0); b21_b22 = (1, 0, c, 0);
    # b22_t2 = (cq2, sq2, 0, 0); b21_t2 = (cq2, sq2, c, 0)
    a1, a2 = _load_distribution(p, fx, fy, st[5])
    # internal_force (5.75-5.80)
    c2, s2, rx2, ry2 = cq2, sq2, c, 0.0
    eta_z = a2 * mz  # 5.75
    f_eta_y6 = -f11[2] - a1 * _tf(c1, s1, rx1, ry1, fx, fy, mz)[2]  # 5.76
    eta_y = (f_eta_y6 - eta_z) / (rx1 * c1 + ry1 * s1)  # 5.77
    f_eta_x6 = (
        f21[2]
        + _tf(1.0, 0.0, c, 0.0, f22[0], f22[1], f22[2])[2]
        + a2 * _tf(c2, s2, rx2, ry2, fx, fy, mz)[2]
    )  # 5.78
    u62 = rx2 * c2 + ry2 * s2
    u61 = rx2 * s2 - ry2 * c2
    eta_x = (f_eta_x6 - eta_z - u62 * eta_y) / u61  # 5.79
    ex, ey, ez = eta_x, eta_y, eta_z
    t1 = (a1 * fx + ex, a1 * fy + ey, a1 * mz + ez)
    t2 = (a2 * fx - ex, a2 * fy - ey, a2 * mz - ez)
    g = _tf(c1, s1, rx1, ry1, t1[0], t1[1], t1[2])
    s = f11
    b11 = (s[0] + g[0], s[1] + g[1], s[2] + g[2])
    g = _tf(cq, sq, 0.0, 0.0, b11[0], b11[1], b11[2])
    s = f1
    b1 = (s[0] + g[0], s[1] + g[1], s[2] + g[2])
    g = _tf(cq2, sq2, 0.0, 0.0, t2[0], t2[1], t2[2])
    s = f22
    b22 = (s[0] + g[0], s[1] + g[1], s[2] + g[2])
    g = _tf(1.0, 0.0, c, 0.0, b22[0], b22[1], b22[2])
    s = f21
    b21 = (s[0] + g[0], s[1] + g[1], s[2] + g[2])
    b2 = _tf(cq1, sq1, -l1, 0.0, b21[0], b21[1], b21[2])
    bcc = (b1[0] + b2[0], b1[1] + b2[1], b1[2] + b2[2])
    return t1, t2, b11, b1, b22, b21, b2, bcc, (ex, ey, ez), a1, a2


@numba.njit(cache=True)
def _vpf(vr0, vr1, vr2, v0, v1, v2, fr, f):
    """:func:`vdc.planar.virtual_power_flow`."""
    return (vr0 - v0) * (fr[0] - f[0]) + (vr1 - v1) * (fr[1] - f[1]) + (vr2 - v2) * (fr[2] - f[2])


@numba.njit(cache=True)
def chain_step(p, th, thd, thdd, qd_r, qdd_r, f_b, m_b, f_b_est, m_b_est, compute_vpf, out):
    """The closed chain of one controller sample; writes :data:`CHAIN_OUT` into ``out[0:19]``.

    Parameters
    ----------
    p : float64 array
        :func:`systems.boom.controllers.vdc.compiled.closed_chain.pack_chain`.
    th, thd, thdd : float
        Measured (clamped) θ, θ̇ and the θ̈ estimate (θ̈ only for the VPFs).
    qd_r, qdd_r : float
        Required q̇_r, q̈_r.
    f_b, m_b : float
        Root force / moment of the flexible link (eq. 5.27-5.28).
    f_b_est, m_b_est : float
        Their observer-based estimates (VPFs only).
    compute_vpf : bool
        ``VDCOptions.compute_vpf``; False: ``f_c_model`` and the VPFs are 0.0.
    out : float64 array
        At least 19 entries.
    """
    st = chain_state(p, th)
    tb = P_TCC_B3
    tc, ts, trx, tr_y = p[tb], p[tb + 1], p[tb + 2], p[tb + 3]
    # 5.29, 5.31
    fx, fy, mz = _tf(tc, ts, trx, tr_y, 0.0, f_b, m_b)
    # chain.required
    fr1, fr11, fr21, fr22 = _net_forces(p, st, qdd_r, thd * qd_r, thd, qd_r, True)
    rt1, rt2, rb11, rb1, rb22, rb21, rb2, rbcc, reta, ra1, ra2 = _distribute(
        p, st, fx, fy, mz, fr1, fr11, fr21, fr22
    )
    out[O_F_CR] = rb22[0]
    out[O_ALPHA1] = ra1
    out[O_ALPHA2] = ra2
    out[O_ETA] = reta[0]
    out[O_ETA + 1] = reta[1]
    out[O_ETA + 2] = reta[2]
    out[O_F_TCC] = fx
    out[O_F_TCC + 1] = fy
    out[O_F_TCC + 2] = mz
    if not compute_vpf:
        for j in range(O_F_C_MODEL, N_OUT):
            out[j] = 0.0
        return
    # chain.actual
    ex, ey, ez = _tf(tc, ts, trx, tr_y, 0.0, f_b_est, m_b_est)  # 5.30
    f1, f11, f21, f22 = _net_forces(p, st, thdd, thd * thd, thd, thd, False)
    t1, t2, b11, b1, b22, b21, b2, bcc, _eta, _a1, _a2 = _distribute(p, st, ex, ey, ez, f1, f11, f21, f22)
    out[O_F_C_MODEL] = b22[0]
    # chain_vpfs: frame velocities v_r (at qd_r) and v (at thd)
    c = st[3]
    kx = st[12]
    k1 = st[13]
    l2 = p[P_L2]
    q1d = k1 * thd
    q1d_r = k1 * qd_r
    tv1 = l2 * thd
    tvr1 = l2 * qd_r
    i = O_VPF
    out[i] = _vpf(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, rbcc, bcc)
    out[i + 1] = _vpf(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, rb1, b1)
    out[i + 2] = _vpf(0.0, 0.0, qd_r, 0.0, 0.0, thd, rb11, b11)
    out[i + 3] = _vpf(0.0, tvr1, qd_r, 0.0, tv1, thd, rt1, t1)
    out[i + 4] = _vpf(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, rb2, b2)
    out[i + 5] = _vpf(0.0, 0.0, q1d_r, 0.0, 0.0, q1d, rb21, b21)
    out[i + 6] = _vpf(kx * qd_r, c * q1d_r, q1d_r, kx * thd, c * q1d, q1d, rb22, b22)
    out[i + 7] = _vpf(0.0, tvr1, qd_r, 0.0, tv1, thd, rt2, t2)
    out[i + 8] = _vpf(0.0, tvr1, qd_r, 0.0, tv1, thd, (fx, fy, mz), (ex, ey, ez))
