"""A friction-aware contact-force estimate beyond seed 001's eq. 15 (issue 25): stick-hold with the
environment's stiffness.

Why: eq. 15 inverts the pressure forces, and a piston's friction reaches the foot through J_x^{-T}.
While a piston slides its friction is the controller's model (Coulomb + viscous, adapted, eq. 121);
while it is stuck it is anywhere in ±k_f (1.6 kN) and the pressures alone cannot tell it from a
contact force.  But a stuck crane does not move, and the contact force of a sprung environment is
a function of where the foot is: so while the pistons stick the estimate is *held* and moved only
by the foot's encoder-resolution displacement times the environment's stiffness (the paper's own
identification, Fig. 9: 2.25e5 N/m), and while they slide it is pulled toward the
friction-compensated eq. 15.  Per sample (Δt):

    f̂⁻ = f̂ − k_e Δy_G               (prediction; only in a contact task, δ_f = 1, while f̂ < 0)
    w  = Π_k min(1, |ẋ_k| / v_slide)²  (both pistons sliding: their friction is the model's)
    f̂  = f̂⁻ + w Δt/τ (f_meas − f̂⁻)    (f_meas: eq. 15 with the sliding friction model removed)

No MuJoCo, no plant state: the encoders' foot Y and piston rates and the pressure estimate only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class StickHoldGains:
    """Gains of :class:`StickHoldEstimate`.

    Attributes
    ----------
    env_stiffness_n_per_m : float
        k_e, 2.25e5 N/m: seed 001's best linear fit of its environment (Sec. VI-B, Fig. 9).
    slide_speed_m_s : float
        v_slide, 2e-3 m/s (CHOSEN): piston speed above which the friction model's sliding
        part is trusted (the friction model's presliding bristles take ~1e-4 m, i.e. < 0.1 s
        at this speed).
    time_constant_s : float
        τ, 0.03 s (CHOSEN): how fast a sliding measurement pulls the estimate (filters the
        transmitters' noise as well).
    """

    env_stiffness_n_per_m: float = 2.25e5
    slide_speed_m_s: float = 2e-3
    time_constant_s: float = 0.03

    def __post_init__(self) -> None:
        for name in ("env_stiffness_n_per_m", "slide_speed_m_s", "time_constant_s"):
            v = getattr(self, name)
            if isinstance(v, bool) or not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0.0):
                raise ValueError(f"StickHoldGains.{name} must be a finite number > 0, got {v!r}")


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

    def step(self, f_meas_n: float, y_m: float, piston_speeds_m_s: tuple[float, ...], *, contact: bool) -> float:
        """One sample: the friction-compensated eq. 15 value, the foot's Y (m), the piston rates (m/s) and
        whether the task is in contact (δ_f = 1: in free space the held value is not moved by Δy)."""
        g = self.gains
        if self._y is None:
            self.reset(f_meas_n, y_m)
        f = self.value
        if contact and f < 0.0:
            f = min(0.0, f - g.env_stiffness_n_per_m * (y_m - self._y))  # foot down (Δy < 0): more push
        self._y = float(y_m)
        w = 1.0
        for v in piston_speeds_m_s:
            w *= min(1.0, abs(v) / g.slide_speed_m_s) ** 2
        self.weight = w
        self.value = f + w * min(1.0, self.dt / g.time_constant_s) * (f_meas_n - f)
        return self.value
