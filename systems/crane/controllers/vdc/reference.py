"""Desired trajectories of seed 001's experiments (Sec. VI-B, VI-C, Fig. 8, 10).

A :class:`CraneTask` gives, at time t, δ_f (eq. 22), the desired contact
force φ_d (N, along Y of {C}; negative: the end effector pushes down), and
the desired motion χ_d, χ̇_d along X of {C} (m, m/s, from the start point)
and, in free space, y_d, ẏ_d along Y (m, m/s, from the start point).
"""

from __future__ import annotations

import math
from dataclasses import dataclass


def ramp(t: float, t0: float, t1: float, a: float, b: float) -> float:
    """Linear ramp from a (t ≤ t0) to b (t ≥ t1)."""
    if t <= t0:
        return a
    if t >= t1:
        return b
    return a + (b - a) * (t - t0) / (t1 - t0)


def quintic(t: float, t0: float, t1: float, a: float, b: float) -> tuple[float, float]:
    """Rest-to-rest quintic from a to b over [t0, t1]: (value, rate)."""
    if t <= t0:
        return a, 0.0
    if t >= t1:
        return b, 0.0
    T = t1 - t0
    s = (t - t0) / T
    return a + (b - a) * (10 * s**3 - 15 * s**4 + 6 * s**5), (b - a) * (30 * s**2 - 60 * s**3 + 30 * s**4) / T


@dataclass(frozen=True)
class CraneTask:
    """Force/motion task.

    Attributes
    ----------
    contact : bool
        δ_f = 1 (hybrid motion/force, eq. 34) or 0 (free space: Y position control).
    f_max_n : float
        Desired contact force at the plateau (N, < 0 pushes down).
    ramp_down : (float, float)
        φ_d ramps 0 → f_max over [t0, t1] (s).
    ramp_up : (float, float) or None
        φ_d ramps f_max → 0 over [t0, t1] (s).
    travel_m : float
        χ_d travels 0 → travel along X of {C}...
    travel_window : (float, float) or None
        ... over [t0, t1] (s) (quintic).
    y_travel_m, y_window
        Free space only: Y motion (m) over [t0, t1].
    """

    contact: bool = True
    f_max_n: float = -8000.0
    ramp_down: tuple[float, float] = (0.0, 2.0)
    ramp_up: tuple[float, float] | None = None
    travel_m: float = 0.0
    travel_window: tuple[float, float] | None = None
    y_travel_m: float = 0.0
    y_window: tuple[float, float] | None = None
    free_until_s: float = 0.0
    free_lift_m: float = 0.05
    free_travel_m: float = 0.5

    def __post_init__(self) -> None:
        if not math.isfinite(self.f_max_n):
            raise ValueError(f"f_max_n must be finite, got {self.f_max_n!r}")
        for name in ("ramp_down", "ramp_up", "travel_window", "y_window"):
            w = getattr(self, name)
            if w is not None and not (len(w) == 2 and w[0] < w[1]):
                raise ValueError(f"{name} must be (t0, t1) with t0 < t1, got {w!r}")

    def at(self, t: float) -> tuple[float, float, float, float, float, float]:
        """(δ_f, φ_d (N), χ_d (m), χ̇_d (m/s), y_d (m), ẏ_d (m/s)) at t (s)."""
        T = self.free_until_s
        if t < T:  # the free-space calibration phase: up, out along X and back, down (quintics)
            y, yd = quintic(t, 0.0, 1.0, 0.0, self.free_lift_m)
            if t > T - 1.0:
                y, yd = quintic(t, T - 1.0, T, self.free_lift_m, 0.0)
            chi, chid = quintic(t, 1.0, 0.5 * T, 0.0, self.free_travel_m)
            if t > 0.5 * T:
                chi, chid = quintic(t, 0.5 * T, T - 1.0, self.free_travel_m, 0.0)
            return 0.0, 0.0, chi, chid, y, yd
        phi = 0.0
        if self.contact:
            phi = ramp(t, *self.ramp_down, 0.0, self.f_max_n)
            if self.ramp_up is not None and t > self.ramp_up[0]:
                phi = ramp(t, *self.ramp_up, self.f_max_n, 0.0)
        chi, chid = (0.0, 0.0) if self.travel_window is None else quintic(t, *self.travel_window, 0.0, self.travel_m)
        y, yd = (0.0, 0.0) if self.y_window is None else quintic(t, *self.y_window, 0.0, self.y_travel_m)
        return (1.0 if self.contact else 0.0), phi, chi, chid, y, yd

    def phases(self) -> tuple[tuple[str, float, float], ...]:
        """Table II phases: (name, t0, t1)."""
        out = [("down-ramp", self.ramp_down[0], self.ramp_down[1])]
        if self.free_until_s > 0.0:
            out.insert(0, ("calibration", 0.0, self.free_until_s))
        if self.travel_window is not None:
            out.append(("constrained motion", self.travel_window[0], self.travel_window[1]))
        if self.ramp_up is not None:
            out.append(("up-ramp", self.ramp_up[0], self.ramp_up[1]))
        return tuple(out)
