"""The Virtual Decomposition Controller of the flexible hydraulic boom (thesis Ch. 5-6).

:class:`VDCController` implements the :class:`scenarios.protocols.Controller`
protocol: ``reset(meas)``, ``step(t, meas) -> (u,)`` (valve voltage, saturated
to ±10 V), ``record`` (the internal signals of the last step, SI units) and
``sample_time_s``.  Its only inputs are :class:`systems.boom.measurements.Measurements`
(quantised encoder θ, IMU gyros/accelerometers — through the injected tip
observer —, transducer pressures p_a, p_b, p_s, the last u); everything else
is derived inside.

One sample (2 ms), in the thesis' order:

1. **Signal conditioning** (Appendix A, Table 2; :class:`systems.boom.controllers.vdc.gains.SignalConditioning`):
   θ̇ by the eq. 6.2 derivative estimator; GMA (eq. 6.3, α = 0.04) on p_s,
   p_a, p_b, f_p, f_pr, ẋ_r, ẋ (each switchable); the tip arc and tip angle
   rates by eq. 6.2 (or from the observer).
2. **Closed-chain kinematics** (Sec. 5.3.1): q, x, q1, q2 and their rates
   from θ, θ̇ (eq. 5.32-5.39, :mod:`systems.boom.controllers.vdc.kinematics`).
3. **Trajectory** (Sec. 6.4): θ_d, θ̇_d, θ̈_d; the desired piston
   ``x_d = x(θ_d)``, ``ẋ_d = (∂x/∂q)(θ_d) θ̇_d``,
   ``ẍ_d = (∂x/∂q) θ̈_d + (∂²x/∂q²) θ̇_d²``; the required piston velocity
   ``ẋ_r = ẋ_d + λ_x (x_d - x)`` (5.150) and
   ``ẍ_r = ẍ_d + λ_x (ẋ_d - ẋ)``; the closed chain's required joint rate
   ``q̇_r = ẋ_r / (∂x/∂q)`` (5.81 inverted, at the measured configuration)
   and ``q̈_r = (ẍ_r - (∂²x/∂q²) θ̇ q̇_r) / (∂x/∂q)``; every required frame
   velocity (5.84-5.90) and its time derivative
   (:meth:`ClosedChainKinematics.frame_accelerations`).
4. **Flexible link** (Sec. 5.2, :class:`systems.boom.controllers.vdc.flexible_link.FlexibleLinkController`):
   required tip rates, tip PI forces (+ load feed-forward), backward
   recursion to f_Br, m_Br, root forces f_B, m_B (5.27-5.28); the closed
   chain's required force at its driving cutting point
   ``^Tcc F_r = ^Tcc U_B3 [0, f_B, m_B]`` (5.29-5.31).
5. **Closed chain** (Sec. 5.4-5.5, :mod:`systems.boom.controllers.vdc.closed_chain`): required net
   forces (5.104-5.107), load distribution (5.66-5.74) of ``^Tcc F_r`` by its
   own direction, required internal force (5.75-5.80), force
   transformations (5.108-5.114), ``f_cr = x_fᵀ ^B22 F_r`` (5.115).
6. **Actuator** (Sec. 5.6, :mod:`systems.boom.controllers.vdc.actuator`): friction compensation,
   ``f_pr``, ``ḟ_pr``, ``u_fd`` (5.149), the valve inverse (5.148), ±10 V.
7. **Virtual power flows** (eq. 3.16; option ``compute_vpf``): at every
   frame of the closed chain, with "actual" force vectors built by the same
   construction from the model net forces at the measured motion (θ̈ by
   eq. 6.2 applied to θ̇) and ``^Tcc F = ^Tcc U_B3 [0, f̂_B, m̂_B]``, where
   f̂_B, m̂_B are the observer-based estimates of
   :func:`systems.boom.controllers.vdc.flexible_link.shape_loads`; the flexible link's p_B, p_T
   (5.160-5.161) and the actuator coupling term ``(ẋ_r - ẋ)(f_cr - f_c)``.
   They are logged, never used for control.

Departures from / readings of the printed thesis (each documented where
implemented):

* effective chamber lengths ``(V_0 + A x)/A`` in 5.141-5.149, pressures
  clipped into [p_r, p_s] and valve gains bounded below (:mod:`systems.boom.controllers.vdc.actuator`);
* 5.23-5.24 read as desired-minus-actual; the desired tip includes the
  static sag of the controller's FE model (:mod:`systems.boom.controllers.vdc.flexible_link`);
* the closed chain is driven by ``f_B, m_B`` of 5.27-5.28 (5.29 left), not
  by ``f_Br, m_Br``;
* optionally (``SignalConditioning.root_filter_hz``, on in the
  ``"regularised"`` set at 6 Hz, off in ``"thesis"``) ``f_B, m_B`` pass a
  2nd-order low-pass before 5.29-5.31: their k_mB term carries the time
  derivative of the required tip force, i.e. the observed tip acceleration,
  whose gain at the 17.7 Hz second bending mode destabilises the loop
  (:class:`systems.boom.controllers.vdc.gains.SignalConditioning`);
* the desired tip's static sag includes the axial-gravity (P-δ) softening
  of the observer's model (``VDCOptions.static_axial_gravity``);
* with ``VDCGains.tip_reference="modal"`` (the ``tuned`` set) the trajectory
  passes :class:`systems.boom.controllers.vdc.reference.ReferenceGenerator` first: the joint command
  θ_c leads the path by the first-mode inversion (``path_feedforward``) and
  the flexible link's desired tip gains the first mode's response to θ_c
  (``FlexibleLinkController.step(tip_dyn=...)``); steps 3-6 then use θ_c.
  The record keeps ``theta_ref`` = the requested θ, ``theta_gov`` = the
  governed one (:class:`systems.boom.controllers.vdc.reference.GovernedTrajectory`), ``theta_cmd`` = θ_c;
* integral action in 5.150 (``VDCGains.k_ix``): ``ẋ_r += k_ix ∫(x_d - x)``,
  clamped to ``ix_limit_m_s`` and frozen while the valve is saturated in its
  direction;
* tip-load force/moment and beam-weight feed-forward (default on,
  :class:`systems.boom.controllers.vdc.gains.VDCOptions`; ``options="literal"`` switches them off);
* f_p formed from the raw pressures before its GMA; ḟ_pr is the eq. 6.2
  derivative of the filtered f_pr; the chain uses the unfiltered ẋ_r;
* every derivative of the flexible link selectable between the printed
  backward differences and smoother forms (:class:`systems.boom.controllers.vdc.gains.SignalConditioning`);
* the load distribution uses each vector's own direction (``^Tcc F_r`` for
  the required forces, ``^Tcc F`` for the actual ones); sign(0) = +1 in
  5.67.  The chain being statically determinate, the split changes only η,
  never f_cr;
* misprints corrected: 5.60 (product, not sum), 5.88-5.89 (transposes,
  ẋ_r), 5.95 (sign), 5.165 (m_Br), 6.2 (x(kh - 5h)) — here and in
  :mod:`systems.boom.controllers.vdc.kinematics`, :mod:`vdc.spatial`, :mod:`vdc.filters`.

Record keys (all floats, SI): see :data:`RECORD_KEYS`.
"""

from __future__ import annotations

import math
import warnings
from typing import TYPE_CHECKING, Any, Protocol

from hydraulics.params import HydraulicsParams
from systems.boom.params.beam import BoomParams
from fem.constants import GRAVITY_M_S2
from systems.boom.params.constants import SAMPLE_TIME_S
from systems.boom.params.geometry import ClosedChainGeometry
from systems.boom.params.rigid import ClosedChainBodies
from systems.boom.controllers.vdc.actuator import ActuatorController
from systems.boom.controllers.vdc.closed_chain import ClosedChainModel, chain_vpfs
from vdc.filters import DerivativeFilter
from systems.boom.controllers.vdc.flexible_link import FlexibleLinkController
from systems.boom.controllers.vdc.gains import (
    SignalConditioning,
    VDCGains,
    VDCOptions,
    get_conditioning,
    get_gains,
    get_options,
)
from systems.boom.controllers.vdc.kinematics import ClosedChainKinematics
from systems.boom.measurements import Measurements
from vdc.planar import gravity_in_frame, regressor, transform_force
from vdc.trajectory import Trajectory

if TYPE_CHECKING:  # pragma: no cover
    from systems.boom.controllers.vdc.adaptive import AdaptationGains

__all__ = ["RECORD_KEYS", "RigidTipObserver", "TipObserver", "VDCController", "tip_from_estimate"]

#: Margin (rad) beyond the stroke within which θ and θ_d are accepted; values
#: outside are clamped before the kinematics (keeps eq. 5.37-5.39 regular).
THETA_MARGIN_RAD = math.radians(20.0)


class TipObserver(Protocol):
    """What the controller needs from the tip observer (e.g. :class:`systems.boom.controllers.vdc.observer.BoomObserver`).

    ``reset(meas)`` and ``update(meas)`` return an estimate that is either an
    object with the attributes ``tip_deflection_m``, ``tip_slope_rad``,
    ``tip_deflection_rate_m_s``, ``tip_slope_rate_rad_s``
    (:class:`systems.boom.controllers.vdc.observer.ObserverEstimate`) or a 4-sequence
    ``(y_t, φ_t, ẏ_t, φ̇_t)``: tip deflection (m) and slope (rad) relative to
    the rigid line, and their rates.
    """

    def reset(self, meas: Measurements) -> Any: ...

    def update(self, meas: Measurements) -> Any: ...


class RigidTipObserver:
    """Stand-in observer that reports an undeformed boom (all zeros).

    For tests, benchmarks and a rigid-boom reference; a real controller
    passes :class:`systems.boom.controllers.vdc.observer.BoomObserver`.
    """

    __slots__ = ()

    _ZERO = (0.0, 0.0, 0.0, 0.0)

    def reset(self, meas: Measurements) -> tuple[float, float, float, float]:
        return self._ZERO

    def update(self, meas: Measurements) -> tuple[float, float, float, float]:
        return self._ZERO


def tip_from_estimate(est: Any) -> tuple[float, float, float, float, float | None, float | None]:
    """``(y_t, φ_t, ẏ_t, φ̇_t, θ̂, θ̂̇)`` from an observer estimate (see :class:`TipObserver`).

    θ̂, θ̂̇ are the estimate's ``theta_rad``, ``theta_rate_rad_s`` if it has
    them, else None.
    """
    try:
        tip = (est.tip_deflection_m, est.tip_slope_rad, est.tip_deflection_rate_m_s, est.tip_slope_rate_rad_s)
    except AttributeError:
        y, p, yd, pd = est
        return (float(y), float(p), float(yd), float(pd), None, None)
    return tip + (getattr(est, "theta_rad", None), getattr(est, "theta_rate_rad_s", None))


RECORD_KEYS: tuple[str, ...] = (
    # boom angle and piston
    "theta", "theta_ref", "theta_gov", "theta_cmd", "theta_dot_ref", "theta_ddot_ref", "theta_dot_est", "theta_ddot_est",
    "x", "xdot", "x_ref", "xdot_des", "xdot_ref", "xdot_ref_filt", "xdot_filt", "theta_dot_req",
    # forces and valve
    "f_cr", "f_pr", "f_ref", "f_pr_dot", "f_p", "f_f", "f_c_meas", "u_fd", "u_raw", "u", "saturated",
    "p_a_filt", "p_b_filt", "p_s_filt", "friction_z", "friction_xdot_tilde",
    # flexible link
    "tip_ref", "tip_target", "tip_est", "tip_slope_ref", "tip_slope_est", "tip_rate_ref", "tip_rate_est",
    "tip_slope_rate_ref", "tip_slope_rate_est", "tip_rate_req", "tip_slope_rate_req",
    "tip_accel_req", "tip_slope_accel_req", "y_t", "phi_t",
    "f_tr", "m_tr", "f_tff", "m_tff", "f_br", "m_br", "f_b", "m_b", "f_b_est", "m_b_est",
    "root_rate_req", "root_slope_rate_req",
    # closed chain
    "alpha1", "alpha2", "eta_x", "eta_y", "eta_z", "f_tcc_x", "f_tcc_y", "m_tcc",
    "f_c_model",
    # virtual power flows (eq. 3.16, 5.160-5.161, 5.182)
    "vpf_bcc", "vpf_b1", "vpf_b11", "vpf_t1", "vpf_b2", "vpf_b21", "vpf_b22", "vpf_t2", "vpf_tcc",
    "vpf_flex_b", "vpf_flex_t", "vpf_actuator",
)  # fmt: skip


class VDCController:
    """Virtual Decomposition Controller (thesis Ch. 5, Sec. 6.2-6.4); see the module docstring.

    Parameters
    ----------
    boom : params.BoomParams
        The controller's model of the boom (EI, ρ, lengths, tip load).  A
        scenario may give the plant a different (e.g. heavier) one.
    geometry : params.ClosedChainGeometry
        Closed-chain geometry (kinematics, clamp offset).
    bodies : params.ClosedChainBodies
        Table 6.1 rigid-body parameters (Θ_A of eq. 5.103).
    hydraulics_params : hydraulics.params.HydraulicsParams
        Valve coefficients, pressures, areas, dead volumes, bulk modulus,
        friction parameters.
    gains : VDCGains or str
        Gain set or its name (``"thesis"``, ``"tuned"``), :mod:`systems.boom.controllers.vdc.gains`.
    trajectory : vdc.trajectory.Trajectory
        θ_d(t) (Sec. 6.4).
    observer : TipObserver or None
        Tip deflection/slope estimator; ``None`` uses :class:`RigidTipObserver`.
    sample_time_s : float, keyword-only
        Control period (s), also ΔT of eq. 5.13-5.21; default 2 ms.
    conditioning : SignalConditioning or str, keyword-only
        Filter switches (default ``"thesis"`` = Table 2).
    options : VDCOptions or str, keyword-only
        Model options (default ``"default"``).
    adapt : bool, keyword-only
        Parameter adaptation with projection (:mod:`systems.boom.controllers.vdc.adaptive`); False
        (default) is the fixed controller, unchanged.  With an observer that
        estimates the load (:class:`systems.boom.controllers.vdc.observer.load.LoadAwareObserver`) the
        tip mass follows the composite law and, once the load has settled,
        the reference model (and a sine still to come, see ``regovern``) is
        re-tuned for it.
    adaptation_gains : systems.boom.controllers.vdc.adaptive.AdaptationGains or None, keyword-only
        Time constants and the groups that adapt (default
        :class:`~systems.boom.controllers.vdc.adaptive.AdaptationGains`).
    adaptation_tracking : bool, keyword-only
        Compute and record the drives ``s`` without adapting (the fixed
        controller with the bookkeeping; how :data:`systems.boom.controllers.vdc.adaptive.S_REF` is
        measured).
    regovern : callable or None, keyword-only
        ``mass_kg -> trajectory``: the scenario's reference governor for a
        given tip load; called when the load has been identified before a
        sine starts.
    compiled : bool or "auto", keyword-only
        Run each sample as one numba kernel (:mod:`systems.boom.controllers.vdc.compiled`, the same
        arithmetic as :meth:`step`'s Python, tested against it): True
        requires it (``ValueError`` at reset where it cannot run), "auto"
        uses it where it can (:func:`systems.boom.controllers.vdc.compiled.step.unsupported` says
        why not: adaptation, other observers, no numba), False (default)
        runs the Python step.  Kept as ``compiled_request`` and read at each
        reset.  While compiled, ``flex``, ``actuator`` and ``observer`` keep
        the state of the last reset; :attr:`record` is built from
        :attr:`record_array` on access.
    """

    def __init__(
        self,
        boom: BoomParams,
        geometry: ClosedChainGeometry,
        bodies: ClosedChainBodies,
        hydraulics_params: HydraulicsParams,
        gains: VDCGains | str,
        trajectory: Trajectory,
        observer: TipObserver | None,
        *,
        sample_time_s: float = SAMPLE_TIME_S,
        conditioning: SignalConditioning | str = "thesis",
        options: VDCOptions | str = "default",
        adapt: bool = False,
        adaptation_gains: "AdaptationGains | None" = None,
        adaptation_tracking: bool = False,
        regovern=None,
        compiled: bool | str = False,
    ) -> None:
        if compiled not in (True, False, "auto"):
            raise ValueError(f"compiled must be True, False or 'auto', got {compiled!r}")
        self.compiled_request = compiled
        self._compiled = None
        self.compiled_reason: str | None = None
        if not isinstance(boom, BoomParams):
            raise ValueError(f"boom must be a BoomParams, got {boom!r}")
        if not isinstance(geometry, ClosedChainGeometry):
            raise ValueError(f"geometry must be a ClosedChainGeometry, got {geometry!r}")
        if not hasattr(trajectory, "evaluate"):
            raise ValueError(f"trajectory must have evaluate(t) -> (θ, θ̇, θ̈), got {trajectory!r}")
        h = float(sample_time_s)
        if not (math.isfinite(h) and h > 0.0):
            raise ValueError(f"sample_time_s must be a finite number > 0, got {sample_time_s!r}")
        self.sample_time_s = h
        self.gains = get_gains(gains)
        self.conditioning = get_conditioning(conditioning)
        self.options = get_options(options)
        if abs(self.gains.sample_time_s - h) > 1e-12:
            warnings.warn(
                f"gain set tuned for {self.gains.sample_time_s} s, controller runs at {h} s",
                stacklevel=2,
            )
        self.boom = boom
        self.geometry = geometry
        self.bodies = bodies
        self.hydraulics_params = hydraulics_params
        self.trajectory = trajectory
        self.observer = RigidTipObserver() if observer is None else observer
        self.kin = ClosedChainKinematics(geometry, hydraulics_params.cylinder)
        g = self.gains
        self.chain = ClosedChainModel(self.kin, bodies, k_b1=g.k_b1, k_b11=g.k_b11, k_b21=g.k_b21, k_b22=g.k_b22)
        self._th_lo = self.kin.theta_min - THETA_MARGIN_RAD
        self._th_hi = self.kin.theta_max + THETA_MARGIN_RAD
        self.flex = FlexibleLinkController(
            boom, geometry, g, sample_time_s=h, conditioning=self.conditioning, options=self.options,
            theta_range_rad=(self._th_lo, self._th_hi),
        )
        self.actuator = ActuatorController(
            hydraulics_params, g, sample_time_s=h, conditioning=self.conditioning, options=self.options,
        )
        self._tip_from_observer = self.conditioning.tip_angle_source == "observer"
        self.reference = None
        if g.tip_reference == "modal":
            from systems.boom.controllers.vdc.reference import FirstModeModel, ReferenceGenerator

            mode = FirstModeModel.from_boom(boom, geometry, damping_ratio=g.tip_reference_zeta,
                                            n_elements=self.options.fe_elements)
            self.reference = ReferenceGenerator(trajectory, mode, sample_time_s=h, invert_path=g.path_feedforward)
        self.adaptation = None
        if adapt or adaptation_tracking:
            from systems.boom.controllers.vdc.adaptive import AdaptationGains, BoomAdaptation, parameter_table

            ag = AdaptationGains() if adaptation_gains is None else adaptation_gains
            self.flex.enable_load_adaptation(boom, geometry)
            sag_per_kg = abs(self.flex.table_dm.lookup(ag.reference_angle_rad)[0])
            table = parameter_table(boom, bodies, hydraulics_params, lambda_f=g.lambda_f,
                                    static_sag_per_kg_m=sag_per_kg, gains=ag)
            self.adaptation = BoomAdaptation(table, sample_time_s=h, enabled=bool(adapt),
                                             composite_time_s=ag.tau_composite_s, groups=ag.groups)
            self.actuator.track_regressors = True
        self._reference_mass = boom.tip.mass_kg
        self._reference0 = self.reference
        self._trajectory0 = trajectory
        self._regovern = regovern
        self.reference_retunes = 0
        self._requested = getattr(trajectory, "requested_position", None)
        self._ix = 0.0
        self._d_theta = DerivativeFilter(h)
        self._d_theta_dot = DerivativeFilter(h)
        self._record: dict[str, float] = {}
        self._started = False

    # ------------------------------------------------------------------
    @property
    def record(self) -> dict[str, float]:
        """Internal signals of the last step (see :data:`RECORD_KEYS`), SI units."""
        if self._compiled is not None:
            return dict(zip(RECORD_KEYS, self._compiled.record.tolist())) if self._stepped else {}
        return self._record

    @property
    def record_array(self):
        """The compiled step's record as a float vector in :data:`RECORD_KEYS` order (updated in place
        each sample; see :attr:`record_keys`), or None when the step runs in Python."""
        return self._compiled.record if self._compiled is not None else None

    @property
    def record_keys(self) -> tuple[str, ...]:
        """The names of :attr:`record_array`'s entries."""
        return RECORD_KEYS

    @property
    def compiled(self) -> bool:
        """Whether the samples run as the compiled kernel (decided at reset)."""
        return self._compiled is not None

    def _clamp(self, th: float) -> float:
        lo, hi = self._th_lo, self._th_hi
        if th < lo:
            return lo
        if th > hi:
            return hi
        return th if th == th else lo

    def reset(self, meas: Measurements) -> None:
        """Start from the first sample (plant at rest): prime θ filters, observer, link state."""
        th = self._clamp(meas.theta_rad)
        self._d_theta.reset(th)
        self._d_theta_dot.reset(0.0)
        y_t, phi_t, _, _, _, _ = tip_from_estimate(self.observer.reset(meas))
        self.flex.reset(th, y_t, phi_t)
        self.actuator.reset()
        if self._reference0 is not None:
            self.trajectory = self._trajectory0
            self.reference = self._reference0
            self._reference_mass = self.boom.tip.mass_kg
            self.reference_retunes = 0
            self.reference.reset()
        if self.adaptation is not None:
            self.adaptation.reset()
            self._apply_estimates()
        self._ix = 0.0
        self._u_last = 0.0
        self._record = {}
        self._started = True
        self._stepped = False
        self._compiled = None
        if self.compiled_request:
            from systems.boom.controllers.vdc.compiled.step import CompiledStep, unsupported

            self.compiled_reason = unsupported(self)
            if self.compiled_reason is None and not (len(meas.gyro_rad_s) == 3 and len(meas.accel_m_s2) == 3):
                self.compiled_reason = "the compiled step reads three IMUs"
            if self.compiled_reason is None:
                try:
                    self._compiled = CompiledStep.from_controller(self)
                except NotImplementedError as exc:  # a configuration a subsystem kernel does not cover
                    self.compiled_reason = str(exc)
            if self.compiled_reason is not None and self.compiled_request is True:
                raise ValueError(f"compiled=True, but the compiled step cannot run: {self.compiled_reason}")

    def _apply_estimates(self) -> None:
        """Put the adapted parameters (:mod:`systems.boom.controllers.vdc.adaptive`) into the chain, the link and the actuator.

        Only the groups that adapt are written each sample (the others keep
        the nominal values set at reset).
        """
        ad = self.adaptation
        groups = ad.groups
        chain = self.chain
        if "rigid body b11" in groups:
            chain.theta_b11 = ad.body_theta("b11")
        if "rigid body b21" in groups:
            chain.theta_b21 = ad.body_theta("b21")
        if "rigid body b22" in groups:
            chain.theta_b22 = ad.body_theta("b22")
        p = ad.values
        self.flex.m_tip = p[ad.i_tip_m]
        self.flex.i_tip = p[ad.i_tip_i]
        if any(g in groups for g in ("piston friction", "cylinder", "valve")):
            self.actuator.set_parameters([p[i] for i in ad.i_fric], p[ad.i_beta], p[ad.i_aa], p[ad.i_ab],
                                         [p[i] for i in ad.i_valve])

    def _adapt(self, t_s: float, st, thd: float, qd_r: float, qdd_r: float, ang, v_r, v, fl, act) -> None:
        """Drives of every adapted parameter (seed 001 eq. 102, 121-123) and one projection step (eq. 8)."""
        ad = self.adaptation
        dv_r = self.kin.frame_accelerations(st, thd, qd_r, qdd_r)
        for name in ("b11", "b21", "b22"):
            a_r, a = getattr(v_r, name), getattr(v, name)
            rows = regressor(getattr(dv_r, name), a[2], a_r, gravity_in_frame(getattr(ang, name)))
            ad.drive_body(name, rows, (a_r[0] - a[0], a_r[1] - a[1], a_r[2] - a[2]))
        obs = self.observer
        m_obs = obs.tip_mass_kg if getattr(getattr(obs, "estimator", None), "observable", False) else None
        if m_obs is None and hasattr(obs, "estimator"):
            # the load is not observable yet: the tip estimate carries the nominal sag, so the tracking-error
            # drive would only see noise and dynamics (held at zero until the observer knows the load)
            ad.drive_tip(0.0, 0.0, fl.slope_accel_req, fl.slope_rate_req - fl.slope_rate_est, None)
        else:
            ad.drive_tip(fl.tip_accel_req + GRAVITY_M_S2 * math.cos(fl.slope_est),
                         fl.tip_rate_req - fl.tip_rate_est, fl.slope_accel_req,
                         fl.slope_rate_req - fl.slope_rate_est, m_obs)
        y_f, y_d, y_v, e_f, sat = self.actuator.regressors
        ad.drive_friction(y_f, act.xdot_r - act.xdot)
        ad.drive_cylinder(y_d, y_v, e_f, sat)
        if sat:  # saturated valve: no tracking-error drive, only the composite term of the load
            ad.freeze()
            ad.drive_tip(0.0, 0.0, 0.0, 0.0, m_obs)
        if ad.adapter.enabled:
            ad.update()
            self._apply_estimates()
            if self.reference is not None and m_obs is not None:
                m_hat = ad.values[ad.i_tip_m]
                if abs(m_hat - self._reference_mass) >= 3.0 and abs(m_hat - m_obs) <= 1.0:
                    self._retune_reference(m_hat, t_s)

    def _retune_reference(self, mass_kg: float, t_s: float) -> None:
        """Certainty equivalence: the first-mode reference model (:mod:`systems.boom.controllers.vdc.reference`) for the adapted load.

        The mode's frequency and compliance move with the load (1.16 Hz at
        60 kg, 0.98 Hz at 90 kg); the generator's state (the mode's response)
        carries over.  Called once the adapted mass has settled on the
        observer's, i.e. at a quasi-static moment, so the path-inversion
        gains change where the path's accelerations are zero.
        """
        from systems.boom.controllers.vdc.reference import FirstModeModel, ReferenceGenerator

        old = self.reference
        trajectory = old.trajectory
        sine = getattr(trajectory, "sine", None)
        if self._regovern is not None and sine is not None and t_s < sine.start_s:
            # the sine has not started: let the governor size it for the adapted load
            trajectory = self._regovern(mass_kg)
            self.trajectory = trajectory
        mode = FirstModeModel.from_boom(self.boom.with_tip_mass(mass_kg), self.geometry,
                                        damping_ratio=self.gains.tip_reference_zeta,
                                        n_elements=self.options.fe_elements)
        new = ReferenceGenerator(trajectory, mode, sample_time_s=self.sample_time_s, invert_path=old.invert)
        new._z, new._zd, new._u_prev = old._z, old._zd, old._u_prev
        self.reference = new
        self._reference_mass = float(mass_kg)
        self.reference_retunes += 1

    def step(self, t_s: float, meas: Measurements) -> tuple[float]:
        """One control period; returns ``(u,)``, the valve voltage (V), saturated to ±10 V."""
        if not self._started:
            self.reset(meas)
        if self._compiled is not None:
            self._stepped = True
            return (self._compiled.step(t_s, meas),)
        kin = self.kin
        g = self.gains
        # 1.-2. boom angle, rate, closed-chain configuration
        th = self._clamp(meas.theta_rad)
        thd = self._d_theta.update(th)  # eq. 6.2
        thdd = self._d_theta_dot.update(thd)  # θ̈ estimate (VPF record only)
        st = kin.state(th)  # 5.32-5.36
        x = st.x
        kx = st.dx_dq
        xdot = kx * thd  # 5.37
        # 3. trajectory and required rates
        if self.reference is not None:
            rs = self.reference.step(t_s)
            th_d, thd_d, thdd_d, th_gov = rs.theta, rs.theta_dot, rs.theta_ddot, rs.theta_path
            tip_dyn = (rs.y_dyn, rs.y_dyn_dot, rs.y_dyn_ddot, rs.phi_dyn, rs.phi_dyn_dot, rs.phi_dyn_ddot)
        else:
            th_d, thd_d, thdd_d = self.trajectory.evaluate(t_s)
            th_gov = th_d
            tip_dyn = None
        th_req = th_gov if self._requested is None else self._requested(t_s)
        std = kin.state(self._clamp(th_d))
        x_d = std.x
        xdot_d = std.dx_dq * thd_d
        xddot_d = std.dx_dq * thdd_d + std.d2x_dq2 * thd_d * thd_d
        lam = g.lambda_x
        e_x = x_d - x
        xdot_r = xdot_d + lam * e_x  # 5.150
        xddot_r = xddot_d + lam * (xdot_d - xdot)
        if g.k_ix > 0.0:  # integral action (VDCGains.k_ix), with anti-windup
            u_last = self._u_last
            if not (abs(u_last) >= self.actuator.vm.u_max * (1.0 - 1e-9) and u_last * e_x > 0.0):
                self._ix += e_x * self.sample_time_s
            lim = g.ix_limit_m_s / g.k_ix
            if self._ix > lim:
                self._ix = lim
            elif self._ix < -lim:
                self._ix = -lim
            xdot_r += g.k_ix * self._ix
            if -lim < self._ix < lim:
                xddot_r += g.k_ix * e_x
        qd_r = xdot_r / kx  # 5.81 inverted
        qdd_r = (xddot_r - st.d2x_dq2 * thd * qd_r) / kx
        # 4. flexible link
        y_t, phi_t, y_t_dot, phi_t_dot, th_obs, thd_obs = tip_from_estimate(self.observer.update(meas))
        if self._tip_from_observer and th_obs is not None:
            fl = self.flex.step(th_d, thd_d, th, thd, y_t, phi_t, y_t_dot, phi_t_dot, thdd_d,
                                th_obs, thd if thd_obs is None else thd_obs, tip_dyn)
        else:
            fl = self.flex.step(th_d, thd_d, th, thd, y_t, phi_t, y_t_dot, phi_t_dot, thdd_d, tip_dyn=tip_dyn)
        tcc_b3 = kin.tcc_b3
        f_tcc_r = transform_force(tcc_b3, (0.0, fl.f_b, fl.m_b))  # 5.29, 5.31
        # 5. closed chain
        tr = kin.transforms(st)
        ang = kin.frame_angles(st)
        cf_r, _, v_r, v = self.chain.required(st, thd, qd_r, qdd_r, f_tcc_r, transforms=tr, angles=ang)
        f_cr = cf_r.f_c  # 5.115
        # 6. actuator
        act = self.actuator.step(f_cr, xdot_r, xdot, x, meas.p_a_pa, meas.p_b_pa, meas.p_s_pa)
        self._u_last = act.u
        # 6b. parameter adaptation (option; the estimates take effect from the next sample)
        if self.adaptation is not None:
            self._adapt(t_s, st, thd, qd_r, qdd_r, ang, v_r, v, fl, act)
        # 7. virtual power flows (record only)
        if self.options.compute_vpf:
            f_tcc = transform_force(tcc_b3, (0.0, fl.f_b_est, fl.m_b_est))  # 5.30, estimated
            cf, _ = self.chain.actual(st, thd, thdd, f_tcc, transforms=tr, angles=ang)
            vp = chain_vpfs(v_r, v, cf_r, cf)
            f_c_model = cf.f_c
        else:
            vp = (0.0,) * 9
            f_c_model = 0.0
        eta = cf_r.eta
        self._record = {
            "theta": th, "theta_ref": th_req, "theta_gov": th_gov, "theta_cmd": th_d,
            "theta_dot_ref": thd_d, "theta_ddot_ref": thdd_d,
            "theta_dot_est": thd, "theta_ddot_est": thdd,
            "x": x, "xdot": xdot, "x_ref": x_d, "xdot_des": xdot_d, "xdot_ref": xdot_r,
            "xdot_ref_filt": act.xdot_r, "xdot_filt": act.xdot, "theta_dot_req": qd_r,
            "f_cr": f_cr, "f_pr": act.f_pr, "f_ref": act.f_pr, "f_pr_dot": act.f_pr_dot, "f_p": act.f_p,
            "f_f": act.f_f, "f_c_meas": act.f_c_meas, "u_fd": act.u_fd, "u_raw": act.u_raw, "u": act.u,
            "saturated": act.saturated, "p_a_filt": act.p_a, "p_b_filt": act.p_b, "p_s_filt": act.p_s,
            "friction_z": act.z, "friction_xdot_tilde": act.xdot_tilde,
            "tip_ref": fl.tip_ref if th_req == th_d and tip_dyn is None else self.flex.desired_tip(th_req)[0],
            "tip_target": fl.tip_ref, "tip_est": fl.tip_est, "tip_slope_ref": fl.slope_ref,
            "tip_slope_est": fl.slope_est, "tip_rate_ref": fl.tip_rate_ref, "tip_rate_est": fl.tip_rate_est,
            "tip_slope_rate_ref": fl.slope_rate_ref, "tip_slope_rate_est": fl.slope_rate_est,
            "tip_rate_req": fl.tip_rate_req, "tip_slope_rate_req": fl.slope_rate_req,
            "tip_accel_req": fl.tip_accel_req, "tip_slope_accel_req": fl.slope_accel_req,
            "y_t": y_t, "phi_t": phi_t,
            "f_tr": fl.f_tr, "m_tr": fl.m_tr, "f_tff": fl.f_tff, "m_tff": fl.m_tff,
            "f_br": fl.f_br, "m_br": fl.m_br, "f_b": fl.f_b, "m_b": fl.m_b,
            "f_b_est": fl.f_b_est, "m_b_est": fl.m_b_est,
            "root_rate_req": fl.root_rate_req, "root_slope_rate_req": fl.root_slope_rate_req,
            "alpha1": cf_r.alpha1, "alpha2": cf_r.alpha2, "eta_x": eta[0], "eta_y": eta[1], "eta_z": eta[2],
            "f_tcc_x": f_tcc_r[0], "f_tcc_y": f_tcc_r[1], "m_tcc": f_tcc_r[2], "f_c_model": f_c_model,
            "vpf_bcc": vp[0], "vpf_b1": vp[1], "vpf_b11": vp[2], "vpf_t1": vp[3], "vpf_b2": vp[4],
            "vpf_b21": vp[5], "vpf_b22": vp[6], "vpf_t2": vp[7], "vpf_tcc": vp[8],
            "vpf_flex_b": fl.p_b, "vpf_flex_t": fl.p_t, "vpf_actuator": act.p_act,
        }  # fmt: skip
        if self.adaptation is not None:
            rec = self._record
            ad = self.adaptation
            for name, value, drive, q in zip(ad.names, ad.values, ad.drives, ad.adapter.parameters):
                rec["adapt_" + name] = value
                rec["drive_" + name] = drive
                rec["bound_lo_" + name] = q.lower
                rec["bound_hi_" + name] = q.upper
            obs_m = getattr(self.observer, "tip_mass_kg", None)
            if obs_m is not None:
                rec["observer_tip_mass_kg"] = obs_m
        return (act.u,)
