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

One source, two paths: the sample is the boom's graph
(:data:`systems.boom.controllers.vdc.wiring.WIRING`) written by :mod:`vdc.kernel` as one
plain function over float vectors (``graph_step`` of ``boom_kernel.py``) that :meth:`VDCController.reset` packs
from the subsystems (whose own vectors then become views into them, so
``flex``, ``actuator``, ``observer``, ``adaptation`` show the running
state); ``compiled`` runs it compiled by numba
(:mod:`vdc.jit`), else as Python.  Closing a block
of the load estimate and re-tuning the reference generator (rare, FE models
and fits) run in Python between the compiled parts.

Record keys (all floats, SI): see :data:`RECORD_KEYS`.
"""

from __future__ import annotations

import math
import warnings
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np

from hydraulics.params import HydraulicsParams
from systems.boom.params.beam import BoomParams
from systems.boom.params.constants import SAMPLE_TIME_S
from systems.boom.params.geometry import ClosedChainGeometry
from systems.boom.params.rigid import ClosedChainBodies
from systems.boom.controllers.vdc import step as kernel
from vdc.kernel import kernel_functions
from systems.boom.controllers.vdc.actuator import ActuatorController
from systems.boom.controllers.vdc.adaptive import A_HAS_REF, apply_estimates
from systems.boom.controllers.vdc.closed_chain import ClosedChainModel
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
from systems.boom.controllers.vdc.observer.runtime import P_ACC
from systems.boom.controllers.vdc.step import RECORD_KEYS
from systems.boom.controllers.vdc.wiring import WIRING
from systems.boom.measurements import Measurements
from vdc.filters import derivative_reset
from vdc.trajectory import Trajectory, pack_trajectory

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
    the rigid line, and their rates.  :class:`~systems.boom.controllers.vdc.observer.BoomObserver`
    and :class:`~systems.boom.controllers.vdc.observer.load.LoadAwareObserver` run inside the
    step; any other observer is called before it.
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
        Run the sample (``graph_step`` of :data:`systems.boom.controllers.vdc.wiring.WIRING`) compiled
        by numba: True requires it (``ValueError`` at reset where numba is
        missing), "auto" where numba is installed, False (default) as
        Python (the same function, the same floats).  Kept as
        ``compiled_request`` and read at each reset; :attr:`compiled` says
        what runs, :attr:`compiled_reason` why not.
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
        self.compiled_reason: str | None = None
        self._compiled = False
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
                                             composite_time_s=ag.tau_composite_s, groups=ag.groups,
                                             k_x_nominal=g.k_x if (adapt and ag.schedule_k_x) else None)
            self.actuator.track_regressors = True
        self._reference0 = self.reference
        self._trajectory0 = trajectory
        self._regovern = regovern
        self.reference_retunes = 0
        self._requested = getattr(trajectory, "requested_position", None)
        self._requested_traj = getattr(trajectory, "requested", None)
        self._record_keys = RECORD_KEYS
        self._rec = None
        self._started = False
        self._stepped = False

    # ------------------------------------------------------------------
    @property
    def record(self) -> dict[str, float]:
        """Internal signals of the last step (see :data:`RECORD_KEYS`), SI units."""
        return dict(zip(self._record_keys, self._rec.tolist())) if self._stepped else {}

    @property
    def record_array(self) -> np.ndarray | None:
        """The record as a float vector in :attr:`record_keys` order, updated in place each sample (None before
        the first reset)."""
        return self._rec

    @property
    def record_keys(self) -> tuple[str, ...]:
        """The names of :attr:`record_array`'s entries: :data:`RECORD_KEYS`, then with the adaptation per
        parameter ``adapt_``, ``drive_``, ``bound_lo_``, ``bound_hi_`` and the observer's tip mass."""
        return self._record_keys

    @property
    def compiled(self) -> bool:
        """Whether the samples run compiled by numba (decided at reset)."""
        return self._compiled

    def _clamp(self, th: float) -> float:
        return kernel._clamp(th, self._th_lo, self._th_hi)

    def reset(self, meas: Measurements) -> None:
        """Start from the first sample (plant at rest): prime θ filters, observer, link state; pack the vectors."""
        th = self._clamp(meas.theta_rad)
        y_t, phi_t, _, _, _, _ = tip_from_estimate(self.observer.reset(meas))
        self.flex.reset(th, y_t, phi_t)
        self.actuator.reset()
        if self._reference0 is not None:
            self.trajectory = self._trajectory0
            self.reference = self._reference0
            self.reference_retunes = 0
            self.reference.reset()
        if self.adaptation is not None:
            self.adaptation.reset()
        self._pack(meas, th)
        if self.adaptation is not None:
            apply_estimates(self.adaptation.p, self.adaptation.s, self.chain.p, self.flex.p, self.actuator.p)
        self._started = True
        self._stepped = False
        self._choose_path()

    def _choose_path(self) -> None:
        # the boom's graph as one per-sample function (vdc.kernel), compiled where requested and possible
        self._fn, self._tail, self._compiled, self.compiled_reason = kernel_functions(WIRING, self.compiled_request)

    def _pack(self, meas: Measurements, th: float) -> None:
        """Build P, S, W, the record and the input vector from the subsystems, and bind them to views."""
        from systems.boom.controllers.vdc.observer import BoomObserver
        from systems.boom.controllers.vdc.observer.load import LoadAwareObserver

        g = self.gains
        h = self.sample_time_s
        empty = np.zeros(0)
        obs = self.observer
        kind = 0
        if type(obs) is BoomObserver:
            kind = 1
        elif type(obs) is LoadAwareObserver and type(obs.observer) is BoomObserver:
            kind = 2
        c = np.zeros(kernel.C_SLOTS)
        c[kernel.C_TH_LO:kernel.C_U_MAX + 1] = (self._th_lo, self._th_hi, g.lambda_x, g.k_ix, g.ix_limit_m_s, h,
                                                self.actuator.vm.u_max)
        c[kernel.C_TIP_FROM_OBS] = self._tip_from_observer
        c[kernel.C_HAS_REF] = self.reference is not None
        c[kernel.C_VPF] = self.options.compute_vpf
        c[kernel.C_OBSERVER] = kind
        c[kernel.C_DINV] = 1.0 / (35.0 * h)
        c[kernel.C_ADAPT] = self.adaptation is not None
        record_m_obs = self.adaptation is not None and getattr(obs, "tip_mass_kg", None) is not None
        c[kernel.C_RECORD_M_OBS] = record_m_obs
        traj = req = empty
        self._traj_outside = False
        if self.reference is None:
            try:
                traj = pack_trajectory(self.trajectory)
            except NotImplementedError:
                c[kernel.C_TRAJ] = 1.0
                self._traj_outside = True
        self._req_outside = False
        if self._requested is not None:
            try:
                req = pack_trajectory(self._requested_traj)
                c[kernel.C_REQ] = 1.0
            except NotImplementedError:
                c[kernel.C_REQ] = 2.0
                self._req_outside = True
        cs = np.zeros(kernel.CS_SLOTS)
        derivative_reset(cs, kernel.CS_D_THETA, th)
        derivative_reset(cs, kernel.CS_D_THETA_DOT, 0.0)
        ref = self.reference
        inner = obs.observer if kind == 2 else obs
        ad = self.adaptation
        if ad is not None:
            ad.p[A_HAS_REF] = ref is not None
            ad.s[-1] = self.boom.tip.mass_kg  # the tip mass the reference generator is built for
        p_parts = {"c": c, "traj": traj, "req": req, "ref": empty if ref is None else ref.p,
                   "ref_tp": empty if ref is None else ref.tp, "flex": self.flex.p, "chain": self.chain.p,
                   "act": self.actuator.p, "obs": inner.p if kind else empty, "load": obs.p if kind == 2 else empty,
                   "adapt": empty if ad is None else ad.p}
        s_parts = {"cs": cs, "ref": empty if ref is None else ref.s, "flex": self.flex.s, "act": self.actuator.s,
                   "obs": inner.s if kind else empty, "load": obs.s if kind == 2 else empty,
                   "adapt": empty if ad is None else ad.s}
        p_len = [p_parts[k].size for k in kernel.P_PARTS]
        s_len = [s_parts[k].size for k in kernel.S_PARTS]
        off = np.concatenate([[0], np.cumsum(p_len), [0], np.cumsum(s_len)]).astype(np.int64)
        P = np.zeros(off[kernel.O_P_END])
        S = np.zeros(off[kernel.O_S_END])

        def view(a, k):
            return a[off[k]:off[k + 1]]

        view(P, kernel.O_TRAJ)[:] = traj
        view(P, kernel.O_REQ)[:] = req
        view(S, kernel.O_CS)[:] = cs
        if ref is not None:
            ref.bind(view(P, kernel.O_REF), view(S, kernel.O_REF_S), view(P, kernel.O_REF_TP))
        self.flex.bind(view(P, kernel.O_FLEX), view(S, kernel.O_FLEX_S))
        self.chain.bind(view(P, kernel.O_CHAIN))
        self.actuator.bind(view(P, kernel.O_ACT), view(S, kernel.O_ACT_S))
        if kind == 1:
            obs.bind(view(P, kernel.O_OBS), view(S, kernel.O_OBS_S))
        elif kind == 2:
            obs.bind(view(P, kernel.O_LOAD), view(S, kernel.O_LOAD_S), view(P, kernel.O_OBS), view(S, kernel.O_OBS_S))
        if ad is not None:
            ad.bind(view(P, kernel.O_ADAPT), view(S, kernel.O_ADAPT_S))
        self.P, self.S, self.off = P, S, off
        n_out = inner._out.size if kind else 0
        self.W = np.zeros(kernel.W_OBS + n_out)
        keys = RECORD_KEYS
        if ad is not None:
            keys += tuple(f"{pre}{name}" for name in ad.names for pre in ("adapt_", "drive_", "bound_lo_", "bound_hi_"))
            if record_m_obs:
                keys += ("observer_tip_mass_kg",)
        self._record_keys = keys
        self._rec = np.zeros(len(keys))
        n_imu = inner._n_imu if kind else 0
        self._y = np.zeros(kernel.Y_IMU + 3 * n_imu)
        self._obs_kind = kind
        self._obs_outside = kind == 0 and not isinstance(obs, RigidTipObserver)
        self._gyro = self._y[kernel.Y_IMU:kernel.Y_IMU + n_imu]
        self._accel = self._y[kernel.Y_IMU + n_imu:].reshape((n_imu, 2))
        use_acc = bool(kind) and (inner.p[P_ACC] != 0.0 or kind == 2)
        imu_args = n_imu == 3
        c[kernel.C_IMU_ARGS] = imu_args
        view(P, kernel.O_C)[:] = c
        # what the step needs from Python per sample: the inputs written into y (IMUs of another count, an
        # observer or a trajectory outside the step), and the three IMUs as arguments (1: gyros, 2: and
        # accelerometers)
        self._prep = (bool(kind) and not imu_args) or self._traj_outside or self._req_outside or self._obs_outside
        self._imu_mode = (2 if use_acc else 1) if imu_args else 0
        self._events = kind == 2 or self.adaptation is not None
        self._args = (P, S, off, self.W, self._rec, self._y)

    def _inputs(self, t_s: float, meas: Measurements) -> None:
        """Write what the step reads from ``y`` besides its arguments (``Y_*``, :mod:`systems.boom.controllers.vdc.step`)."""
        y = self._y
        if self._obs_kind and self._imu_mode == 0:
            self._gyro[:] = meas.gyro_rad_s
            self._accel[:] = meas.accel_m_s2
        elif self._obs_outside:
            obs = self.observer
            y_t, phi_t, y_t_dot, phi_t_dot, th_obs, thd_obs = tip_from_estimate(obs.update(meas))
            y[kernel.Y_EST:kernel.Y_EST + 4] = (y_t, phi_t, y_t_dot, phi_t_dot)
            y[kernel.Y_EST + 4] = 0.0 if th_obs is None else th_obs
            y[kernel.Y_EST + 5] = 0.0 if thd_obs is None else thd_obs
            y[kernel.Y_HAS_TH_OBS] = th_obs is not None
            y[kernel.Y_HAS_THD_OBS] = thd_obs is not None
            if self.adaptation is not None:
                est = getattr(obs, "estimator", None)
                y[kernel.Y_HAS_EST] = est is not None
                y[kernel.Y_OBSERVABLE] = bool(getattr(est, "observable", False))
                m = getattr(obs, "tip_mass_kg", None)
                y[kernel.Y_M_OBS] = math.nan if m is None else m
        if self._traj_outside:
            y[kernel.Y_TRAJ:kernel.Y_TRAJ + 3] = self.trajectory.evaluate(t_s)
        if self._req_outside:
            y[kernel.Y_REQ] = self._requested(t_s)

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
        new.s[:] = old.s
        new.bind(old.p, old.s, old.tp)
        self.reference = new
        self.adaptation.s[-1] = float(mass_kg)
        self.reference_retunes += 1

    def step(self, t_s: float, meas: Measurements) -> tuple[float]:
        """One control period; returns ``(u,)``, the valve voltage (V), saturated to ±10 V."""
        if not self._started:
            self.reset(meas)
        self._stepped = True
        if self._prep:
            self._inputs(t_s, meas)
        mode = self._imu_mode
        if mode == 0:
            u = self._fn(*self._args, t_s, meas.theta_rad, meas.p_a_pa, meas.p_b_pa, meas.p_s_pa, 0.0, 0.0, 0.0,
                         0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        elif mode == 1:
            g = meas.gyro_rad_s
            u = self._fn(*self._args, t_s, meas.theta_rad, meas.p_a_pa, meas.p_b_pa, meas.p_s_pa, g[0], g[1], g[2],
                         0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        else:
            g = meas.gyro_rad_s
            (a0, a1), (a2, a3), (a4, a5) = meas.accel_m_s2
            u = self._fn(*self._args, t_s, meas.theta_rad, meas.p_a_pa, meas.p_b_pa, meas.p_s_pa, g[0], g[1], g[2],
                         a0, a1, a2, a3, a4, a5)
        if self._events:
            W = self.W
            if W[kernel.W_BLOCK] != 0.0:  # the load estimate closes a block (and may re-design the observer)
                W[kernel.W_BLOCK] = 0.0
                est = self.observer.after_block(meas)
                if est is not None:
                    W[kernel.W_EST:kernel.W_EST + 6] = (est.tip_deflection_m, est.tip_slope_rad,
                                                        est.tip_deflection_rate_m_s, est.tip_slope_rate_rad_s,
                                                        est.theta_rad, est.theta_rate_rad_s)
                u = self._tail(*self._args)
            if W[kernel.W_RETUNE] != 0.0:  # the adapted load has settled: re-tune the reference generator
                W[kernel.W_RETUNE] = 0.0
                self._retune_reference(self.adaptation.values[self.adaptation.i_tip_m], t_s)
        return (u,)

