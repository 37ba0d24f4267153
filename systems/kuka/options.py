"""Run options of the KUKA 361 (``--plant KEY=VALUE``, ``--option KEY=VALUE``): frozen, validated."""

from __future__ import annotations

import math
from dataclasses import dataclass

from systems.kuka.params import CONTROL_PERIOD_S, TIMESTEP_S


def _check(name: str, value, lo: float, hi: float) -> None:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not (math.isfinite(value) and lo <= value <= hi):
        raise ValueError(f"{name} must be a number in [{lo:g}, {hi:g}], got {value!r}")


def _check_bool(name: str, value) -> None:
    if not isinstance(value, bool):
        raise ValueError(f"{name} must be true or false, got {value!r}")


@dataclass(frozen=True)
class KukaPlantOptions:
    """The plant's options.

    Attributes
    ----------
    timestep_s : float
        Physics step (s); a whole number of them must make the 2.5 ms control
        period.  The contacts' time constant is twice it (``systems.kuka.model``).
    friction : bool
        The drives' Coulomb friction and constant offsets on (viscous friction is always on).
    """

    timestep_s: float = TIMESTEP_S
    friction: bool = True

    def __post_init__(self) -> None:
        _check("timestep_s", self.timestep_s, 1e-5, CONTROL_PERIOD_S)
        ratio = CONTROL_PERIOD_S / self.timestep_s
        if abs(ratio - round(ratio)) > 1e-9 * ratio:
            raise ValueError(f"timestep_s must divide the {CONTROL_PERIOD_S} s control period, got {self.timestep_s!r}")
        _check_bool("friction", self.friction)


@dataclass(frozen=True)
class ForceRegulationOptions:
    """``kuka-force-regulation`` (Fig. 2).  Step and ramp amplitudes are not in the paper: chosen here.

    Attributes
    ----------
    gap_m : float
        Start gap between the lowest ball and the plate (m); ≈ 0.1 m brings the
        touch-down just before 10 s at A_f·F_d = 10 mm/s.
    f_n : float
        Desired force from t = 0 (N), 20 (Fig. 2).
    step_time_s, step_to_n : float
        The force reference steps to ``step_to_n`` at ``step_time_s``.
    ramp_start_s, ramp_end_s, ramp_to_n : float
        Then ramps linearly to ``ramp_to_n``.  CHOSEN 20 N (was 15 N): the balls sit on a 62.5 mm
        circle, so a moment of F · 31 mm about the line through two balls unloads the third (0.47 N m at
        15 N, 0.62 N m at 20 N), and the controller's torque scatter at the wrist (encoder counts through
        the joint gains, a few tenths of N m) unloaded a ball for single samples below ≈ 19.5 N
        (``docs/kuka.md``, "Contact: lifted samples").  The paper gives no amplitudes.
    duration_s : float
    tilt_deg : float
        The plate's true tilt about X (deg), unknown to the controller.
    adapt : bool
        Parameter adaptation on.
    """

    gap_m: float = 0.095
    f_n: float = 20.0
    step_time_s: float = 20.0
    step_to_n: float = 30.0
    ramp_start_s: float = 26.0
    ramp_end_s: float = 32.0
    ramp_to_n: float = 20.0
    duration_s: float = 38.0
    tilt_deg: float = 0.0
    adapt: bool = True

    def __post_init__(self) -> None:
        _check("gap_m", self.gap_m, 0.0, 0.3)
        for name in ("f_n", "step_to_n", "ramp_to_n"):
            _check(name, getattr(self, name), 0.0, 200.0)
        _check("duration_s", self.duration_s, 0.01, 120.0)
        _check("step_time_s", self.step_time_s, 0.0, 120.0)
        _check("ramp_start_s", self.ramp_start_s, self.step_time_s, 120.0)
        _check("ramp_end_s", self.ramp_end_s, self.ramp_start_s, 120.0)
        _check("tilt_deg", self.tilt_deg, -15.0, 15.0)
        _check_bool("adapt", self.adapt)


@dataclass(frozen=True)
class HybridOptions:
    """``kuka-hybrid`` (Figs. 3-4) and ``kuka-inclined`` (Figs. 5-6).

    Attributes
    ----------
    gap_m : float
        Start gap (m).
    f_n : float
        Desired force (N), 40.
    move_start_s, move_end_s : float
        The Y motion's window (s): 20 to 27.
    v_y_m_s : float
        Its speed along Y of the nominal plate frame (m/s), 0.030.
    duration_s : float
    tilt_deg : float
        The plate's true tilt about X (deg): 0 (hybrid) or 5.5 (inclined).
    adapt : bool
    """

    gap_m: float = 0.095
    f_n: float = 40.0
    move_start_s: float = 20.0
    move_end_s: float = 27.0
    v_y_m_s: float = 0.030
    duration_s: float = 32.0
    tilt_deg: float = 0.0
    adapt: bool = True

    def __post_init__(self) -> None:
        _check("gap_m", self.gap_m, 0.0, 0.3)
        _check("f_n", self.f_n, 0.0, 200.0)
        _check("move_start_s", self.move_start_s, 0.0, 120.0)
        _check("move_end_s", self.move_end_s, self.move_start_s, 120.0)
        _check("v_y_m_s", self.v_y_m_s, -0.1, 0.1)
        _check("duration_s", self.duration_s, 0.01, 120.0)
        _check("tilt_deg", self.tilt_deg, -15.0, 15.0)
        _check_bool("adapt", self.adapt)


@dataclass(frozen=True)
class InclinedOptions(HybridOptions):
    """``kuka-inclined``: :class:`HybridOptions` with the plate tilted 5.5° about X (Figs. 5-6)."""

    tilt_deg: float = 5.5


@dataclass(frozen=True)
class FreeMotionOptions:
    """``kuka-free-motion``: a point-to-point move without contact (quintic in joint space).

    Attributes
    ----------
    move_s : float
        Duration of the move (s).
    hold_s : float
        Rest before and after it (s).
    dq1_deg, dq2_deg, dq3_deg : float
        Joint increments of axes 1-3 (deg); the wrist turns dq_wrist_deg on axes 4-6.
    dq_wrist_deg : float
    """

    move_s: float = 3.0
    hold_s: float = 0.5
    dq1_deg: float = 30.0
    dq2_deg: float = -10.0
    dq3_deg: float = 15.0
    dq_wrist_deg: float = 20.0

    def __post_init__(self) -> None:
        _check("move_s", self.move_s, 0.2, 60.0)
        _check("hold_s", self.hold_s, 0.0, 30.0)
        for name in ("dq1_deg", "dq2_deg", "dq3_deg", "dq_wrist_deg"):
            _check(name, getattr(self, name), -60.0, 60.0)
