"""A friction-aware contact-force estimate beyond seed 001's eq. 15 (issue 25): stick-hold with the
environment's stiffness.

Why: eq. 15 inverts the pressure forces, and a piston's friction reaches the foot through J_x^{-T}.
While a piston slides its friction is the controller's model (Coulomb + viscous, adapted, eq. 121);
while it is stuck it is anywhere in ±k_f (1.6 kN) and the pressures alone cannot tell it from a
contact force.  But a stuck crane does not move, and the contact force of a sprung environment is
a function of where the foot is: so while the pistons stick the estimate is *held* and moved only
by the foot's encoder-resolution displacement times the environment's tangent stiffness (the paper's
own identification, Fig. 9: the curve, or its 2.25e5 N/m linear fit), and while they slide it is pulled toward the
friction-compensated eq. 15.  Per sample (Δt):

    f̂⁻ = f̂ + k_t(f̂) Δy_G               (prediction; only in a contact task, δ_f = 1, while f̂ < 0)
    w  = Π_k min(1, |ẋ_k| / v_slide)²  (both pistons sliding: their friction is the model's)
    f̂  = f̂⁻ + w Δt/τ (f_meas − f̂⁻)    (f_meas: eq. 15 with the sliding friction model removed)

No MuJoCo, no plant state: the encoders' foot Y and piston rates and the pressure estimate only.

With ``trust="presliding"`` (default) f_meas is eq. 15 minus the *whole* friction model, its
presliding branch included (:class:`PistonFriction`: the elastic-plastic presliding contact of the
project's friction model, :func:`hydraulics.friction.plant_friction_n`, whose deflection y follows
the encoders' piston stroke and is clipped at ±z_ss), and w = Π_k s_k with s_k = 1 once piston k has
slipped (|y_k| reached z_ss) since the start: before that y_k's offset, and so the stuck piston's
force anywhere in ±k_f, is unknown; after it y_k is tracked to the encoders' µm.  Why: while the
pistons creep (0.3-1 mm/s in the down ramp) the friction is the 1.6 kN break-away force, of which
the sliding part weighted by 1 − 𝓛 is only a fraction; the rest (≈ 280 N at the foot, the lift
and jib reflections 0.10 and 0.07 N/N) biased the speed-weighted estimate (``trust="speed"``, the
first version) before touch-down and through the whole down ramp.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from hydraulics.friction import FrictionParams, friction_vector, plant_friction_n


@dataclass(frozen=True)
class StickHoldGains:
    """Gains of :class:`StickHoldEstimate`.

    Attributes
    ----------
    trust : {"presliding", "speed"}
        When a sample may pull the estimate: "presliding" (default): f_meas minus the whole friction
        model (:class:`PistonFriction`), weight 1 once both pistons have slipped; "speed": f_meas
        minus the sliding part only, weight Π min(1, |ẋ_k|/v_slide)² (the first version).
    env_stiffness_n_per_m : float
        k_e, 2.25e5 N/m: seed 001's best linear fit of its environment (Sec. VI-B, Fig. 9)
        (used as given only with ``use_model_law=False``).
    slide_speed_m_s : float
        v_slide, 1e-3 m/s (CHOSEN; ``trust="speed"`` only): piston speed above which the friction model's sliding
        part is trusted (the friction model's presliding bristles take ~1e-4 m, i.e. ~0.1 s
        at this speed).
    time_constant_s : float
        τ, 0.03 s (CHOSEN): how fast a trusted measurement pulls the estimate (filters the
        transmitters' noise as well).  Measured with ``trust="presliding"`` over seeds 0-3
        (``python -m systems.crane.studies.table2 --estimate stick_hold --set
        stick_hold.time_constant_s=...``), constrained-motion maximum against the true force at
        f_max −2 / −4 / −8 kN: τ = 0.01 s 187-195 / 193-201 / 334-350 N (8 of 9 estimate cells
        at or below the paper per seed), 0.03 s 181-188 / 187-194 / 323-333 N (9 of 9),
        0.05 s 177-183 / 183-189 / 321-329 N (9 of 9); seed 0 at τ = 0.1 s: 499 N at −8 kN
        (a slow estimate inside the force loop overshoots the jib's break-away), so 0.03 s keeps
        a factor 3 from there.  With ``trust="speed"`` (first version, seed 0): (v_slide, τ) =
        (2e-3 m/s, 0.03 s) 348 / 384 / 401 N, (1e-3, 0.03) 357 / 355 / 391 N, (1e-3, 0.01)
        350 / 341 / 267 N.
    env_k3_n_per_m3 : float
        k₃ of a stiffening law F = k_e d + k₃ d³ (N/m³); 0: the linear k_e.  With k₃ > 0 the
        prediction uses the law's tangent at the deflection the current estimate implies.
    use_model_law : bool
        True (default): the controller's wiring replaces k_e and k₃ by its model's environment law
        (``CraneParams.environment``: the Fig. 9 curve, k₁ = 1.6e5 N/m and 8 kN at 35 mm; measured
        with the linear 2.25e5 N/m fit instead, the true force at 9 s was −40 / −170 N at f_max
        −2 / −8 kN, with the curve −49 / −10 N, seed 0, 0.01-s d/dt V_r and f_pr filters; with the
        0.04-s ones over seeds 0-3: docs/crane.md "crane:seeds"); False: k_e and k₃ as given.
    """

    env_stiffness_n_per_m: float = 2.25e5
    trust: str = "presliding"
    slide_speed_m_s: float = 1e-3
    time_constant_s: float = 0.03
    env_k3_n_per_m3: float = 0.0
    use_model_law: bool = True

    def __post_init__(self) -> None:
        if self.trust not in ("presliding", "speed"):
            raise ValueError(f"StickHoldGains.trust must be 'presliding' or 'speed', got {self.trust!r}")
        for name in ("env_stiffness_n_per_m", "slide_speed_m_s", "time_constant_s"):
            v = getattr(self, name)
            if isinstance(v, bool) or not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0.0):
                raise ValueError(f"StickHoldGains.{name} must be a finite number > 0, got {v!r}")
        k3 = self.env_k3_n_per_m3
        if isinstance(k3, bool) or not (isinstance(k3, (int, float)) and math.isfinite(k3) and k3 >= 0.0):
            raise ValueError(f"StickHoldGains.env_k3_n_per_m3 must be a finite number >= 0, got {k3!r}")

    def tangent_n_per_m(self, force_n: float) -> float:
        """dF/dd (N/m) of the law at the deflection where F = |force_n| (Newton on k_e d + k₃ d³)."""
        k1, k3 = self.env_stiffness_n_per_m, self.env_k3_n_per_m3
        if k3 == 0.0:
            return k1
        f, d = abs(force_n), abs(force_n) / k1
        for _ in range(30):
            step = (k1 * d + k3 * d**3 - f) / (k1 + 3.0 * k3 * d * d)
            d -= step
            if abs(step) < 1e-12:
                break
        return k1 + 3.0 * k3 * d * d


class StickHoldEstimate:
    """Stick-hold contact-force estimate along Y of {C} (N, < 0 pushing down); see the module docstring.

    Parameters
    ----------
    gains : StickHoldGains
    sample_time_s : float
    """

    def __init__(self, gains: StickHoldGains, *, sample_time_s: float) -> None:
        self.gains, self.dt = gains, float(sample_time_s)
        self.value = 0.0
        self.weight = 0.0
        self._y: float | None = None

    def reset(self, f_meas_n: float, y_m: float) -> None:
        """Start at ``f_meas_n`` with the foot at ``y_m`` (m)."""
        self.value, self._y, self.weight = float(f_meas_n), float(y_m), 0.0

    def step(self, f_meas_n: float, y_m: float, piston_speeds_m_s: tuple[float, ...], *, contact: bool,
             weight: float | None = None) -> float:
        """One sample: the friction-compensated eq. 15 value, the foot's Y (m), the piston rates (m/s) and
        whether the task is in contact (δ_f = 1: in free space the held value is not moved by Δy);
        ``weight`` in [0, 1] replaces the speed weight (``trust="presliding"``)."""
        g = self.gains
        if self._y is None:
            self.reset(f_meas_n, y_m)
        f = self.value
        if contact and f < 0.0:
            f = min(0.0, f + g.tangent_n_per_m(f) * (y_m - self._y))  # foot down (Δy < 0): more push
        self._y = float(y_m)
        if weight is None:
            w = 1.0
            for v in piston_speeds_m_s:
                w *= min(1.0, abs(v) / g.slide_speed_m_s) ** 2
        else:
            w = min(1.0, max(0.0, float(weight)))
        self.weight = w
        self.value = f + w * min(1.0, self.dt / g.time_constant_s) * (f_meas_n - f)
        return self.value


class PistonFriction:
    """One piston's friction as the project's friction model has it, from the encoders' stroke (N).

    ``(1 − 𝓛) f_cf(z, ẋ) + 𝓛 k_f y/z_ss`` (eq. 5.125-5.126 with the elastic-plastic presliding
    contact, :func:`hydraulics.friction.plant_friction_n`), with the controller's friction parameters;
    y follows the measured stroke x, dy = dx, clipped at ±z_ss.  y starts at 0, which is wrong by
    the unknown presliding deflection of a piston at rest: :attr:`slipped` turns true once |y|
    reached z_ss (the contact slipped, so from there y is the true deflection to the stroke's
    resolution).

    Parameters
    ----------
    params : FrictionParams
        The controller's model of the piston friction (N, m, s).
    """

    def __init__(self, params: FrictionParams) -> None:
        self.fv = friction_vector(params)
        self.z_ss = params.z_ss_m
        self.y = 0.0
        self.slipped = False
        self._x: float | None = None

    def reset(self, x_m: float) -> None:
        """Start with the piston at stroke ``x_m`` (m), deflection unknown."""
        self.y, self.slipped, self._x = 0.0, False, float(x_m)

    def step(self, x_m: float, z_m: float, xdot_m_s: float, xdot_filtered_m_s: float) -> float:
        """Friction (N, the sign of the motion) at stroke ``x_m`` (m); z, ẋ, x̃ as the cylinder law has them."""
        if self._x is None:
            self.reset(x_m)
        self.y = min(self.z_ss, max(-self.z_ss, self.y + (float(x_m) - self._x)))
        self._x = float(x_m)
        if abs(self.y) >= self.z_ss:
            self.slipped = True
        return plant_friction_n(self.fv, z_m, self.y, xdot_m_s, xdot_filtered_m_s)
