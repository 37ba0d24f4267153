"""Hydraulic actuator control of the VDC (thesis Sec. 5.6, eq. 5.129-5.153).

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
"""

from __future__ import annotations

import math
from typing import NamedTuple

from hydraulics.friction import advance_friction_state, friction_regressor, friction_theta
from hydraulics.params import HydraulicsParams
from systems.boom.params.constants import SAMPLE_TIME_S
from vdc.filters import DerivativeFilter, GMAFilter
from systems.boom.controllers.vdc.gains import SignalConditioning, VDCGains, VDCOptions

__all__ = [
    "ActuatorController",
    "ActuatorOutput",
    "ValveModel",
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
        xs = 0.0 if x < 0.0 else (self.stroke if x > self.stroke else x)
        return self.len_a0 + xs, self.len_b0 + self.stroke - xs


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
    xa, xb = vm.effective_lengths(x)
    sqrt = math.sqrt
    d_pos = vm.c_p1 * sqrt(p_s - pa) / xa + vm.c_n2 * sqrt(pb - p_r) / xb  # 5.145
    d_neg = vm.c_n1 * sqrt(pa - p_r) / xa + vm.c_p2 * sqrt(p_s - pb) / xb  # 5.146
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


class ActuatorController:
    """Sec. 5.6 control of the valve-controlled cylinder (see the module docstring).

    Parameters
    ----------
    hydraulics : hydraulics.params.HydraulicsParams
        Valve coefficients (Table 6.2), return pressure, areas, stroke, dead
        volumes, bulk modulus, friction parameters (Table 6.3) — the
        controller's model of the actuator.
    gains : VDCGains
        K_Fp, K_x.
    sample_time_s : float
    conditioning : SignalConditioning
        GMA switches (Table 2).
    options : VDCOptions
        ``friction_compensation``.
    """

    __slots__ = ("hp", "vm", "gains", "dt", "conditioning", "options", "theta_f", "fp",
                 "_g_pa", "_g_pb", "_g_ps", "_g_fp", "_g_fpr", "_g_xdr", "_g_xd", "_d_fpr",
                 "_z", "_xt", "_fric", "_inv_beta", "_kfp", "_kx", "flow_area_a", "flow_area_b",
                 "track_regressors", "regressors")

    def __init__(
        self,
        hydraulics: HydraulicsParams,
        gains: VDCGains,
        *,
        sample_time_s: float = SAMPLE_TIME_S,
        conditioning: SignalConditioning | None = None,
        options: VDCOptions | None = None,
    ) -> None:
        if not isinstance(hydraulics, HydraulicsParams):
            raise ValueError(f"hydraulics must be a HydraulicsParams, got {hydraulics!r}")
        self.hp = hydraulics
        self.vm = ValveModel.from_params(hydraulics)
        self.gains = gains
        self.dt = float(sample_time_s)
        c = self.conditioning = conditioning or SignalConditioning()
        self.options = options or VDCOptions()
        self.fp = hydraulics.friction
        self.theta_f = friction_theta(self.fp)  # 5.131
        a = c.gma_alpha
        self._g_pa = GMAFilter(alpha=a) if c.gma_p_a else None
        self._g_pb = GMAFilter(alpha=a) if c.gma_p_b else None
        self._g_ps = GMAFilter(alpha=a) if c.gma_p_s else None
        self._g_fp = GMAFilter(alpha=a) if c.gma_f_p else None
        self._g_fpr = GMAFilter(alpha=a) if c.gma_f_pr else None
        self._g_xdr = GMAFilter(alpha=a) if c.gma_xdot_r else None
        self._g_xd = GMAFilter(alpha=a) if c.gma_xdot else None
        self._d_fpr = DerivativeFilter(self.dt)
        self._fric = self.options.friction_compensation
        self._inv_beta = 1.0 / self.vm.beta
        # θ_d of eq. 5.152-5.153 (seed 001 eq. 116): 1/β and the flow areas; f_p keeps the known areas.
        self.flow_area_a = self.vm.area_a
        self.flow_area_b = self.vm.area_b
        #: With ``track_regressors`` every step leaves ``regressors = (Y_f, Y_d, Y_v(u), f_pr - f_p, saturated)``
        #: for the adaptation (:mod:`systems.boom.controllers.vdc.adaptive`).
        self.track_regressors = False
        self.regressors = None
        self._kfp = gains.k_fp
        self._kx = gains.k_x
        self.reset()

    def reset(self) -> None:
        """Unprime every filter; friction state z = 0, x̃ = 0."""
        for f in (self._g_pa, self._g_pb, self._g_ps, self._g_fp, self._g_fpr, self._g_xdr, self._g_xd):
            if f is not None:
                f.reset(None)
        self._d_fpr.reset(None)
        self._z = 0.0
        self._xt = 0.0

    def set_parameters(self, theta_f, inv_beta: float, area_a: float, area_b: float, valve) -> None:
        """Adapted θ_f (7), 1/β (1/Pa), flow areas (m²) and valve coefficients (c_p1, c_n1, c_p2, c_n2)."""
        self.theta_f = tuple(theta_f)
        self._inv_beta = float(inv_beta)
        self.flow_area_a = float(area_a)
        self.flow_area_b = float(area_b)
        c_p1, c_n1, c_p2, c_n2 = valve
        self.vm = self.vm._replace(c_p1=c_p1, c_n1=c_n1, c_p2=c_p2, c_n2=c_n2)

    def friction(self, f_d: float, xdot: float) -> float:
        """``f_f = Y_f θ_f`` (eq. 5.129-5.130) at the current friction state, F_d = f_d."""
        y = friction_regressor(self._z, xdot, self._xt, f_d, self.fp)
        t = self.theta_f
        return y[0] * t[0] + y[1] * t[1] + y[2] * t[2] + y[3] * t[3] + y[4] * t[4] + y[5] * t[5] + y[6] * t[6]

    def step(
        self,
        f_cr: float,
        xdot_r: float,
        xdot: float,
        x: float,
        p_a: float,
        p_b: float,
        p_s: float,
    ) -> ActuatorOutput:
        """One sample of eq. 5.129-5.153 and 5.148.

        Parameters
        ----------
        f_cr : float
            Required cylinder force (eq. 5.115), N.
        xdot_r : float
            Required piston velocity (eq. 5.150), m/s, before its GMA.
        xdot : float
            Piston velocity estimate ``(∂x/∂q) θ̇`` (eq. 5.37), before its GMA.
        x : float
            Piston position (eq. 5.34), m.
        p_a, p_b, p_s : float
            Raw transducer pressures (Pa gauge).
        """
        vm = self.vm
        # -- signal conditioning (Table 2) --
        f_p_raw = vm.area_a * p_a - vm.area_b * p_b  # 5.140 (raw pressures)
        f_p = self._g_fp.update(f_p_raw) if self._g_fp is not None else f_p_raw
        pa = self._g_pa.update(p_a) if self._g_pa is not None else p_a
        pb = self._g_pb.update(p_b) if self._g_pb is not None else p_b
        ps = self._g_ps.update(p_s) if self._g_ps is not None else p_s
        xd = self._g_xd.update(xdot) if self._g_xd is not None else xdot
        xdr = self._g_xdr.update(xdot_r) if self._g_xdr is not None else xdot_r
        # -- friction (5.122, 5.127, 5.129-5.131) --
        self._z, self._xt = advance_friction_state(self._z, self._xt, xd, self.dt, self.fp)
        f_f = self.friction(f_cr, xd) if self._fric else 0.0
        f_pr_raw = f_cr + f_f  # 5.151
        f_pr = self._g_fpr.update(f_pr_raw) if self._g_fpr is not None else f_pr_raw
        f_pr_dot = self._d_fpr.update(f_pr)  # Table 2: eq. 6.2
        # -- 5.149 with the effective chamber lengths --
        xa, xb = vm.effective_lengths(x)
        u_fd = (
            f_pr_dot * self._inv_beta + (self.flow_area_a / xa + self.flow_area_b / xb) * xd  # Y_c θ_c (5.152-5.153)
            + self._kfp * (f_pr - f_p)
            + self._kx * (xdr - xd)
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
        if self.track_regressors:
            y_f = friction_regressor(self._z, xd, self._xt, f_cr, self.fp)
            p_r = vm.p_r
            ps_c = p_r if ps < p_r else ps
            pa_c = p_r if pa < p_r else (ps_c if pa > ps_c else pa)
            pb_c = p_r if pb < p_r else (ps_c if pb > ps_c else pb)
            if u > 0.0:
                y_v = (math.sqrt(ps_c - pa_c) / xa * u, 0.0, 0.0, math.sqrt(pb_c - p_r) / xb * u)
            else:
                y_v = (0.0, math.sqrt(pa_c - p_r) / xa * u, math.sqrt(ps_c - pb_c) / xb * u, 0.0)
            self.regressors = (y_f, (f_pr_dot, xd / xa, xd / xb), y_v, f_pr - f_p, sat > 0.0)
        return tuple.__new__(ActuatorOutput, (
            f_f, f_pr, f_pr_dot, f_p, f_c_meas, xd, xdr, pa, pb, ps, u_fd, u_raw, u, sat,
            self._z, self._xt, (xdr - xd) * (f_cr - f_c_meas),
        ))  # fmt: skip
