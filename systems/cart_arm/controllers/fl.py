"""Controllers of the cart-arm system (seed 004): feedback linearization + output feedback, and PD.

Both follow :class:`scenarios.protocols.Controller` and read
:class:`systems.cart_arm.measurements.CartArmMeasurements` (duck-typed: the
fields ``cart_x_m, theta1_rad, theta2_rad, cart_v_m_s, theta1_dot_rad_s,
theta2_dot_rad_s, strain1, strain2``).  No MuJoCo.

:class:`CartArmFLController` (seed 004 eq. 8, 17-26):

1. ξ from the sensors: y, θ1 (potentiometers), q = c_ε⁺ ε from the strain
   gauges of each arm (least-squares inverse of eq. 8 / 15; exact for two
   gauges and two modes), and, articulated, the model's θ2 (to arm 1's
   undeformed axis) from the elbow potentiometer, θ2 = θ2_hinge + ψ1'(L)ᵀ q1
   (:meth:`systems.cart_arm.controllers.model.CartArmModel.theta2_from_hinge`).
2. ξ̇: rigid rates from the tachometers (articulated, θ̇2 is already the
   model's: the forearm motor's tachometer less the arm motor's,
   :mod:`systems.cart_arm.sensors`).  The modal rates are not measured
   (seed 004); the feedback gain has zeros there (eq. 26), but the FL terms
   of eq. 23 (Coriolis/centrifugal f̃, structural damping) use them: ``modal_rate="filtered"`` (default) estimates q̇ by a
   first-order filtered derivative ``ω_c s / (s + ω_c)`` of q (backward
   Euler, ω_c = ``modal_rate_cutoff_rad_s``); ``"none"`` sets q̇ = 0 there
   (those terms dropped).
3. U = −G (ξ − ξ_ref, ξ̇) (eq. 26 on the linear system of eq. 22 + 25,
   regulation to ξ_ref = (y_ref, θ1_ref[, θ2_ref], 0), default the origin as
   in the paper's manoeuvres), E_a = eq. 23(ξ, ξ̇, U), clipped to each
   motor's ``voltage_limit_v``.

:class:`CartArmPDController`: the baseline, decoupled PD per motor on the
potentiometers and tachometers only (rule of
:class:`systems.cart_arm.controllers.design.PDDesign`).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from systems.cart_arm.controllers.design import FLDesign, PDDesign, design_fl, pd_design
from systems.cart_arm.controllers.model import CartArmModel, build_model
from systems.cart_arm.controllers.eigenstructure import PoleTargets
from systems.cart_arm.params import CartArmParams

__all__ = ["CartArmFLController", "CartArmPDController", "MODAL_RATE_MODES", "SATURATION_MODES", "LINEARIZATION_MODES", "ReferenceTrajectory", "feedforward",
           "reference_state", "smooth_step7",
           "minimum_jerk"]

MODAL_RATE_MODES = ("filtered", "none")
SATURATION_MODES = ("scale", "clip")
LINEARIZATION_MODES = ("collocated", "paper")


def minimum_jerk(t_s: float, duration_s: float) -> tuple[float, float, float]:
    """Progress s(t) ∈ [0, 1] of a minimum-jerk blend, ṡ (1/s) and s̈ (1/s²).

    ``s = 10 τ³ − 15 τ⁴ + 6 τ⁵``, τ = t / duration, held at 1 afterwards.
    """
    if duration_s <= 0.0:
        return 1.0, 0.0, 0.0
    tau = min(max(t_s / duration_s, 0.0), 1.0)
    s = tau**3 * (10.0 - 15.0 * tau + 6.0 * tau**2)
    sd = 30.0 * tau**2 * (1.0 - tau) ** 2 / duration_s
    sdd = 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau) / duration_s**2
    return s, sd, sdd


@dataclass(frozen=True)
class ReferenceTrajectory:
    """A smooth rigid reference from the start to ``target`` (minimum-jerk, 5th order), then held.

    ``ξ_r,ref(t) = start + (target − start) s(t / duration_s)`` with
    :func:`minimum_jerk`'s s, and its first two derivatives: zero velocity
    and acceleration at both ends, peak acceleration 5.77 Δ / T², so that
    the arms are not excited by a step (what the paper's step regulation
    does instead: docs/cart_arm.md (controllers/fl.py, "Why a smooth reference")).

    Attributes
    ----------
    duration_s : float
        T (s).
    target : tuple of float
        (y m, θ1 rad[, θ2 rad]) at the end (θ2 as the elbow pot reads it).
    start : tuple of float or None
        At t = 0; None: the rigid coordinates the controller measures at
        ``reset`` (the maneuver's start state).
    """

    duration_s: float
    target: tuple[float, ...] = (0.0, 0.0, 0.0)
    start: tuple[float, ...] | None = None

    def __post_init__(self) -> None:
        if not (math.isfinite(self.duration_s) and self.duration_s > 0.0):
            raise ValueError(f"duration_s must be finite and > 0, got {self.duration_s!r}")

    def with_start(self, start: Sequence[float]) -> ReferenceTrajectory:
        """The same trajectory starting at ``start``."""
        return dataclasses.replace(self, start=tuple(float(v) for v in start))

    def __call__(self, t_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(γ0, γ̇0, γ̈0, γ⃛0) of the reference at ``t_s`` (rigid coordinates only)."""
        tgt = np.asarray(self.target, dtype=float)
        st = tgt if self.start is None else np.asarray(self.start, dtype=float)[: tgt.size]
        tgt = tgt[: st.size]
        s, sd, sdd, sddd = smooth_step7(t_s, self.duration_s)
        d = tgt - st
        return st + s * d, sd * d, sdd * d, sddd * d


class _Reference:
    """A constant, callable or :class:`ReferenceTrajectory` reference, resolved at reset."""

    def __init__(self, model: CartArmModel, reference: Any) -> None:
        from systems.cart_arm.controllers.shaping import ShapedReference

        self._nr = model.n_rigid
        self._model = model
        self._spec = reference
        self._fn: Any = None
        #: The shaped reference's table (ξ_ref, ξ̇_ref, E along it), or None.
        self.shaped = reference if isinstance(reference, ShapedReference) else None
        if self.shaped is not None:
            if self.shaped.xi.shape[1] != model.n:
                raise ValueError(f"the shaped reference has {self.shaped.xi.shape[1]} coordinates, the model {model.n}")
            self._fn = self.shaped
        elif isinstance(reference, ReferenceTrajectory):
            _reference(model, tuple(reference.target) + (0.0,) * (3 - len(reference.target)))
        elif callable(reference):
            self._fn = reference
        else:
            const = _reference(model, reference)
            z = np.zeros(self._nr)
            self._fn = lambda t: (const, z, z, z)
        self._t0 = 0.0

    def reset(self, t_s: float, rigid: np.ndarray) -> None:
        self._t0 = float(t_s)
        if isinstance(self._spec, ReferenceTrajectory):
            spec = self._spec if self._spec.start is not None else self._spec.with_start(rigid)
            self._fn = spec

    def elapsed(self, t_s: float) -> float:
        """Time since the reset (s)."""
        return float(t_s) - self._t0

    def __call__(self, t_s: float) -> tuple[np.ndarray, ...]:
        """(position, velocity, acceleration, jerk) of the rigid reference (jerk 0 if not given;
        the shaped reference gives acceleration and jerk 0: its controller reads the table)."""
        if self._fn is None:  # never reset: start = target
            self._fn = self._spec.with_start(self._spec.target)
        out = [np.asarray(v, dtype=float)[: self._nr] for v in self._fn(float(t_s) - self._t0)]
        while len(out) < 4:
            out.append(np.zeros(self._nr))
        return tuple(out)


def smooth_step7(t_s: float, duration_s: float) -> tuple[float, float, float, float]:
    """Progress s ∈ [0, 1] of the 7th-order rest-to-rest blend and ṡ, s̈, s⃛ (1/s^k).

    ``s = 35 τ⁴ − 84 τ⁵ + 70 τ⁶ − 20 τ⁷``: velocity, acceleration and jerk
    zero at both ends (the quasi-static arm deflection of
    :func:`reference_state` then starts and ends at rest), held at 1 after.
    """
    if duration_s <= 0.0:
        return 1.0, 0.0, 0.0, 0.0
    tau = min(max(t_s / duration_s, 0.0), 1.0)
    s = tau**4 * (35.0 - 84.0 * tau + 70.0 * tau**2 - 20.0 * tau**3)
    sd = 140.0 * tau**3 * (1.0 - tau) ** 3 / duration_s
    sdd = 420.0 * tau**2 * (1.0 - tau) ** 2 * (1.0 - 2.0 * tau) / duration_s**2
    sddd = 840.0 * tau * (1.0 - tau) * (5.0 * tau**2 - 5.0 * tau + 1.0) / duration_s**3
    return s, sd, sdd, sddd


def reference_state(fl: Any, position: np.ndarray, velocity: np.ndarray, acceleration: np.ndarray,
                    jerk: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(ξ_ref, ξ̇_ref, U_ff) of a rigid reference γ0(t) with the arms' quasi-static deflection.

    On the linear model of eq. 22 + 25 (η = (γ0, γ1), :meth:`FeedbackLinearization.second_order_matrices`)
    with γ̈1 = γ̇1 = 0 in the flexible rows::

        B̂0 U − K̂01 γ1 = M̂00 γ̈0 + Ĉ00 γ̇0
        X ᵀB0 U − K11 γ1 = M̃01ᵀ γ̈0 + C̃10 γ̇0

    solved for (U_ff, γ1); γ̇1 the same with (γ⃛0, γ̈0).  ξ = L̃ η.  A reference
    that asked the arm to stay straight while the base accelerates would
    have the modal gains fight the deflection it needs (≈ ρ a L⁴ / 8EI).
    """
    nr = fl.model.n_rigid
    m, c, k, b = fl.second_order_matrices()
    lhs = np.hstack([b, -k[:, nr:]])
    sol = np.linalg.solve(lhs, m[:, :nr] @ acceleration + c[:, :nr] @ velocity)
    sol_d = np.linalg.solve(lhs, m[:, :nr] @ jerk + c[:, :nr] @ acceleration)
    eta = np.concatenate([position, sol[b.shape[1]:]])
    eta_d = np.concatenate([velocity, sol_d[b.shape[1]:]])
    return fl.l_tilde @ eta, fl.l_tilde @ eta_d, sol[: b.shape[1]]


def feedforward(fl: Any, position: np.ndarray, velocity: np.ndarray, acceleration: np.ndarray) -> np.ndarray:
    """U_ff of eq. 22 for a rigid reference (γ0, γ̇0, γ̈0), arms undeformed (γ1 = 0) (V).

    ``B̂0 U_ff = M̂00 γ̈0 + Ĉ00 γ̇0 + K̂00 γ0``.
    """
    rhs = fl.mhat00 @ acceleration + fl.chat00 @ velocity + fl.khat00 @ position
    return np.linalg.solve(fl.bhat0, rhs)


def _positive(name: str, v: float) -> float:
    v = float(v)
    if not (math.isfinite(v) and v > 0.0):
        raise ValueError(f"{name} must be finite and > 0, got {v!r}")
    return v


def _reference(model: CartArmModel, reference: Sequence[float]) -> np.ndarray:
    ref = np.asarray(reference, dtype=float)
    nr = model.n_rigid
    if ref.shape == (3,) and nr == 2:
        ref = ref[:2]
    if ref.shape != (nr,) or not np.all(np.isfinite(ref)):
        raise ValueError(f"reference must be {nr} finite values (y m, θ1 rad[, θ2 rad]), got {reference!r}")
    return ref


def _strain(values: Sequence[float], n_gauges: int, arm: int) -> np.ndarray:
    e = np.asarray(values, dtype=float)
    if e.shape != (n_gauges,):
        raise ValueError(f"strain{arm + 1} must have {n_gauges} gauge readings, got {e.shape}")
    return e


class CartArmFLController:
    """Feedback linearization (eq. 23) + robust output feedback (eq. 26) of seed 004.

    Parameters
    ----------
    design : FLDesign
        From :func:`systems.cart_arm.controllers.design.design_fl`.
    sample_time_s : float, keyword-only
        Control period (s).
    reference : sequence of float, callable or ReferenceTrajectory, keyword-only
        (y_ref m, θ1_ref rad[, θ2_ref rad]) to regulate to (the paper's
        step); θ2 as the elbow potentiometer reads it (to arm 1's tip
        tangent; equal to the model's θ2 at rest).  A callable
        ``t → (ξ_r,ref, ξ̇_r,ref, ξ̈_r,ref)`` (t from ``reset``) or a
        :class:`ReferenceTrajectory` is tracked: ``U = U_ff − G (ξ − ξ_ref,
        ξ̇ − ξ̇_ref)`` with the rigid feed-forward of eq. 22
        (:func:`feedforward`, arms undeformed in the reference).
    modal_rate : {"filtered", "none"}, keyword-only
        q̇ for the FL terms (module docstring).
    modal_rate_cutoff_rad_s : float, keyword-only
        ω_c of the filtered derivative (rad/s).
    feedback_linearization : bool, keyword-only
        False: E_a = U (the linear output feedback alone, for comparison).
    saturation : {"clip", "scale"}, keyword-only
        How E_a is kept inside the voltage limits: ``clip`` clips each motor,
        ``scale`` shrinks U along its direction (:meth:`_within_limits`).
    linearization : {"collocated", "paper"}, keyword-only
        ``"paper"``: E_a of eq. 23 (prescribes the transformed coordinates
        γ0 = ξ_r − L̃01 q; off the origin its eq. 25 remainder is linear in
        the state and the articulated loop is unstable for θ2 ≠ 0).
        ``"collocated"``: the same inversion in ξ, prescribing the hub
        accelerations (:meth:`FeedbackLinearization.voltage_collocated`);
        identical to eq. 23 at the origin (same design, same poles there).
        None (default): ``"collocated"`` articulated, ``"paper"`` one arm
        (whose eq. 23 loop is fine; measured:
        docs/cart_arm.md (controllers/fl.py, "Default linearization")).
    """

    def __init__(
        self,
        design: FLDesign,
        *,
        sample_time_s: float,
        reference: Any = (0.0, 0.0, 0.0),
        modal_rate: str = "none",
        modal_rate_cutoff_rad_s: float = 150.0,
        feedback_linearization: bool = True,
        saturation: str = "clip",
        linearization: str | None = None,
    ) -> None:
        if linearization is None:
            linearization = "collocated" if design.model.articulated else "paper"
        if linearization not in LINEARIZATION_MODES:
            raise ValueError(f"linearization must be one of {LINEARIZATION_MODES}, got {linearization!r}")
        self._linearization = linearization
        if saturation not in SATURATION_MODES:
            raise ValueError(f"saturation must be one of {SATURATION_MODES}, got {saturation!r}")
        self._scale_u = saturation == "scale"
        if not isinstance(design, FLDesign):
            raise ValueError(f"design must be an FLDesign, got {type(design).__name__}")
        if modal_rate not in MODAL_RATE_MODES:
            raise ValueError(f"modal_rate must be one of {MODAL_RATE_MODES}, got {modal_rate!r}")
        self.design = design
        self.sample_time_s = _positive("sample_time_s", sample_time_s)
        self._wc = _positive("modal_rate_cutoff_rad_s", modal_rate_cutoff_rad_s)
        self._modal_rate = modal_rate
        self._use_fl = bool(feedback_linearization)
        m = design.model
        self._model = m
        self._reference = _Reference(m, reference)
        self._ref = np.zeros(m.n_rigid)
        self._inv = [np.linalg.pinv(a.strain_matrix) for a in m.arms]
        self._gain = np.array(design.gain)
        self._limits = np.array(m.voltage_limits_v)
        self._q_prev: np.ndarray | None = None
        self._qd = np.zeros(m.n_flex)
        self._record: dict[str, float] = {}

    @classmethod
    def from_params(
        cls,
        params: CartArmParams,
        *,
        sample_time_s: float,
        targets: PoleTargets | None = None,
        n_modes: int = 2,
        elbow_drive: str = "wire",
        **options: Any,
    ) -> CartArmFLController:
        """Run the design (:func:`systems.cart_arm.controllers.design.design_fl`) and build the controller.

        ``options`` are the keyword options of the constructor.
        """
        d = design_fl(params, targets=targets, n_modes=n_modes, elbow_drive=elbow_drive, check_robustness=False)
        return cls(d, sample_time_s=sample_time_s, **options)

    # -------------------------------------------------------------- helpers
    def state_from(self, meas: Any, *, q_dot: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """(ξ, ξ̇) reconstructed from a measurement (module docstring, steps 1-2).

        ``q_dot`` overrides the modal-rate estimate (None: the controller's
        current estimate).
        """
        m = self._model
        nr = m.n_rigid
        q = np.concatenate([inv @ _strain(s, a.strain_matrix.shape[0], i)
                            for i, (inv, a, s) in enumerate(zip(self._inv, m.arms, (meas.strain1, meas.strain2)))])
        qd = self._qd if q_dot is None else np.asarray(q_dot, dtype=float)
        xi = np.zeros(m.n)
        xd = np.zeros(m.n)
        xi[0], xi[1] = meas.cart_x_m, meas.theta1_rad
        xd[0], xd[1] = meas.cart_v_m_s, meas.theta1_dot_rad_s
        xi[nr:] = q
        xd[nr:] = qd
        if m.articulated:
            s1 = m.flex_slice(0)
            slope = m.arms[0].tip_slope_per_m
            xi[2] = meas.theta2_rad + float(slope @ xi[s1])
            xd[2] = meas.theta2_dot_rad_s  # already the model's θ̇2 (the motors' tachometers)
        return xi, xd

    def _reference_state(self, t_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(ξ_ref, ξ̇_ref, U_ff) at ``t_s``."""
        n, nr = self._model.n, self._model.n_rigid
        pos, vel, acc, jerk = self._reference(t_s)
        self._ref = pos
        shaped = self._reference.shaped
        if shaped is not None:
            return self._shaped_state(shaped, self._reference.elapsed(t_s))
        if not (np.any(vel != 0.0) or np.any(acc != 0.0) or np.any(jerk != 0.0)):
            r = np.zeros(n)
            r[:nr] = pos
            return r, np.zeros(n), np.zeros(self._model.n_inputs)
        return reference_state(self.design.fl, pos, vel, acc, jerk)

    def _shaped_state(self, shaped: Any, t_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(ξ_ref, ξ̇_ref, U_ff) of the shaped reference ``t_s`` after the reset.

        U_ff is the U for which the feedback linearisation returns the model's voltages E(t) at
        the reference state (E_a is affine in U), with the modal rates the controller itself
        uses there; after the end, the held target and U_ff = 0.
        """
        r, rd, _ = shaped.at(t_s)
        # The voltage is held over the period: the model's E half a period ahead is what the
        # hold applies on average (a 1 ms lag of a ±7 V feed-forward is ~0.4 mm of arm-1 tip).
        e = shaped.at(t_s + 0.5 * self.sample_time_s)[2]
        m = self._model
        if t_s >= shaped.duration_s:
            return r, np.zeros(m.n), np.zeros(m.n_inputs)
        xd = rd.copy()
        if self._modal_rate == "none":
            xd[m.n_rigid:] = 0.0
        e0 = self._voltage(r, xd.copy(), np.zeros(m.n_inputs))
        jac = np.column_stack([self._voltage(r, xd.copy(), col) - e0 for col in np.eye(m.n_inputs)])
        return r, rd, np.linalg.solve(jac, e - e0)

    def reference_position(self, t_s: float) -> np.ndarray:
        """The rigid reference (y m, θ1 rad[, θ2 rad]) at ``t_s`` (after :meth:`reset`)."""
        return np.array(self._reference(t_s)[0], dtype=float)

    # ------------------------------------------------------------- protocol
    def reset(self, meas: Any) -> None:
        """Start from ``meas``: the modal-rate filter starts at rest on its q."""
        xi, _ = self.state_from(meas, q_dot=np.zeros(self._model.n_flex))
        self._q_prev = xi[self._model.n_rigid:].copy()
        self._qd = np.zeros(self._model.n_flex)
        rigid = np.array([meas.cart_x_m, meas.theta1_rad, meas.theta2_rad][: self._model.n_rigid])
        self._reference.reset(float(meas.t_s), rigid)
        self._record = {}

    def step(self, t_s: float, meas: Any) -> tuple[float, ...]:
        """Motor voltages (V) for this period (v0 cart, v1 arm[, v2 forearm])."""
        m = self._model
        nr = m.n_rigid
        xi, _ = self.state_from(meas, q_dot=np.zeros(m.n_flex))
        q = xi[nr:]
        if self._q_prev is None:
            self._q_prev = q.copy()
        if self._modal_rate == "filtered":
            self._qd = (self._qd + self._wc * (q - self._q_prev)) / (1.0 + self._wc * self.sample_time_s)
        else:
            self._qd = np.zeros(m.n_flex)
        self._q_prev = q.copy()
        xi, xd = self.state_from(meas)
        r, rd, uff = self._reference_state(t_s)
        x = np.concatenate([xi - r, xd - rd])
        u = uff - self._gain @ x
        if self._use_fl:
            e = self._voltage(xi, xd.copy(), u)
            v = self._within_limits(e, xi, xd, u) if self._scale_u else np.clip(e, -self._limits, self._limits)
        else:
            e = u
            v = np.clip(e, -self._limits, self._limits)
        sat = bool(np.any(np.abs(e) > self._limits))
        rec = {
            "cart_x_ref": float(self._ref[0]),
            "theta1_ref": float(self._ref[1]),
            **({"theta2_ref": float(self._ref[2])} if nr == 3 else {}),
            "saturated": 1.0 if sat else 0.0,
        }
        for i, a in enumerate(m.arms):
            qa = xi[m.flex_slice(i)]
            for j, val in enumerate(qa):
                rec[f"q{i + 1}_est_{j + 1}"] = float(val)
            rec[f"tip{i + 1}_est_m"] = float(a.tip @ qa)
        if nr == 3:
            rec["theta2_model_rad"] = float(xi[2])
        for j in range(m.n_inputs):
            rec[f"u{j}_v"] = float(u[j])
            rec[f"ea{j}_v"] = float(e[j])
        self._record = rec
        return tuple(float(x) for x in v)

    def _voltage(self, xi: np.ndarray, xd: np.ndarray, u: np.ndarray) -> np.ndarray:
        fl = self.design.fl
        if self._linearization == "paper":
            return fl.voltage(xi, xd, u)
        return fl.voltage_collocated(xi, xd, u)

    def _within_limits(self, e: np.ndarray, xi: np.ndarray, xd: np.ndarray, u: np.ndarray) -> np.ndarray:
        """E_a inside the voltage limits by scaling U, not by clipping E_a.

        E_a of eq. 23 is affine in U: E_a(αU) = E_a(0) + α (E_a(U) − E_a(0)).
        Clipping each motor's voltage separately breaks the linearisation in
        an arbitrary direction (the loop then limit-cycles at the limits);
        the largest α ∈ [0, 1] that keeps every motor inside its limit keeps
        the direction of the linear design's input.  If E_a(0) alone (the
        compensation of the nonlinear and coupling terms) exceeds a limit,
        that part is clipped.
        """
        lim = self._limits
        if np.all(np.abs(e) <= lim):
            return e
        e0 = self._voltage(xi, xd.copy(), np.zeros_like(u))
        d = e - e0
        alpha = 1.0
        for j in range(len(e)):
            if abs(e0[j]) >= lim[j]:
                alpha = 0.0
                break
            if d[j] > 0.0:
                alpha = min(alpha, (lim[j] - e0[j]) / d[j])
            elif d[j] < 0.0:
                alpha = min(alpha, (-lim[j] - e0[j]) / d[j])
        return np.clip(e0 + max(alpha, 0.0) * d, -lim, lim)

    @property
    def record(self) -> dict[str, float]:
        """Signals of the last step (SI): references, q estimates, U (``u{j}_v``),
        unsaturated E_a (``ea{j}_v``), ``saturated`` (1.0/0.0)."""
        return dict(self._record)


class CartArmPDController:
    """Baseline: decoupled PD per motor on potentiometers and tachometers (no strain gauges).

    ``v_j = −k_p,j (ψ_j − ψ_ref,j) − k_d,j ψ̇_j`` with ψ the motor coordinates
    (y, θ1 and, articulated, θ1 + θ2 for the wire drive / θ2 for a joint
    drive, θ2 as the elbow potentiometer reads it), gains of
    :class:`systems.cart_arm.controllers.design.PDDesign` (slow pole at seed 004's rigid
    target, fast pole left at the motor's back-EMF pole), clipped to the
    voltage limits.

    Parameters
    ----------
    model : CartArmModel
    pd : PDDesign
    sample_time_s : float, keyword-only
    reference : sequence of float, callable or ReferenceTrajectory, keyword-only
        (y_ref, θ1_ref[, θ2_ref]) (m, rad), or a trajectory as for
        :class:`CartArmFLController` (tracked with ``ψ̇_ref`` in the rate
        term, no feed-forward).
    """

    def __init__(self, model: CartArmModel, pd: PDDesign, *, sample_time_s: float,
                 reference: Any = (0.0, 0.0, 0.0)) -> None:
        if not isinstance(model, CartArmModel):
            raise ValueError(f"model must be a CartArmModel, got {type(model).__name__}")
        if not isinstance(pd, PDDesign):
            raise ValueError(f"pd must be a PDDesign, got {type(pd).__name__}")
        self.sample_time_s = _positive("sample_time_s", sample_time_s)
        self._model = model
        self.pd = pd
        self._reference = _Reference(model, reference)
        self._ref = np.zeros(model.n_rigid)
        nr, n = model.n_rigid, model.n
        self._gp = np.array(pd.gain[:, :nr])
        self._gd = np.array(pd.gain[:, n:n + nr])
        self._limits = np.array(model.voltage_limits_v)
        self._record: dict[str, float] = {}

    @classmethod
    def from_params(cls, params: CartArmParams, *, sample_time_s: float, targets: PoleTargets | None = None,
                    elbow_drive: str = "wire", **options: Any) -> CartArmPDController:
        """Build the model and the PD rule for ``params``."""
        model = build_model(params, elbow_drive=elbow_drive)
        return cls(model, pd_design(model, targets), sample_time_s=sample_time_s, **options)

    def reference_position(self, t_s: float) -> np.ndarray:
        """The rigid reference (y m, θ1 rad[, θ2 rad]) at ``t_s`` (after :meth:`reset`)."""
        return np.array(self._reference(t_s)[0], dtype=float)

    def reset(self, meas: Any) -> None:
        """Start the reference at ``meas`` (no other state)."""
        nr = self._model.n_rigid
        self._reference.reset(float(meas.t_s), np.array([meas.cart_x_m, meas.theta1_rad, meas.theta2_rad][:nr]))
        self._record = {}

    def step(self, t_s: float, meas: Any) -> tuple[float, ...]:
        """Motor voltages (V)."""
        nr = self._model.n_rigid
        ref, ref_v, _, _ = self._reference(t_s)
        self._ref = ref
        pos = np.array([meas.cart_x_m, meas.theta1_rad, meas.theta2_rad][:nr]) - ref
        vel = np.array([meas.cart_v_m_s, meas.theta1_dot_rad_s, meas.theta2_dot_rad_s][:nr]) - ref_v
        e = -self._gp @ pos - self._gd @ vel
        v = np.clip(e, -self._limits, self._limits)
        rec = {
            "cart_x_ref": float(self._ref[0]),
            "theta1_ref": float(self._ref[1]),
            **({"theta2_ref": float(self._ref[2])} if nr == 3 else {}),
            "saturated": 1.0 if np.any(np.abs(e) > self._limits) else 0.0,
        }
        for j in range(self._model.n_inputs):
            rec[f"ea{j}_v"] = float(e[j])
        self._record = rec
        return tuple(float(x) for x in v)

    @property
    def record(self) -> dict[str, float]:
        """Signals of the last step (SI)."""
        return dict(self._record)
