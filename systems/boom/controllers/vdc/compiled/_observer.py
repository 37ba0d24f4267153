"""numba copy of :meth:`systems.boom.controllers.vdc.observer.BoomObserver.update` (with ``_fill``), for an observer already reset.

``observer_update(p, s, theta, gyro0, gyro1, gyro2, acc0_along, acc0_trans,
acc1_along, acc1_trans, acc2_along, acc2_trans, out)``: ``p``, ``s`` from
:func:`systems.boom.controllers.vdc.compiled.observer.pack_observer` (layouts there); the three IMUs
are scalar arguments (the accelerometer ones are ignored when the observer
does not use them).  ``s`` (``_v`` and the scratch) is advanced in place;
the estimate (:data:`systems.boom.controllers.vdc.compiled.observer.OBS_OUT`) is written to
``out[0:14]``.

The two matrix-vector products are ``np.dot(M, v, out)`` (numba calls
BLAS dgemv, as ``np.matmul`` does in the Python observer): with the
OpenBLAS builds of this environment the result is bit-identical to the
Python observer (a plain loop is not: it sums in another order), and it
writes into preallocated scratch, so a call allocates nothing.  The
scalar arithmetic is that of ``_fill`` operation by operation, no fastmath.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from systems.boom.controllers.vdc.compiled.observer import (
    P_ACC, P_AUX_COLS, P_AUX_OFF, P_AUX_ROWS, P_G, P_IMU_OFF, P_M_COLS, P_M_OFF, P_M_ROWS, P_NU, P_NW, P_NX,
    P_S_AUXOUT, P_S_AV, P_S_MOUT, P_SD,
)

__all__ = ["observer_update"]


@numba.njit(cache=True)
def _accel_remainders(p, s, i, th, ct, g, a0, a1, a2, a3, a4, a5):
    """The accelerometer pseudo-measurements of ``_fill``: s[i + 2k], s[i + 2k + 1] for IMU k."""
    nx = int(p[P_NX])
    nu = int(p[P_NU])
    nw = int(p[P_NW])
    r = int(p[P_AUX_ROWS])
    c = int(p[P_AUX_COLS])
    o = int(p[P_AUX_OFF])
    j_av = int(p[P_S_AV])
    j_q = int(p[P_S_AUXOUT])
    j = nx + nw  # ŵ_k starts here in v
    av = s[j_av:j_av + nx + nu]
    for m in range(nx):
        av[m] = s[m]
    for m in range(nu):
        av[nx + m] = s[j + m]
    q = s[j_q:j_q + r]
    np.dot(p[o:o + r * c].reshape((r, c)), av, q)
    n = 3
    thd = q[6 * n]
    thdd = q[6 * n + 1]
    imu = int(p[P_IMU_OFF])
    for k in range(n):
        radius = p[imu + 4 * k]
        dz = p[imu + 4 * k + 1]
        ca = p[imu + 4 * k + 2]
        sa = p[imu + 4 * k + 3]
        phi = q[6 * k]
        phid = q[6 * k + 1]
        v = q[6 * k + 3]
        vd = q[6 * k + 4]
        vdd = q[6 * k + 5]
        psi = th + phi
        sp = math.sin(phi)
        acc_t = radius * thdd + vdd
        cen = radius * thd * thd
        n_along = g * math.sin(psi) - ca * phi + acc_t * sp - cen - 2.0 * vd * thd - v * thdd
        psid = thd + phid
        n_trans = (
            g * (math.cos(psi) - ct)
            + sa * phi
            + acc_t * (math.cos(phi) - 1.0)
            + cen * sp
            - dz * psid * psid
            - v * thd * thd
        )
        if k == 0:
            s_along, s_trans = a0, a1
        elif k == 1:
            s_along, s_trans = a2, a3
        else:
            s_along, s_trans = a4, a5
        s[i + 2 * k] = s_along - n_along
        s[i + 2 * k + 1] = s_trans - n_trans


@numba.njit(cache=True)
def observer_update(p, s, theta, gyro0, gyro1, gyro2, acc0_along, acc0_trans, acc1_along, acc1_trans,
                    acc2_along, acc2_trans, out):
    """``BoomObserver.update`` (see the module docstring)."""
    nx = int(p[P_NX])
    nu = int(p[P_NU])
    nw = int(p[P_NW])
    k = nx + nw
    # -- _fill(v, k, meas, v[:nx]) --
    th = theta
    g = p[P_G]
    ct = math.cos(th)
    u = g * ct
    s[k] = u
    if nu == 2:
        s[k + 1] = u * (g * math.sin(th) - p[P_SD])
    i = k + nu
    s[i] = th
    s[i + 1] = gyro0
    s[i + 2] = gyro1
    s[i + 3] = gyro2
    if p[P_ACC] != 0.0:
        _accel_remainders(p, s, i + 4, th, ct, g, acc0_along, acc0_trans, acc1_along, acc1_trans,
                          acc2_along, acc2_trans)
    # -- out = M v; shift --
    r = int(p[P_M_ROWS])
    c = int(p[P_M_COLS])
    o = int(p[P_M_OFF])
    j_o = int(p[P_S_MOUT])
    mo = s[j_o:j_o + r]
    np.dot(p[o:o + r * c].reshape((r, c)), s[:c], mo)
    for m in range(nx):
        s[m] = mo[m]
    for m in range(nx, k):
        s[m] = s[m + nw]
    for m in range(r - nx):
        out[m] = mo[nx + m]
