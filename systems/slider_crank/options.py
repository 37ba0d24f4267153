"""Run options (``--plant KEY=VALUE``, ``--set KEY=VALUE``): frozen dataclasses that validate themselves."""

from __future__ import annotations

import math
from dataclasses import dataclass

from scenarios.loop import substeps
from systems.slider_crank.params import CONTROL_PERIOD_S, TIMESTEP_S

#: (τ1, τ2, τ3) of the trapezoidal speed, Sec. 4.1.2.
TRAPEZOID_CASES = {1: (40.0, 110.0, 150.0), 2: (50.0, 100.0, 150.0)}


def _check_range(name: str, value, low: float, high: float) -> None:
    number = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    if not (number and low <= value <= high):
        raise ValueError(f"{name} must be in [{low:g}, {high:g}], got {value!r}")


def _check_bool(name: str, value) -> None:
    if not isinstance(value, bool):
        raise ValueError(f"{name} must be true or false, got {value!r}")


@dataclass(frozen=True)
class SliderCrankPlantOptions:
    """The plant's options.

    Attributes
    ----------
    timestep_s : float
        Physics step (s); a whole number of them must make the 50 µs control period.
    segments : int
        Rod hinges (even, 4-16).
    current_loop : bool
        The FOC current loop as a first-order lag (2 kHz) instead of ideal.
    """

    timestep_s: float = TIMESTEP_S
    segments: int = 8
    current_loop: bool = False

    def __post_init__(self) -> None:
        _check_range("timestep_s", self.timestep_s, 1e-7, 5e-6)
        substeps(CONTROL_PERIOD_S, self.timestep_s)
        if not (isinstance(self.segments, int) and not isinstance(self.segments, bool)
                and 4 <= self.segments <= 16 and self.segments % 2 == 0):
            raise ValueError(f"segments must be an even integer in [4, 16], got {self.segments!r}")
        _check_bool("current_loop", self.current_loop)


@dataclass(frozen=True)
class ConstantSpeedOptions:
    """``slider-crank-constant-speed``: dθ/dτ = ``speed`` from θ = 0, rod undeformed (Sec. 4.1.1, Fig. 6).

    Attributes
    ----------
    speed : float
        dθ/dτ (-); 0.2 is 693 rad/s.
    duration_tau : float
        Run length in τ = ω_T t.
    disturbance : bool
        F = 49 N on the slider for 50 ≤ τ ≤ 200.
    drive : str
        ``"prescribed"`` (the paper's Sec. 4.1: the crank follows θ = ω τ
        exactly) or ``"constant_current"`` (the motor at a constant
        i_q = B_m ω/(g_r K_t), the viscous loss at the set speed: an
        uncontrolled drive whose speed is free to vary over a turn).
    """

    speed: float = 0.2
    duration_tau: float = 300.0
    disturbance: bool = False
    drive: str = "prescribed"

    def __post_init__(self) -> None:
        _check_range("speed", self.speed, 0.001, 0.3)
        _check_range("duration_tau", self.duration_tau, 1.0, 2000.0)
        _check_bool("disturbance", self.disturbance)
        if self.drive not in ("prescribed", "constant_current"):
            raise ValueError(f"drive must be 'prescribed' or 'constant_current', got {self.drive!r}")


@dataclass(frozen=True)
class TrapezoidOptions:
    """``slider-crank-trapezoid``: dθ/dτ 0 → 0.2 → 0 (Sec. 4.1.2, Fig. 7), from rest.

    Attributes
    ----------
    case : int
        1: (τ1, τ2, τ3) = (40, 110, 150); 2: (50, 100, 150).
    duration_tau : float
    disturbance : bool
    """

    case: int = 1
    duration_tau: float = 300.0
    disturbance: bool = False

    def __post_init__(self) -> None:
        if self.case not in TRAPEZOID_CASES or isinstance(self.case, bool):
            raise ValueError(f"case must be 1 or 2, got {self.case!r}")
        _check_range("duration_tau", self.duration_tau, 1.0, 2000.0)
        _check_bool("disturbance", self.disturbance)

    @property
    def taus(self) -> tuple[float, float, float]:
        return TRAPEZOID_CASES[self.case]


@dataclass(frozen=True)
class VscOptions:
    """``slider-crank-vsc-speed`` / ``-vsc-track`` (Sec. 4.2, Figs. 8-11).

    Attributes
    ----------
    disturbance : bool
        F = 49 N on the slider for 50 ≤ τ ≤ 200 (Figs. 9, 11).
    duration_tau : float
    """

    disturbance: bool = False
    duration_tau: float = 300.0

    def __post_init__(self) -> None:
        _check_bool("disturbance", self.disturbance)
        _check_range("duration_tau", self.duration_tau, 1.0, 2000.0)
