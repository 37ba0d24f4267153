"""numba kernels of the trajectories and the reference generator (layouts: :mod:`systems.boom.controllers.vdc.compiled.trajectory`).

Line-by-line copies of :meth:`vdc.trajectory.CubicPath.derivatives`,
:meth:`vdc.trajectory.SmoothPath.derivatives`,
:meth:`vdc.trajectory.Sine.evaluate` and
:meth:`systems.boom.controllers.vdc.reference.ReferenceGenerator.step` (same operations, same order).
"""

from __future__ import annotations

import math

import numba

_ROWS = 9
_ROW_LEN = 57
_SINE = 63


@numba.njit(cache=True)
def _poly(tp, k, tau):
    """Horner over row k of a SmoothPath's coefficients (``for a in reversed(row)``)."""
    n = int(tp[_ROW_LEN + k])
    acc = 0.0
    for i in range(n - 1, -1, -1):
        acc = acc * tau + tp[_ROWS + 8 * k + i]
    return acc


@numba.njit(cache=True)
def path_derivatives(tp, t):
    """``(q, q̇, q̈, q⁽³⁾, q⁽⁴⁾, q⁽⁵⁾)`` of the path at t (``path.derivatives(t, 5)``)."""
    t0 = tp[1]
    tf = tp[2]
    if tp[0] == 1.0:  # CubicPath.evaluate, then derivatives' third
        if t < t0:
            q, v, a = tp[3], 0.0, 0.0
        elif t > tf:
            q, v, a = tp[4], 0.0, 0.0
        else:
            tau = t - t0
            a1 = tp[5]
            a2 = tp[6]
            a3 = tp[7]
            q = tp[3] + tau * (a1 + tau * (a2 + tau * a3))
            v = a1 + tau * (2.0 * a2 + 3.0 * tau * a3)
            a = 2.0 * a2 + 6.0 * tau * a3
        j = 6.0 * tp[7] if (t0 <= t and t <= tf) else 0.0
        return q, v, a, j, 0.0, 0.0
    # SmoothPath.derivatives(t, 5)
    if t <= t0 or t >= tf:
        return (tp[3] if t <= t0 else tp[4]), 0.0, 0.0, 0.0, 0.0, 0.0
    tau = t - t0
    nd = int(tp[8])
    d0 = _poly(tp, 0, tau) if nd > 0 else 0.0
    d1 = _poly(tp, 1, tau) if nd > 1 else 0.0
    d2 = _poly(tp, 2, tau) if nd > 2 else 0.0
    d3 = _poly(tp, 3, tau) if nd > 3 else 0.0
    d4 = _poly(tp, 4, tau) if nd > 4 else 0.0
    d5 = _poly(tp, 5, tau) if nd > 5 else 0.0
    return d0 + tp[3], d1, d2, d3, d4, d5


@numba.njit(cache=True)
def sine_evaluate(tp, t):
    """``Sine.evaluate(t)`` (zeros without a sine)."""
    if tp[_SINE] == 0.0:
        return 0.0, 0.0, 0.0
    tau = t - tp[_SINE + 3]
    if tau <= 0.0:
        return 0.0, 0.0, 0.0
    w = tp[_SINE + 2]
    a = tp[_SINE + 1]
    sn = math.sin(w * tau)
    cs = math.cos(w * tau)
    p = a * sn
    v = a * w * cs
    acc = -a * w * w * sn
    tr = tp[_SINE + 4]
    if tau >= tr:
        return p, v, acc
    s = tau / tr
    s2 = s * s
    e = s2 * s * (10.0 + s * (-15.0 + 6.0 * s))
    de = 30.0 * s2 * (1.0 + s * (-2.0 + s)) / tr
    dde = 60.0 * s * (1.0 + s * (-3.0 + 2.0 * s)) / (tr * tr)
    return e * p, e * v + de * p, e * acc + 2.0 * de * v + dde * p


@numba.njit(cache=True)
def trajectory_evaluate(tp, t):
    """``Trajectory.evaluate(t)``: path plus sine."""
    q, v, a, _, _, _ = path_derivatives(tp, t)
    if tp[_SINE] == 0.0:
        return q, v, a
    sq, sv, sa = sine_evaluate(tp, t)
    return q + sq, v + sv, a + sa


@numba.njit(cache=True)
def reference_step(rp, rs, tp, t):
    """``ReferenceGenerator.step(t)``: (θ_c, θ̇_c, θ̈_c, θ_path, y, ẏ, ÿ, φ, φ̇, φ̈); advances ``rs``."""
    if rp[12] != 0.0:  # _command with the path inversion
        q, v, a, j, s, c = path_derivatives(tp, t)
        k1 = rp[0]
        k2 = rp[1]
        th = q + k1 * a - k2 * j
        thd = v + k1 * j - k2 * s
        thdd = a + k1 * s - k2 * c
    else:
        q, v, a, _, _, _ = path_derivatives(tp, t)
        th, thd, thdd = q, v, a
    if tp[_SINE] != 0.0:
        sq, sv, sa = sine_evaluate(tp, t)
        th, thd, thdd, q = th + sq, thd + sv, thdd + sa, q + sq
    w = rp[9]
    zeta = rp[10]
    c = rp[11]
    if rs[3] == 0.0:
        rs[0] = -c * thdd
        rs[1] = 0.0
    else:
        u2 = rs[2] + thdd
        z = rs[0]
        zd = rs[1]
        rs[0] = rp[3] * z + rp[4] * zd + rp[7] * u2
        rs[1] = rp[5] * z + rp[6] * zd + rp[8] * u2
    rs[2] = thdd
    rs[3] = 1.0
    z = rs[0]
    zd = rs[1]
    zdd = -2.0 * zeta * w * zd - w * w * z - w * w * c * thdd
    r = rp[2]
    return th, thd, thdd, q, z, zd, zdd, r * z, r * zd, r * zdd
