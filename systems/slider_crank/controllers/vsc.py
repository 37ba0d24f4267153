"""Reaching-law variable structure control of the slider-crank (seed 003, Sec. 3), on the sensors only.

Both laws work in the paper's units (τ = ω_T t, U = I_q* = g_r K_t i_q*/(ρA l³ ω_T²),
with ρAl³ for the printed ρAl², see ``docs/slider_crank.md``) on the one-mode
model q = [θ, g] (:class:`systems.slider_crank.controllers.one_mode.OneModeModel`):

* integral VSC speed control, eq. 22 and 30:
  S = C1 e + C2 ∫₀^τ e dτ, e = q' - q'_d, U = -(C1 b)⁻¹ [C2 e + C1 (a - q''_d) + P S + Q |S|^κ sat(S)];
* VSC tracking, eq. 26 and 31:
  S = C_i ẽ_i + C_j ẽ_j, ẽ_i = q - q_d, ẽ_j = q' - q'_d,
  U = -(C_j b)⁻¹ [C_i ẽ_j + C_j (a - q''_d) + P S + Q |S|^κ sat(S)];

with the reaching law of eq. 28 and sgn replaced by sat(S/Δ) (eq. 32).  The
paper's gain rows are over q = [θ h f g Ψ] (Appendix D); the reduced model
has no h, f (axially rigid) and Ψ = π g (slaved), so the θ entry is kept, the
g entry becomes C_g + π C_Ψ and h, f drop.  For the speed law C1 = C_j (on
the speed error) and C2 = C_i (on its integral), as eq. 26 pairs C_i with
the lower derivative.  Other readings (``mapping``: ``swapped``, ``no_psi``,
``flipped``; ``rod_gain_scale``) exist to measure why the deflection is not
reduced (``docs/slider_crank.md``, "Why the VSC cannot reduce the deflection").

Measurements: the crank encoder and its differenced speed, and g from two
strain gauges at the hinges beside midspan (:mod:`systems.slider_crank.sensors`),
ġ by differencing.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from systems.slider_crank.controllers.one_mode import OneModeModel
from systems.slider_crank.params import CONTROL_PERIOD_S, SliderCrankParams


@dataclass(frozen=True)
class VSCGains:
    """Gains of Sec. 4.2 over q = [θ h f g Ψ], reaching law P, Q, κ, boundary layer Δ.

    Attributes
    ----------
    c_i, c_j : tuple of 5 floats
    p, q : float
        P, Q of eq. 28.
    kappa : float
        κ of eq. 28 (0.3).
    boundary : float
        Δ of eq. 32 (0.5).
    name : str
    mapping : str
        The reading of the rows (:data:`MAPPINGS`; ``"paper"`` is the one
        described in the module docstring).
    rod_gain_scale : float
        Factor on the g entries (1: the paper's).
    """

    c_i: tuple[float, ...]
    c_j: tuple[float, ...]
    p: float
    q: float
    kappa: float = 0.3
    boundary: float = 0.5
    name: str = ""
    mapping: str = "paper"
    rod_gain_scale: float = 1.0

    def reduced(self, row: tuple[float, ...]) -> np.ndarray:
        """The row over [θ, g] under :attr:`mapping`: θ's entry, and g's (plus π Ψ's, Ψ = π g) times the scale."""
        if self.mapping not in MAPPINGS:
            raise ValueError(f"mapping must be one of {', '.join(MAPPINGS)}, got {self.mapping!r}")
        rod = row[3] if self.mapping == "no_psi" else row[3] + math.pi * row[4]
        if self.mapping == "flipped":
            rod = -rod
        return np.array([row[0], self.rod_gain_scale * rod])

    def rows(self, mode: str) -> tuple[np.ndarray, np.ndarray]:
        """(row on the lower derivative, row on the higher): eq. 22's (C2, C1) or eq. 26's (C_i, C_j).

        Eq. 26 pairs C_i with the lower derivative (ẽ_i = q - q_d); the speed
        law's printed rows are read the same way, C2 = C_i on ∫e and C1 = C_j
        on e, except under ``mapping="swapped"`` (C1 = C_i, C2 = C_j).
        """
        lo, hi = self.reduced(self.c_i), self.reduced(self.c_j)
        if mode == "speed" and self.mapping == "swapped":
            lo, hi = hi, lo
        return lo, hi


#: The gain-to-state readings :class:`VSCGains` knows (see :attr:`VSCGains.mapping`).
MAPPINGS = ("paper", "swapped", "no_psi", "flipped")


#: Sec. 4.2.1 (constant speed) and 4.2.2 (trapezoid).
SPEED_GAINS = VSCGains((0.06, 0.03, 0.02, 0.008, 0.005), (0.5, 0.65, 0.8, -0.05, -0.02), 0.003, 2e-4, name="speed")
TRACK_GAINS = VSCGains((5.0, 6.0, 12.0, 0.08, 0.05), (50.0, 10.0, 30.0, 0.75, 0.35), 0.05, 0.0025, name="track")


def sat(s: float, boundary: float) -> float:
    """Eq. 32."""
    return s / boundary if abs(s) <= boundary else math.copysign(1.0, s)


class VSCController:
    """Eq. 30 (``mode="speed"``) or eq. 31 (``mode="track"``) on a trajectory ``t_s -> (θ, θ̇, θ̈)``.

    Parameters
    ----------
    params : SliderCrankParams
    gains : VSCGains
    trajectory : callable
    mode : str
    omega1_rad_s, zeta1 : float
        The rod's first mode for the one-mode model.
    """

    sample_time_s = CONTROL_PERIOD_S

    def __init__(self, params: SliderCrankParams, gains: VSCGains, trajectory, mode: str, *,
                 omega1_rad_s: float, zeta1: float) -> None:
        if mode not in ("speed", "track"):
            raise ValueError(f"mode must be 'speed' or 'track', got {mode!r}")
        self.params, self.gains, self.trajectory, self.mode = params, gains, trajectory, mode
        self.model = OneModeModel(params, omega1_rad_s, zeta1)
        self.wt = params.omega_t_rad_s
        rod = params.rod
        # U = I_q* = g_r K_t i_q / (ρA l³ ω_T²)
        self.amps_per_u = rod.mass_per_length_kg_m * rod.length_m**3 * self.wt**2 / self.model.torque_per_amp
        self.c_lo, self.c_hi = gains.rows(mode)
        self.record: dict[str, float] = {}
        self._integral = np.zeros(2)
        self._last: tuple[float, float] | None = None

    def reset(self, meas) -> None:
        self._integral = np.zeros(2)
        self._last = None

    def step(self, t_s: float, meas) -> tuple[float]:
        th_d, w_d, a_d = self.trajectory(t_s)
        g = meas.g1
        if self._last is None or t_s <= self._last[0]:
            g_dot = 0.0
        else:
            g_dot = (g - self._last[1]) / (t_s - self._last[0])
        self._last = (t_s, g)
        q = np.array([meas.theta_rad, g])
        qd = np.array([meas.theta_dot_rad_s, g_dot])
        a_si, b_si = self.model.ab(q, qd)
        wt = self.wt
        # to τ units: q' = q̇/ω_T, q'' = q̈/ω_T², and U in place of i_q
        a = a_si / wt**2
        b = b_si * self.amps_per_u / wt**2
        e = qd / wt - np.array([w_d / wt, 0.0])
        qdd_d = np.array([a_d / wt**2, 0.0])
        gn = self.gains
        if self.mode == "speed":
            s = float(self.c_hi @ e + self.c_lo @ self._integral)
            lead, drive = self.c_lo @ e, self.c_hi
        else:
            e_pos = q - np.array([th_d, 0.0])
            s = float(self.c_lo @ e_pos + self.c_hi @ e)
            lead, drive = self.c_lo @ e, self.c_hi
        reach = gn.p * s + gn.q * abs(s) ** gn.kappa * sat(s, gn.boundary)
        u = -(float(lead) + float(drive @ (a - qdd_d)) + reach) / float(drive @ b)
        self._integral = self._integral + e * (wt * self.sample_time_s)
        i_q = u * self.amps_per_u
        self.record = {"theta_ref": th_d, "theta_dot_ref": w_d, "s": s, "u_dimensionless": u, "g1_est": g}
        return (i_q,)
