"""Flexible link of the VDC (thesis Sec. 5.2, eq. 5.1-5.31, 5.160-5.166).

Coordinates (the coherent reading used throughout)
--------------------------------------------------
``y(x, t)`` is the transverse position of the beam's neutral axis in the
pivot frame, in the plane of motion, positive in the lifting direction
(+y of {B3} = counter-clockwise), along the flexible span ``x ∈ [0, l]``
measured from the clamped section {B3} (``l`` = flexible length,
``l0`` = pivot-to-clamp distance, ``L = l0 + l`` = boom length from the
pivot, eq. 5.22).  Small rotations: the rigid part of the motion is
``(l0 + x) θ``.  Hence

* at the root (the clamp, driven cutting point {B3}):
  ``y(0, t) = l0 θ`` and ``y'(0, t) = θ`` (clamped), so ``ẏ(0) = l0 θ̇``,
  ``ẏ'(0) = θ̇`` come from the closed-chain encoder;
* at the tip (driving cutting point T): ``y(l, t) = L θ + y_t = p``, the arc
  approximation of eq. 5.22, and ``y'(l, t) = θ + φ_t``, with ``y_t``,
  ``φ_t`` the tip deflection and slope relative to the rigid line (from the
  observer, thesis App. B, Sec. 6.1).

``y''`` and ``y'''`` are unaffected by the rigid part (it is linear in x).

Boundary forces and their directions (eq. 5.4-5.7, 5.9-5.12)
-------------------------------------------------------------
From the power balance of eq. 5.159-5.161 (power in at B: ``ẏ(0) f_B +
ẏ'(0) m_B``, power out at T: ``ẏ(l) f_T + ẏ'(l) m_T``):

* ``f_B = EI y'''(0)``, ``m_B = -EI y''(0)``: the shear force (+y of {B3})
  and moment (+z) that the **closed chain exerts on the link** at {B3}
  — exactly the VDC reference direction of the cutting point {B3}/{Tcc},
  driving for the chain, driven for the link (Definition 3.1), so
  ``^B3 F = [0, f_B, m_B]`` (eq. 5.29) needs no sign change;
* ``f_T = EI y'''(l)``, ``m_T = -EI y''(l)``: the force and moment the
  **link exerts on the tip load** (its driving cutting point).

Static check: a cantilever with tip force/moment has ``y'''`` constant and
``y''`` linear, so ``f_B = f_T`` and ``m_B = m_T + f_T l``; the recursion
below reproduces that exactly for any N (a test).

Control law (what :class:`FlexibleLinkController` computes per sample)
----------------------------------------------------------------------
1. Desired tip (Sec. 5.2.4): ``y_d(l) = L θ_d + y_t,static(θ_d)`` and
   ``y'_d(l) = θ_d + φ_t,static(θ_d)``, the static gravity deflection of the
   controller's FE model (:func:`fem.static_deflection`, tabulated at
   construction,
   :class:`~systems.boom.controllers.vdc.static_deflection.StaticDeflectionTable`).
   Without it the tip objective would fight the boom-angle objective by the
   static sag (~0.19 m cos θ for the nominal boom).
2. Required tip rates (5.23-5.24): ``ẏ_r(l) = ẏ_d(l) + λ_f (y_d(l) - y(l))``,
   ``ẏ'_r(l) = ẏ'_d(l) + λ_m (y'_d(l) - y'(l))``.  The printed
   ``λ_f [y_r(l) - y(l)]`` is read as the desired-minus-actual error (with
   ``y_r`` the integral of ``ẏ_r`` it would be a first-order lag of the
   desired velocity whose position error is never fed back).
3. Tip forces (5.25-5.26): PI of the velocity errors with k_fv, k_fI, k_mv,
   k_mI, plus (option ``tip_load_feedforward``) the known load terms of the
   "f_T measurable" design 5.162-5.163: ``f_T ≈ m_tip (ÿ_r(l) + g cos y'(l))``
   and ``m_T ≈ I_t ÿ'_r(l)`` (the load, centred at the free end, is the
   body the link drives; "the load mass ... is incorporated into f_T and
   m_T", Sec. 5.2).  ``y'(l)`` being the absolute tip angle,
   ``ÿ'_r(l)`` is the absolute angular acceleration ``θ̈ + φ̈_t`` required.
4. Backward spatial recursion, Sec. 5.2.3 (:class:`BeamRecursion`), from
   ``y_r(l)`` (integral of ``ẏ_r(l)``, kept as state), ``y'_r(l)`` (integral
   of ``ẏ'_r(l)``), ``y''_r(l) = -m_Tr/EI`` and ``y'''_r(l) = f_Tr/EI``
   (5.11-5.12) to ``f_Br = EI y'''_r(0)``, ``m_Br = -EI y''_r(0)`` (5.9-5.10)
   and the root rates ``ẏ_r(0)``, ``ẏ'_r(0)`` (backward differences in time,
   5.20).  With option ``beam_gravity`` eq. 5.8/5.15 carry the beam's own
   transverse weight: ``ρ(ÿ_r + g cos θ) + EI y_r'''' + k_v(ẏ_r - ẏ) = 0``.
5. Root forces (5.27-5.28): ``f_B = f_Br + k_fB (ẏ_r(0) - ẏ(0))``,
   ``m_B = m_Br + k_mB (ẏ'_r(0) - ẏ'(0))`` (5.165 prints ``f_Br`` in the
   moment equation, a typo for ``m_Br``).  These are the forces the closed
   chain is to exert on the link: ``^B3 F_r^chain = [0, f_B, 0, 0, 0, m_B]``
   (5.29 left), carried to {Tcc} by the constant ``^Tcc U_B3`` (5.30-5.31)
   — that is the closed chain's required force at its driving cutting
   point.  (Using the ``f_Br, m_Br`` of 5.29 right instead would leave k_fB,
   k_mB without any effect on the cylinder.)
6. Optional root-force low-pass (``SignalConditioning.root_filter_hz``; not
   in the thesis): ``f_B, m_B`` through :class:`SecondOrderLowPass` before
   5.29.  How the loop damps the first bending mode, and why the second
   mode then needs this filter: ``ẏ'_r(0)`` of step 4 is the rate of
   ``y'_r(l) + l m_Tr/EI + (l²/2EI)(1 - 1/N) f_Tr``, and the tip-load term
   ``f_Tr ∋ m_tip λ_f (ẏ_d(l) - ẏ(l))`` makes it hold ``-κ λ_f ÿ(l)``
   (κ = 0.8 l² m_tip/(2EI)).  For the first mode ``-ÿ(l) ≈ ω₁² y_t``, so
   ``k_mB (ẏ'_r(0) - θ̇)`` turns the boom towards its deflected tip, which
   damps the mode (:data:`systems.boom.controllers.vdc.gains.TUNED_GAINS`); the same term weighs the
   second mode (17.7 Hz) by ω², ~260× more, and closes an unstable loop
   there unless it is low-passed.

Numerics of the recursion (what to expect)
------------------------------------------
* Eq. 5.16-5.19 are explicit Euler steps from the tip: exact for a tip
  force/moment (``y'''`` constant), first order in Δx otherwise.  A uniform
  load q (the beam weight) gives ``f_B = f_T + q l`` exactly but
  ``m_B = m_T + f_T l + q l² (N-1)/(2N)``: 80 % of the beam-weight moment
  for N = 5; rigid-body inertia likewise converges as 1/N (tests).
* Marching the beam equation from the tip to the root is ill-posed: a
  component of frequency ω grows like ``exp(l (ρω²/EI)^¼)`` over the span,
  and step 3 (5.20-5.21) differences, twice in time, positions that contain
  ``Δx³ f_Tr/EI``.  With N = 5 and ΔT = 2 ms, white noise on f_Tr reaches
  f_Br amplified ~90× (backward differences) or ~3× (eq. 6.2 in step 3,
  ``SignalConditioning.section_rates = "derivative"``); the 0.009° encoder
  steps, through λ_f = 180 1/s and the backward difference of ``ẏ_r(l)``,
  alone give f_B, m_B of 10⁴-10⁵ N, N m rms.  The ``"regularised"``
  conditioning set (:mod:`systems.boom.controllers.vdc.gains`) forms these derivatives with far less
  noise gain; the printed form stays available (the ``"thesis"`` default).

"Actual" forces (for the virtual power flows only)
--------------------------------------------------
f_B, f_T, m_B, m_T are not measured on the bench.  Their estimates
(:func:`shape_loads`) are the boundary loads of the cubic elastic shape
through the clamp (``y = y' = 0`` relative to the rigid line) and the
observed tip deflection and slope: ``y_e(x) = a x² + b x³`` with
``a = (3 y_t - φ_t l)/l²``, ``b = (φ_t l - 2 y_t)/l³``, so
``f_B = f_T = 6 EI b``, ``m_B = -2 EI a``, ``m_T = -EI (2a + 6 b l)``
(exact for a quasi-static tip-loaded beam).
"""

from __future__ import annotations

import math
from typing import NamedTuple, Sequence

import numpy as np

from systems.boom.params.beam import BoomParams
from fem.constants import GRAVITY_M_S2
from systems.boom.params.constants import SAMPLE_TIME_S
from systems.boom.params.geometry import ClosedChainGeometry
from vdc.filters import DERIVATIVE_SLOTS, LOWPASS_SLOTS, SecondOrderLowPass, derivative_unprime, \
    derivative_update, lowpass_update
from systems.boom.controllers.vdc.gains import SignalConditioning, VDCGains, VDCOptions
from vdc.subsystems.beam_recursion import REC_P_SLOTS, BeamRecursion, RecursionResult, rec_reset, \
    recursion_solve
from systems.boom.controllers.vdc.static_deflection import StaticDeflectionTable, static_lookup

__all__ = [
    "BeamRecursion",
    "FlexibleLinkController",
    "FlexibleLinkOutput",
    "RecursionResult",
    "SecondOrderLowPass",
    "StaticDeflectionTable",
    "flex_desired_tip",
    "flex_step",
    "shape_loads",
    "static_lookup",
]

G = GRAVITY_M_S2


def shape_loads(y_t: float, phi_t: float, length: float, ei: float) -> tuple[float, float, float, float]:
    """Boundary loads ``(f_B, m_B, f_T, m_T)`` of the cubic clamped shape through (y_t, φ_t).

    See the module docstring; signs as eq. 5.4-5.7 (N, N m, N, N m).
    """
    l = length
    a = (3.0 * y_t - phi_t * l) / (l * l)
    b = (phi_t * l - 2.0 * y_t) / (l * l * l)
    f = 6.0 * ei * b
    return f, -2.0 * ei * a, f, -ei * (2.0 * a + 6.0 * b * l)


# ---------------------------------------------------------------------------
# The flexible-link controller
# ---------------------------------------------------------------------------
class FlexibleLinkOutput(NamedTuple):
    """Everything :meth:`FlexibleLinkController.step` computes (SI units).

    Tip (x = l): ``tip_ref`` = y_d(l) (p_d), ``tip_est`` = y(l) = Lθ + ŷ_t,
    ``slope_ref`` = y'_d(l), ``slope_est`` = y'(l); their rates
    (``*_rate_*``); ``tip_rate_req`` = ẏ_r(l) (5.23), ``slope_rate_req`` =
    ẏ'_r(l) (5.24); ``tip_accel_req`` = ÿ_r(l), ``slope_accel_req`` =
    ÿ'_r(l); ``f_tr``, ``m_tr`` (5.25-5.26, feed-forward included) and
    ``f_tff``, ``m_tff`` (the feed-forward part alone).
    Root (x = 0): ``f_br``, ``m_br`` (5.9-5.10), ``root_rate_req`` = ẏ_r(0),
    ``root_slope_rate_req`` = ẏ'_r(0), ``root_rate`` = l0 θ̇,
    ``root_slope_rate`` = θ̇, ``f_b``, ``m_b`` (5.27-5.28).
    Estimates: ``f_b_est``, ``m_b_est``, ``f_t_est``, ``m_t_est``
    (:func:`shape_loads`).  VPFs: ``p_b`` (5.160), ``p_t`` (5.161), both with
    the estimated actual forces.
    """

    tip_ref: float
    tip_est: float
    slope_ref: float
    slope_est: float
    tip_rate_ref: float
    tip_rate_est: float
    slope_rate_ref: float
    slope_rate_est: float
    tip_rate_req: float
    slope_rate_req: float
    tip_accel_req: float
    slope_accel_req: float
    f_tr: float
    m_tr: float
    f_tff: float
    m_tff: float
    f_br: float
    m_br: float
    root_rate_req: float
    root_slope_rate_req: float
    root_rate: float
    root_slope_rate: float
    f_b: float
    m_b: float
    f_b_est: float
    m_b_est: float
    f_t_est: float
    m_t_est: float
    p_b: float
    p_t: float


# Constants ``p`` of :func:`flex_step` (FlexibleLinkController.p): ΔT, L, l0, l, EI, ρ, m_tip, I_tip,
# m_tip at construction, k_fv, k_fI, k_mv, k_mI, k_fB, k_mB, λ_f, λ_m, g (SI); the switches (0/1);
# 1/(35 ΔT) of the eq. 6.2 filters; the two low-passes' (b0, b1, b2, a1, a2); the recursion's constants;
# the offsets of the static table and of the table per kg (0: none); then the table blocks.
(P_DT, P_L, P_L0, P_LEN, P_EI, P_RHO, P_M_TIP, P_I_TIP, P_M_TIP0, P_K_FV, P_K_FI, P_K_MV, P_K_MI, P_K_FB, P_K_MB,
 P_LAMBDA_F, P_LAMBDA_M, P_G, P_DERIV_DESIRED, P_DERIV_TIP, P_FF, P_GRAV, P_ACC_MODE, P_HAS_LP, P_HAS_DM,
 P_INV) = range(26)
P_LPF = 26
P_LPM = P_LPF + 5
P_REC = P_LPM + 5
P_OFF_TAB = P_REC + REC_P_SLOTS
P_OFF_DM = P_OFF_TAB + 1
P_HDR = P_OFF_DM + 1
#: ``tip_accel`` modes (P_ACC_MODE).
ACC_ANALYTIC, ACC_DERIVATIVE, ACC_BACKWARD = 0, 1, 2
_ACC = {"analytic": ACC_ANALYTIC, "derivative": ACC_DERIVATIVE, "backward": ACC_BACKWARD}
# State ``s``: ∫e_v, ∫e_w, y_r(l), y'_r(l), the last ẏ_r(l), ẏ'_r(l), primed; the six eq. 6.2 filters of
# p_d, s_d, p, s, ẏ_r(l), ẏ'_r(l); the f_B and m_B low-passes; then the recursion's state.
S_INT_V, S_INT_W, S_Y_L, S_DY_L, S_VR_PREV, S_WR_PREV, S_PRIMED = range(7)
S_D_PD = 7
S_D_SD, S_D_P, S_D_S, S_D_VR, S_D_WR = (S_D_PD + DERIVATIVE_SLOTS * k for k in range(1, 6))
S_LP_F = S_D_PD + 6 * DERIVATIVE_SLOTS
S_LP_M = S_LP_F + LOWPASS_SLOTS
S_REC = S_LP_M + LOWPASS_SLOTS


def flex_static(p, theta_d):
    """Static tip deflection, slope and their θ-derivatives at θ_d, the load's share following m_tip."""
    ys, ps, dys, dps = static_lookup(p, int(p[P_OFF_TAB]), theta_d)
    if p[P_HAS_DM] != 0.0:
        dm = p[P_M_TIP] - p[P_M_TIP0]
        a, b, c, d = static_lookup(p, int(p[P_OFF_DM]), theta_d)
        return ys + dm * a, ps + dm * b, dys + dm * c, dps + dm * d
    return ys, ps, dys, dps


def flex_desired_tip(p, theta_d):
    """``(y_d(l), y'_d(l)) = (L θ_d + y_t,static(θ_d), θ_d + φ_t,static(θ_d))`` (m, rad)."""
    ys, ps, _, _ = flex_static(p, theta_d)
    return p[P_L] * theta_d + ys, theta_d + ps


def flex_step(p, s, theta_d, theta_dot_d, theta, theta_dot, y_t, phi_t, y_t_dot, phi_t_dot, theta_ddot_d,
              theta_tip, theta_dot_tip, has_tip_dyn, yd, ydd, yddd, fd, fdd, fddd):
    """One sample of Sec. 5.2 (eq. 5.13-5.28, 5.160-5.161); advances ``s``, returns a :class:`FlexibleLinkOutput`.

    The arguments are those of :meth:`FlexibleLinkController.step` with ``theta_tip``, ``theta_dot_tip``
    given (θ, θ̇ where the tip angle comes from the encoder) and ``tip_dyn`` as a flag and six floats.
    """
    dt = p[P_DT]
    L = p[P_L]
    g = p[P_G]
    lambda_f = p[P_LAMBDA_F]
    lambda_m = p[P_LAMBDA_M]
    inv = p[P_INV]
    ys, ps, dys, dps = flex_static(p, theta_d)
    p_d = L * theta_d + ys  # y_d(l)
    s_d = theta_d + ps  # y'_d(l)
    if has_tip_dyn:
        p_d += yd
        s_d += fd
    else:
        ydd = yddd = fdd = fddd = 0.0
    pt = L * theta_tip + y_t  # y(l), eq. 5.22
    st = theta_tip + phi_t  # y'(l)
    if p[P_DERIV_DESIRED] != 0.0:
        pd_dot = derivative_update(s, S_D_PD, inv, p_d)  # Table 2, eq. 6.2
        sd_dot = derivative_update(s, S_D_SD, inv, s_d)
    else:
        pd_dot = (L + dys) * theta_dot_d + ydd
        sd_dot = (1.0 + dps) * theta_dot_d + fdd
    if p[P_DERIV_TIP] != 0.0:
        p_dot = derivative_update(s, S_D_P, inv, pt)
        s_dot = derivative_update(s, S_D_S, inv, st)
    else:
        p_dot = L * theta_dot_tip + y_t_dot
        s_dot = theta_dot_tip + phi_t_dot
    v_r = pd_dot + lambda_f * (p_d - pt)  # 5.23
    w_r = sd_dot + lambda_m * (s_d - st)  # 5.24
    mode = int(p[P_ACC_MODE])
    primed = s[S_PRIMED] != 0.0
    if mode == ACC_ANALYTIC:  # d/dt of 5.23-5.24 (d²y_static/dθ² θ̇_d² neglected)
        a_r = (L + dys) * theta_ddot_d + yddd + lambda_f * (pd_dot - p_dot)
        al_r = (1.0 + dps) * theta_ddot_d + fddd + lambda_m * (sd_dot - s_dot)
    elif mode == ACC_DERIVATIVE:
        a_r = derivative_update(s, S_D_VR, inv, v_r)
        al_r = derivative_update(s, S_D_WR, inv, w_r)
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
        f_ff = p[P_M_TIP] * (a_r + g * math.cos(st))
        m_ff = p[P_I_TIP] * al_r
    else:
        f_ff = 0.0
        m_ff = 0.0
    f_tr = p[P_K_FV] * e_v + p[P_K_FI] * s[S_INT_V] + f_ff  # 5.25 (+ 5.162)
    m_tr = p[P_K_MV] * e_w + p[P_K_MI] * s[S_INT_W] + m_ff  # 5.26 (+ 5.163)
    s[S_Y_L] += v_r * dt  # y_r(l, k) = y_r(l, k-1) + ΔT ẏ_r(l, k)  (5.13 inverted)
    s[S_DY_L] += w_r * dt
    ei = p[P_EI]
    load_accel = g * math.cos(theta) if p[P_GRAV] != 0.0 else 0.0
    f_br, m_br, _, _, _, _, ydot0, dydot0, _ = recursion_solve(
        p[P_REC:P_REC + REC_P_SLOTS], s[S_REC:], s[S_Y_L], s[S_DY_L], -m_tr / ei, f_tr / ei, v_r, a_r,  # 5.11-5.12
        load_accel, _NO_VELOCITIES)
    root_rate = p[P_L0] * theta_dot  # ẏ(0) = l0 θ̇
    e0 = ydot0 - root_rate
    e0w = dydot0 - theta_dot  # ẏ'(0) = θ̇
    f_b = f_br + p[P_K_FB] * e0  # 5.27
    m_b = m_br + p[P_K_MB] * e0w  # 5.28 (5.165 misprints f_Br)
    if p[P_HAS_LP] != 0.0:  # SignalConditioning.root_filter_hz (not in the thesis)
        f_b = lowpass_update(s, S_LP_F, p[P_LPF], p[P_LPF + 1], p[P_LPF + 2], p[P_LPF + 3], p[P_LPF + 4], f_b)
        m_b = lowpass_update(s, S_LP_M, p[P_LPM], p[P_LPM + 1], p[P_LPM + 2], p[P_LPM + 3], p[P_LPM + 4], m_b)
    fbe, mbe, fte, mte = shape_loads(y_t, phi_t, p[P_LEN], ei)
    p_b = e0 * (f_br - fbe) + e0w * (m_br - mbe)  # 5.160
    p_t = e_v * (f_tr - fte) + e_w * (m_tr - mte)  # 5.161
    return FlexibleLinkOutput(
        p_d, pt, s_d, st, pd_dot, p_dot, sd_dot, s_dot, v_r, w_r, a_r, al_r,
        f_tr, m_tr, f_ff, m_ff, f_br, m_br, ydot0, dydot0, root_rate, theta_dot,
        f_b, m_b, fbe, mbe, fte, mte, p_b, p_t,
    )  # fmt: skip


_NO_VELOCITIES = np.zeros(0)  # the controller never passes the sections' actual velocities (k_v = 0)


class FlexibleLinkController:
    """Sec. 5.2 control of the flexible link (see the module docstring for the law).

    :meth:`step` is :func:`flex_step` on the vectors :attr:`p` (constants)
    and :attr:`s` (state), built here; the controller
    (:class:`~systems.boom.controllers.vdc.controller.VDCController`) keeps
    them inside its own (:meth:`bind`).

    Parameters
    ----------
    boom : params.BoomParams
        The controller's model of the boom: EI, ρ, length, tip load (which
        may differ from the plant's).
    geometry : params.ClosedChainGeometry
        Fixes the clamp offset l0 and hence the flexible length l.
    gains : VDCGains
        k_fv, k_fI, k_mv, k_mI, k_fB, k_mB, λ_f, λ_m, k_v, N.
    sample_time_s : float
        ΔT (s).
    conditioning : SignalConditioning
        ``tip_rates``, ``desired_tip_rates`` (Table 2).
    options : VDCOptions
        ``tip_load_feedforward``, ``beam_gravity``,
        static table settings.
    theta_range_rad : (float, float)
        Range of the static-deflection table.
    """

    __slots__ = (
        "boom", "gains", "conditioning", "options", "dt", "length", "l0", "boom_length", "ei", "rho",
        "table", "recursion", "m_tip0", "table_dm", "p", "s", "_lp",
    )

    def __init__(
        self,
        boom: BoomParams,
        geometry: ClosedChainGeometry,
        gains: VDCGains,
        *,
        sample_time_s: float = SAMPLE_TIME_S,
        conditioning: SignalConditioning | None = None,
        options: VDCOptions | None = None,
        theta_range_rad: tuple[float, float] = (math.radians(0.0), math.radians(90.0)),
    ) -> None:
        self.boom = boom
        self.gains = gains
        self.conditioning = conditioning or SignalConditioning()
        self.options = options or VDCOptions()
        self.dt = float(sample_time_s)
        self.l0 = boom.clamp_offset_m(geometry)
        self.length = boom.flexible_length_m(geometry)
        self.boom_length = boom.total_length_m  # L of eq. 5.22
        self.ei = boom.bending_stiffness_n_m2
        self.rho = boom.mass_per_length_kg_m
        self.m_tip0 = boom.tip.mass_kg
        self.table_dm = None
        self.table = StaticDeflectionTable(
            boom, geometry, theta_min_rad=theta_range_rad[0], theta_max_rad=theta_range_rad[1],
            step_rad=math.radians(self.options.static_table_step_deg), n_elements=self.options.fe_elements,
            axial_gravity=self.options.static_axial_gravity,
        )
        self.recursion = BeamRecursion(self.length, self.ei, self.rho, gains.n_sections, self.dt, k_v=gains.k_v,
                                       section_rates=self.conditioning.section_rates)
        if self.conditioning.tip_accel not in _ACC:
            raise ValueError(f"unknown tip_accel mode {self.conditioning.tip_accel!r}")
        fc = self.conditioning.root_filter_hz
        self._lp = SecondOrderLowPass(fc, self.conditioning.root_filter_zeta, self.dt) if fc > 0.0 else None
        self.p = self._constants(boom.tip.mass_kg, boom.tip.rotary_inertia_kg_m2)
        self.s = np.zeros(S_REC + self.recursion.rs.size)
        self.recursion.rp = self.p[P_REC:P_REC + REC_P_SLOTS]
        self.recursion.rs = self.s[S_REC:]
        self.reset()

    def _constants(self, m_tip: float, i_tip: float) -> np.ndarray:
        g, c, o = self.gains, self.conditioning, self.options
        hdr = np.zeros(P_HDR)
        hdr[P_DT:P_G + 1] = (self.dt, self.boom_length, self.l0, self.length, self.ei, self.rho, m_tip, i_tip,
                             self.m_tip0, g.k_fv, g.k_fi, g.k_mv, g.k_mi, g.k_fb, g.k_mb, g.lambda_f, g.lambda_m, G)
        hdr[P_DERIV_DESIRED] = c.desired_tip_rates == "derivative"
        hdr[P_DERIV_TIP] = c.tip_rates == "derivative"
        hdr[P_FF] = o.tip_load_feedforward
        hdr[P_GRAV] = o.beam_gravity
        hdr[P_ACC_MODE] = _ACC[c.tip_accel]
        hdr[P_INV] = 1.0 / (35.0 * self.dt)
        if self._lp is not None:
            hdr[P_HAS_LP] = 1.0
            hdr[P_LPF:P_LPF + 5] = self._lp.coefficients
            hdr[P_LPM:P_LPM + 5] = self._lp.coefficients
        hdr[P_REC:P_REC + REC_P_SLOTS] = self.recursion.rp
        blocks = [hdr, self.table.block]
        hdr[P_OFF_TAB] = P_HDR
        if self.table_dm is not None:
            hdr[P_HAS_DM] = 1.0
            hdr[P_OFF_DM] = P_HDR + self.table.block.size
            blocks.append(self.table_dm.block)
        return np.concatenate(blocks)

    @property
    def m_tip(self) -> float:
        """The tip mass of the feed-forward and of the desired sag (kg); the adaptation writes it."""
        return float(self.p[P_M_TIP])

    @m_tip.setter
    def m_tip(self, value: float) -> None:
        self.p[P_M_TIP] = value

    @property
    def i_tip(self) -> float:
        """The tip load's rotary inertia of the moment feed-forward (kg m²)."""
        return float(self.p[P_I_TIP])

    @i_tip.setter
    def i_tip(self, value: float) -> None:
        self.p[P_I_TIP] = value

    def bind(self, p: np.ndarray, s: np.ndarray) -> None:
        """Keep the constants and the state in ``p``, ``s`` (views into a controller's vectors, same lengths)."""
        p[:] = self.p
        s[:] = self.s
        self.p, self.s = p, s
        self.recursion.rp = p[P_REC:P_REC + REC_P_SLOTS]
        self.recursion.rs = s[S_REC:]

    def reset(self, theta: float | None = None, y_t: float = 0.0, phi_t: float = 0.0) -> None:
        """Clear all state; ``y_r(l)``, ``y'_r(l)`` start at the measured tip (if θ is given)."""
        s = self.s
        s[:S_REC] = 0.0
        for k in range(6):
            derivative_unprime(s, S_D_PD + DERIVATIVE_SLOTS * k)
        rec_reset(self.recursion.rp, self.recursion.rs)
        if theta is not None:
            s[S_Y_L] = self.boom_length * theta + y_t
            s[S_DY_L] = theta + phi_t

    def enable_load_adaptation(self, boom: BoomParams, geometry: ClosedChainGeometry,
                               delta_kg: float = 30.0) -> None:
        """Let the desired static sag follow ``m_tip`` (an adapted tip mass, :mod:`systems.boom.controllers.vdc.adaptive`).

        Tabulates the sag per kg of tip mass, ``(sag(m₀ + Δ) − sag(m₀))/Δ``
        (Δ = 30 kg, P-δ included as in :class:`StaticDeflectionTable`); the
        sag is then ``sag(m₀) + (m_tip − m₀) ∂sag/∂m`` (the residual
        curvature in m, from the P-δ term, is < 1 % of the change).  Call it
        before :meth:`bind` (the constants grow by the table).
        """
        heavy = boom.with_tip_mass(boom.tip.mass_kg + delta_kg)
        t0 = self.table
        t1 = StaticDeflectionTable(heavy, geometry, theta_min_rad=t0.theta0,
                                   theta_max_rad=t0.theta0 + t0.step * (t0.n - 1) + 1e-12, step_rad=t0.step,
                                   n_elements=self.options.fe_elements, axial_gravity=self.options.static_axial_gravity)
        t1._set(*([(a - b) / delta_kg for a, b in zip(t1._column_values(k), t0._column_values(k))]
                  for k in range(4)))
        self.table_dm = t1
        p = self._constants(self.m_tip, self.i_tip)
        self.p = p
        self.recursion.rp = p[P_REC:P_REC + REC_P_SLOTS]

    def desired_tip(self, theta_d: float) -> tuple[float, float]:
        """``(y_d(l), y'_d(l)) = (L θ_d + y_t,static(θ_d), θ_d + φ_t,static(θ_d))`` (:func:`flex_desired_tip`)."""
        return flex_desired_tip(self.p, theta_d)

    def step(
        self,
        theta_d: float,
        theta_dot_d: float,
        theta: float,
        theta_dot: float,
        y_t: float,
        phi_t: float,
        y_t_dot: float,
        phi_t_dot: float,
        theta_ddot_d: float = 0.0,
        theta_tip: float | None = None,
        theta_dot_tip: float | None = None,
        tip_dyn: Sequence[float] | None = None,
    ) -> FlexibleLinkOutput:
        """One sample of Sec. 5.2 (eq. 5.13-5.28, 5.160-5.161), :func:`flex_step`.

        Parameters
        ----------
        theta_d, theta_dot_d : float
            Desired boom angle and rate (rad, rad/s).
        theta, theta_dot : float
            Measured boom angle (encoder) and its eq. 6.2 rate.
        y_t, phi_t, y_t_dot, phi_t_dot : float
            Observer: tip deflection, slope (relative to the rigid line) and
            their rates.
        theta_ddot_d : float
            Desired boom acceleration (rad/s²); used by ``tip_accel="analytic"``.
        theta_tip, theta_dot_tip : float or None
            θ and θ̇ for the tip arc and angle (default: ``theta``,
            ``theta_dot``), e.g. the observer's filtered estimates.
        tip_dyn : sequence of 6 floats or None
            ``(y, ẏ, ÿ, φ, φ̇, φ̈)``: a dynamic tip deflection and slope
            target relative to the rigid line at θ_d (m, rad and rates),
            added to the static one (:class:`systems.boom.controllers.vdc.reference.ReferenceGenerator`,
            not in the thesis); None: the thesis' ``y_d(l) = L θ_d +
            y_t,static``.
        """
        dyn = (0.0,) * 6 if tip_dyn is None else tuple(tip_dyn)
        return flex_step(self.p, self.s, theta_d, theta_dot_d, theta, theta_dot, y_t, phi_t, y_t_dot, phi_t_dot,
                         theta_ddot_d, theta if theta_tip is None else theta_tip,
                         theta_dot if theta_dot_tip is None else theta_dot_tip, tip_dyn is not None, *dyn)
