"""The controller's reference generator: first-mode feed-forward and a governed sine.

Not in the thesis (its VDC asks the tip to follow the rigid line ``L θ_d`` plus
the static sag, Sec. 5.2.4, whatever the path's accelerations).  Two facts of a
flexible boom make that reference inconsistent with the beam's physics:

* **On the path** the tip lags: a base angular acceleration θ̈ bends the
  clamped beam by ``y_t ≈ -C_y θ̈`` (quasi-static), with ``C_y`` the tip
  compliance to the inertial load ``-M_qθ θ̈`` of the controller's FE model
  (:attr:`FirstModeModel.tip_compliance_m`, 83 mm per rad/s² for the thesis
  boom).  At the cubic's end accelerations (±0.32 rad/s² for measurement 1)
  that is ±27 mm.  The inversion below leads the joint by
  ``e = (C_y/L) (θ̈_d - (2ζ/ω₁) θ⃛_d)`` so that the tip, not only the joint,
  follows ``L θ_d``: the joint command is ``θ_c = θ_d + e`` and the beam's
  predicted deflection is ``-L e``.  It needs θ̈_d and θ⃛_d continuous, hence
  the smooth paths of :class:`vdc.trajectory.SmoothPath` (septic: jerk
  continuous).  The correction is the first two terms of the series of the
  exact inversion of one mode, ``(L - ω₁² C_y) ë + 2ζω₁ L ė + ω₁² L e =
  ω₁² C_y θ̈_d``; the exact ODE is not usable as it stands because for the
  one-mode truncation ``ω₁² C_y`` (4.57 m) exceeds L (4.5 m): its leading
  coefficient is negative and the truncated model's zero is unstable, an
  artefact of dropping the higher modes.
* **On a sine** (measurements 2-4) the joint is what is asked to follow, and
  the beam answers with its own dynamics: near the 1.18 Hz first mode a 2°
  joint sine bends the tip by tens of centimetres, above it the tip moves
  against the joint.  A tip objective of ``L θ_d`` there either pins the
  joint (1 Hz: the VDC's joint amplitude fell to a third) or is chased into
  saturation (3 Hz).  The generator therefore gives the flexible link the
  *model-consistent* tip target: the first mode's response to the joint
  command, ``z̈ + 2ζω₁ ż + ω₁² z = -ω₁² C_y θ̈_c`` (static limit
  ``z = -C_y θ̈_c``), integrated online (Tustin, the sample time of the
  controller), with the tip slope ``(C_φ/C_y) z``.  ζ is the damping the
  reference asks of the closed loop; the tip loop damps the plant's mode
  towards it instead of pulling the tip onto the rigid line.

The path's share of the joint command is inverted, the sine's passes through
unchanged; both drive the mode model, so the tip target is the same
function of the joint command whatever its origin.

:class:`GovernedTrajectory` carries a requested trajectory and the one the
controller actually follows (a sine scaled to what the actuator can deliver,
:mod:`systems.boom.studies.feasibility`), so both can be logged.

One sample of the generator is :func:`reference_step`, a plain function
(numba-compilable, :mod:`vdc.jit`) over its
constants, its state and the packed trajectory
(:func:`vdc.trajectory.pack_trajectory`) as float vectors.

Units: SI (rad, m, s).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

from systems.boom.params.beam import BoomParams
from systems.boom.params.geometry import ClosedChainGeometry
import numpy as np

from vdc.trajectory import Trajectory, pack_trajectory, path_derivatives, trajectory_sine

#: κ of the sine's adaptive feed-forward (per cycle of the sine; γ = κ f, 1/s): :func:`sine_adapt`.  0.4:
#: γ = 1 1/s at 1 Hz cavitated at 0.951° (the correction overshoots while the first mode still beats), 0.4 1/s
#: at 10 Hz had not converged by the end of the sine (ratio 1.065); docs/boom.md ("Governor margin").
SINE_FEEDFORWARD_RATE = 0.4
#: Bound of the feed-forward's correction |δ| = |c - 1| (-): the nominal loops need up to 0.56 (10 Hz: the
#: loop's 1.156 at 34° lag before it); the bound keeps a mismatched plant near its resonance (the
#: ``payload`` case's 90 kg plant at 1 Hz would need |δ| ≈ 2.4) from driving the valve into saturation.
SINE_CORRECTION_MAX = 0.7

__all__ = ["REF_P_SLOTS", "SINE_FEEDFORWARD_RATE", "sine_adapt", "REF_S_SLOTS", "FirstModeModel", "GovernedTrajectory", "ReferenceGenerator",
           "ReferenceSample", "reference_step"]


@dataclass(frozen=True)
class FirstModeModel:
    """The first bending mode of the controller's beam model, as the reference sees it.

    Attributes
    ----------
    omega_rad_s : float
        ω₁, first natural frequency of the clamped beam with its tip load (rad/s).
    damping_ratio : float
        ζ of the reference model (-): the damping the tip target asks of the
        closed loop (not the structure's ~1 %).
    tip_compliance_m : float
        C_y: quasi-static tip deflection per unit base angular acceleration,
        ``y_t = -C_y θ̈`` (m per rad/s², i.e. m s²/rad).
    slope_compliance_rad : float
        C_φ: the same for the tip slope (rad per rad/s²).
    boom_length_m : float
        L of eq. 5.22 (pivot to tip, m).
    """

    omega_rad_s: float
    damping_ratio: float
    tip_compliance_m: float
    slope_compliance_rad: float
    boom_length_m: float

    def __post_init__(self) -> None:
        for name in ("omega_rad_s", "tip_compliance_m", "boom_length_m"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0.0):
                raise ValueError(f"{name} must be finite and > 0, got {v!r}")
        if not (math.isfinite(self.damping_ratio) and 0.0 <= self.damping_ratio <= 2.0):
            raise ValueError(f"damping_ratio must be in [0, 2], got {self.damping_ratio!r}")
        if not math.isfinite(self.slope_compliance_rad):
            raise ValueError(f"slope_compliance_rad must be finite, got {self.slope_compliance_rad!r}")

    @classmethod
    def from_boom(cls, boom: BoomParams, geometry: ClosedChainGeometry, *, damping_ratio: float,
                  n_elements: int = 20) -> "FirstModeModel":
        """From the controller's FE model (:mod:`fem`, thesis Ch. 4): ω₁ by
        :func:`fem.modal_analysis`, ``C = K_qq⁻¹ M_qθ`` at the tip DOFs (all
        modes' static share, so the quasi-static limit is exact)."""
        import numpy as np

        import fem

        model = fem.assemble(fem.BeamFE.from_boom(boom, geometry), n_elements)
        modes = fem.modal_analysis(model, n_modes=1)
        comp = np.linalg.solve(model.k_qq, model.m_qtheta)
        return cls(
            omega_rad_s=float(modes.omega_rad_s[0]),
            damping_ratio=float(damping_ratio),
            tip_compliance_m=float(comp[model.tip_deflection_index]),
            slope_compliance_rad=float(comp[model.tip_slope_index]),
            boom_length_m=boom.total_length_m,
        )


class GovernedTrajectory:
    """A requested trajectory and the governed one the controller follows.

    ``evaluate`` (and every other :class:`vdc.trajectory.Trajectory` method)
    is the governed trajectory's; :meth:`requested_position` the requested
    θ for the record (``theta_ref`` stays the request, ``theta_gov`` is
    what was followed).

    Parameters
    ----------
    requested, governed : vdc.trajectory.Trajectory
    """

    __slots__ = ("requested", "governed", "path", "sine")

    def __init__(self, requested: Trajectory, governed: Trajectory) -> None:
        self.requested = requested
        self.governed = governed
        self.path = governed.path
        self.sine = governed.sine

    @property
    def amplitude_scale(self) -> float:
        """Governed / requested sine amplitude (1 without a sine)."""
        if self.requested.sine is None or self.requested.sine.amplitude_rad == 0.0:
            return 1.0
        return self.governed.sine.amplitude_rad / self.requested.sine.amplitude_rad

    def requested_position(self, t_s: float) -> float:
        return self.requested.evaluate(t_s)[0]

    def evaluate(self, t_s: float):
        return self.governed.evaluate(t_s)

    def evaluate_array(self, t_s):
        return self.governed.evaluate_array(t_s)


class ReferenceSample(NamedTuple):
    """One sample of the reference generator (rad, rad/s, rad/s²; m, m/s, m/s²)."""

    theta: float          # joint command θ_c (what the closed chain follows)
    theta_dot: float
    theta_ddot: float
    theta_path: float     # the (governed) trajectory's θ_d, before the inversion
    y_dyn: float          # tip deflection target relative to the rigid line at θ_c (m)
    y_dyn_dot: float
    y_dyn_ddot: float
    phi_dyn: float        # tip slope target relative to the rigid line (rad)
    phi_dyn_dot: float
    phi_dyn_ddot: float


#: Constants of :func:`reference_step`: k1 = C/L, k2 = (C/L) 2ζ/ω (s), C_φ/C_y (rad/m), the Tustin
#: matrix a11, a12, a21, a22 and input b1, b2 of the mode model, ω (rad/s), ζ, C_y (m s²/rad), invert (0/1),
#: steady sine (0/1: the sine's share of the tip target is the mode's steady-state response, not integrated),
#: κ of the sine's adaptive feed-forward (per cycle, 0: off), the sample time h (s).
REF_P_SLOTS = 16
#: State: z (m), ż (m/s), the last θ̈_c (rad/s²), started (0/1), the feed-forward's in-phase and quadrature
#: corrections δa, δb (-) of the commanded sine, the valve saturated in the last sample (0/1), the filtered
#: phasors of the boom angle Y (rad, 2) and of the commanded sine U (rad, 2), the filter's weight (-).
REF_S_SLOTS = 12


def reference_step(rp, rs, tp, t_s):
    """:meth:`ReferenceGenerator.step` at ``t_s`` on the packed trajectory ``tp``; advances ``rs``.

    Returns the fields of :class:`ReferenceSample` (θ_c, θ̇_c, θ̈_c, θ_path, y, ẏ, ÿ, φ, φ̇, φ̈).
    """
    q, v, a, j, sn, c5 = path_derivatives(tp, t_s)
    if rp[12] != 0.0:  # lead the joint by the first-mode inversion of the path
        k1 = rp[0]
        k2 = rp[1]
        th = q + k1 * a - k2 * j
        thd = v + k1 * j - k2 * sn
        thdd = a + k1 * sn - k2 * c5
    else:
        th, thd, thdd = q, v, a
    w = rp[9]
    zeta = rp[10]
    c = rp[11]
    # the sine's share of the tip target (m, m/s, m/s²), when it is the steady state (see the module docstring)
    zs = 0.0
    zsd = 0.0
    zsdd = 0.0
    u = thdd  # what drives the integrated mode model
    if tp[63] != 0.0:  # the sine passes through, corrected by the adaptive feed-forward (sine_adapt)
        sq, sv, sa = trajectory_sine(tp, t_s)
        q = q + sq
        om = tp[65]  # the packed sine: flag, A, Ω, start, ramp (vdc.trajectory.pack_trajectory)
        ga = 1.0 + rs[4]
        gb = rs[5]
        # g A sin(Ωτ + φ) = (g cos φ) sin + (g sin φ) cos, with cos = θ̇_sine/(AΩ), and its derivatives
        sq, sv, sa = ga * sq + gb * sv / om, ga * sv + gb * sa / om, ga * sa - gb * om * sv
        th, thd, thdd = th + sq, thd + sv, thdd + sa
        if rp[13] != 0.0:
            # K = -ω₁² C / (ω₁² - Ω² + 2jζω₁Ω), z_ss = Re(K U e^{jΩt}) = K_r u + (K_i/Ω) u̇ with
            # u = θ̈_sine, u̇ = -Ω² θ̇_sine (exact after the fade-in, continuous through it)
            dr = w * w - om * om
            di = 2.0 * zeta * w * om
            den = dr * dr + di * di
            kr = -w * w * c * dr / den
            ki = w * w * c * di / den
            zs = kr * sa - ki * om * sv
            zsd = -om * om * kr * sv - om * ki * sa
            zsdd = -om * om * zs
        else:
            u = thdd
    if rs[3] == 0.0:  # start quasi-statically on the present acceleration
        rs[0] = -c * u
        rs[1] = 0.0
    else:
        u2 = rs[2] + u
        z = rs[0]
        zd = rs[1]
        rs[0] = rp[3] * z + rp[4] * zd + rp[7] * u2
        rs[1] = rp[5] * z + rp[6] * zd + rp[8] * u2
    rs[2] = u
    rs[3] = 1.0
    z = rs[0]
    zd = rs[1]
    zdd = -2.0 * zeta * w * zd - w * w * z - w * w * c * u + zsdd
    z = z + zs
    zd = zd + zsd
    r = rp[2]
    return th, thd, thdd, q, z, zd, zdd, r * z, r * zd, r * zdd


def sine_adapt(rp, rs, tp, t_s, theta):
    """One update of the sine's adaptive feed-forward from the measured boom angle ``theta`` (rad).

    Adaptive feed-forward cancellation at the known frequency Ω (Bodson, Sacks & Khosla, IEEE TAC 39(9),
    1994; not in the thesis).  With phasors ``X = x_s + j x_c`` of ``x = x_s sin Ωτ + x_c cos Ωτ`` the
    commanded sine is ``A (1 + δ)``, ``δ = δa + j δb``, and ``δ' = 2γ E conj(T̂)/(A |T̂|)``: a gradient on the
    demodulated error ``e = θ_gov - θ`` (``E`` its phasor), turned by the loop's phase at Ω, which is
    identified online as ``T̂ = Y/U`` from the boom angle's and the command's phasors demodulated through
    the same first-order low-pass (rate γ; their ratio carries neither its lag nor the start-up), with
    γ = κ f (κ per cycle of the sine).  The plain gradient (no turn, until the filter's weight is 1/2)
    converges only while that phase is within ±90°; the turn keeps it converging where the loop leads
    or lags more (the ``payload`` case's mismatched plant leads by ~104° at 1 Hz).  It stops only when the
    boom's sine at Ω is the governed one, so the amplitude ratio and the lag go to 1 and 0 whatever the
    loop's gain there.  Adapts after the sine's fade-in; the path's share of ``e`` (no component at Ω)
    averages out; ``|δ| ≤`` :data:`SINE_CORRECTION_MAX`; backs off while the valve saturates.
    """
    if tp[63] == 0.0 or rp[14] == 0.0:
        return
    a = tp[64]
    om = tp[65]
    if a <= 0.0 or t_s - tp[66] < tp[67]:
        return
    if rs[6] != 0.0:  # the valve saturated: back off towards the uncorrected sine at the rate 2γ
        leak = 1.0 - 2.0 * rp[14] * (om / (2.0 * math.pi)) * rp[15]
        rs[4] *= leak
        rs[5] *= leak
        return
    q = path_derivatives(tp, t_s)[0]
    sq, sv, _ = trajectory_sine(tp, t_s)
    e = q + sq - theta
    sn = sq / a
    cs = sv / (a * om)
    gam = rp[14] * (om / (2.0 * math.pi)) * rp[15]
    # the loop's phase at Ω, identified online: T̂ = Y/U from the demodulated boom angle Y and command U
    u = a * ((1.0 + rs[4]) * sn + rs[5] * cs)
    y = theta - q
    rs[7] += gam * (2.0 * y * sn - rs[7])
    rs[8] += gam * (2.0 * y * cs - rs[8])
    rs[9] += gam * (2.0 * u * sn - rs[9])
    rs[10] += gam * (2.0 * u * cs - rs[10])
    rs[11] += gam * (1.0 - rs[11])
    # gradient step on the phasor E of e, turned by -arg T̂ (conj(T̂)/|T̂| = conj(Y) U / |Y U|)
    ga = 2.0 * gam * e * sn / a
    gb = 2.0 * gam * e * cs / a
    pr = rs[7] * rs[9] + rs[8] * rs[10]
    pi_ = rs[7] * rs[10] - rs[8] * rs[9]
    pm = math.hypot(pr, pi_)
    if rs[11] >= 0.5 and pm > 0.0:
        pr /= pm
        pi_ /= pm
        ga, gb = ga * pr - gb * pi_, ga * pi_ + gb * pr
    da = rs[4] + ga
    db = rs[5] + gb
    # projection onto |δ| <= SINE_CORRECTION_MAX: beyond ±90° of loop phase at Ω the gradient runs away
    mag = math.hypot(da, db)
    if mag > SINE_CORRECTION_MAX:
        da *= SINE_CORRECTION_MAX / mag
        db *= SINE_CORRECTION_MAX / mag
    rs[4] = da
    rs[5] = db


class ReferenceGenerator:
    """Joint command and model-consistent tip target (see the module docstring).

    :meth:`step` is :func:`reference_step` on :attr:`p` (constants),
    :attr:`s` (state) and :attr:`tp` (the packed trajectory).

    Parameters
    ----------
    trajectory : vdc.trajectory.Trajectory or GovernedTrajectory
        θ_d(t): a path (whose share is inverted) plus an optional sine, of
        the classes :func:`vdc.trajectory.pack_trajectory` packs.
    model : FirstModeModel
    sample_time_s : float, keyword-only
        The controller's period (s): the mode model is advanced once per call.
    invert_path : bool, keyword-only
        Lead the joint on the path (default True).  False: the joint follows
        θ_d, the tip target is still the mode's response.
    sine_response : {"steady", "integrated"}, keyword-only
        The sine's share of the tip target: ``"steady"`` (default) the mode's
        steady-state response to the sine, no free oscillation; ``"integrated"``
        the mode model driven by the sine from rest (free oscillation at ω₁
        included, the former behaviour).
    sine_feedforward_rate : float, keyword-only
        κ of :func:`sine_adapt` (per cycle of the sine); 0 switches the adaptive feed-forward off.
    """

    __slots__ = ("trajectory", "model", "h", "invert", "steady", "p", "s", "tp")

    def __init__(self, trajectory, model: FirstModeModel, *, sample_time_s: float, invert_path: bool = True,
                 sine_response: str = "steady", sine_feedforward_rate: float = SINE_FEEDFORWARD_RATE) -> None:
        if sine_response not in ("steady", "integrated"):
            raise ValueError(f"sine_response must be 'steady' or 'integrated', got {sine_response!r}")
        self.steady = sine_response == "steady"
        gamma = float(sine_feedforward_rate)
        if not (math.isfinite(gamma) and gamma >= 0.0):
            raise ValueError(f"sine_feedforward_rate must be finite and >= 0, got {sine_feedforward_rate!r}")
        h = float(sample_time_s)
        if not (math.isfinite(h) and h > 0.0):
            raise ValueError(f"sample_time_s must be finite and > 0, got {sample_time_s!r}")
        try:
            self.tp = pack_trajectory(trajectory)
        except NotImplementedError as exc:
            raise ValueError(f"the reference generator cannot follow this trajectory: {exc}") from None
        self.trajectory = trajectory
        self.model = model
        self.h = h
        self.invert = bool(invert_path)
        w, z, c, L = model.omega_rad_s, model.damping_ratio, model.tip_compliance_m, model.boom_length_m
        k1 = c / L
        k2 = c / L * 2.0 * z / w
        ratio = model.slope_compliance_rad / c
        # Tustin discretisation of x' = A x + B u, x = (z, ż), u = θ̈_c:
        # A = [[0, 1], [-w², -2ζw]], B = [0, -w² C].
        a = ((0.0, 1.0), (-w * w, -2.0 * z * w))
        hh = 0.5 * h
        m11, m12, m21, m22 = 1.0 - hh * a[0][0], -hh * a[0][1], -hh * a[1][0], 1.0 - hh * a[1][1]
        det = m11 * m22 - m12 * m21
        i11, i12, i21, i22 = m22 / det, -m12 / det, -m21 / det, m11 / det
        p11, p12, p21, p22 = 1.0 + hh * a[0][0], hh * a[0][1], hh * a[1][0], 1.0 + hh * a[1][1]
        b = -w * w * c * hh  # h B / 2 (second entry; the first is 0)
        self.p = np.array([k1, k2, ratio, i11 * p11 + i12 * p21, i11 * p12 + i12 * p22, i21 * p11 + i22 * p21,
                           i21 * p12 + i22 * p22, i12 * b, i22 * b, w, z, c, 1.0 if self.invert else 0.0,
                           1.0 if self.steady else 0.0, gamma, h])
        self.s = np.zeros(REF_S_SLOTS)
        self.reset()

    def bind(self, p: np.ndarray, s: np.ndarray, tp: np.ndarray) -> None:
        """Keep the constants, the state and the trajectory in ``p``, ``s``, ``tp`` (views into a controller's vectors)."""
        p[:] = self.p
        s[:] = self.s
        tp[:] = self.tp
        self.p, self.s, self.tp = p, s, tp

    def reset(self) -> None:
        """Beam at rest (the scenarios start from rest)."""
        self.s[:] = 0.0

    def step(self, t_s: float) -> ReferenceSample:
        """Advance the mode model to ``t_s`` (one period after the last call) and sample."""
        return ReferenceSample(*reference_step(self.p, self.s, self.tp, t_s))
