"""The crank's prescribed motions (Sec. 4.1), in τ = ω_T t and in SI (no MuJoCo).

Each is a callable ``t_s -> (θ rad, θ̇ rad/s, θ̈ rad/s²)``.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class ConstantSpeed:
    """θ = ω τ: dθ/dτ = ``speed`` from θ = 0 at τ = 0 (Sec. 4.1.1: 0.2)."""

    speed: float
    omega_t_rad_s: float

    def in_tau(self, tau: float) -> tuple[float, float, float]:
        return self.speed * tau, self.speed, 0.0

    def __call__(self, t_s: float) -> tuple[float, float, float]:
        th, w, _ = self.in_tau(self.omega_t_rad_s * t_s)
        return th, w * self.omega_t_rad_s, 0.0


@dataclass(frozen=True)
class Trapezoid:
    """The trapezoidal speed of Sec. 4.1.2 (dθ_d/dτ 0 → peak over τ1, held to τ2, → 0 at τ3), θ its integral.

    θ(τ3) = peak (τ1 + 2(τ2 - τ1) + (τ3 - τ2))/2: 22 rad for case 1, 20 for case 2.
    """

    tau1: float
    tau2: float
    tau3: float
    omega_t_rad_s: float
    peak: float = 0.2

    def __post_init__(self) -> None:
        if not 0.0 < self.tau1 <= self.tau2 < self.tau3:
            raise ValueError(f"need 0 < τ1 <= τ2 < τ3, got {(self.tau1, self.tau2, self.tau3)!r}")

    def in_tau(self, tau: float) -> tuple[float, float, float]:
        """(θ, dθ/dτ, d²θ/dτ²) at τ."""
        t1, t2, t3, w = self.tau1, self.tau2, self.tau3, self.peak
        if tau <= 0.0:
            return 0.0, 0.0, 0.0
        if tau <= t1:
            return 0.5 * w * tau * tau / t1, w * tau / t1, w / t1
        th1 = 0.5 * w * t1
        if tau <= t2:
            return th1 + w * (tau - t1), w, 0.0
        th2 = th1 + w * (t2 - t1)
        down = t3 - t2
        if tau <= t3:
            s = tau - t2
            return th2 + w * (s - 0.5 * s * s / down), w * (t3 - tau) / down, -w / down
        return th2 + 0.5 * w * down, 0.0, 0.0

    def __call__(self, t_s: float) -> tuple[float, float, float]:
        wt = self.omega_t_rad_s
        th, w, a = self.in_tau(wt * t_s)
        return th, w * wt, a * wt * wt
