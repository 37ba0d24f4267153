"""A valve-controlled hydraulic cylinder's VDC law, one sample at a time (thesis Sec. 5.6, eq. 5.129-5.153).

Per sample, from the required cylinder force ``f_cr`` (eq. 5.115) and the
required piston velocity ``ẋ_r`` (eq. 5.150):

1. friction compensation ``f_f = Y_f θ_f`` (eq. 5.129-5.131) with the
   desired output force ``F_d = f_cr``; the bristle deflection z (eq. 5.122)
   and the filtered speed x̃ (eq. 5.127) are integrated inside the
   controller from the piston velocity estimate (:mod:`hydraulics.friction`
   is reused for Y_f, θ_f and the exact state update);
2. ``f_pr = f_cr + f_f`` (eq. 5.151), GMA-filtered (Table 2), and ``ḟ_pr``
   by the eq. 6.2 derivative estimator;
3. ``f_p = A_a p_a - A_b p_b`` (eq. 5.140) from the transducer pressures,
   GMA-filtered;
4. ``u_fd = Y_c θ_c + K_Fp (f_pr - f_p) + K_x (ẋ_r - ẋ)`` (eq. 5.149,
   5.152-5.153);
5. the valve inverse (eq. 5.148) and the ±10 V saturation.

Departure: effective chamber lengths
------------------------------------
Eq. 5.138-5.139 write the chamber volumes as ``A_a x`` and ``A_b (l_0 - x)``
(l_0 the stroke), which makes eq. 5.141-5.149 singular at both ends of the
stroke (and x = 0 is the boom's rest position).  The controller knows the
cylinder's design, so it uses the *effective lengths*

    x_a = (V_a0 + A_a x) / A_a,      x_b = (V_b0 + A_b (l_0 - x)) / A_b,

with the dead volumes V_a0, V_b0 of :class:`hydraulics.params.CylinderParams`
(hoses, ports).  Eq. 5.141-5.149 keep their printed form with ``x → x_a`` and
``l_0 - x → x_b`` (they follow from eq. 5.133 with the true volumes exactly
as printed).  ``x`` is clipped to [0, l_0] for this purpose.

Univalence guards (eq. 5.145-5.146)
-----------------------------------
The valve gains ``D+ = c_p1 v(p_s - p_a)/x_a + c_n2 v(p_b - p_r)/x_b`` and
``D- = c_n1 v(p_a - p_r)/x_a + c_p2 v(p_s - p_b)/x_b`` must be > 0.  Chamber
pressures are clipped into [p_r, p_s] before the square roots (so every
``v(·) >= 0``, e.g. ``p_s - p_a >= 0``), and each gain is bounded below by
``D_min = c_min sqrt(Δp_min) / x_max`` with Δp_min = 1 bar, the gain of the
weakest edge at 1 bar across the longest effective chamber: the inverse can
then never divide by ~0 (it saturates instead).  With the clipping applied
on both sides, :func:`valve_forward` (5.142) and :func:`valve_inverse`
(5.148) are exact inverses.

Pressures are gauge (as the transducers read and as eq. 5.140 needs).

One sample is :func:`actuator_step`, a plain function (numba-compilable,
:mod:`vdc.jit`) over the constants and the state of
:class:`systems.boom.controllers.vdc.actuator.ActuatorController` (the boom's binding to its gains) as
float vectors; the friction model is that of
:mod:`hydraulics.friction` (:func:`~hydraulics.friction.advance_friction_state`,
:func:`~hydraulics.friction.friction_regressor`), called with a
:class:`FrictionConstants` view of the parameters.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from hydraulics.friction import advance_friction_state, friction_regressor
from hydraulics.params import HydraulicsParams
from vdc.filters import DERIVATIVE_SLOTS, GMA_SLOTS, derivative_update, gma_update

__all__ = [
    "ActuatorOutput",
    "FrictionConstants",
    "ValveModel",
    "actuator_step",
    "effective_lengths",
    "valve_forward",
    "valve_gains",
    "valve_inverse",
]

#: Δp_min of the univalence guard (Pa): 1 bar.
DP_MIN_PA = 1e5


class ValveModel(NamedTuple):
    """What the valve inverse needs (from :class:`HydraulicsParams`), plain floats.

    ``c_p1, c_n1, c_p2, c_n2`` (Table 6.2), ``p_r`` (return pressure, Pa),
    ``area_a``, ``area_b`` (m²), ``stroke`` (l_0, m), ``len_a0 = V_a0/A_a`` and
    ``len_b0 = V_b0/A_b`` (m), ``d_min`` (guard, m²/(s V)), ``u_max`` (V),
    ``beta`` (bulk modulus, Pa).
    """

    c_p1: float
    c_n1: float
    c_p2: float
    c_n2: float
    p_r: float
    area_a: float
    area_b: float
    stroke: float
    len_a0: float
    len_b0: float
    d_min: float
    u_max: float
    beta: float

    @classmethod
    def from_params(cls, hp: HydraulicsParams) -> "ValveModel":
        v, cyl = hp.valve, hp.cylinder
        a_a, a_b = cyl.piston_area_a_m2, cyl.piston_area_b_m2
        la0 = cyl.dead_volume_a_m3 / a_a
        lb0 = cyl.dead_volume_b_m3 / a_b
        x_max = max(la0, lb0) + cyl.stroke_m
        c_min = min(v.c_p1, v.c_n1, v.c_p2, v.c_n2)
        return cls(v.c_p1, v.c_n1, v.c_p2, v.c_n2, hp.supply.return_pressure_pa, a_a, a_b, cyl.stroke_m,
                   la0, lb0, c_min * math.sqrt(DP_MIN_PA) / x_max, v.command_limit_v,
                   hp.fluid.bulk_modulus_pa)

    def effective_lengths(self, x: float) -> tuple[float, float]:
        """``(x_a, x_b)`` = ``((V_a0 + A_a x)/A_a, (V_b0 + A_b(l_0 - x))/A_b)``, x clipped to [0, l_0]."""
        return effective_lengths(self.stroke, self.len_a0, self.len_b0, x)


def effective_lengths(stroke_m, len_a0_m, len_b0_m, x_m):
    """``(x_a, x_b)`` = ``(V_a0/A_a + x, V_b0/A_b + l_0 - x)`` (m), x clipped to [0, l_0] (module docstring)."""
    xs = 0.0 if x_m < 0.0 else (stroke_m if x_m > stroke_m else x_m)
    return len_a0_m + xs, len_b0_m + stroke_m - xs


def valve_gains(vm: ValveModel, p_a: float, p_b: float, p_s: float, x: float) -> tuple[float, float]:
    """``(D+, D-)``: the denominators of eq. 5.145-5.148 (m²/(s V)), guarded.

    ``D+`` multiplies ``u`` for u > 0 (P→A, B→T), ``D-`` for u < 0 (A→T, P→B).
    Pressures are clipped into [p_r, p_s]; both results are >= ``vm.d_min``.
    """
    p_r = vm.p_r
    if p_s < p_r:
        p_s = p_r
    pa = p_r if p_a < p_r else (p_s if p_a > p_s else p_a)
    pb = p_r if p_b < p_r else (p_s if p_b > p_s else p_b)
    xa, xb = effective_lengths(vm.stroke, vm.len_a0, vm.len_b0, x)
    d_pos = vm.c_p1 * math.sqrt(p_s - pa) / xa + vm.c_n2 * math.sqrt(pb - p_r) / xb  # 5.145
    d_neg = vm.c_n1 * math.sqrt(pa - p_r) / xa + vm.c_p2 * math.sqrt(p_s - pb) / xb  # 5.146
    d_min = vm.d_min
    return (d_pos if d_pos > d_min else d_min), (d_neg if d_neg > d_min else d_min)


def valve_forward(vm: ValveModel, u: float, p_a: float, p_b: float, p_s: float, x: float) -> float:
    """``u_f = Y_v(u) θ_v`` of eq. 5.142 (with the guards of :func:`valve_gains`), m²/s."""
    d_pos, d_neg = valve_gains(vm, p_a, p_b, p_s, x)
    return d_pos * u if u > 0.0 else d_neg * u


def valve_inverse(vm: ValveModel, u_fd: float, p_a: float, p_b: float, p_s: float, x: float) -> float:
    """Valve voltage of eq. 5.148 for a desired ``u_fd`` (V, *not* saturated)."""
    d_pos, d_neg = valve_gains(vm, p_a, p_b, p_s, x)
    return u_fd / d_pos if u_fd > 0.0 else u_fd / d_neg


class ActuatorOutput(NamedTuple):
    """One sample of :meth:`ActuatorController.step` (SI units).

    ``f_f`` friction compensation (5.129), ``f_pr`` required piston force
    (5.151, after its filter), ``f_pr_dot`` (eq. 6.2), ``f_p`` measured piston
    force (5.140, after its filter), ``f_c_meas = f_p - f_f`` (5.128, the
    cylinder output force implied by the measurement and the friction
    model), ``xdot`` and ``xdot_r`` as used (after their filters), ``p_a``,
    ``p_b``, ``p_s`` as used by the valve inverse, ``u_fd`` (5.149), ``u_raw``
    (5.148 before saturation), ``u`` (saturated), ``saturated`` (1.0 / 0.0),
    ``z``, ``xdot_tilde`` (friction states), ``p_act`` =
    ``(ẋ_r - ẋ)(f_cr - f_c,meas)``, the coupling term of eq. 5.182.
    """

    f_f: float
    f_pr: float
    f_pr_dot: float
    f_p: float
    f_c_meas: float
    xdot: float
    xdot_r: float
    p_a: float
    p_b: float
    p_s: float
    u_fd: float
    u_raw: float
    u: float
    saturated: float
    z: float
    xdot_tilde: float
    p_act: float


class FrictionConstants(NamedTuple):
    """The :class:`hydraulics.params.FrictionParams` fields that :mod:`hydraulics.friction`'s regressor and state
    update read (a namedtuple, so that the compiled step passes it too)."""

    z_ss_m: float
    phi: float
    delta_per_n: float
    delta1_s_per_m: float
    speed_filter_rate_per_s: float


# Constants ``p`` of :func:`actuator_step`: the ValveModel fields, 1/β, the flow areas A_a, A_b of
# θ_d, K_Fp, K_x, h, friction compensation (0/1), the FrictionConstants, θ_f (7), 1/(35 h), regressors
# (0/1), then per GMA filter (f_p, p_a, p_b, p_s, ẋ, ẋ_r, f_pr): on (0/1), α, 1 - α.
P_VM = 0
P_INV_BETA = P_VM + len(ValveModel._fields)
P_FLOW_A, P_FLOW_B, P_KFP, P_KX, P_DT, P_FRIC = range(P_INV_BETA + 1, P_INV_BETA + 7)
P_FRICTION = P_FRIC + 1
P_THETA_F = P_FRICTION + len(FrictionConstants._fields)
P_D_INV = P_THETA_F + 7
P_TRACK = P_D_INV + 1
P_GMA = P_TRACK + 1
G_FP, G_PA, G_PB, G_PS, G_XD, G_XDR, G_FPR = range(7)
P_SLOTS = P_GMA + 3 * 7
# State ``s``: friction z, x̃; the seven GMA filters; the eq. 6.2 filter of f_pr.
S_Z, S_XT = 0, 1
S_GMA = 2
S_DERIV = S_GMA + GMA_SLOTS * 7
S_SLOTS = S_DERIV + DERIVATIVE_SLOTS
_GMA_SWITCHES = ("gma_f_p", "gma_p_a", "gma_p_b", "gma_p_s", "gma_xdot", "gma_xdot_r", "gma_f_pr")
_NO_REGRESSORS = ((0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 0.0), 0.0, False)


def _gma(p, s, g, x):
    """GMA filter g (Table 2) if it is switched on, else x."""
    j = P_GMA + 3 * g
    if p[j] != 0.0:
        return gma_update(s, S_GMA + GMA_SLOTS * g, p[j + 1], p[j + 2], x)
    return x


def actuator_step(p, s, f_cr, xdot_r, xdot, x, p_a, p_b, p_s):
    """One sample of eq. 5.129-5.153 and 5.148; advances ``s``.

    Parameters
    ----------
    p, s : float64 arrays
        :attr:`ActuatorController.p`, :attr:`ActuatorController.s`.
    f_cr, xdot_r, xdot, x, p_a, p_b, p_s : float
        As :meth:`ActuatorController.step`.

    Returns
    -------
    (ActuatorOutput, regressors)
        ``regressors = (Y_f, Y_d, Y_v(u), f_pr - f_p, saturated)`` where the
        constants ask for them (the adaptation), zeros otherwise.
    """
    vm = ValveModel(p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8], p[9], p[10], p[11], p[12])
    fc = FrictionConstants(p[P_FRICTION], p[P_FRICTION + 1], p[P_FRICTION + 2], p[P_FRICTION + 3],
                           p[P_FRICTION + 4])
    # -- signal conditioning (Table 2) --
    f_p_raw = vm.area_a * p_a - vm.area_b * p_b  # 5.140 (raw pressures)
    f_p = _gma(p, s, G_FP, f_p_raw)
    pa = _gma(p, s, G_PA, p_a)
    pb = _gma(p, s, G_PB, p_b)
    ps = _gma(p, s, G_PS, p_s)
    xd = _gma(p, s, G_XD, xdot)
    xdr = _gma(p, s, G_XDR, xdot_r)
    # -- friction (5.122, 5.127, 5.129-5.131) --
    z, xt = advance_friction_state(s[S_Z], s[S_XT], xd, p[P_DT], fc)
    s[S_Z] = z
    s[S_XT] = xt
    if p[P_FRIC] != 0.0:
        y = friction_regressor(z, xd, xt, f_cr, fc)  # F_d = f_cr
        t = P_THETA_F
        f_f = (y[0] * p[t] + y[1] * p[t + 1] + y[2] * p[t + 2] + y[3] * p[t + 3] + y[4] * p[t + 4]
               + y[5] * p[t + 5] + y[6] * p[t + 6])
    else:
        f_f = 0.0
    f_pr_raw = f_cr + f_f  # 5.151
    f_pr = _gma(p, s, G_FPR, f_pr_raw)
    f_pr_dot = derivative_update(s, S_DERIV, p[P_D_INV], f_pr)  # Table 2: eq. 6.2
    # -- 5.149 with the effective chamber lengths --
    xa, xb = effective_lengths(vm.stroke, vm.len_a0, vm.len_b0, x)
    u_fd = (
        f_pr_dot * p[P_INV_BETA] + (p[P_FLOW_A] / xa + p[P_FLOW_B] / xb) * xd  # Y_c θ_c (5.152-5.153)
        + p[P_KFP] * (f_pr - f_p)
        + p[P_KX] * (xdr - xd)
    )
    u_raw = valve_inverse(vm, u_fd, pa, pb, ps, x)  # 5.148
    lim = vm.u_max
    if u_raw > lim:
        u, sat = lim, 1.0
    elif u_raw < -lim:
        u, sat = -lim, 1.0
    elif u_raw == u_raw:
        u, sat = u_raw, 0.0
    else:  # NaN guard: never command a NaN
        u, sat = 0.0, 1.0
    f_c_meas = f_p - f_f
    out = ActuatorOutput(f_f, f_pr, f_pr_dot, f_p, f_c_meas, xd, xdr, pa, pb, ps, u_fd, u_raw, u, sat, z, xt,
                         (xdr - xd) * (f_cr - f_c_meas))
    if p[P_TRACK] == 0.0:
        return out, _NO_REGRESSORS
    y_f = friction_regressor(z, xd, xt, f_cr, fc)
    p_r = vm.p_r
    ps_c = p_r if ps < p_r else ps
    pa_c = p_r if pa < p_r else (ps_c if pa > ps_c else pa)
    pb_c = p_r if pb < p_r else (ps_c if pb > ps_c else pb)
    if u > 0.0:
        y_v = (math.sqrt(ps_c - pa_c) / xa * u, 0.0, 0.0, math.sqrt(pb_c - p_r) / xb * u)
    else:
        y_v = (0.0, math.sqrt(pa_c - p_r) / xa * u, math.sqrt(ps_c - pb_c) / xb * u, 0.0)
    return out, (y_f, (f_pr_dot, xd / xa, xd / xb), y_v, f_pr - f_p, sat > 0.0)


