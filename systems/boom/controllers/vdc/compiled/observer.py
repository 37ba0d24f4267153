"""Packing of :class:`systems.boom.controllers.vdc.observer.BoomObserver` for the numba kernel :func:`systems.boom.controllers.vdc.compiled._observer.observer_update`.

Pure Python (no numba).  :func:`pack_observer` turns an observer that has
been :meth:`~systems.boom.controllers.vdc.observer.BoomObserver.reset` (the reset itself stays in
Python) into two float64 vectors:

``p`` (constants)
    a header of :data:`P_HDR` entries (dimensions, offsets, g, the axial
    design acceleration; integers stored as floats; index constants
    ``P_*``), then the row-major matrix ``_m`` (``P_M_ROWS`` × ``P_M_COLS``
    at ``P_M_OFF``), the row-major ``_aux`` (``P_AUX_ROWS`` ×
    ``P_AUX_COLS`` at ``P_AUX_OFF``; 0 × 0 without accelerometers) and the
    IMU constants ``(radius, dz, g cos θ_d, g sin θ_d)`` per IMU (at
    ``P_IMU_OFF``, 4 × n_imu).  Length ``P_HDR + rows·cols(_m) +
    rows·cols(_aux) + 4 n_imu``: 18 + 26·24 + 0 + 12 = 654 for the default
    observer, 18 + 26·36 + 20·14 + 12 = 1246 with the accelerometers (1329
    with the tip-force state too).
``s`` (state and scratch)
    ``s[0:nv]`` is a copy of ``_v`` = ``[x̂_{k-1}; ŵ_{k-1}; ŵ_k]``
    (nv = nx + 2 nw: 24 default, 36 with the accelerometers); the rest is
    work space the kernel overwrites each call (so that it allocates
    nothing): the accelerometer model's input (nx + nu, at ``p[P_S_AV]``),
    its output (``P_AUX_ROWS``, at ``p[P_S_AUXOUT]``) and ``M v``
    (``P_M_ROWS``, at ``p[P_S_MOUT]``).  Length ``p[P_S_LEN]``: 64 default,
    96 with the accelerometers (99 with the tip-force state).

The kernel writes the estimate's floats (:data:`OBS_OUT`, the
:class:`systems.boom.controllers.vdc.observer.ObserverEstimate` fields after ``t_s``, the tuples
flattened) into ``out[0:OBS_N]``; the first six are what the controller
uses (:func:`systems.boom.controllers.vdc.controller.tip_from_estimate`).

Supported: :class:`BoomObserver` itself (not a subclass such as
:class:`systems.boom.controllers.vdc.observer.load.LoadAwareObserver`) with three IMUs, with or
without the accelerometers, one or two gravity inputs, with or without
gyro-bias and tip-force states.  Anything else raises
``NotImplementedError``.
"""

from __future__ import annotations

import numpy as np

from systems.boom.controllers.vdc.observer.runtime import BoomObserver, ObserverEstimate

__all__ = ["OBS_N", "OBS_OUT", "estimate_from_out", "pack_observer", "unpack_observer_state"]

#: The kernel's gyro / accelerometer arguments are three scalars each.
N_IMU = 3
#: Names of the kernel's outputs, in order.
OBS_OUT: tuple[str, ...] = (
    "tip_deflection_m", "tip_slope_rad", "tip_deflection_rate_m_s", "tip_slope_rate_rad_s",
    "theta_rad", "theta_rate_rad_s", "theta_accel_rad_s2",
    "gyro_rad_s_1", "gyro_rad_s_2", "gyro_rad_s_3",
    "gyro_bias_rad_s_1", "gyro_bias_rad_s_2", "gyro_bias_rad_s_3",
    "tip_force_n",
)
OBS_N = len(OBS_OUT)  # 14 = 7 + 2 n_imu + 1

# -- header of p ------------------------------------------------------------------------------
P_NX = 0  #: states
P_NU = 1  #: gravity inputs (1 or 2)
P_NW = 2  #: ŵ entries (inputs + measurements)
P_NIMU = 3
P_ACC = 4  #: accelerometers used (1.0 / 0.0)
P_G = 5  #: gravity (m/s²)
P_SD = 6  #: g sin θ_d (the axial design acceleration)
P_M_ROWS = 7
P_M_COLS = 8
P_M_OFF = 9
P_AUX_ROWS = 10
P_AUX_COLS = 11
P_AUX_OFF = 12
P_IMU_OFF = 13
P_S_AV = 14  #: offsets in s of the scratch areas, and the length of s
P_S_AUXOUT = 15
P_S_MOUT = 16
P_S_LEN = 17
P_HDR = 18


def pack_observer(obs: BoomObserver) -> tuple[np.ndarray, np.ndarray]:
    """``(p, s)`` of a reset :class:`BoomObserver` in its current state (see the module docstring)."""
    if type(obs) is not BoomObserver:
        raise NotImplementedError(f"only BoomObserver itself is ported, got {type(obs).__name__}")
    if obs._n_imu != N_IMU:
        raise NotImplementedError(f"the kernel takes {N_IMU} IMUs, this observer has {obs._n_imu}")
    if obs._nu not in (1, 2):
        raise NotImplementedError(f"{obs._nu} gravity inputs")
    if obs._last is None:
        raise RuntimeError("reset the observer (in Python) before packing it")
    nx, nu, nw = obs._nx, obs._nu, obs._nw
    m = np.ascontiguousarray(obs._m, dtype=np.float64)
    if m.shape != (nx + OBS_N, nx + 2 * nw):
        raise NotImplementedError(f"unexpected observer matrix shape {m.shape}")
    acc = bool(obs._acc)
    if acc:
        aux = np.ascontiguousarray(obs._aux, dtype=np.float64)
        if aux.shape != (6 * N_IMU + 2, nx + nu) or len(obs._imu) != N_IMU:
            raise NotImplementedError(f"unexpected accelerometer model shape {aux.shape}")
        imu = np.array(obs._imu, dtype=np.float64).ravel()
    else:
        aux = np.zeros((0, 0))
        imu = np.zeros(4 * N_IMU)
    nv = nx + 2 * nw
    hdr = np.zeros(P_HDR)
    hdr[P_NX] = nx
    hdr[P_NU] = nu
    hdr[P_NW] = nw
    hdr[P_NIMU] = N_IMU
    hdr[P_ACC] = 1.0 if acc else 0.0
    hdr[P_G] = obs._g
    hdr[P_SD] = obs._sd
    hdr[P_M_ROWS], hdr[P_M_COLS] = m.shape
    hdr[P_M_OFF] = P_HDR
    hdr[P_AUX_ROWS], hdr[P_AUX_COLS] = aux.shape
    hdr[P_AUX_OFF] = P_HDR + m.size
    hdr[P_IMU_OFF] = P_HDR + m.size + aux.size
    hdr[P_S_AV] = nv
    hdr[P_S_AUXOUT] = nv + nx + nu
    hdr[P_S_MOUT] = nv + nx + nu + aux.shape[0]
    hdr[P_S_LEN] = nv + nx + nu + aux.shape[0] + m.shape[0]
    p = np.concatenate([hdr, m.ravel(), aux.ravel(), imu])
    s = np.zeros(int(hdr[P_S_LEN]))
    s[:nv] = obs._v
    return p, s


def unpack_observer_state(obs: BoomObserver, p: np.ndarray, s: np.ndarray, t_s: float, out: np.ndarray) -> None:
    """Write the kernel's state back into ``obs`` (``_v`` and the last estimate, at time ``t_s``)."""
    nv = int(p[P_S_AV])
    obs._v[:] = s[:nv]
    obs._last = estimate_from_out(t_s, out)


def estimate_from_out(t_s: float, out: np.ndarray) -> ObserverEstimate:
    """The :class:`ObserverEstimate` the kernel's ``out`` stands for."""
    o = [float(v) for v in out[:OBS_N]]
    n = N_IMU
    return ObserverEstimate(t_s, o[0], o[1], o[2], o[3], o[4], o[5], o[6],
                            tuple(o[7:7 + n]), tuple(o[7 + n:7 + 2 * n]), o[7 + 2 * n])
