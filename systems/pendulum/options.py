"""Run options (``--plant KEY=VALUE``, ``--option KEY=VALUE``): frozen dataclasses that validate themselves."""

from __future__ import annotations

import math
from dataclasses import dataclass

from scenarios.loop import substeps
from systems.pendulum.params import CONTROL_PERIOD_S, TIMESTEP_S


def _check_range(name: str, value: float, low: float, high: float, *, either_sign: bool = False) -> None:
    """``ValueError`` naming ``name`` unless ``value`` (or ``|value|``) is a finite number in [low, high]."""
    number = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    if not (number and low <= (abs(value) if either_sign else value) <= high):
        size = " in magnitude" if either_sign else ""
        raise ValueError(f"{name} must be in [{low:g}, {high:g}]{size}, got {value!r}")


@dataclass(frozen=True)
class PendulumPlantOptions:
    """The plant's options.

    Attributes
    ----------
    timestep_s : float
        Physics time step (s); a whole number of them must make the 2 ms control period.
    """

    timestep_s: float = TIMESTEP_S

    def __post_init__(self) -> None:
        _check_range("timestep_s", self.timestep_s, 1e-6, CONTROL_PERIOD_S)
        substeps(CONTROL_PERIOD_S, self.timestep_s)  # ValueError unless it divides the period


@dataclass(frozen=True)
class StepOptions:
    """``pendulum-step``: the reference jumps from 0 to ``amplitude_deg`` at ``step_time_s`` (s)."""

    amplitude_deg: float = 30.0
    step_time_s: float = 0.5

    def __post_init__(self) -> None:
        _check_range("amplitude_deg", self.amplitude_deg, 1.0, 90.0, either_sign=True)
        _check_range("step_time_s", self.step_time_s, 0.0, 10.0)


@dataclass(frozen=True)
class SwingOptions:
    """``pendulum-swing``: the reference θ_ref = A sin(2π f t), A = ``amplitude_deg``, f = ``frequency_hz``."""

    amplitude_deg: float = 20.0
    frequency_hz: float = 0.5

    def __post_init__(self) -> None:
        _check_range("amplitude_deg", self.amplitude_deg, 0.0, 90.0, either_sign=True)
        _check_range("frequency_hz", self.frequency_hz, 0.01, 5.0)
