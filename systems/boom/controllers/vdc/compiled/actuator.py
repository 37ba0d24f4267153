"""Packing of :class:`systems.boom.controllers.vdc.actuator.ActuatorController` for the kernel :func:`systems.boom.controllers.vdc.compiled._actuator.actuator_step`.

Pure Python (no numba).  :func:`pack_actuator` turns a controller, in
whatever state it is (fresh, reset, mid-run, after ``set_parameters``),
into two float64 vectors:

``p`` (constants, length :data:`P_LEN`)
    the valve model (``vm``), the parameters ``set_parameters`` may have
    changed (θ_f, 1/β, flow areas), K_Fp, K_x, h, the friction parameters,
    the switches (0.0 / 1.0) and the filter constants; index constants
    ``P_*`` below.
``s`` (state, length :data:`S_LEN`)
    the friction state z, x̃, the seven GMA filters (2 slots each, layout
    of :mod:`systems.boom.controllers.vdc.compiled._filters`; the slots of a filter that is switched
    off stay unused) and the eq. 6.2 derivative of f_pr (7 slots); index
    constants ``S_*`` below.

The kernel writes the fields of :class:`systems.boom.controllers.vdc.actuator.ActuatorOutput`, in
that order (:data:`ACT_OUT`), into ``out[0:ACT_N]``.

``track_regressors`` (the adaptive controller) is not ported:
:func:`pack_actuator` raises ``NotImplementedError`` for it.
"""

from __future__ import annotations

import numpy as np

from systems.boom.controllers.vdc.actuator import ActuatorController, ActuatorOutput

__all__ = ["ACT_N", "ACT_OUT", "P_LEN", "S_LEN", "pack_actuator", "unpack_actuator_state"]

#: Names of the kernel's outputs, in order (the fields of ActuatorOutput).
ACT_OUT: tuple[str, ...] = tuple(ActuatorOutput._fields)
ACT_N = len(ACT_OUT)
#: Index of each output in ``out``.
O_F_F, O_F_PR, O_F_PR_DOT, O_F_P, O_F_C_MEAS, O_XDOT, O_XDOT_R, O_P_A, O_P_B, O_P_S, O_U_FD, O_U_RAW, O_U, \
    O_SATURATED, O_Z, O_XDOT_TILDE, O_P_ACT = range(17)
assert ACT_N == 17 and ACT_OUT[O_U] == "u" and ACT_OUT[O_P_ACT] == "p_act"

# -- constants p ------------------------------------------------------------------------------
# valve model (ValveModel fields, same names)
P_C_P1 = 0
P_C_N1 = 1
P_C_P2 = 2
P_C_N2 = 3
P_P_R = 4
P_AREA_A = 5
P_AREA_B = 6
P_STROKE = 7
P_LEN_A0 = 8
P_LEN_B0 = 9
P_D_MIN = 10
P_U_MAX = 11  #: vm.u_max (V), the ±limit of the saturation
# controller
P_INV_BETA = 12
P_FLOW_AREA_A = 13
P_FLOW_AREA_B = 14
P_KFP = 15
P_KX = 16
P_DT = 17
P_FRIC = 18  #: friction compensation on (1.0) / off (0.0)
# friction parameters (FrictionParams) used by the regressor and the state update
P_Z_SS = 19
P_PHI = 20
P_DELTA = 21
P_DELTA1 = 22
P_SPEED_RATE = 23
P_THETA_F = 24  #: θ_f, 7 values (24..30)
# eq. 6.2 derivative of f_pr: 1/(35 h)
P_D_INV = 31
# GMA filters, in this order: f_p, p_a, p_b, p_s, xdot, xdot_r, f_pr; each: on-flag, a = α, b = 1 - α
G_FP, G_PA, G_PB, G_PS, G_XD, G_XDR, G_FPR = range(7)
P_GMA = 32  #: P_GMA + 3 g + (0: flag, 1: a, 2: b) for filter g
P_LEN = P_GMA + 3 * 7  # 53

# -- state s ----------------------------------------------------------------------------------
S_Z = 0
S_XT = 1
S_GMA = 2  #: S_GMA + 2 g: the two GMA slots of filter g (y, primed)
S_DERIV = S_GMA + 2 * 7  # 16: the 7 slots of the f_pr derivative
S_LEN = S_DERIV + 7  # 23

_GMA_ATTRS = ("_g_fp", "_g_pa", "_g_pb", "_g_ps", "_g_xd", "_g_xdr", "_g_fpr")


def pack_actuator(act: ActuatorController) -> tuple[np.ndarray, np.ndarray]:
    """``(p, s)`` of an :class:`ActuatorController` in its current state (see the module docstring)."""
    if type(act) is not ActuatorController:
        raise NotImplementedError(f"only ActuatorController itself is ported, got {type(act).__name__}")
    if act.track_regressors:
        raise NotImplementedError("track_regressors (the adaptive controller's regressors) is not ported")
    from systems.boom.controllers.vdc.compiled._filters import deriv_pack, gma_pack  # pure-Python helpers (numba is imported there)

    vm = act.vm
    fp = act.fp
    p = np.zeros(P_LEN)
    p[P_C_P1:P_U_MAX + 1] = (vm.c_p1, vm.c_n1, vm.c_p2, vm.c_n2, vm.p_r, vm.area_a, vm.area_b, vm.stroke,
                             vm.len_a0, vm.len_b0, vm.d_min, vm.u_max)
    p[P_INV_BETA] = act._inv_beta
    p[P_FLOW_AREA_A] = act.flow_area_a
    p[P_FLOW_AREA_B] = act.flow_area_b
    p[P_KFP] = act._kfp
    p[P_KX] = act._kx
    p[P_DT] = act.dt
    p[P_FRIC] = 1.0 if act._fric else 0.0
    p[P_Z_SS] = fp.z_ss_m
    p[P_PHI] = fp.phi
    p[P_DELTA] = fp.delta_per_n
    p[P_DELTA1] = fp.delta1_s_per_m
    p[P_SPEED_RATE] = fp.speed_filter_rate_per_s
    theta_f = tuple(act.theta_f)
    if len(theta_f) != 7:
        raise ValueError(f"theta_f must have 7 entries, got {len(theta_f)}")
    p[P_THETA_F:P_THETA_F + 7] = theta_f
    p[P_D_INV] = act._d_fpr._inv

    s = np.zeros(S_LEN)
    s[S_Z] = act._z
    s[S_XT] = act._xt
    for g, name in enumerate(_GMA_ATTRS):
        f = getattr(act, name)
        if f is not None:
            p[P_GMA + 3 * g] = 1.0
            p[P_GMA + 3 * g + 1] = f._a
            p[P_GMA + 3 * g + 2] = f._b
            gma_pack(f, s, S_GMA + 2 * g)
    deriv_pack(act._d_fpr, s, S_DERIV)
    return p, s


def unpack_actuator_state(act: ActuatorController, s: np.ndarray) -> None:
    """Write a kernel state ``s`` back into ``act`` (the inverse of the state half of :func:`pack_actuator`)."""
    act._z = float(s[S_Z])
    act._xt = float(s[S_XT])
    for g, name in enumerate(_GMA_ATTRS):
        f = getattr(act, name)
        if f is not None:
            i = S_GMA + 2 * g
            f._y = float(s[i])
            f._primed = bool(s[i + 1] != 0.0)
    d = act._d_fpr
    i = S_DERIV
    d._x1, d._x2, d._x3, d._x4, d._x5 = (float(v) for v in s[i:i + 5])
    d._primed = bool(s[i + 5] != 0.0)
    d._last = float(s[i + 6])
